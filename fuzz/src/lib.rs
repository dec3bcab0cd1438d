//! Shared helpers of the pitsil fuzz targets: reader invariants and the point-set decoder.
#![allow(missing_docs)]

use pitsil_core::DVec3;
use pitsil_io::{Cloud, Format, ReadOptions};
use std::path::Path;

/// Reads `data` as `format` from memory; an error is fine, a panic is a finding. A cloud that
/// loads must be self-consistent.
pub fn read_and_check(data: &[u8], format: Format, opts: &ReadOptions) -> Option<Cloud> {
    let name = Path::new("fuzz-input");
    match pitsil_io::read_bytes(name, data, format, opts) {
        Ok(cloud) => {
            check_cloud(&cloud);
            Some(cloud)
        }
        Err(e) => {
            // The error must render.
            let _ = e.to_string();
            None
        }
    }
}

/// Invariants every loaded cloud satisfies (see the `Cloud` and `Scan` docs).
pub fn check_cloud(c: &Cloud) {
    let n = c.positions.len();
    assert_eq!(c.len(), n);
    for s in &c.scans {
        assert!(
            s.start.checked_add(s.len).is_some_and(|e| e <= n),
            "scan {s:?} runs past the {n} records"
        );
    }
    // At most 64 attributes: a LAS file may describe thousands of extra bytes, and checking
    // every one over every record made inputs time out in this check, not in the reader.
    for name in c.attribute_names().into_iter().take(64) {
        let v = c
            .attribute_values(&name)
            .unwrap_or_else(|| panic!("attribute {name} is listed but has no values"));
        assert_eq!(
            v.len(),
            n,
            "attribute {name} has {} values for {n} records",
            v.len()
        );
    }
    assert!(c.finite_count() <= n);
    let _ = c.bounding_box();
    let _ = c.info().to_json();
}

/// Installs (once) a panic hook that does not abort, for targets whose front end catches
/// panics of a third-party decoder (`las`, `e57`): such a caught panic is tolerated, an
/// uncaught one still aborts in libFuzzer's `catch_unwind`. Set `PITSIL_FUZZ_STRICT=1` to keep
/// libFuzzer's aborting hook and see the third-party panics too.
pub fn tolerate_caught_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if std::env::var_os("PITSIL_FUZZ_STRICT").is_none() {
            std::panic::set_hook(Box::new(|_| {}));
        }
    });
}

/// Bytes consumed from the front; zeros once exhausted.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, pos: 0 }
    }
    pub fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos = (self.pos + 1).min(self.data.len());
        b
    }
    pub fn f64_bits(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }
}

/// `2^e` for any `e` (0 or infinity outside the f64 range), exactly.
pub fn pow2(e: i32) -> f64 {
    let mut s = 1.0f64;
    let (step, k) = if e >= 0 {
        (2f64.powi(64), e)
    } else {
        (2f64.powi(-64), -e)
    };
    let mut k = k;
    while k >= 64 {
        s *= step;
        k -= 64;
    }
    let last = 2f64.powi(k);
    if e >= 0 {
        s * last
    } else {
        s / last
    }
}

/// A decoded point set with what the decoder did.
#[derive(Debug, Clone)]
pub struct PointSet {
    pub points: Vec<DVec3>,
}

/// The hull targets' input: a flag byte, then [`decode_points`]`(.., 4, 40)`; `None` for no
/// bytes. `PITSIL_FUZZ_PRINT=1` prints what was decoded.
pub fn flags_and_points(data: &[u8]) -> Option<(u8, Vec<DVec3>)> {
    let (&flags, rest) = data.split_first()?;
    let pts = decode_points(&mut Bytes::new(rest), 4, 40).points;
    if std::env::var_os("PITSIL_FUZZ_PRINT").is_some() {
        eprintln!("flags {flags:#04x} points {pts:?}");
    }
    Some((flags, pts))
}

/// Decodes 4–40 points: a header (count, mode, exponent, offset), 3 bytes per point on a
/// small integer lattice, then edit operations until the bytes run out: duplicate a point,
/// midpoint of two points, next float in one coordinate, or raw f64 bits for one coordinate.
///
/// Mode bits: 0–1 lattice width (3, 5, 17 or 256 values), 2 scale by `2^e` with `e` in
/// -128..=127, 3 scale by `2^(8e)` instead (overflow/underflow territory), 4 translate by a
/// lattice offset times `2^(e/2)`.
pub fn decode_points(b: &mut Bytes, min: usize, max: usize) -> PointSet {
    let n = min + b.u8() as usize % (max - min + 1);
    let mode = b.u8();
    let e = b.u8() as i8 as i32;
    let off = [b.u8(), b.u8(), b.u8()];
    let coord = |v: u8| -> f64 {
        match mode & 3 {
            0 => (v % 3) as f64 - 1.0,
            1 => (v % 5) as f64 - 2.0,
            2 => (v % 17) as f64 - 8.0,
            _ => v as i8 as f64,
        }
    };
    let scale = if mode & 8 != 0 {
        pow2(8 * e)
    } else if mode & 4 != 0 {
        pow2(e)
    } else {
        1.0
    };
    let shift = if mode & 16 != 0 {
        DVec3::new(off[0] as i8 as f64, off[1] as i8 as f64, off[2] as i8 as f64) * pow2(e / 2)
    } else {
        DVec3::ZERO
    };
    let mut pts: Vec<DVec3> = (0..n)
        .map(|_| {
            let p = DVec3::new(coord(b.u8()), coord(b.u8()), coord(b.u8()));
            p * scale + shift
        })
        .collect();
    while b.remaining() > 0 {
        let op = b.u8();
        let i = b.u8() as usize % n;
        match op % 4 {
            0 => {
                let j = b.u8() as usize % n;
                pts[i] = pts[j];
            }
            1 => {
                let (j, k) = (b.u8() as usize % n, b.u8() as usize % n);
                pts[i] = (pts[j] + pts[k]) * 0.5;
            }
            2 => {
                let k = (op as usize >> 2) % 3;
                let x = pts[i][k];
                let up = op & 0x80 != 0;
                pts[i][k] = next_float(x, up);
            }
            _ => {
                let k = (op as usize >> 2) % 3;
                pts[i][k] = b.f64_bits();
            }
        }
    }
    PointSet { points: pts }
}

/// The neighbouring float of `x` upwards or downwards (finite `x` only; others unchanged).
pub fn next_float(x: f64, up: bool) -> f64 {
    if !x.is_finite() {
        return x;
    }
    if x == 0.0 {
        let t = f64::from_bits(1);
        return if up { t } else { -t };
    }
    let bits = x.to_bits();
    let away = (x > 0.0) == up;
    f64::from_bits(if away { bits + 1 } else { bits - 1 })
}

/// Number of distinct points (by `==`, so `-0.0 == 0.0`).
pub fn distinct(points: &[DVec3]) -> Vec<DVec3> {
    let mut d: Vec<DVec3> = Vec::new();
    for &p in points {
        if !d.contains(&p) {
            d.push(p);
        }
    }
    d
}

fn orient3d(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    let k = |p: DVec3| robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    };
    robust::orient3d(k(a), k(b), k(c), k(d))
}

/// Exact: are all points on one line?
pub fn all_collinear(d: &[DVec3]) -> bool {
    if d.len() < 3 {
        return true;
    }
    let a = d[0];
    let b = d[1];
    d[2..]
        .iter()
        .all(|&c| pitsil_core::predicates::collinear(a, b, c))
}

/// Exact: are all points in one plane?
pub fn all_coplanar(d: &[DVec3]) -> bool {
    if d.len() < 4 {
        return true;
    }
    let a = d[0];
    let b = d[1];
    let Some(&c) = d[2..]
        .iter()
        .find(|&&c| !pitsil_core::predicates::collinear(a, b, c))
    else {
        return true;
    };
    d.iter().all(|&p| orient3d(a, b, c, p) == 0.0)
}

/// Writes `data` to a per-process scratch file (on /dev/shm when it exists) named
/// `input.<ext>` and returns its path, for the readers that stream from disk.
pub fn scratch_file(ext: &str, data: &[u8]) -> std::path::PathBuf {
    let dir = if Path::new("/dev/shm").is_dir() {
        std::path::PathBuf::from("/dev/shm")
    } else {
        std::env::temp_dir()
    };
    let path = dir.join(format!("pitsil-fuzz-{}.{ext}", std::process::id()));
    std::fs::write(&path, data).expect("cannot write the scratch file");
    path
}

/// Whether every coordinate is 0 or of magnitude in `[2^-250, 2^250]`: there the `robust`
/// predicates neither overflow nor underflow, so the exact oracles are trustworthy.
pub fn in_exact_range(points: &[DVec3]) -> bool {
    let (lo, hi) = (pow2(-250), pow2(250));
    points
        .iter()
        .flat_map(|p| p.to_array())
        .all(|c| c == 0.0 || (c.abs() >= lo && c.abs() <= hi))
}

/// The set scaled by a power of two into [`in_exact_range`] (largest magnitude near 2^100),
/// when its dynamic range allows; scaling by `2^k` is exact there and keeps every orientation.
pub fn scaled_into_exact_range(points: &[DVec3]) -> Option<Vec<DVec3>> {
    let max = points
        .iter()
        .flat_map(|p| p.to_array())
        .fold(0.0f64, |m, c| m.max(c.abs()));
    if max == 0.0 || !max.is_finite() {
        return None;
    }
    let e = max.log2().floor() as i32;
    let s = pow2(100 - e);
    let scaled: Vec<DVec3> = points.iter().map(|&p| p * s).collect();
    // Exactness of the scaling: scaling back must restore every coordinate.
    let back = pow2(e - 100);
    let exact = scaled.iter().zip(points).all(|(q, p)| *q * back == *p);
    (exact && in_exact_range(&scaled)).then_some(scaled)
}
