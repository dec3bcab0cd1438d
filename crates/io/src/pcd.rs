//! PCD (Point Cloud Library) reader: ascii, binary and binary_compressed (LZF) data.

use crate::attributes::{Attrs, Ty};
use crate::cloud::{Cloud, Scan};
use crate::error::{Fail, PResult};
use crate::text::{lines, num, show, split_into};
use crate::Format;

/// Decompresses LZF data (the format of liblzf, used by PCD binary_compressed) into exactly
/// `out_len` bytes.
pub(crate) fn lzf_decompress(input: &[u8], out_len: usize) -> Option<Vec<u8>> {
    let mut out: Vec<u8> = Vec::with_capacity(out_len);
    let mut i = 0usize;
    while i < input.len() {
        let ctrl = input[i] as usize;
        i += 1;
        if ctrl < 32 {
            // Literal run of ctrl + 1 bytes.
            let n = ctrl + 1;
            let lit = input.get(i..i + n)?;
            if out.len() + n > out_len {
                return None;
            }
            out.extend_from_slice(lit);
            i += n;
        } else {
            // Back reference.
            let mut len = ctrl >> 5;
            if len == 7 {
                len += *input.get(i)? as usize;
                i += 1;
            }
            len += 2;
            let back = ((ctrl & 0x1f) << 8) + *input.get(i)? as usize + 1;
            i += 1;
            if back > out.len() || out.len() + len > out_len {
                return None;
            }
            let start = out.len() - back;
            if back >= len {
                out.extend_from_within(start..start + len);
            } else {
                for k in 0..len {
                    let b = out[start + k];
                    out.push(b);
                }
            }
        }
    }
    (out.len() == out_len).then_some(out)
}

/// One PCD column after COUNT expansion.
struct Col {
    name: String,
    ty: Ty,
    size: usize,
    /// Source type letter and size, for decoding.
    kind: u8,
    /// Byte offset within a binary record.
    offset: usize,
    /// Index of the field (before COUNT expansion) for the SoA compressed layout.
    field: usize,
    /// Element index within the field.
    elem: usize,
}

fn decode(kind: u8, size: usize, b: &[u8]) -> f64 {
    let mut a = [0u8; 8];
    if let Some(s) = b.get(..size) {
        a[..size].copy_from_slice(s);
    }
    match (kind, size) {
        (b'F', 4) => f32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
        (b'F', 8) => f64::from_le_bytes(a),
        (b'I', 1) => a[0] as i8 as f64,
        (b'I', 2) => i16::from_le_bytes([a[0], a[1]]) as f64,
        (b'I', 4) => i32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
        (b'I', 8) => i64::from_le_bytes(a) as f64,
        (b'U', 1) => a[0] as f64,
        (b'U', 2) => u16::from_le_bytes([a[0], a[1]]) as f64,
        (b'U', 4) => u32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
        (b'U', 8) => u64::from_le_bytes(a) as f64,
        _ => f64::NAN,
    }
}

fn attr_ty(kind: u8, size: usize) -> Ty {
    match (kind, size) {
        (b'F', 4) => Ty::F32,
        (b'I', 1) => Ty::I8,
        (b'I', 2) => Ty::I16,
        (b'I', 4) => Ty::I32,
        (b'U', 1) => Ty::U8,
        (b'U', 2) => Ty::U16,
        (b'U', 4) => Ty::U32,
        _ => Ty::F64,
    }
}

fn parse_usize(t: &[u8], ln: usize, what: &str) -> PResult<usize> {
    std::str::from_utf8(t)
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
        .ok_or_else(|| Fail::at_line(ln, format!("bad {what} '{}'", show(t))))
}

/// Quaternion (w, x, y, z) to a row-major rotation matrix.
pub(crate) fn quat_to_matrix(w: f64, x: f64, y: f64, z: f64) -> [[f64; 3]; 3] {
    let n = (w * w + x * x + y * y + z * z).sqrt();
    let (w, x, y, z) = if n > 0.0 {
        (w / n, x / n, y / n, z / n)
    } else {
        (1.0, 0.0, 0.0, 0.0)
    };
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// Reads a PCD file.
pub(crate) fn read_pcd(bytes: &[u8]) -> PResult<Cloud> {
    let mut fields: Vec<String> = Vec::new();
    let mut sizes: Vec<usize> = Vec::new();
    let mut types: Vec<u8> = Vec::new();
    let mut counts: Vec<usize> = Vec::new();
    let mut width: Option<usize> = None;
    let mut height: usize = 1;
    let mut points: Option<usize> = None;
    let mut viewpoint: Option<[f64; 7]> = None;
    let mut data: Option<(String, usize, usize)> = None; // (kind, line, byte offset of data)
    let mut toks = Vec::new();
    let mut offset = 0usize;
    let mut ln = 0usize;
    while offset < bytes.len() {
        let end = bytes[offset..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |k| offset + k);
        let raw = &bytes[offset..end];
        let line = raw.strip_suffix(b"\r").unwrap_or(raw);
        ln += 1;
        let next = (end + 1).min(bytes.len());
        split_into(line, &mut toks);
        offset = next;
        let Some(key) = toks.first() else { continue };
        if key.starts_with(b"#") {
            continue;
        }
        let key = show(key).to_ascii_uppercase();
        let rest = &toks[1..];
        match key.as_str() {
            "VERSION" => {}
            "FIELDS" | "COLUMNS" => fields = rest.iter().map(|t| show(t)).collect(),
            "SIZE" => {
                sizes = rest
                    .iter()
                    .map(|t| parse_usize(t, ln, "SIZE"))
                    .collect::<PResult<_>>()?
            }
            "TYPE" => types = rest.iter().map(|t| t.first().copied().unwrap_or(b'?').to_ascii_uppercase()).collect(),
            "COUNT" => {
                counts = rest
                    .iter()
                    .map(|t| parse_usize(t, ln, "COUNT"))
                    .collect::<PResult<_>>()?
            }
            "WIDTH" => width = Some(parse_usize(rest.first().copied().unwrap_or(b""), ln, "WIDTH")?),
            "HEIGHT" => height = parse_usize(rest.first().copied().unwrap_or(b""), ln, "HEIGHT")?,
            "POINTS" => points = Some(parse_usize(rest.first().copied().unwrap_or(b""), ln, "POINTS")?),
            "VIEWPOINT" => {
                let mut v = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
                if rest.len() != 7 {
                    return Err(Fail::at_line(ln, "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)"));
                }
                for (k, t) in rest.iter().enumerate() {
                    v[k] = num(t).ok_or_else(|| Fail::at_line(ln, format!("'{}' is not a number", show(t))))?;
                }
                viewpoint = Some(v);
            }
            "DATA" => {
                let kind = rest.first().map(|t| show(t).to_ascii_lowercase()).unwrap_or_default();
                data = Some((kind, ln, next));
                break;
            }
            _ => {
                return Err(Fail::at_line(
                    ln,
                    format!(
                        "not a PCD header: expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA, found '{}'",
                        show(toks[0])
                    ),
                ))
            }
        }
    }
    let Some((kind, data_line, data_off)) = data else {
        return Err(Fail::bad("PCD header has no DATA line"));
    };
    if fields.is_empty() {
        return Err(Fail::bad("PCD header has no FIELDS line"));
    }
    let nf = fields.len();
    if counts.is_empty() {
        counts = vec![1; nf];
    }
    if kind != "ascii" && (sizes.len() != nf || types.len() != nf) || counts.len() != nf {
        return Err(Fail::bad(format!(
            "PCD header: FIELDS has {nf} entries but SIZE has {}, TYPE {} and COUNT {}",
            sizes.len(),
            types.len(),
            counts.len()
        )));
    }
    if sizes.len() != nf {
        sizes = vec![4; nf];
    }
    if types.len() != nf {
        types = vec![b'F'; nf];
    }
    // Every column takes at least a byte (binary) or a character (ascii) of the data.
    let total_cols = counts.iter().fold(0usize, |a, &c| a.saturating_add(c));
    if total_cols > bytes.len() {
        return Err(Fail::bad(format!(
            "PCD header: COUNT adds up to {total_cols} values per point, more than the file holds"
        )));
    }
    // Columns after COUNT expansion.
    let mut cols: Vec<Col> = Vec::new();
    let mut rec = 0usize;
    for f in 0..nf {
        if !matches!((types[f], sizes[f]), (b'F', 4 | 8) | (b'I' | b'U', 1 | 2 | 4 | 8)) {
            return Err(Fail::bad(format!(
                "PCD field {}: unsupported TYPE {} with SIZE {}",
                fields[f], types[f] as char, sizes[f]
            )));
        }
        for e in 0..counts[f] {
            let name = if counts[f] == 1 {
                fields[f].clone()
            } else {
                format!("{}_{e}", fields[f])
            };
            cols.push(Col {
                name,
                ty: attr_ty(types[f], sizes[f]),
                size: sizes[f],
                kind: types[f],
                offset: rec,
                field: f,
                elem: e,
            });
            rec = rec
                .checked_add(sizes[f])
                .ok_or_else(|| Fail::bad("PCD record size overflows"))?;
        }
    }
    let find = |c: &str| cols.iter().position(|k| k.name.eq_ignore_ascii_case(c));
    let (Some(xi), Some(yi), Some(zi)) = (find("x"), find("y"), find("z")) else {
        return Err(Fail::bad(format!(
            "PCD file has no x, y and z fields (FIELDS {})",
            fields.join(" ")
        )));
    };
    let w = width.unwrap_or(points.unwrap_or(0));
    let n = match points {
        Some(p) => p,
        None => w
            .checked_mul(height)
            .ok_or_else(|| Fail::bad("PCD WIDTH x HEIGHT overflows"))?,
    };
    if w.checked_mul(height) != Some(n) {
        return Err(Fail::bad(format!(
            "PCD header: WIDTH {w} x HEIGHT {height} does not match POINTS {n}"
        )));
    }
    // Attribute layout: every column but x, y, z; packed rgb/rgba becomes red, green, blue (alpha).
    enum Out {
        Plain(usize),
        Rgb(usize, bool),
    }
    let mut attrs = Attrs::default();
    let mut outs: Vec<Out> = Vec::new();
    for (i, c) in cols.iter().enumerate() {
        if i == xi || i == yi || i == zi || c.name == "_" {
            continue;
        }
        let lname = c.name.to_ascii_lowercase();
        if (lname == "rgb" || lname == "rgba") && c.size == 4 {
            attrs.push_field("red".into(), Ty::U8);
            attrs.push_field("green".into(), Ty::U8);
            attrs.push_field("blue".into(), Ty::U8);
            let alpha = lname == "rgba";
            if alpha {
                attrs.push_field("alpha".into(), Ty::U8);
            }
            outs.push(Out::Rgb(i, alpha));
        } else {
            attrs.push_field(c.name.clone(), c.ty);
            outs.push(Out::Plain(i));
        }
    }
    let body = bytes.get(data_off..).unwrap_or(&[]);
    // Each record: the values of every column, as f64 (packed colours keep their bits in u32).
    let mut positions = Vec::with_capacity(n.min(body.len() / 3 + 1));
    let mut adata = Vec::with_capacity(n.min(body.len() / 3 + 1).saturating_mul(attrs.stride));
    let mut vals = vec![0.0f64; cols.len()];
    let mut bits = vec![0u32; cols.len()];
    let emit = |vals: &[f64], bits: &[u32], positions: &mut Vec<[f64; 3]>, adata: &mut Vec<u8>| {
        positions.push([vals[xi], vals[yi], vals[zi]]);
        for o in &outs {
            match *o {
                Out::Plain(i) => cols[i].ty.put_le(vals[i], adata),
                Out::Rgb(i, alpha) => {
                    let v = bits[i];
                    adata.extend_from_slice(&[(v >> 16) as u8, (v >> 8) as u8, v as u8]);
                    if alpha {
                        adata.push((v >> 24) as u8);
                    }
                }
            }
        }
    };
    let packed = |c: &Col, b: &[u8]| -> u32 {
        let mut a = [0u8; 4];
        if let Some(s) = b.get(..4) {
            a.copy_from_slice(s);
        }
        let _ = c;
        u32::from_le_bytes(a)
    };
    match kind.as_str() {
        "ascii" => {
            let mut count = 0usize;
            for (ln, line) in lines(body) {
                let ln = ln + data_line;
                split_into(line, &mut toks);
                if toks.is_empty() {
                    continue;
                }
                if count == n {
                    return Err(Fail::at_line(
                        ln,
                        format!("PCD header says {n} points but more data follows"),
                    ));
                }
                if toks.len() != cols.len() {
                    return Err(Fail::at_line(
                        ln,
                        format!("expected {} values, found {}", cols.len(), toks.len()),
                    ));
                }
                for (i, t) in toks.iter().enumerate() {
                    let v =
                        num(t).ok_or_else(|| Fail::at_line(ln, format!("'{}' is not a number", show(t))))?;
                    vals[i] = if cols[i].ty == Ty::F32 { v as f32 as f64 } else { v };
                    bits[i] = if cols[i].kind == b'F' {
                        (v as f32).to_bits()
                    } else {
                        v as u32
                    };
                }
                emit(&vals, &bits, &mut positions, &mut adata);
                count += 1;
            }
            if count != n {
                return Err(Fail::bad(format!(
                    "PCD header says {n} points but the data has {count}"
                )));
            }
        }
        "binary" => {
            let need = n.checked_mul(rec).filter(|&s| s <= body.len());
            if need.is_none() {
                return Err(Fail::at_offset(
                    data_off + body.len(),
                    format!(
                        "PCD binary data is truncated: header says {n} points of {rec} bytes but only {} bytes follow",
                        body.len()
                    ),
                ));
            }
            if rec > 0 {
                for r in body.chunks_exact(rec).take(n) {
                    for (i, c) in cols.iter().enumerate() {
                        let b = &r[c.offset..];
                        vals[i] = decode(c.kind, c.size, b);
                        bits[i] = packed(c, b);
                    }
                    emit(&vals, &bits, &mut positions, &mut adata);
                }
            } else {
                return Err(Fail::bad("PCD record has no bytes"));
            }
        }
        "binary_compressed" => {
            let word = |k: usize| -> PResult<usize> {
                let b = body
                    .get(k..k + 4)
                    .ok_or_else(|| Fail::at_offset(data_off + k, "PCD compressed data is truncated"))?;
                Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
            };
            let csize = word(0)?;
            let usize_ = word(4)?;
            let expect = n
                .checked_mul(rec)
                .ok_or_else(|| Fail::bad("PCD size overflows"))?;
            if usize_ != expect {
                return Err(Fail::at_offset(
                    data_off + 4,
                    format!("PCD compressed data says {usize_} bytes uncompressed but {n} points of {rec} bytes need {expect}"),
                ));
            }
            let comp = body.get(8..8 + csize).ok_or_else(|| {
                Fail::at_offset(
                    data_off + body.len(),
                    format!(
                        "PCD compressed data is truncated: {csize} bytes announced, {} present",
                        body.len().saturating_sub(8)
                    ),
                )
            })?;
            // LZF expands at most ~ 264/2 times; refuse absurd sizes before allocating.
            if expect > comp.len().saturating_mul(140).saturating_add(1024) {
                return Err(Fail::at_offset(data_off, "PCD compressed sizes are inconsistent"));
            }
            let raw = if expect == 0 {
                Vec::new()
            } else {
                lzf_decompress(comp, expect)
                    .ok_or_else(|| Fail::at_offset(data_off + 8, "PCD compressed data is corrupt (LZF)"))?
            };
            // Structure-of-arrays: field f holds n * count[f] * size[f] bytes.
            let mut fstart = vec![0usize; nf];
            let mut acc = 0usize;
            for f in 0..nf {
                fstart[f] = acc;
                acc += n * counts[f] * sizes[f];
            }
            for p in 0..n {
                for (i, c) in cols.iter().enumerate() {
                    let at = fstart[c.field] + (p * counts[c.field] + c.elem) * c.size;
                    let b = raw.get(at..).unwrap_or(&[]);
                    vals[i] = decode(c.kind, c.size, b);
                    bits[i] = packed(c, b);
                }
                emit(&vals, &bits, &mut positions, &mut adata);
            }
        }
        other => {
            return Err(Fail::at_line(
                data_line,
                format!("unknown PCD DATA kind '{other}' (expected ascii, binary or binary_compressed)"),
            ))
        }
    }
    attrs.data = adata;
    let pos_ty = if cols[xi].ty == Ty::F32 && cols[yi].ty == Ty::F32 && cols[zi].ty == Ty::F32 {
        Ty::F32
    } else {
        Ty::F64
    };
    let mut cloud = Cloud::new(Format::Pcd, positions, attrs, pos_ty);
    if height > 1 {
        cloud.grid = Some((w, height));
    }
    let vp = viewpoint.unwrap_or([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    if viewpoint.is_some() || height > 1 {
        cloud.scans.push(Scan {
            name: None,
            start: 0,
            len: n,
            sensor: Some([vp[0], vp[1], vp[2]]),
            rotation: Some(quat_to_matrix(vp[3], vp[4], vp[5], vp[6])),
            grid: (height > 1).then_some((w, height)),
        });
    }
    Ok(cloud)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lzf_literals_and_back_references() {
        // "abcabcabcX": literal "abc", back reference (offset 3, length 6), literal "X".
        let comp = [2, b'a', b'b', b'c', (4 << 5), 2, 0, b'X'];
        assert_eq!(lzf_decompress(&comp, 10).unwrap(), b"abcabcabcX");
        // Long match: length 7 + extra byte.
        let comp = [0, b'z', (7 << 5), 3, 0];
        assert_eq!(lzf_decompress(&comp, 13).unwrap(), vec![b'z'; 13]);
        // Corrupt: reference before the start, wrong size, truncated.
        assert!(lzf_decompress(&[(1 << 5), 5], 3).is_none());
        assert!(lzf_decompress(&[0, b'a'], 2).is_none());
        assert!(lzf_decompress(&[3, b'a'], 4).is_none());
    }

    #[test]
    fn quaternion_rotation() {
        let r = quat_to_matrix(1.0, 0.0, 0.0, 0.0);
        assert_eq!(r, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        // 90 degrees about z maps x to y.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let r = quat_to_matrix(h, 0.0, 0.0, h);
        assert!((r[1][0] - 1.0).abs() < 1e-12 && r[0][0].abs() < 1e-12);
    }

    #[test]
    fn pcd_ascii_rgb_and_count() {
        let f = b"# c\nVERSION .7\nFIELDS x y z rgb n\nSIZE 4 4 4 4 4\nTYPE F F F U F\nCOUNT 1 1 1 1 2\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 16711935 0.5 0.25\nnan nan nan 65280 1 2\n";
        let c = read_pcd(f).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c.finite_count(), 1);
        assert_eq!(c.attribute_names(), ["red", "green", "blue", "n_0", "n_1"]);
        assert_eq!(c.attribute_values("red").unwrap(), [255.0, 0.0]);
        assert_eq!(c.attribute_values("green").unwrap(), [0.0, 255.0]);
        assert_eq!(c.attribute_values("blue").unwrap(), [255.0, 0.0]);
        assert_eq!(c.attribute_values("n_1").unwrap(), [0.25, 2.0]);
        assert!(c.scans.is_empty() && c.grid.is_none());
    }
}
