//! Exact 3D convex hulls: randomized incremental insertion (the default) and quickhull.
//!
//! A point is a hull vertex exactly when it is an extreme point of the convex hull of the
//! input, decided with exact orientation signs ([`crate::predicates`]) on the given f64
//! coordinates: no epsilons, no facet merging (inputs whose products would overflow or
//! underflow are multiplied by a power of two first, which keeps every sign). Points inside a
//! face or an edge are not vertices; every exact duplicate of an extreme point is reported too.
//!
//! Layout (see `ARCHITECTURE.md`): this module holds the public API and the build pipeline
//! (scan, presort, construction, back to input indices); `scan.rs` the pass over the input, the
//! prescaling and the first tetrahedron; `order.rs` the presorts and [`direction_order`];
//! `faces.rs` the triangulated surface both constructions grow (64-byte faces with twin
//! half-edges, the visibility search, the cone, the final pass); `incremental.rs`
//! ([`Algorithm::Incremental`]) locates each point by walking over the cones from a fixed
//! interior point; `quickhull.rs` ([`Algorithm::Quickhull`]) keeps conflict lists as segments
//! of one contiguous arena. Nothing is allocated per point: all scratch buffers live in a
//! reusable [`HullBuilder`].

use crate::cancel::CancelToken;
use glam::DVec3;
use std::fmt;

mod faces;
mod incremental;
mod order;
mod quickhull;
mod scan;

use faces::Surface;
use incremental::Incremental;
pub use order::direction_order;
pub(crate) use order::direction_order_with;
use order::Presort;
use quickhull::Quickhull;
pub(crate) use scan::ScanBlocks;
use scan::{Prescale, Scan};

/// The most points one hull takes: a hull of `n` points has at most `2n − 4` faces (room for
/// `2n + 8` is kept), and a half-edge `4f + e` must fit in 32 bits below `u32::MAX`, which
/// means "none" (536,870,904 points: about 13 GB of input coordinates).
///
/// ```
/// use pitsil_core::hull::MAX_POINTS;
/// let faces = 2 * MAX_POINTS as u64 + 8;
/// assert!(4 * (faces - 1) + 2 < u64::from(u32::MAX));
/// ```
pub const MAX_POINTS: usize = (1 << 29) - 8;

/// Why a hull could not be built.
///
/// ```
/// use pitsil_core::{ConvexHull, DVec3, HullError};
/// let flat = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ONE.with_z(0.0)];
/// assert_eq!(ConvexHull::new(&flat), Err(HullError::Coplanar));
/// assert_eq!(ConvexHull::new(&[DVec3::X; 5]), Err(HullError::TooFewPoints { distinct: 1 }));
/// let nan = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::splat(f64::NAN)];
/// assert_eq!(ConvexHull::new(&nan), Err(HullError::NonFinite { index: 3 }));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum HullError {
    /// Point `index` has a NaN or infinite coordinate.
    NonFinite {
        /// Index of the first offending point.
        index: usize,
    },
    /// Fewer than 4 distinct points.
    TooFewPoints {
        /// Number of distinct points (0 to 3).
        distinct: usize,
    },
    /// All points lie on one line.
    Collinear,
    /// All points lie in one plane.
    Coplanar,
    /// The coordinates span too wide a range of magnitudes for exact f64 orientation signs:
    /// the largest and the smallest nonzero absolute coordinate are more than 2^500 apart, so
    /// products of coordinate differences would overflow or lose bits to underflow whatever
    /// power-of-two scaling is applied.
    OutOfRange {
        /// Smallest nonzero coordinate magnitude.
        min: f64,
        /// Largest coordinate magnitude.
        max: f64,
    },
    /// More points than the hull's 32-bit half-edge indices can address (see [`MAX_POINTS`]).
    TooManyPoints {
        /// Number of points given.
        count: usize,
    },
    /// The build was cancelled through its [`crate::cancel::CancelToken`].
    Cancelled,
    /// An internal invariant failed (a bug: please report it with the input).
    Internal(String),
}

impl fmt::Display for HullError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HullError::NonFinite { index } => write!(f, "point {index} has a non-finite coordinate"),
            HullError::TooFewPoints { distinct } => {
                write!(f, "a 3D hull needs at least 4 distinct points, got {distinct}")
            }
            HullError::Collinear => write!(f, "all points are collinear: the hull is not 3-dimensional"),
            HullError::Coplanar => write!(f, "all points are coplanar: the hull is not 3-dimensional"),
            HullError::OutOfRange { min, max } => write!(
                f,
                "coordinate magnitudes from {min:e} to {max:e} are too far apart for exact predicates \
                 (rescale the cloud or drop outliers)"
            ),
            HullError::TooManyPoints { count } => {
                write!(f, "{count} points is more than the {MAX_POINTS} a hull can index")
            }
            HullError::Cancelled => write!(f, "cancelled"),
            HullError::Internal(m) => write!(f, "internal hull failure: {m}"),
        }
    }
}

impl std::error::Error for HullError {}

/// The hull of a point set: its vertices and, on request, its triangles.
///
/// ```
/// use pitsil_core::{validate::check_hull, ConvexHull, DVec3};
/// // A cube's corners and its centre: the centre is not a vertex.
/// let mut pts: Vec<DVec3> = (0..8).map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64)).collect();
/// pts.push(DVec3::splat(0.5));
/// let h = ConvexHull::new(&pts).unwrap();
/// assert_eq!(h.vertices, (0..8).collect::<Vec<u32>>());
/// assert_eq!(h.triangles.len(), 12);
/// assert!(check_hull(&pts, &h).is_ok());
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConvexHull {
    /// Indices of the extreme points (and their exact duplicates), ascending.
    pub vertices: Vec<u32>,
    /// Outward-oriented (counter-clockwise seen from outside) triangles, as point indices.
    /// Empty unless asked for. Triangles may have non-extreme points (on an edge or inside a
    /// face) as corners: they triangulate the boundary exactly, without merging coplanar facets.
    pub triangles: Vec<[u32; 3]>,
}

impl ConvexHull {
    /// The hull of `points`, with its triangles.
    ///
    /// ```
    /// use pitsil_core::{ConvexHull, DVec3};
    /// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(0.1)];
    /// let h = ConvexHull::new(&pts).unwrap();
    /// assert_eq!(h.vertices, vec![0, 1, 2, 3]);
    /// assert_eq!(h.triangles.len(), 4);
    /// ```
    pub fn new(points: &[DVec3]) -> Result<Self, HullError> {
        HullBuilder::new().build(points, true)
    }
}

/// Indices (ascending) of the extreme points of `points`, with exact duplicates.
///
/// ```
/// use pitsil_core::{hull_vertices, DVec3, HullError};
/// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::X];
/// assert_eq!(hull_vertices(&pts).unwrap(), vec![0, 1, 2, 3, 4]);
/// assert_eq!(hull_vertices(&pts[..3]), Err(HullError::TooFewPoints { distinct: 3 }));
/// ```
pub fn hull_vertices(points: &[DVec3]) -> Result<Vec<u32>, HullError> {
    HullBuilder::new().vertices(points)
}

/// How [`HullBuilder`] constructs the hull. Both give the same vertex sets (the hull is
/// unique); they differ in speed and, where faces are coplanar, in the triangulation.
///
/// ```
/// use pitsil_core::{hull::{Algorithm, HullBuilder}, DVec3};
/// let pts: Vec<DVec3> = (0..500).map(|i| {
///     let t = i as f64 * 2.399963;
///     let z = 1.0 - 2.0 * (i as f64 + 0.5) / 500.0;
///     DVec3::new((1.0 - z * z).sqrt() * t.cos(), (1.0 - z * z).sqrt() * t.sin(), z)
/// }).collect();
/// let a = HullBuilder::new().algorithm(Algorithm::Incremental).vertices(&pts).unwrap();
/// let b = HullBuilder::new().algorithm(Algorithm::Quickhull).vertices(&pts).unwrap();
/// assert_eq!(a, b);
/// assert_eq!(Algorithm::default(), Algorithm::Incremental);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Algorithm {
    /// Randomized incremental insertion in a biased randomized order, each point located by a
    /// walk over the cones from a fixed interior point (no conflict lists). The default: fastest
    /// where many points are vertices. Falls back to [`Algorithm::Quickhull`] for the rare
    /// input whose first tetrahedron has no representable interior point.
    #[default]
    Incremental,
    /// Quickhull: each face keeps the points above it, the farthest is inserted next.
    Quickhull,
}

/// Reusable hull workspace: build many hulls without reallocating.
///
/// ```
/// use pitsil_core::{hull::HullBuilder, DVec3};
/// let mut b = HullBuilder::new();
/// let cube: Vec<DVec3> = (0..8)
///     .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
///     .collect();
/// assert_eq!(b.vertices(&cube).unwrap(), (0..8).collect::<Vec<u32>>());
/// let mut with_centre = cube.clone();
/// with_centre.push(DVec3::splat(0.5));
/// assert_eq!(b.vertices(&with_centre).unwrap().len(), 8);
/// ```
#[derive(Default)]
pub struct HullBuilder {
    /// The triangulated surface under construction (both constructions).
    surface: Surface,
    /// The incremental construction's insertion order.
    incremental: Incremental,
    /// Quickhull's conflict lists and planes.
    quickhull: Quickhull,
    /// The last presort's permutation and keys.
    presort: Presort,
    /// The points as the construction takes them (sorted, prescaled) when that is a copy.
    prepared: Vec<DVec3>,
    algorithm: Algorithm,
    cancel: Option<CancelToken>,
}

/// Inputs at least this large are presorted (by direction for the incremental construction,
/// in Morton order for quickhull), so that faces and points that are close in space are close
/// in memory.
const PRESORT_MIN: usize = 4096;

/// A build checks its cancel token at least once per this many insertions.
const CANCEL_INTERVAL: usize = 4096;

/// `Err(HullError::Cancelled)` when `token` is cancelled.
#[inline]
fn check_cancel(token: Option<&CancelToken>) -> Result<(), HullError> {
    match token {
        Some(t) if t.is_cancelled() => Err(HullError::Cancelled),
        _ => Ok(()),
    }
}

impl HullBuilder {
    /// An empty workspace.
    ///
    /// ```
    /// let _b = pitsil_core::hull::HullBuilder::new();
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Chooses the construction (see [`Algorithm`]).
    ///
    /// ```
    /// use pitsil_core::{hull::{Algorithm, HullBuilder}, DVec3};
    /// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(0.1)];
    /// let a = HullBuilder::new().vertices(&pts).unwrap();
    /// let b = HullBuilder::new().algorithm(Algorithm::Quickhull).vertices(&pts).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn algorithm(mut self, algorithm: Algorithm) -> Self {
        self.algorithm = algorithm;
        self
    }

    /// Makes the builds check `token` (after the scan, after the presort, and at least once
    /// per 4096 insertions of either construction) and return [`HullError::Cancelled`] once it
    /// is cancelled; `None` stops checking. A cancelled build leaves no result; the workspace
    /// stays usable.
    ///
    /// ```
    /// use pitsil_core::{cancel::CancelToken, hull::HullBuilder, DVec3, HullError};
    /// let pts: Vec<DVec3> = (0..10_000)
    ///     .map(|i| {
    ///         let t = i as f64 * 0.618;
    ///         DVec3::new(t.cos(), t.sin(), (i % 97) as f64 * 0.01)
    ///     })
    ///     .collect();
    /// let mut b = HullBuilder::new();
    /// let token = CancelToken::new();
    /// b.set_cancel(Some(token.clone()));
    /// token.cancel();
    /// assert_eq!(b.vertices(&pts), Err(HullError::Cancelled));
    /// b.set_cancel(None);
    /// assert!(b.vertices(&pts).is_ok());
    /// ```
    pub fn set_cancel(&mut self, token: Option<CancelToken>) {
        self.cancel = token;
    }

    /// Indices (ascending) of the extreme points of `points`, with exact duplicates.
    ///
    /// ```
    /// use pitsil_core::{hull::HullBuilder, DVec3};
    /// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(0.1), DVec3::X];
    /// assert_eq!(HullBuilder::new().vertices(&pts).unwrap(), vec![0, 1, 2, 3, 5]);
    /// ```
    pub fn vertices(&mut self, points: &[DVec3]) -> Result<Vec<u32>, HullError> {
        Ok(self.build(points, false)?.vertices)
    }

    /// Builds the hull of `points`; `triangles` asks for the triangulated boundary too.
    ///
    /// ```
    /// use pitsil_core::{hull::HullBuilder, DVec3};
    /// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    /// let h = HullBuilder::new().build(&pts, true).unwrap();
    /// assert_eq!(h.triangles.len(), 4);
    /// ```
    pub fn build(&mut self, points: &[DVec3], triangles: bool) -> Result<ConvexHull, HullError> {
        let (scan, prescale) = scan::prepare(points)?;
        self.build_copy(points, triangles, &scan, prescale)
    }

    /// [`HullBuilder::build`] after the scan: small unscaled inputs are built as they are,
    /// others on a presorted, prescaled copy.
    fn build_copy(
        &mut self,
        points: &[DVec3],
        triangles: bool,
        scan: &Scan,
        prescale: Prescale,
    ) -> Result<ConvexHull, HullError> {
        let bounds = scan.bounds(prescale);
        if points.len() < PRESORT_MIN && prescale.is_identity() {
            let simplex = scan::tetrahedron_among_all(points, &scan.extremes, prescale)?;
            return self.construct(points, triangles, simplex, bounds, 0);
        }
        let simplex = self.presort(points, scan, prescale)?;
        let mut prepared = std::mem::take(&mut self.prepared);
        self.presort.gather(points, prescale, &mut prepared);
        let result = self.construct_presorted(&prepared, triangles, simplex, bounds);
        self.prepared = prepared;
        Ok(self.presort.to_input_indices(result?, points.len()))
    }

    /// [`HullBuilder::build`] for callers that do not need `points` in their order afterwards:
    /// the hull works on the slice itself, put in its spatial order, instead of on a copy of it
    /// kept for the whole build (the sort's scratch lives in memory the faces reuse afterwards:
    /// one copy of the points less at the peak, and fewer fresh pages for a process to fault
    /// in). On return the slice holds the same points in an unspecified order (also on error);
    /// the indices in the result refer to the order before the call.
    ///
    /// ```
    /// use pitsil_core::{hull::HullBuilder, DVec3};
    /// let mut pts: Vec<DVec3> = (0..5000)
    ///     .map(|i| {
    ///         let t = i as f64 * 0.618;
    ///         DVec3::new(t.cos(), t.sin(), (i % 7) as f64)
    ///     })
    ///     .collect();
    /// let expected = HullBuilder::new().build(&pts, true).unwrap();
    /// let h = HullBuilder::new().build_in_place(&mut pts, true).unwrap();
    /// assert_eq!(h.vertices, expected.vertices);
    /// ```
    pub fn build_in_place(&mut self, points: &mut [DVec3], triangles: bool) -> Result<ConvexHull, HullError> {
        let (scan, prescale) = scan::prepare(points)?;
        // Prescaled inputs need their copy; small ones are not sorted at all.
        if !prescale.is_identity() || points.len() < PRESORT_MIN {
            return self.build_copy(points, triangles, &scan, prescale);
        }
        // Gathering into a scratch copy and copying it back is faster than following the
        // permutation's cycles in place (one random read per point instead of a dependent
        // chain of them). The scratch, and the sort's, is the start of the face array, so the
        // faces later grow into memory that is already in use instead of into fresh pages.
        self.surface.lend(points.len(), std::mem::size_of_val(points));
        let simplex = self.presort(points, &scan, prescale)?;
        let scratch = self.surface.point_scratch(points.len());
        self.presort.gather_into(points, scratch);
        points.copy_from_slice(scratch);
        let result = self.construct_presorted(points, triangles, simplex, scan.bounds(prescale));
        Ok(self.presort.to_input_indices(result?, points.len()))
    }

    /// Builds the hull of `points` taken in the given order, without the spatial presort of
    /// [`HullBuilder::build`]: for callers that already hold the points in a coherent order
    /// (such as [`direction_order`] about a point inside the hull, or about the viewpoint of
    /// an HPR image). The first `likely` points are inserted first (in randomized rounds), then
    /// the rest: put the points most likely to be vertices there, and most of the others are
    /// dropped without ever entering the hull. The answer does not depend on the order or on
    /// `likely`, only the time does.
    ///
    /// ```
    /// use pitsil_core::{hull::{direction_order, HullBuilder}, DVec3};
    /// let pts: Vec<DVec3> = (0..1000)
    ///     .map(|i| {
    ///         let t = i as f64 * 0.618;
    ///         DVec3::new(t.cos(), t.sin(), (i as f64 / 500.0) - 1.0)
    ///     })
    ///     .collect();
    /// let order = direction_order(&pts, DVec3::ZERO);
    /// let sorted: Vec<DVec3> = order.iter().map(|&i| pts[i as usize]).collect();
    /// let h = HullBuilder::new().build_presorted(&sorted, 0, false).unwrap();
    /// let mut back: Vec<u32> = h.vertices.iter().map(|&k| order[k as usize]).collect();
    /// back.sort_unstable();
    /// assert_eq!(back, HullBuilder::new().vertices(&pts).unwrap());
    /// ```
    pub fn build_presorted(
        &mut self,
        points: &[DVec3],
        likely: usize,
        triangles: bool,
    ) -> Result<ConvexHull, HullError> {
        self.build_presorted_scanned(points, || Scan::of(points), likely, triangles)
    }

    /// [`HullBuilder::build_presorted`] of `points`, which went through `scan` block after
    /// block as they were written (so that the build does not read them once more for it).
    pub(crate) fn build_presorted_from_blocks(
        &mut self,
        points: &[DVec3],
        scan: ScanBlocks,
        likely: usize,
        triangles: bool,
    ) -> Result<ConvexHull, HullError> {
        self.build_presorted_scanned(points, || scan.finish(points), likely, triangles)
    }

    fn build_presorted_scanned(
        &mut self,
        points: &[DVec3],
        scan: impl FnOnce() -> Result<Scan, HullError>,
        likely: usize,
        triangles: bool,
    ) -> Result<ConvexHull, HullError> {
        let (scan, prescale) = scan::prepare_scanned(points, scan)?;
        let simplex = scan::first_tetrahedron(points, &scan.extremes, prescale)?;
        let bounds = scan.bounds(prescale);
        if prescale.is_identity() {
            return self.construct(points, triangles, simplex, bounds, likely);
        }
        let mut scaled = std::mem::take(&mut self.prepared);
        scaled.clear();
        scaled.extend(points.iter().map(|&p| prescale.apply(p)));
        let result = self.construct(&scaled, triangles, simplex, bounds, likely);
        self.prepared = scaled;
        result
    }

    /// The presort for the construction (`self.presort`). The incremental construction sorts
    /// by direction from the centre of its first tetrahedron, and gets that tetrahedron back in
    /// sorted places; quickhull (`None`) chooses its own on the sorted points.
    fn presort(
        &mut self,
        points: &[DVec3],
        scan: &Scan,
        prescale: Prescale,
    ) -> Result<Option<[u32; 4]>, HullError> {
        let cancel = self.cancel.as_ref();
        check_cancel(cancel)?;
        let places = match self.algorithm {
            Algorithm::Incremental => {
                let simplex = scan::first_tetrahedron(points, &scan.extremes, prescale)?;
                // The order depends only on directions, so the keys are computed on the
                // unscaled points about the unscaled centre (a power of two keeps directions).
                let [a, b, c, d] = simplex.map(|i| points[i as usize]);
                let centre = ((a + b) + (c + d)) * 0.25;
                self.presort.by_direction(points, centre, self.surface.scratch());
                let places = self.presort.places(simplex);
                // The keys' buffer becomes the insertion order's (same length, in memory).
                self.incremental.reuse(self.presort.take_keys());
                Some(places)
            }
            Algorithm::Quickhull => {
                self.presort.morton(points, self.surface.scratch());
                drop(self.presort.take_keys());
                None
            }
        };
        check_cancel(cancel)?;
        Ok(places)
    }

    /// [`HullBuilder::construct`] on presorted points, with the first tetrahedron from
    /// [`HullBuilder::presort`] or, for quickhull, chosen on them.
    fn construct_presorted(
        &mut self,
        points: &[DVec3],
        triangles: bool,
        simplex: Option<[u32; 4]>,
        bounds: (DVec3, DVec3),
    ) -> Result<ConvexHull, HullError> {
        let simplex = match simplex {
            Some(s) => s,
            None => scan::tetrahedron_among_all(points, &Scan::of(points)?.extremes, Prescale::NONE)?,
        };
        self.construct(points, triangles, simplex, bounds, 0)
    }

    /// The hull of `points` (sorted and prescaled as they are to be built) from the tetrahedron
    /// `simplex`: the chosen construction, then the final pass. `bounds`: the points' smallest
    /// and largest coordinates; `likely`: see [`HullBuilder::build_presorted`].
    fn construct(
        &mut self,
        points: &[DVec3],
        triangles: bool,
        simplex: [u32; 4],
        bounds: (DVec3, DVec3),
        likely: usize,
    ) -> Result<ConvexHull, HullError> {
        let cancel = self.cancel.as_ref();
        self.surface.reset(points.len());
        let built = self.algorithm == Algorithm::Incremental && {
            self.surface.add_tetrahedron(points, simplex);
            self.incremental
                .insert_all(&mut self.surface, points, simplex, bounds, likely, cancel)?
        };
        if !built {
            // Quickhull, chosen or as the fallback.
            self.surface.reset(points.len());
            self.quickhull.build(&mut self.surface, points, simplex, cancel)?;
        }
        Ok(self.surface.finish(points, triangles))
    }
}

/// The indices of the `true` entries of `mask`, ascending. Every index is written and the
/// position advances by the mask: no branch on the mask (a coin toss for hull vertices).
pub(crate) fn compact_mask(mask: &[bool]) -> Vec<u32> {
    let count = mask.iter().filter(|&&m| m).count();
    let mut out = vec![0u32; count + 1];
    let mut k = 0usize;
    for (i, &m) in mask.iter().enumerate() {
        out[k] = i as u32;
        k += usize::from(m);
    }
    out.truncate(count);
    out
}
