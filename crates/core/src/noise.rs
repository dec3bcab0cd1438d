//! The cloud's noise scale relative to its sampling spacing, estimated from the cloud itself.
//!
//! A seeded sample of [`SAMPLE_POINTS`] points is drawn; for each, its [`NEIGHBOURS`] nearest
//! neighbours are found on a uniform grid, a plane is fitted to the point and its neighbours by
//! PCA, and a quadric height field over that plane by least squares. The residual is the
//! standard deviation of the heights about the quadric: on a clean surface it is the part of the
//! shape a quadric does not fit over the neighbourhood (a small fraction of the spacing), on a
//! scan it is dominated by the depth noise. The local spacing is `s = √(π·d_k² / k)` (`d_k` the
//! distance to the `k`-th neighbour: the neighbourhood is a disc of `k` points). The estimate is
//! the ratio of the medians, `ρ = median residual / median s` (for depth-quantized clouds, see
//! below).
//!
//! Why the ratio matters is in [`crate::gamma`] (noise-aware pit exponents and γv).
//!
//! # Noise or shape: the residual at two scales
//!
//! On a clean surface the residual is the part of the shape a quadric does not fit, which grows
//! quickly with the size of the neighbourhood; depth noise does not grow with it. [`NoiseScale`]
//! measures `ρ` on the cloud and on a seeded 1/[`COARSE_FACTOR`] subsample (spacing about four
//! times larger) and compares the two residuals in absolute terms, `g = 4·ρ_coarse / ρ`: about 1
//! for noise, 8–18 on the clean benchmark meshes (their residual is shape), 1.0–3.0 on their
//! noisy samples (σ = 0.02% of the diagonal at 200k and 1M points), 2.7 on a TSDF fragment and
//! on a scanned bust whose vertices carry the scanner's noise (a cloud under ~16,000 points is
//! too small for the test, [`COARSE_MIN_POINTS`], and counts as shape). The noise part of `ρ` is
//! `ρ_n = ρ·w`, `w` going from 1 at `g ≤ 4` to 0 at `g ≥ 7` ([`NOISE_GROWTH`]), linear in between.
//!
//! # Quantized depth
//!
//! Depth cameras store depth in steps (the Kinect frames of PCL's samples: a step of about
//! one spacing at 2 m). Within a step the points of a frame lie exactly on one plane of equal
//! depth, so most neighbourhoods fit exactly and the median residual is 0, while the steps
//! between the layers are what the strong pit levels read. When at least a quarter of the
//! sampled neighbourhoods fit exactly (residual at most 1e−6 spacings), nine in ten of those
//! are parallel (one camera's layers, not the faces of an exact model at angles to each other)
//! and at least eight neighbourhoods straddle two layers, the estimate is the uniform
//! quantization error of the step instead: `σ = Δ/√12`, with `Δ` twice the 90th percentile of
//! the straddling residuals (an even split between two layers `Δ` apart has a residual of
//! `Δ/2`). On those three frames `ρ` is 0.26–0.39 (their median residual is 0).
//!
//! The cost is one pass over the points (a grid key and a hash look-up each) plus the sample's
//! neighbourhoods; no allocation per point. The sample is drawn with [`crate::rng::uniform`]
//! under a fixed seed, so the result is deterministic and the same on every platform.
//!
//! ```
//! use pitsil_core::{noise::noise_ratio, DVec3};
//! use pitsil_core::rng::SplitMix64;
//! // A 300 x 300 grid on the unit square (spacing 1/300), flat, then with depth noise of
//! // half a spacing.
//! let mut r = SplitMix64(5);
//! let flat: Vec<DVec3> = (0..90_000)
//!     .map(|i| DVec3::new((i % 300) as f64 / 300.0, (i / 300) as f64 / 300.0, 0.0))
//!     .collect();
//! assert!(noise_ratio(&flat) < 0.02);
//! let noisy: Vec<DVec3> = flat
//!     .iter()
//!     .map(|p| {
//!         // Uniform in [-a, a] has standard deviation a/√3.
//!         let a = 0.5 / 300.0 * 3f64.sqrt();
//!         *p + DVec3::Z * a * (2.0 * r.next_f64() - 1.0)
//!     })
//!     .collect();
//! let rho = noise_ratio(&noisy);
//! assert!(rho > 0.35 && rho < 0.6, "{rho}");
//! ```

use crate::rng::uniform;
use glam::DVec3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Number of sampled points whose neighbourhoods are fitted.
///
/// ```
/// use pitsil_core::noise::SAMPLE_POINTS;
/// assert_eq!(SAMPLE_POINTS, 1024);
/// ```
pub const SAMPLE_POINTS: usize = 1024;

/// Neighbours per fitted neighbourhood (the point itself not counted).
///
/// ```
/// use pitsil_core::{noise::{noise_ratio, NEIGHBOURS}, DVec3};
/// // Too few points for neighbourhoods of NEIGHBOURS: no estimate.
/// let few: Vec<DVec3> = (0..4 * NEIGHBOURS - 1).map(|i| DVec3::new(i as f64, (i * i) as f64, 0.0)).collect();
/// assert_eq!(noise_ratio(&few), 0.0);
/// ```
pub const NEIGHBOURS: usize = 16;

/// Seed of the sample.
const SAMPLE_SEED: u64 = 0x6e6f_6973_6531;

/// Target mean number of points per occupied grid cell.
const POINTS_PER_CELL: f64 = 6.0;

/// A multiplicative hash for grid keys (the keys are already well mixed by the cell packing).
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_u64(&mut self, k: u64) {
        self.0 = crate::rng::mix64(k);
    }
}

type KeyMap<V> = HashMap<u64, V, BuildHasherDefault<KeyHasher>>;

/// Grid cell of `p` (origin `lo`, cell size `g`): 21 bits per axis.
#[inline]
fn cell(p: DVec3, lo: DVec3, g: f64) -> [i64; 3] {
    let q = (p - lo) / g;
    [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
}

#[inline]
fn key(c: [i64; 3]) -> u64 {
    let m = |x: i64| (x.clamp(0, (1 << 21) - 1)) as u64;
    (m(c[0]) << 42) | (m(c[1]) << 21) | m(c[2])
}

/// Eigenvalues (ascending) of a symmetric 3×3 matrix `[xx, yy, zz, xy, xz, yz]`.
fn symmetric_eigenvalues(a: [f64; 6]) -> [f64; 3] {
    let [xx, yy, zz, xy, xz, yz] = a;
    let p1 = xy * xy + xz * xz + yz * yz;
    let q = (xx + yy + zz) / 3.0;
    if p1 <= 1e-30 * (q * q).max(1e-300) {
        let mut e = [xx, yy, zz];
        e.sort_by(f64::total_cmp);
        return e;
    }
    let p2 = (xx - q).powi(2) + (yy - q).powi(2) + (zz - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let (bxx, byy, bzz) = ((xx - q) / p, (yy - q) / p, (zz - q) / p);
    let (bxy, bxz, byz) = (xy / p, xz / p, yz / p);
    let det = bxx * (byy * bzz - byz * byz) - bxy * (bxy * bzz - byz * bxz) + bxz * (bxy * byz - byy * bxz);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let e2 = 3.0 * q - e1 - e3;
    [e3, e2, e1]
}

/// Unit eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix `[xx, yy, zz, xy, xz, yz]`.
fn smallest_eigenvector(a: [f64; 6]) -> DVec3 {
    let l = symmetric_eigenvalues(a)[0];
    let [xx, yy, zz, xy, xz, yz] = a;
    let r0 = DVec3::new(xx - l, xy, xz);
    let r1 = DVec3::new(xy, yy - l, yz);
    let r2 = DVec3::new(xz, yz, zz - l);
    // The eigenvector is orthogonal to every row of A − λI: the largest cross product of two rows.
    [r0.cross(r1), r0.cross(r2), r1.cross(r2)]
        .into_iter()
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
        .map_or(DVec3::Z, |v| v.normalize_or(DVec3::Z))
}

/// Standard deviation of the residual of the least-squares quadric height field
/// `h = a·x² + b·xy + c·y² + d·x + e·y + f` over the plane through `mean` normal to `normal`,
/// fitted to `hood` and `p` (coordinates divided by `scale`); `None` when the system is singular.
fn quadric_residual(
    hood: impl Iterator<Item = DVec3> + Clone,
    p: DVec3,
    mean: DVec3,
    normal: DVec3,
    scale: f64,
) -> Option<f64> {
    let helper = if normal.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
    let u = normal.cross(helper).normalize();
    let v = normal.cross(u);
    let all = hood.chain(std::iter::once(p));
    let row = |q: DVec3| {
        let d = (q - mean) / scale;
        let (x, y) = (d.dot(u), d.dot(v));
        ([x * x, x * y, y * y, x, y, 1.0], d.dot(normal))
    };
    // Normal equations [AᵀA | Aᵀh], solved by Gaussian elimination with partial pivoting.
    let mut m = [[0.0f64; 7]; 6];
    let mut count = 0usize;
    for q in all.clone() {
        let (a, h) = row(q);
        for (mi, &ai) in m.iter_mut().zip(&a) {
            for (mij, &aj) in mi.iter_mut().zip(&a) {
                *mij += ai * aj;
            }
            mi[6] += ai * h;
        }
        count += 1;
    }
    for c in 0..6 {
        let piv = (c..6).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[piv][c].abs() < 1e-12 {
            return None;
        }
        m.swap(c, piv);
        let pivot_row = m[c];
        for (r, row) in m.iter_mut().enumerate() {
            if r != c {
                let f = row[c] / pivot_row[c];
                for (x, &p) in row[c..].iter_mut().zip(&pivot_row[c..]) {
                    *x -= f * p;
                }
            }
        }
    }
    let beta: [f64; 6] = std::array::from_fn(|i| m[i][6] / m[i][i]);
    let rss: f64 = all
        .map(|q| {
            let (a, h) = row(q);
            let fit: f64 = a.iter().zip(&beta).map(|(x, b)| x * b).sum();
            (h - fit).powi(2)
        })
        .sum();
    (count > 6).then(|| (rss / (count - 6) as f64).sqrt() * scale)
}

/// One point in [`COARSE_FACTOR`] (seeded, by index) forms the coarse subsample of
/// [`NoiseScale`].
///
/// ```
/// use pitsil_core::noise::{NoiseScale, COARSE_FACTOR};
/// // The coarse spacing is √COARSE_FACTOR = 4 times larger, so noise (a residual that does not
/// // grow) gives a coarse ratio four times smaller: growth 1.
/// let s = NoiseScale { ratio: 0.2, coarse_ratio: 0.2 / (COARSE_FACTOR as f64).sqrt() };
/// assert!((s.growth() - 1.0).abs() < 1e-12);
/// ```
pub const COARSE_FACTOR: usize = 16;

/// Growth `g` of the residual from the cloud to its coarse subsample below which `ρ` is all
/// noise (`.0`) and above which it is all shape (`.1`), linear in between.
///
/// ```
/// use pitsil_core::noise::{NoiseScale, NOISE_GROWTH};
/// let with_growth = |g: f64| NoiseScale { ratio: 0.1, coarse_ratio: 0.1 * g / 4.0 };
/// assert_eq!(with_growth(NOISE_GROWTH.0).noise_part(), 0.1);
/// assert_eq!(with_growth(NOISE_GROWTH.1).noise_part(), 0.0);
/// ```
pub const NOISE_GROWTH: (f64, f64) = (4.0, 7.0);

/// Fewest points of the coarse subsample for [`NoiseScale`] to tell noise from shape (a cloud
/// of about 16,000 points): below it, 16 neighbours of a few hundred points span much of the
/// surface, and on the benchmark meshes reduced to 900–1,200 points the growth test read shape as
/// noise.
///
/// ```
/// use pitsil_core::noise::{COARSE_FACTOR, COARSE_MIN_POINTS};
/// assert_eq!(COARSE_MIN_POINTS * COARSE_FACTOR, 16_384);
/// ```
pub const COARSE_MIN_POINTS: usize = 1024;

/// Seed of the coarse subsample.
const COARSE_SEED: u64 = 0x636f_6172_7365;

/// The noise ratio of a cloud at its own spacing and at four times it (see the module
/// documentation, "Noise or shape").
///
/// ```
/// use pitsil_core::{noise::NoiseScale, DVec3};
/// use pitsil_core::rng::SplitMix64;
/// // A 400 x 400 grid on a gently curved patch, clean and with depth noise of 0.3 spacings.
/// let mut r = SplitMix64(3);
/// let patch: Vec<DVec3> = (0..160_000)
///     .map(|i| {
///         let (x, y) = ((i % 400) as f64 / 400.0, (i / 400) as f64 / 400.0);
///         DVec3::new(x, y, 0.3 * (4.0 * x).sin() * (3.0 * y).cos())
///     })
///     .collect();
/// let clean = NoiseScale::of(&patch);
/// assert_eq!(clean.noise_part(), 0.0);
/// let noisy: Vec<DVec3> = patch
///     .iter()
///     .map(|p| *p + DVec3::Z * 0.3 / 400.0 * 3f64.sqrt() * (2.0 * r.next_f64() - 1.0))
///     .collect();
/// let noisy = NoiseScale::of(&noisy);
/// assert!(noisy.growth() < 2.0, "{noisy:?}");
/// assert_eq!(noisy.noise_part(), noisy.ratio);
/// // Under 16,000 points or so the coarse subsample is too small to tell: counted as shape.
/// let few = NoiseScale::of(&patch[..8000]);
/// assert_eq!((few.coarse_ratio, few.noise_part()), (0.0, 0.0));
/// assert_eq!(NoiseScale::of(&[]), NoiseScale::default());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoiseScale {
    /// [`noise_ratio`] of the cloud.
    pub ratio: f64,
    /// [`noise_ratio`] of its coarse subsample (0 when that has fewer than
    /// [`COARSE_MIN_POINTS`] points: too few to tell, read as shape).
    pub coarse_ratio: f64,
}

impl NoiseScale {
    /// Both ratios of `points`.
    ///
    /// ```
    /// use pitsil_core::{noise::NoiseScale, DVec3};
    /// // A flat 200 x 200 grid: no residual at either scale.
    /// let flat: Vec<DVec3> = (0..40_000).map(|i| DVec3::new((i % 200) as f64, (i / 200) as f64, 0.0)).collect();
    /// assert_eq!(NoiseScale::of(&flat).noise_part(), 0.0);
    /// ```
    pub fn of(points: &[DVec3]) -> Self {
        let ratio = noise_ratio(points);
        if ratio == 0.0 {
            return NoiseScale::default();
        }
        let p = 1.0 / COARSE_FACTOR as f64;
        let coarse: Vec<DVec3> = points
            .iter()
            .enumerate()
            .filter(|&(i, _)| uniform(COARSE_SEED, i as u64) < p)
            .map(|(_, &q)| q)
            .collect();
        NoiseScale {
            ratio,
            coarse_ratio: if coarse.len() >= COARSE_MIN_POINTS {
                noise_ratio(&coarse)
            } else {
                0.0
            },
        }
    }

    /// The growth `g = 4·ρ_coarse / ρ` of the absolute residual with the spacing (infinite,
    /// i.e. shape, when either ratio is 0).
    ///
    /// ```
    /// let s = pitsil_core::noise::NoiseScale { ratio: 0.1, coarse_ratio: 0.05 };
    /// assert_eq!(s.growth(), 2.0);
    /// ```
    pub fn growth(&self) -> f64 {
        if self.ratio > 0.0 && self.coarse_ratio > 0.0 {
            (COARSE_FACTOR as f64).sqrt() * self.coarse_ratio / self.ratio
        } else {
            f64::INFINITY
        }
    }

    /// The noise part `ρ_n` of the ratio: all of it when the residual hardly grows with the
    /// spacing, none of it when it grows like the shape of a clean surface.
    ///
    /// ```
    /// use pitsil_core::noise::NoiseScale;
    /// assert_eq!(NoiseScale { ratio: 0.2, coarse_ratio: 0.06 }.noise_part(), 0.2);
    /// assert_eq!(NoiseScale { ratio: 0.03, coarse_ratio: 0.1 }.noise_part(), 0.0);
    /// let half = NoiseScale { ratio: 0.1, coarse_ratio: 0.1375 }.noise_part();
    /// assert!((half - 0.05).abs() < 1e-12, "{half}");
    /// ```
    pub fn noise_part(&self) -> f64 {
        self.ratio * self.noise_weight()
    }

    /// Whether both ratios are finite numbers not below 0 (what a measurement gives; a scale
    /// handed in from elsewhere is checked with this).
    ///
    /// ```
    /// use pitsil_core::noise::NoiseScale;
    /// assert!(NoiseScale { ratio: 0.2, coarse_ratio: 0.0 }.is_valid());
    /// assert!(!NoiseScale { ratio: f64::NAN, coarse_ratio: 0.1 }.is_valid());
    /// assert!(!NoiseScale { ratio: 0.2, coarse_ratio: -1.0 }.is_valid());
    /// ```
    pub fn is_valid(&self) -> bool {
        [self.ratio, self.coarse_ratio]
            .iter()
            .all(|x| x.is_finite() && *x >= 0.0)
    }

    /// The share `w` of the ratio that is noise: 1 at a growth up to [`NOISE_GROWTH`]`.0`, 0
    /// from [`NOISE_GROWTH`]`.1` (and for an unknown growth), linear in between.
    ///
    /// ```
    /// use pitsil_core::noise::NoiseScale;
    /// assert_eq!(NoiseScale { ratio: 0.2, coarse_ratio: 0.06 }.noise_weight(), 1.0);
    /// assert_eq!(NoiseScale { ratio: 0.1, coarse_ratio: 0.1375 }.noise_weight(), 0.5);
    /// assert_eq!(NoiseScale { ratio: 0.1, coarse_ratio: 0.0 }.noise_weight(), 0.0);
    /// ```
    pub fn noise_weight(&self) -> f64 {
        let (lo, hi) = NOISE_GROWTH;
        ((hi - self.growth()) / (hi - lo)).clamp(0.0, 1.0)
    }
}

/// The noise-to-spacing ratio `ρ` of `points` (see the module documentation); 0 when there
/// are too few finite points to tell.
///
/// ```
/// use pitsil_core::{noise::noise_ratio, DVec3};
/// assert_eq!(noise_ratio(&[DVec3::ZERO; 10]), 0.0);
/// ```
pub fn noise_ratio(points: &[DVec3]) -> f64 {
    let n = points.len();
    if n < 4 * NEIGHBOURS {
        return 0.0;
    }
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in points.iter().filter(|p| p.is_finite()) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let diag = (hi - lo).length();
    if !(diag > 0.0 && diag.is_finite()) {
        return 0.0;
    }
    // The sample: each point with probability SAMPLE_POINTS / n (seeded, by index).
    let p_sample = (SAMPLE_POINTS as f64 / n as f64).min(1.0);
    let sample: Vec<u32> = (0..n as u32)
        .filter(|&i| uniform(SAMPLE_SEED, u64::from(i)) < p_sample && points[i as usize].is_finite())
        .collect();
    if sample.len() < 8 {
        return 0.0;
    }
    // Cell size: assume a surface (points per cell ∝ g²) and correct once by the occupancy of the
    // sample's cells at a coarse size.
    let mut g = diag * (POINTS_PER_CELL / n as f64).sqrt();
    for _ in 0..3 {
        let coarse = g * (n as f64 / sample.len() as f64).sqrt();
        let mut occupied: KeyMap<()> = KeyMap::default();
        for &i in &sample {
            occupied.insert(key(cell(points[i as usize], lo, coarse)), ());
        }
        let per_cell = sample.len() as f64 / occupied.len() as f64;
        let ratio = POINTS_PER_CELL / per_cell;
        if (ratio - 1.0).abs() < 0.15 {
            break;
        }
        g *= ratio.sqrt().clamp(0.25, 4.0);
    }
    g = g.max(diag * 1e-6);
    // Cells of the sample's 3×3×3 neighbourhoods, each with a slot.
    let mut slots: KeyMap<u32> = KeyMap::default();
    for &i in &sample {
        let c = cell(points[i as usize], lo, g);
        for d in 0..27 {
            let k = key([c[0] + d % 3 - 1, c[1] + (d / 3) % 3 - 1, c[2] + d / 9 - 1]);
            let next = slots.len() as u32;
            slots.entry(k).or_insert(next);
        }
    }
    // One pass over the points: (slot, index) of every point in a wanted cell, bucketed by slot.
    let mut hits: Vec<(u32, u32)> = Vec::with_capacity(sample.len() * 27 * POINTS_PER_CELL as usize * 2);
    for (i, &p) in points.iter().enumerate() {
        if !p.is_finite() {
            continue;
        }
        if let Some(&s) = slots.get(&key(cell(p, lo, g))) {
            hits.push((s, i as u32));
        }
    }
    hits.sort_unstable();
    let mut start = vec![0usize; slots.len() + 1];
    for &(s, _) in &hits {
        start[s as usize + 1] += 1;
    }
    for k in 0..slots.len() {
        start[k + 1] += start[k];
    }
    // Per sampled point: k nearest neighbours among its 27 cells, the residual of the quadric
    // over their PCA plane, and the spacing.
    let mut residuals = Vec::with_capacity(sample.len());
    let mut spacings = Vec::with_capacity(sample.len());
    let mut normals = Vec::with_capacity(sample.len());
    let mut near: Vec<(f64, u32)> = Vec::new();
    for &i in &sample {
        let p = points[i as usize];
        let c = cell(p, lo, g);
        near.clear();
        for d in 0..27 {
            let k = key([c[0] + d % 3 - 1, c[1] + (d / 3) % 3 - 1, c[2] + d / 9 - 1]);
            if let Some(&s) = slots.get(&k) {
                for &(_, j) in &hits[start[s as usize]..start[s as usize + 1]] {
                    if j != i {
                        near.push((points[j as usize].distance_squared(p), j));
                    }
                }
            }
        }
        if near.len() < NEIGHBOURS {
            continue;
        }
        near.select_nth_unstable_by(NEIGHBOURS - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let dk2 = near[NEIGHBOURS - 1].0;
        // The k-th neighbour must lie within the searched cube for the neighbourhood to be exact.
        if dk2 > g * g {
            continue;
        }
        let hood = &near[..NEIGHBOURS];
        let m = (NEIGHBOURS + 1) as f64;
        let mean = (hood.iter().map(|&(_, j)| points[j as usize]).sum::<DVec3>() + p) / m;
        let mut cov = [0.0; 6];
        for q in hood
            .iter()
            .map(|&(_, j)| points[j as usize])
            .chain(std::iter::once(p))
        {
            let v = q - mean;
            cov[0] += v.x * v.x;
            cov[1] += v.y * v.y;
            cov[2] += v.z * v.z;
            cov[3] += v.x * v.y;
            cov[4] += v.x * v.z;
            cov[5] += v.y * v.z;
        }
        let cov = cov.map(|x| x / m);
        let normal = smallest_eigenvector(cov);
        let Some(sigma) = quadric_residual(
            hood.iter().map(|&(_, j)| points[j as usize]),
            p,
            mean,
            normal,
            dk2.sqrt(),
        ) else {
            continue;
        };
        residuals.push(sigma);
        normals.push(normal);
        spacings.push((std::f64::consts::PI * dk2 / NEIGHBOURS as f64).sqrt());
    }
    if residuals.len() < 8 {
        return 0.0;
    }
    let median = |v: &mut Vec<f64>| {
        let mid = v.len() / 2;
        *v.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    let s = median(&mut spacings);
    if s > 0.0 {
        match quantization_step(&residuals, &normals, s) {
            Some(step) => step / 12f64.sqrt() / s,
            None => median(&mut residuals) / s,
        }
    } else {
        0.0
    }
}

/// The depth step of a depth-quantized cloud, from the residuals and normals of its sampled
/// neighbourhoods (spacing `s`): `None` unless a quarter of them fit exactly
/// ([`FLAT_RESIDUAL`]) with nine in ten of those parallel (the layers of equal depth of one
/// camera) and at least eight others straddle two layers.
fn quantization_step(residuals: &[f64], normals: &[DVec3], s: f64) -> Option<f64> {
    let flat: Vec<DVec3> = residuals
        .iter()
        .zip(normals)
        .filter(|&(&r, _)| r <= FLAT_RESIDUAL * s)
        .map(|(_, &n)| n)
        .collect();
    let mut straddling: Vec<f64> = residuals
        .iter()
        .copied()
        .filter(|&r| r > FLAT_RESIDUAL * s)
        .collect();
    if flat.len() * 4 < residuals.len() || straddling.len() < 8 {
        return None;
    }
    // The most common layer normal among a few of the flat neighbourhoods'.
    let parallel = flat
        .iter()
        .take(5)
        .map(|a| flat.iter().filter(|b| a.dot(**b).abs() >= 1.0 - 1e-9).count())
        .max()
        .unwrap_or(0);
    if parallel * 10 < flat.len() * 9 {
        return None;
    }
    // A neighbourhood split evenly between layers a step Δ apart has a residual of Δ/2.
    let at = (straddling.len() * 9 / 10).min(straddling.len() - 1);
    Some(2.0 * *straddling.select_nth_unstable_by(at, f64::total_cmp).1)
}

/// Residual, in spacings, at or below which a neighbourhood fits exactly (f64 rounding; see
/// [`quantization_step`] and the module documentation, "Quantized depth").
const FLAT_RESIDUAL: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_known_matrices() {
        let e = symmetric_eigenvalues([2.0, 3.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(e, [1.0, 2.0, 3.0]);
        // [[2,1,0],[1,2,0],[0,0,5]]: eigenvalues 1, 3, 5.
        let e = symmetric_eigenvalues([2.0, 2.0, 5.0, 1.0, 0.0, 0.0]);
        for (a, b) in e.iter().zip([1.0, 3.0, 5.0]) {
            assert!((a - b).abs() < 1e-12, "{e:?}");
        }
    }

    /// A 320 x 240 depth frame of a pinhole camera (focal length 300 px) looking down +Z at a
    /// tilted, gently bumped plane about 2 units away, depth rounded to multiples of `step`
    /// (none when 0).
    fn depth_frame(step: f64) -> Vec<DVec3> {
        (0..320 * 240)
            .map(|i| {
                let (u, v) = ((i % 320) as f64 - 160.0, (i / 320) as f64 - 120.0);
                let (x, y) = (u / 300.0, v / 300.0);
                // The plane z = 2 + 0.4·X + 0.2·Y with bumps, along the pixel's ray (X = x·z).
                let mut z = 2.0 / (1.0 - 0.4 * x - 0.2 * y) + 0.02 * (9.0 * x).sin() * (7.0 * y).cos();
                if step > 0.0 {
                    z = (z / step).round() * step;
                }
                DVec3::new(x * z, y * z, z)
            })
            .collect()
    }

    #[test]
    fn a_depth_quantized_frame_reads_its_step_as_noise() {
        // Pixel spacing on the surface ≈ 2 / 300 ≈ 0.0067 (more where the plane is tilted).
        let step = 0.006;
        let clean = noise_ratio(&depth_frame(0.0));
        let quantized = noise_ratio(&depth_frame(step));
        assert!(clean < 0.02, "{clean}");
        // σ = Δ/√12 ≈ 0.0017 ≈ 0.26 spacings; the plane's tilt and the ray spread widen the
        // spacing, so accept a factor of two either way.
        assert!((0.1..0.5).contains(&quantized), "{quantized}");
        let residuals_vanish = noise_ratio(&depth_frame(step * 1e-3));
        assert!(residuals_vanish < 0.05, "{residuals_vanish}");
    }

    #[test]
    fn exact_planes_at_angles_are_not_quantized_depth() {
        // Points on the faces of a unit cube: most neighbourhoods fit exactly, but their normals
        // are three directions, not one; the edges' residuals are shape.
        let mut r = crate::rng::SplitMix64(4);
        let cube: Vec<DVec3> = (0..60_000)
            .map(|_| {
                let (a, b) = (r.next_f64(), r.next_f64());
                let side = if r.next_f64() < 0.5 { 0.0 } else { 1.0 };
                match (r.next_f64() * 3.0) as u32 {
                    0 => DVec3::new(side, a, b),
                    1 => DVec3::new(a, side, b),
                    _ => DVec3::new(a, b, side),
                }
            })
            .collect();
        assert!(noise_ratio(&cube) < 0.01, "{}", noise_ratio(&cube));
        let normals = [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            DVec3::X,
            DVec3::Y,
        ];
        let residuals = [0.0, 0.0, 0.0, 0.0, 0.3, 0.3, 0.3, 0.3];
        let mut many_r = residuals.repeat(4);
        many_r.extend([0.2; 8]);
        let mut many_n = normals.repeat(4);
        many_n.extend([DVec3::Z; 8]);
        assert_eq!(quantization_step(&many_r, &many_n, 1.0), None);
        // The same residuals with parallel flat neighbourhoods are quantized depth.
        let parallel: Vec<DVec3> = many_n.iter().map(|_| DVec3::Z).collect();
        assert!(quantization_step(&many_r, &parallel, 1.0).is_some());
    }

    #[test]
    fn scale_invariant_and_deterministic() {
        let mut r = crate::rng::SplitMix64(1);
        let pts: Vec<DVec3> = (0..20_000)
            .map(|_| {
                let (u, v) = (r.next_f64(), r.next_f64());
                DVec3::new(u, v, 0.002 * (r.next_f64() - 0.5))
            })
            .collect();
        let a = noise_ratio(&pts);
        let scaled: Vec<DVec3> = pts.iter().map(|&p| p * 16.0 + DVec3::splat(3.0)).collect();
        let b = noise_ratio(&scaled);
        assert!((a / b - 1.0).abs() < 0.05, "{a} {b}");
        assert_eq!(a, noise_ratio(&pts));
        assert!(a > 0.05, "{a}");
        assert_eq!(noise_ratio(&[DVec3::NAN; 100]), 0.0);
    }
}
