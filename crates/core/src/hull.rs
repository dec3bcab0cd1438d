//! Exact 3D convex hulls: randomized incremental insertion (the default) and quickhull.
//!
//! A point is a hull vertex exactly when it is an extreme point of the convex hull of the
//! input, decided with exact orientation signs ([`crate::predicates`]) on the given f64
//! coordinates: no epsilons, no facet merging (inputs whose products would overflow or
//! underflow are multiplied by a power of two first, which keeps every sign). Points inside a
//! face or an edge are not vertices; every exact duplicate of an extreme point is reported too.
//!
//! Layout (see `ARCHITECTURE.md`): triangles in flat index arrays (three vertex indices and three
//! twin half-edges per face, half-edge `4f + i` runs from vertex `i` to vertex `i + 1` of face
//! `f`), a free list of dead faces and visit epochs instead of cleared marks. The incremental
//! construction ([`Algorithm::Incremental`], in `incremental.rs`) locates each point by walking
//! over the cones from a fixed interior point; quickhull ([`Algorithm::Quickhull`]) keeps conflict
//! lists as segments of one contiguous arena. Nothing is allocated per point: all scratch
//! buffers live in a reusable [`HullBuilder`].

use crate::predicates::{above, collinear, Plane, TINY};
use glam::DVec3;
use std::cmp::Ordering;
use std::fmt;

mod incremental;

pub use incremental::direction_order;

const NONE: u32 = u32::MAX;

/// The most points one hull takes: a hull of `n` points has at most `2n − 4` faces, and a
/// half-edge `4f + e` must fit in 32 bits (536,870,904: about 13 GB of input coordinates).
///
/// ```
/// assert_eq!(pitsil_core::hull::MAX_POINTS, 536_870_904);
/// ```
pub const MAX_POINTS: usize = (1 << 29) - 8;

/// Why a hull could not be built.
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
    /// The build was cancelled through its [`CancelToken`](crate::cancel::CancelToken).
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

/// `Face::mark` of a dead face (visit epochs are multiples of 4, at least 4).
const DEAD: u32 = 1;

/// Half-edge `e` (0 to 2, from corner `e` to corner `e + 1`) of face `f`, as `4f + e`: a shift
/// and a mask take it apart again (no division by 3 in the hot loops).
#[inline(always)]
fn he(f: u32, e: usize) -> u32 {
    (f << 2) | e as u32
}

/// The face of half-edge `h`.
#[inline(always)]
fn he_face(h: u32) -> u32 {
    h >> 2
}

/// The edge (0 to 2) of half-edge `h` within its face.
#[inline(always)]
fn he_edge(h: u32) -> usize {
    (h & 3) as usize
}

/// A placeholder for face slots about to be written.
const UNUSED_FACE: Face = Face {
    v: [NONE; 3],
    twin: [NONE; 3],
    n: DVec3::ZERO,
    err: 0.0,
    mark: DEAD,
    flat: 0,
};

/// One triangle of the hull under construction: one 64-byte cache line (plain data, so that
/// [`HullBuilder::build_in_place`] can use the array's memory as scratch first).
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C, align(64))]
struct Face {
    /// Corners, counter-clockwise seen from outside.
    v: [u32; 3],
    /// Twin half-edge of each edge `v[i] -> v[i+1]`, as [`he`]`(face, edge)`.
    twin: [u32; 3],
    /// Plane normal `(v1 − v0)×(v2 − v0)` in f64 (the filter may be anchored at any corner).
    n: DVec3,
    /// Filter error scale, see [`Plane`].
    err: f64,
    /// Visit epoch, or [`DEAD`].
    mark: u32,
    /// Bit `i`: the faces on both sides of edge `i` are coplanar (exactly). Kept on both sides.
    flat: u32,
}

/// A face's conflict list (quickhull only), parallel to the faces.
#[derive(Clone, Copy)]
struct Conflicts {
    /// Segment in the arena.
    start: u32,
    len: u32,
    /// Conflict point farthest from the plane (next apex).
    furthest: u32,
}

/// Four planes in structure-of-arrays form, so one point is tested against four at once.
#[derive(Clone, Copy, Default)]
struct PlaneChunk {
    ax: [f64; 4],
    ay: [f64; 4],
    az: [f64; 4],
    nx: [f64; 4],
    ny: [f64; 4],
    nz: [f64; 4],
    err: [f64; 4],
}

/// A plane together with its first vertex, for the hot reassignment loop.
#[derive(Clone, Copy)]
struct HotPlane {
    plane: Plane,
    verts: [u32; 3],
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
    // Faces (array of structs: a visibility test touches one or two cache lines).
    faces: Vec<Face>,
    conf: Vec<Conflicts>,
    free: Vec<u32>,
    epoch: u32,
    // Conflict arena.
    arena: Vec<u32>,
    arena_spare: Vec<u32>,
    live_conflicts: usize,
    // Scratch.
    work: Vec<u32>,
    visible: Vec<u32>,
    /// Horizon edges `[a, b, twin, flat]` (flat: the apex is on the twin's plane).
    horizon: Vec<[u32; 4]>,
    /// The visibility search's faces to come back to: `[face, next edge, edges left after it]`.
    stack: Vec<[u32; 3]>,
    segments: Vec<(u32, u32)>,
    new_faces: Vec<u32>,
    hot: Vec<HotPlane>,
    chunks: Vec<PlaneChunk>,
    uncertain: Vec<u32>,
    best: Vec<f64>,
    pending: Vec<(u32, u32)>,
    counts: Vec<u32>,
    candidates: Vec<u32>,
    // Spatial presort.
    sorted: Vec<DVec3>,
    perm: Vec<u32>,
    keys: Vec<u32>,
    keys_spare: Vec<u32>,
    // Insertion order of the incremental algorithm.
    order: Vec<u32>,
    // Quickhull only: keep a conflict list per face.
    track_conflicts: bool,
    algorithm: Algorithm,
    // `build_presorted`'s prefix of likely vertices (0: none).
    likely: usize,
    // Smallest and largest (prescaled) coordinates of the points being built, from the scan.
    bounds: (DVec3, DVec3),
}

/// Inputs at least this large are first put in Morton order, so that conflict lists, faces and
/// points that are close in space are close in memory.
const PRESORT_MIN: usize = 4096;

/// The hull of a point set: its vertices and, on request, its triangles.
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

impl HullBuilder {
    /// An empty workspace.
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

    /// Indices (ascending) of the extreme points of `points`, with exact duplicates.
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
        let (scan, scale) = self.scan(points)?;
        self.build_scanned(points, triangles, &scan, scale)
    }

    /// [`HullBuilder::build`] after [`HullBuilder::scan`].
    fn build_scanned(
        &mut self,
        points: &[DVec3],
        triangles: bool,
        scan: &Scan,
        scale: (f64, f64),
    ) -> Result<ConvexHull, HullError> {
        if points.len() < PRESORT_MIN && scale == (1.0, 1.0) {
            return self.build_in_order(points, triangles);
        }
        let simplex = self.sort(points, scale, &scan.extremes)?;
        self.gather_sorted(points, scale);
        let sorted = std::mem::take(&mut self.sorted);
        let result = self.build_sorted(&sorted, triangles, simplex);
        self.sorted = sorted;
        Ok(self.to_input_indices(result?, points.len()))
    }

    /// [`HullBuilder::build`] for callers that do not need `points` in their order afterwards:
    /// the hull works on the slice itself, put in its spatial order, instead of on a copy of it
    /// kept for the whole build (the sort's scratch lives in memory the faces reuse afterwards:
    /// one copy of the points less at the peak, and fewer fresh pages for a process to fault
    /// in). On return
    /// the slice holds the same points in an unspecified order (also on error); the indices in
    /// the result refer to the order before the call.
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
        let (scan, scale) = self.scan(points)?;
        // Prescaled inputs need their copy; small ones are not sorted at all.
        if scale != (1.0, 1.0) || points.len() < PRESORT_MIN {
            return self.build_scanned(points, triangles, &scan, scale);
        }
        // Gathering into a scratch copy and copying it back is faster than following the
        // permutation's cycles in place (one random read per point instead of a dependent
        // chain of them). The scratch is the start of the face array, so the faces later grow
        // into memory that is already in use instead of into fresh pages.
        self.faces.clear();
        self.reserve_faces(points.len());
        let slots = std::mem::size_of_val(points).div_ceil(std::mem::size_of::<Face>());
        self.faces.resize(slots, UNUSED_FACE);
        // The sort's scratch is there too (`sort_scratch`).
        let simplex = self.sort(points, scale, &scan.extremes)?;
        let bytes = bytemuck::cast_slice_mut::<Face, u8>(&mut self.faces);
        let scratch: &mut [DVec3] = bytemuck::cast_slice_mut(&mut bytes[..std::mem::size_of_val(points)]);
        for (s, &i) in scratch.iter_mut().zip(&self.perm) {
            *s = points[i as usize];
        }
        points.copy_from_slice(scratch);
        let result = self.build_sorted(points, triangles, simplex);
        Ok(self.to_input_indices(result?, points.len()))
    }

    /// What every build starts with: the size check, the scan (finiteness, range, extremes,
    /// `self.bounds`) and the prescaling.
    fn scan(&mut self, points: &[DVec3]) -> Result<(Scan, (f64, f64)), HullError> {
        if points.len() > MAX_POINTS {
            return Err(HullError::TooManyPoints { count: points.len() });
        }
        let scan = Scan::of(points)?;
        let scale = scale_from_range(scan.max, scan.min_nonzero)?;
        self.bounds = scan.scaled_bounds(scale);
        Ok((scan, scale))
    }

    /// `self.perm` for the algorithm: directions for the incremental construction (returning
    /// the first tetrahedron in sorted places), Morton order for quickhull.
    fn sort(
        &mut self,
        points: &[DVec3],
        scale: (f64, f64),
        extremes: &[usize; 6],
    ) -> Result<Option<[u32; 4]>, HullError> {
        if self.algorithm == Algorithm::Incremental {
            Ok(Some(self.sort_by_direction(points, scale, extremes)?))
        } else {
            self.presort(points);
            Ok(None)
        }
    }

    /// A hull built on the sorted points, in input indices (`self.perm`).
    fn to_input_indices(&self, mut hull: ConvexHull, n: usize) -> ConvexHull {
        // Back to input indices, ascending: a mask in input order is cheaper than a sort.
        let mut is_vertex = vec![false; n];
        for &v in &hull.vertices {
            is_vertex[self.perm[v as usize] as usize] = true;
        }
        hull.vertices = compact_mask(&is_vertex);
        for t in &mut hull.triangles {
            *t = t.map(|v| self.perm[v as usize]);
        }
        hull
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
        let (scan, scale) = self.scan(points)?;
        self.likely = likely;
        let result = if scale == (1.0, 1.0) {
            let simplex = simplex_among_extremes(points, &scan.extremes, scale);
            self.build_sorted(points, triangles, simplex)
        } else {
            let mut scaled = std::mem::take(&mut self.sorted);
            scaled.clear();
            scaled.extend(points.iter().map(|&p| p * scale.0 * scale.1));
            let simplex = simplex_among_extremes(points, &scan.extremes, scale);
            let r = self.build_sorted(&scaled, triangles, simplex);
            self.sorted = scaled;
            r
        };
        self.likely = 0;
        result
    }

    fn build_in_order(&mut self, points: &[DVec3], triangles: bool) -> Result<ConvexHull, HullError> {
        self.build_sorted(points, triangles, None)
    }

    fn build_sorted(
        &mut self,
        points: &[DVec3],
        triangles: bool,
        simplex: Option<[u32; 4]>,
    ) -> Result<ConvexHull, HullError> {
        self.reset(points.len());
        let simplex = match simplex {
            Some(s) => s,
            None => initial_simplex(points)?,
        };
        self.track_conflicts = false;
        if self.algorithm == Algorithm::Incremental {
            self.make_tetrahedron(points, simplex);
            if !self.run_incremental(points, simplex)? {
                self.reset(points.len());
                self.track_conflicts = true;
                self.start(points, simplex);
                self.run(points)?;
            }
        } else {
            self.track_conflicts = true;
            self.start(points, simplex);
            self.run(points)?;
        }
        Ok(self.finish(points, triangles))
    }

    /// `self.perm`: the input indices in Morton order (10 bits per axis over the bounding box,
    /// LSD radix sort in two 15-bit passes; stable, so ties keep input order).
    fn presort(&mut self, points: &[DVec3]) {
        let (mut lo, mut hi) = (points[0], points[0]);
        for &p in points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let ext = hi - lo;
        let scale = DVec3::new(
            if ext.x > 0.0 { 1023.0 / ext.x } else { 0.0 },
            if ext.y > 0.0 { 1023.0 / ext.y } else { 0.0 },
            if ext.z > 0.0 { 1023.0 / ext.z } else { 0.0 },
        );
        let spread = |v: u32| -> u32 {
            let mut x = v & 0x3ff;
            x = (x | (x << 16)) & 0x0300_00ff;
            x = (x | (x << 8)) & 0x0300_f00f;
            x = (x | (x << 4)) & 0x030c_30c3;
            x = (x | (x << 2)) & 0x0924_9249;
            x
        };
        self.keys.clear();
        self.keys.extend(points.iter().map(|&p| {
            let q = ((p - lo) * scale).min(DVec3::splat(1023.0)).max(DVec3::ZERO);
            spread(q.x as u32) | (spread(q.y as u32) << 1) | (spread(q.z as u32) << 2)
        }));
        let tmp = sort_scratch(&mut self.faces, &mut self.keys_spare, points.len());
        radix_sort(&self.keys, &mut self.perm, tmp, 15);
        self.release_sort_buffers();
    }

    /// Frees the sort's key buffers, which are as large as the input.
    fn release_sort_buffers(&mut self) {
        self.keys = Vec::new();
        self.keys_spare = Vec::new();
    }

    /// `self.sorted`: the points in the order of `self.perm` (the input index of each sorted
    /// point), multiplied by `scale_by`.
    fn gather_sorted(&mut self, points: &[DVec3], scale_by: (f64, f64)) {
        self.sorted.clear();
        if scale_by == (1.0, 1.0) {
            self.sorted.extend(self.perm.iter().map(|&i| points[i as usize]));
        } else {
            self.sorted.extend(
                self.perm
                    .iter()
                    .map(|&i| points[i as usize] * scale_by.0 * scale_by.1),
            );
        }
    }

    /// Room for every face a hull of `n` points can have (natively).
    fn reserve_faces(&mut self, n: usize) {
        // A hull of n points has at most 2n − 4 faces, and the faces of one insertion are freed
        // before its new ones are taken: with room for 2n, the face array never moves. Natively
        // this reserves address space only; wasm memory is committed when grown, so there it
        // grows on demand.
        if !cfg!(target_arch = "wasm32") {
            self.faces.reserve((2 * n + 8).saturating_sub(self.faces.len()));
        }
    }

    fn reset(&mut self, n: usize) {
        self.faces.clear();
        self.reserve_faces(n);
        self.conf.clear();
        self.free.clear();
        self.epoch = 0;
        self.arena.clear();
        self.arena_spare.clear();
        self.live_conflicts = 0;
        self.work.clear();
        self.candidates.clear();
    }

    #[inline]
    fn vert(&self, f: u32, i: usize) -> u32 {
        self.faces[f as usize].v[i]
    }

    /// A new face with corners `v` (the tetrahedron's; a cone takes its slots in
    /// [`HullBuilder::build_cone`]).
    fn alloc_face(&mut self, points: &[DVec3], v: [u32; 3]) -> u32 {
        let p = Plane::new(
            points[v[0] as usize],
            points[v[1] as usize],
            points[v[2] as usize],
        );
        let face = Face {
            v,
            twin: [NONE; 3],
            n: p.n,
            err: p.err,
            mark: 0,
            flat: 0,
        };
        let f = match self.free.pop() {
            Some(f) => {
                self.faces[f as usize] = face;
                f
            }
            None => {
                self.faces.push(face);
                (self.faces.len() - 1) as u32
            }
        };
        if self.track_conflicts {
            let conf = Conflicts {
                start: 0,
                len: 0,
                furthest: NONE,
            };
            if (f as usize) < self.conf.len() {
                self.conf[f as usize] = conf;
            } else {
                self.conf.push(conf);
            }
        }
        f
    }

    /// Exact sign of `point` against face `f`'s plane, through the filter.
    #[inline(always)]
    fn side(&self, points: &[DVec3], f: u32, p: DVec3) -> Ordering {
        let face = &self.faces[f as usize];
        face_side(face, points, points[face.v[0] as usize], p)
    }

    #[inline]
    fn set_twin(&mut self, h: u32, t: u32) {
        self.faces[he_face(h) as usize].twin[he_edge(h)] = t;
    }

    fn start(&mut self, points: &[DVec3], s: [u32; 4]) {
        self.make_tetrahedron(points, s);
        self.new_faces.clear();
        self.new_faces.extend(0..4);
        self.prepare_hot(points);
        let n = points.len() as u32;
        self.pending.clear();
        for p in 0..n {
            if s.contains(&p) {
                continue;
            }
            self.classify(points, p);
        }
        self.distribute();
    }

    /// The four faces (0 to 3) of the tetrahedron `s`, outward and linked.
    fn make_tetrahedron(&mut self, points: &[DVec3], s: [u32; 4]) {
        let [a, b, c, d] = s;
        // Orient so that d is below (a, b, c).
        let (b, c) = match above(
            points[a as usize],
            points[b as usize],
            points[c as usize],
            points[d as usize],
        ) {
            Ordering::Greater => (c, b),
            _ => (b, c),
        };
        let tris = [[a, b, c], [a, d, b], [b, d, c], [c, d, a]];
        let faces: Vec<u32> = tris.iter().map(|&t| self.alloc_face(points, t)).collect();
        // Link twins by matching reversed directed edges.
        for &f in &faces {
            for i in 0..3 {
                let (u, v) = (self.vert(f, i), self.vert(f, (i + 1) % 3));
                for &g in &faces {
                    for j in 0..3 {
                        if self.vert(g, j) == v && self.vert(g, (j + 1) % 3) == u {
                            self.set_twin(he(f, i), he(g, j));
                        }
                    }
                }
            }
        }
    }

    fn prepare_hot(&mut self, points: &[DVec3]) {
        self.hot.clear();
        self.best.clear();
        for &f in &self.new_faces {
            let face = &self.faces[f as usize];
            let v = face.v;
            self.hot.push(HotPlane {
                plane: Plane {
                    a: points[v[0] as usize],
                    n: face.n,
                    err: face.err,
                },
                verts: v,
            });
            self.best.push(f64::NEG_INFINITY);
        }
        self.chunks.clear();
        let k_n = self.hot.len();
        for c in 0..k_n.div_ceil(4) {
            let mut ch = PlaneChunk::default();
            for l in 0..4 {
                // Pad the last chunk with copies of its first plane: same answers, found earlier.
                let k = if 4 * c + l < k_n { 4 * c + l } else { 4 * c };
                let pl = &self.hot[k].plane;
                ch.ax[l] = pl.a.x;
                ch.ay[l] = pl.a.y;
                ch.az[l] = pl.a.z;
                ch.nx[l] = pl.n.x;
                ch.ny[l] = pl.n.y;
                ch.nz[l] = pl.n.z;
                ch.err[l] = pl.err;
            }
            self.chunks.push(ch);
        }
    }

    #[inline]
    fn assign(&mut self, p: u32, k: usize, value: f64) {
        self.pending.push((p, k as u32));
        // `!(value <= best)` also takes a NaN value (inputs whose products overflow), so a face
        // with conflicts always has a farthest point.
        if value > self.best[k] || value.is_nan() {
            self.best[k] = value;
            let f = self.new_faces[k] as usize;
            self.conf[f].furthest = p;
        }
    }

    /// Finds a new face that `p` is strictly above and queues the assignment; a point above
    /// none is inside the new hull and dropped. Four planes are filtered at a time; only the
    /// uncertain ones go to the exact predicate. The first face in horizon order wins: measured,
    /// this needs a third of the reassignments of starting at the last face hit, or of taking
    /// the face the point is farthest above.
    #[inline(always)]
    fn classify(&mut self, points: &[DVec3], p: u32) {
        let q = points[p as usize];
        let n_chunks = self.chunks.len();
        let k_n = self.hot.len();
        self.uncertain.clear();
        for c in 0..n_chunks {
            let ch = &self.chunks[c];
            let mut val = [0.0; 4];
            let mut bnd = [0.0; 4];
            for l in 0..4 {
                let wx = q.x - ch.ax[l];
                let wy = q.y - ch.ay[l];
                let wz = q.z - ch.az[l];
                val[l] = ch.nx[l] * wx + ch.ny[l] * wy + ch.nz[l] * wz;
                bnd[l] = ch.err[l] * (wx.abs() + wy.abs() + wz.abs());
            }
            let mut hit = usize::MAX;
            let mut unsure = 0u32;
            for l in (0..4).rev() {
                let certain = bnd[l] > TINY;
                if val[l] > bnd[l] && certain {
                    hit = l;
                } else if !(val[l] < -bnd[l] && certain) {
                    unsure |= 1 << l;
                }
            }
            if hit != usize::MAX {
                self.assign(p, 4 * c + hit, val[hit]);
                return;
            }
            while unsure != 0 {
                let l = unsure.trailing_zeros();
                unsure &= unsure - 1;
                let k = 4 * c + l as usize;
                if k < k_n {
                    self.uncertain.push(k as u32);
                }
            }
        }
        let mut zero = false;
        for u in 0..self.uncertain.len() {
            let k = self.uncertain[u] as usize;
            let h = &self.hot[k];
            match above(
                h.plane.a,
                points[h.verts[1] as usize],
                points[h.verts[2] as usize],
                q,
            ) {
                Ordering::Greater => {
                    let value = h.plane.n.dot(q - h.plane.a);
                    self.assign(p, k, value);
                    return;
                }
                Ordering::Equal => zero = true,
                Ordering::Less => {}
            }
        }
        if zero {
            self.candidates.push(p);
        }
    }

    /// Moves the queued assignments into fresh arena segments of the new faces.
    fn distribute(&mut self) {
        let k = self.new_faces.len();
        self.counts.clear();
        self.counts.resize(k + 1, 0);
        for &(_, f) in &self.pending {
            self.counts[f as usize + 1] += 1;
        }
        let base = self.arena.len() as u32;
        for i in 0..k {
            self.counts[i + 1] += self.counts[i];
        }
        for (i, &f) in self.new_faces.iter().enumerate() {
            let c = &mut self.conf[f as usize];
            c.start = base + self.counts[i];
            c.len = self.counts[i + 1] - self.counts[i];
            if c.len > 0 {
                self.work.push(f);
            }
        }
        self.arena.resize(self.arena.len() + self.pending.len(), 0);
        for &(p, f) in &self.pending {
            let slot = &mut self.counts[f as usize];
            self.arena[(base + *slot) as usize] = p;
            *slot += 1;
        }
        self.live_conflicts += self.pending.len();
        self.pending.clear();
    }

    fn run(&mut self, points: &[DVec3]) -> Result<(), HullError> {
        while let Some(f) = self.work.pop() {
            let c = self.conf[f as usize];
            if self.faces[f as usize].mark == DEAD || c.len == 0 {
                continue;
            }
            let apex = if c.furthest == NONE {
                self.arena[c.start as usize]
            } else {
                c.furthest
            };
            self.add_point(points, f, apex)?;
            let garbage = self.arena.len() - self.live_conflicts;
            if garbage > self.live_conflicts && garbage > points.len() / 2 + 1024 {
                self.compact();
            }
        }
        Ok(())
    }

    fn add_point(&mut self, points: &[DVec3], f0: u32, apex: u32) -> Result<(), HullError> {
        self.find_visible(points, f0, points[apex as usize]);
        // Remember the conflict segments, then free the visible faces.
        self.segments.clear();
        for idx in 0..self.visible.len() {
            let f = self.visible[idx];
            let c = &mut self.conf[f as usize];
            if c.len > 0 {
                self.segments.push((c.start, c.len));
                self.live_conflicts -= c.len as usize;
                c.len = 0;
            }
        }
        self.build_cone(points, apex)?;
        // Reassign the orphaned conflict points.
        self.prepare_hot(points);
        self.pending.clear();
        for s in 0..self.segments.len() {
            let (start, len) = self.segments[s];
            for k in start..start + len {
                let p = self.arena[k as usize];
                if p != apex {
                    self.classify(points, p);
                }
            }
        }
        self.distribute();
        Ok(())
    }

    /// Depth-first search of the faces that `q` is strictly above, from `f0` (which it must be
    /// above): fills `self.visible` and `self.horizon`, the directed edges `a -> b` of visible
    /// faces whose twin `t` is not visible, in order around the visible region (counter-clockwise
    /// seen from outside: each edge starts where the one before it ends, the last one ends where
    /// the first starts). Each face's edges are taken in their cyclic order, starting after the
    /// edge the search came in by.
    fn find_visible(&mut self, points: &[DVec3], f0: u32, q: DVec3) {
        const NEXT: [u32; 3] = [1, 2, 0];
        self.next_epoch();
        let vis = self.epoch;
        let below = self.epoch + 1;
        let on = self.epoch + 2;
        let mut visible = std::mem::take(&mut self.visible);
        let mut horizon = std::mem::take(&mut self.horizon);
        let mut stack = std::mem::take(&mut self.stack);
        visible.clear();
        horizon.clear();
        stack.clear();
        let faces = &mut self.faces;
        faces[f0 as usize].mark = vis;
        visible.push(f0);
        // The face being searched, the edge to look across next, and how many of its edges
        // are left after this one; the stack holds the faces to come back to.
        let (mut f, mut e, mut left) = (f0, 0u32, 2u32);
        loop {
            let face = &faces[f as usize];
            let (t, a, b) = (
                face.twin[e as usize],
                face.v[e as usize],
                face.v[NEXT[e as usize] as usize],
            );
            let g = he_face(t) as usize;
            let m = faces[g].mark;
            // Marks at or above `vis` are this search's (older epochs are smaller).
            if m < vis {
                // `a` is a corner of `g` too: its coordinates do not wait for `g`'s.
                match face_side(&faces[g], points, points[a as usize], q) {
                    Ordering::Greater => {
                        faces[g].mark = vis;
                        visible.push(g as u32);
                        if left > 0 {
                            stack.push([f, NEXT[e as usize], left - 1]);
                        }
                        (f, e, left) = (g as u32, NEXT[he_edge(t)], 1);
                        continue;
                    }
                    Ordering::Equal => {
                        faces[g].mark = on;
                        horizon.push([a, b, t, 1]);
                    }
                    Ordering::Less => {
                        faces[g].mark = below;
                        horizon.push([a, b, t, 0]);
                    }
                }
            } else if m != vis {
                horizon.push([a, b, t, u32::from(m == on)]);
            }
            if left > 0 {
                (e, left) = (NEXT[e as usize], left - 1);
            } else if let Some([f2, e2, l2]) = stack.pop() {
                (f, e, left) = (f2, e2, l2);
            } else {
                break;
            }
        }
        self.visible = visible;
        self.horizon = horizon;
        self.stack = stack;
    }

    /// The cone of new faces from `apex` to the horizon (in its cyclic order, see
    /// [`HullBuilder::find_visible`]), linked to each other and to the rest, in place of the
    /// visible faces; the new faces are `self.new_faces`, face `i` on horizon edge `i`.
    fn build_cone(&mut self, points: &[DVec3], apex: u32) -> Result<(), HullError> {
        let k = self.horizon.len();
        if k < 3 {
            return Err(HullError::Internal(format!("horizon of {k} edges")));
        }
        // The slots: the visible faces (last found first), then faces freed before (last freed
        // first), then new ones at the end of the array. Visible faces left over are freed.
        let m = self.visible.len();
        self.new_faces.clear();
        for idx in 0..k {
            let slot = if idx < m {
                self.visible[m - 1 - idx]
            } else if let Some(f) = self.free.pop() {
                f
            } else {
                self.faces.push(UNUSED_FACE);
                (self.faces.len() - 1) as u32
            };
            self.new_faces.push(slot);
        }
        for i in 0..m.saturating_sub(k) {
            let f = self.visible[i];
            self.faces[f as usize].mark = DEAD;
            self.free.push(f);
        }
        let grown = self.faces.len();
        if self.track_conflicts {
            let empty = Conflicts {
                start: 0,
                len: 0,
                furthest: NONE,
            };
            self.conf.resize(grown, empty);
            for idx in 0..k {
                self.conf[self.new_faces[idx] as usize] = empty;
            }
        }
        let q = points[apex as usize];
        // Face `i` is `(a_i, b_i, apex)`; its plane is that of `(apex, a_i, b_i)`, from
        // `u = a_i − q` and `v = b_i − q = a_{i+1} − q`: each difference is computed once, in a
        // window of three horizon edges that wraps around.
        let horizon = &mut self.horizon;
        horizon.push(horizon[0]);
        horizon.push(horizon[1]);
        let faces = &mut self.faces;
        let new_faces = &self.new_faces;
        let mut prev = new_faces[k - 1];
        let mut u = points[horizon[0][0] as usize] - q;
        let mut v = points[horizon[1][0] as usize] - q;
        // Whether edge b -> apex of the previous face is flat (it is edge apex -> a here).
        let mut prev_flat = 0u32;
        let nexts = new_faces[1..].iter().chain(std::iter::once(&new_faces[0]));
        for ((win, &nf), &next) in horizon.windows(3).zip(new_faces).zip(nexts) {
            let [a, b, t, flat] = win[0];
            let c = win[2][0];
            if win[1][0] != b {
                return Err(HullError::Internal(format!(
                    "horizon is not a closed chain at point {b}"
                )));
            }
            let w = points[c as usize] - q;
            let plane = Plane::from_differences(q, u, v);
            // Edge b -> apex is flat when the far corner of the next face (`c`) is on this
            // plane: the filter anchored at the apex, with the difference at hand.
            let value = plane.n.dot(w);
            let bound = plane.err * (w.x.abs() + w.y.abs() + w.z.abs());
            let on_plane = if bound > TINY && value.abs() > bound {
                0
            } else {
                u32::from(exact_side(points, [a, b, apex], points[c as usize]) == Ordering::Equal)
            };
            faces[nf as usize] = Face {
                v: [a, b, apex],
                twin: [t, he(next, 2), he(prev, 1)],
                n: plane.n,
                err: plane.err,
                mark: 0,
                flat: flat | (on_plane << 1) | (prev_flat << 2),
            };
            let old = &mut faces[he_face(t) as usize];
            old.twin[he_edge(t)] = he(nf, 0);
            if flat != 0 {
                old.flat |= flat << he_edge(t);
            }
            prev = nf;
            prev_flat = on_plane;
            u = v;
            v = w;
        }
        // The first face's edge apex -> a is the last face's edge b -> apex.
        faces[new_faces[0] as usize].flat |= prev_flat << 2;
        horizon.truncate(k);
        Ok(())
    }

    /// A fresh visit epoch `e`: marks `e`, `e + 1` and `e + 2` are unused by any face.
    fn next_epoch(&mut self) {
        self.epoch = self.epoch.wrapping_add(4);
        if self.epoch < 4 {
            for f in &mut self.faces {
                if f.mark != DEAD {
                    f.mark = 0;
                }
            }
            self.epoch = 4;
        }
    }

    fn compact(&mut self) {
        let mut out = std::mem::take(&mut self.arena_spare);
        out.clear();
        out.reserve(self.live_conflicts);
        self.next_epoch();
        let stamp = self.epoch;
        for &f in &self.work {
            let face = &mut self.faces[f as usize];
            let c = &mut self.conf[f as usize];
            if face.mark == DEAD || c.len == 0 || face.mark == stamp {
                continue;
            }
            face.mark = stamp;
            let s = c.start as usize;
            let l = c.len as usize;
            c.start = out.len() as u32;
            out.extend_from_slice(&self.arena[s..s + l]);
        }
        self.arena_spare = std::mem::replace(&mut self.arena, out);
        // Keep the spare buffer no larger than twice what is live.
        if self.arena_spare.capacity() > 2 * self.live_conflicts + 4096 {
            self.arena_spare = Vec::new();
        }
    }

    fn finish(&mut self, points: &[DVec3], want_triangles: bool) -> ConvexHull {
        let n = points.len();
        // Creases: edges whose two triangles are not coplanar (recorded as each edge was made).
        // A point is extreme exactly when at least three creases meet at it (one: impossible;
        // two: inside an edge; none: inside a face).
        let mut creases = vec![0u8; n];
        let mut triangles = Vec::new();
        for (f, face) in self.faces.iter().enumerate() {
            if face.mark == DEAD {
                continue;
            }
            if want_triangles {
                triangles.push(face.v);
            }
            for i in 0..3 {
                // Each edge once (from the side with the smaller half-edge), unless flat; added
                // without a branch (the outcome is a coin toss).
                let crease = (he(f as u32, i) < face.twin[i]) & (face.flat & (1 << i) == 0);
                let a = face.v[i] as usize;
                let b = face.v[(i + 1) % 3] as usize;
                creases[a] = creases[a].saturating_add(u8::from(crease));
                creases[b] = creases[b].saturating_add(u8::from(crease));
            }
        }
        let mut is_vertex: Vec<bool> = creases.iter().map(|&c| c >= 3).collect();
        drop(creases);
        self.mark_duplicates(points, &mut is_vertex);
        let vertices = compact_mask(&is_vertex);
        ConvexHull { vertices, triangles }
    }

    /// Points that had an exact zero when discarded may be exact duplicates of extreme points.
    fn mark_duplicates(&mut self, points: &[DVec3], is_vertex: &mut [bool]) {
        if self.candidates.is_empty() {
            return;
        }
        use std::collections::HashMap;
        let key = |p: DVec3| {
            [
                (p.x + 0.0).to_bits(),
                (p.y + 0.0).to_bits(),
                (p.z + 0.0).to_bits(),
            ]
        };
        let mut by_coord: HashMap<[u64; 3], Vec<u32>> = HashMap::new();
        for &c in &self.candidates {
            if !is_vertex[c as usize] {
                by_coord.entry(key(points[c as usize])).or_default().push(c);
            }
        }
        for i in 0..points.len() {
            if is_vertex[i] {
                if let Some(list) = by_coord.remove(&key(points[i])) {
                    for c in list {
                        is_vertex[c as usize] = true;
                    }
                }
            }
        }
    }
}

/// The indices of the `true` entries of `mask`, ascending. Every index is written and the
/// position advances by the mask: no branch on the mask (a coin toss for hull vertices).
fn compact_mask(mask: &[bool]) -> Vec<u32> {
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

/// `order`: the indices `0..keys.len()` sorted by `keys[i]` (stable: equal keys keep index
/// order), for keys of `2 * bits` bits. An LSD radix sort in two passes that moves indices
/// only (the second pass reads the keys through them): three arrays of `n` u32 in all. Both
/// histograms come from one read, and a digit that is the same in every key costs no pass.
fn radix_sort(keys: &[u32], order: &mut Vec<u32>, tmp: &mut [u32], bits: u32) {
    let mask = (1u32 << bits) - 1;
    let n = keys.len();
    let mut counts = vec![0u32; 2 << bits];
    let (low, high) = counts.split_at_mut(1 << bits);
    for &k in keys {
        low[(k & mask) as usize] += 1;
        high[((k >> bits) & mask) as usize] += 1;
    }
    let offsets = |c: &mut [u32]| -> bool {
        if c.iter().any(|&x| x as usize == n) {
            return false;
        }
        let mut sum = 0u32;
        for x in c.iter_mut() {
            let t = *x;
            *x = sum;
            sum += t;
        }
        true
    };
    let sort_low = offsets(low);
    let sort_high = offsets(high);
    order.clear();
    order.resize(n, 0);
    // The low pass goes to `tmp` when the high pass follows, else straight to `order`.
    let first: &mut [u32] = if sort_high { &mut tmp[..n] } else { order };
    if sort_low {
        for (i, &k) in keys.iter().enumerate() {
            let slot = &mut low[(k & mask) as usize];
            first[*slot as usize] = i as u32;
            *slot += 1;
        }
    } else {
        for (i, x) in first.iter_mut().enumerate() {
            *x = i as u32;
        }
    }
    if sort_high {
        for &i in tmp[..n].iter() {
            let slot = &mut high[((keys[i as usize] >> bits) & mask) as usize];
            order[*slot as usize] = i;
            *slot += 1;
        }
    }
}

/// `n` u32 of scratch for the radix sort: the face array's memory when it already holds that
/// much ([`HullBuilder::build_in_place`] sets it up; every build starts its faces afresh), else
/// `spare`.
fn sort_scratch<'a>(faces: &'a mut [Face], spare: &'a mut Vec<u32>, n: usize) -> &'a mut [u32] {
    if std::mem::size_of_val(faces) >= n * std::mem::size_of::<u32>() {
        &mut bytemuck::cast_slice_mut::<Face, u32>(faces)[..n]
    } else {
        spare.clear();
        spare.resize(n, 0);
        spare
    }
}

/// Exact sign of `p` against `face`'s plane through the filter anchored at `corner`, the
/// coordinates of any corner of the face (the bound of [`Plane`] holds for every corner: the
/// exact value `N·(p − corner)` is the same for all three).
#[inline(always)]
fn face_side(face: &Face, points: &[DVec3], corner: DVec3, p: DVec3) -> Ordering {
    // `Plane::test`'s arithmetic, branching on the outcome directly.
    let w = p - corner;
    let value = face.n.dot(w);
    let bound = face.err * (w.x.abs() + w.y.abs() + w.z.abs());
    if value > bound && bound > TINY {
        Ordering::Greater
    } else if value < -bound && bound > TINY {
        Ordering::Less
    } else {
        exact_side(points, face.v, p)
    }
}

/// The exact predicate behind the faces' filter (rarely needed: kept out of line).
#[cold]
#[inline(never)]
fn exact_side(points: &[DVec3], v: [u32; 3], p: DVec3) -> Ordering {
    above(
        points[v[0] as usize],
        points[v[1] as usize],
        points[v[2] as usize],
        p,
    )
}

/// One pass over the input: the first non-finite point (an error), the range of the absolute
/// values of the coordinates, and the points of smallest and largest x, y and z (first ones).
struct Scan {
    max: f64,
    min_nonzero: f64,
    extremes: [usize; 6],
    /// Smallest and largest coordinate on each axis.
    lo: DVec3,
    hi: DVec3,
}

impl Scan {
    /// The bounding box of the points multiplied by `scale.0 * scale.1` (powers of two: the
    /// products are exactly the prescaled coordinates).
    fn scaled_bounds(&self, scale: (f64, f64)) -> (DVec3, DVec3) {
        (self.lo * scale.0 * scale.1, self.hi * scale.0 * scale.1)
    }

    fn of(points: &[DVec3]) -> Result<Scan, HullError> {
        let mut ext = [0usize; 6];
        let (mut lo, mut hi) = match points.first() {
            Some(&p) => (p, p),
            None => (DVec3::ZERO, DVec3::ZERO),
        };
        let mut min_nonzero = DVec3::INFINITY;
        // `c · 0` is 0 for a finite coordinate and NaN otherwise: one NaN makes the sum NaN.
        let mut not_finite = DVec3::ZERO;
        // Blocks of points: a branch-free pass for the block's box, and only when it reaches
        // past the box so far (rare after the first blocks), a second look for the indices.
        const BLOCK: usize = 32;
        for (b, block) in points.chunks(BLOCK).enumerate() {
            let (mut blo, mut bhi) = (block[0], block[0]);
            for &p in block {
                not_finite += p * 0.0;
                let a = p.abs();
                min_nonzero = min_nonzero.min(DVec3::select(a.cmpgt(DVec3::ZERO), a, DVec3::INFINITY));
                blo = blo.min(p);
                bhi = bhi.max(p);
            }
            if blo.cmplt(lo).any() || bhi.cmpgt(hi).any() {
                for (k, &p) in block.iter().enumerate() {
                    for axis in 0..3 {
                        let c = p[axis];
                        if c < lo[axis] {
                            lo[axis] = c;
                            ext[2 * axis] = b * BLOCK + k;
                        }
                        if c > hi[axis] {
                            hi[axis] = c;
                            ext[2 * axis + 1] = b * BLOCK + k;
                        }
                    }
                }
            }
        }
        if !not_finite.is_finite() {
            let index = points.iter().position(|p| !p.is_finite()).unwrap_or(0);
            return Err(HullError::NonFinite { index });
        }
        Ok(Scan {
            max: lo.abs().max(hi.abs()).max_element(),
            min_nonzero: min_nonzero.min_element(),
            extremes: ext,
            lo,
            hi,
        })
    }
}

/// Largest ratio, as a power of two, between the largest and the smallest nonzero absolute
/// coordinate for which the hull is exact.
const MAX_RANGE_LOG2: f64 = 500.0;

/// Smallest nonzero absolute coordinate used without prescaling (2^-200).
const MIN_UNSCALED: f64 = 6.223015277861142e-61;

/// A power of two that brings the largest coordinate to about 2^300 when coordinates are so
/// large or so small that the predicates' products would overflow or underflow (beyond 2^300,
/// below 2^-200, or subnormal), or 1; as
/// two factors applied one after the other, so that neither is subnormal or infinite. When no
/// exact scaling can help, [`HullError::OutOfRange`].
/// Multiplying by a power of two is exact and keeps every orientation sign, so the hull of the
/// scaled points is the hull of the input. When scaling would make some coordinate subnormal
/// (and so round it), no scaling is done, or the input is refused as out of range.
fn scale_from_range(max: f64, min_nonzero: f64) -> Result<(f64, f64), HullError> {
    if max == 0.0 {
        return Ok((1.0, 1.0));
    }
    // The predicates are exact while products of three coordinate differences, and the tails
    // of their exact expansions (down to 2^-159 of a product), stay between 2^-1022 and 2^1023.
    // With the largest coordinate at about 2^300 that holds when the smallest nonzero one is at
    // least 2^-200 (its differences are then at least 2^-252, or zero): magnitudes within 2^500
    // of each other. A wider set has no exact answer here.
    if max.log2() - min_nonzero.log2() > MAX_RANGE_LOG2 {
        return Err(HullError::OutOfRange {
            min: min_nonzero,
            max,
        });
    }
    let e = max.log2().floor() as i32;
    let subnormal = min_nonzero < f64::MIN_POSITIVE;
    // Small coordinates (below 2^-200) beside large ones also lose exactness unscaled (finding
    // 15: images from 2^-222 to 2^101 gave a reflex edge; scaled by 2^199 they are exact).
    if (-200..=300).contains(&e) && !subnormal && min_nonzero >= MIN_UNSCALED {
        return Ok((1.0, 1.0));
    }
    // Bring the largest coordinate to about 2^300: products of three differences stay below
    // 2^1023, and small differences keep as much room above the underflow threshold as possible.
    // 2^(300-e) in two steps so that neither factor is subnormal or infinite.
    let shift = 300 - e;
    let half = 2f64.powi(shift / 2);
    let rest = 2f64.powi(shift - shift / 2);
    let scaled_min = min_nonzero * half * rest;
    if scaled_min < f64::MIN_POSITIVE {
        // Scaling would round small coordinates; unscaled, large ones overflow or small ones underflow.
        if e > 340 || subnormal {
            return Err(HullError::OutOfRange {
                min: min_nonzero,
                max,
            });
        }
        return Ok((1.0, 1.0));
    }
    Ok((half, rest))
}

/// Four points spanning a tetrahedron (exactly), or why none exist.
fn initial_simplex(points: &[DVec3]) -> Result<[u32; 4], HullError> {
    if points.is_empty() {
        return Err(HullError::TooFewPoints { distinct: 0 });
    }
    // Extremes along the axes.
    let mut ext = [0usize; 6];
    for (i, p) in points.iter().enumerate() {
        for axis in 0..3 {
            if p[axis] < points[ext[2 * axis]][axis] {
                ext[2 * axis] = i;
            }
            if p[axis] > points[ext[2 * axis + 1]][axis] {
                ext[2 * axis + 1] = i;
            }
        }
    }
    let (mut a, mut b, mut best) = (ext[0], ext[1], -1.0);
    for &i in &ext {
        for &j in &ext {
            let d = points[i].distance_squared(points[j]);
            if d > best {
                best = d;
                a = i;
                b = j;
            }
        }
    }
    if points[a] == points[b] {
        return Err(HullError::TooFewPoints { distinct: 1 });
    }
    let (pa, pb) = (points[a], points[b]);
    let ab = pb - pa;
    // Farthest from the line ab, then check exactly.
    let mut c = usize::MAX;
    let mut best = 0.0;
    for (i, p) in points.iter().enumerate() {
        let d = ab.cross(*p - pa).length_squared();
        if d > best {
            best = d;
            c = i;
        }
    }
    if c == usize::MAX || collinear(pa, pb, points[c]) {
        c = match points.iter().position(|&p| !collinear(pa, pb, p)) {
            Some(i) => i,
            None => {
                let d = count_distinct(points, 4);
                return Err(if d < 4 {
                    HullError::TooFewPoints { distinct: d }
                } else {
                    HullError::Collinear
                });
            }
        };
    }
    let pc = points[c];
    let plane = Plane::new(pa, pb, pc);
    let mut d = usize::MAX;
    let mut best = 0.0;
    for (i, p) in points.iter().enumerate() {
        let v = plane.test(*p).value.abs();
        if v > best {
            best = v;
            d = i;
        }
    }
    if d == usize::MAX || above(pa, pb, pc, points[d]) == Ordering::Equal {
        d = match points
            .iter()
            .position(|&p| above(pa, pb, pc, p) != Ordering::Equal)
        {
            Some(i) => i,
            None => {
                let k = count_distinct(points, 4);
                return Err(if k < 4 {
                    HullError::TooFewPoints { distinct: k }
                } else {
                    HullError::Coplanar
                });
            }
        };
    }
    Ok([a as u32, b as u32, c as u32, d as u32])
}

/// Four of the six axis extremes `ext` that span a tetrahedron exactly (coordinates multiplied
/// by `scale`), chosen like [`initial_simplex`] does among all points, or `None` (the caller then
/// searches all points).
fn simplex_among_extremes(points: &[DVec3], ext: &[usize; 6], scale: (f64, f64)) -> Option<[u32; 4]> {
    let p = ext.map(|i| points[i] * scale.0 * scale.1);
    let (mut a, mut b, mut best) = (0, 0, -1.0);
    for i in 0..6 {
        for j in 0..6 {
            let d = p[i].distance_squared(p[j]);
            if d > best {
                best = d;
                a = i;
                b = j;
            }
        }
    }
    let ab = p[b] - p[a];
    let c = (0..6).max_by(|&i, &j| {
        let di = ab.cross(p[i] - p[a]).length_squared();
        let dj = ab.cross(p[j] - p[a]).length_squared();
        di.total_cmp(&dj)
    })?;
    if collinear(p[a], p[b], p[c]) {
        return None;
    }
    let plane = Plane::new(p[a], p[b], p[c]);
    let d = (0..6).max_by(|&i, &j| {
        let vi = plane.test(p[i]).value.abs();
        let vj = plane.test(p[j]).value.abs();
        vi.total_cmp(&vj)
    })?;
    if above(p[a], p[b], p[c], p[d]) == Ordering::Equal {
        return None;
    }
    Some([ext[a] as u32, ext[b] as u32, ext[c] as u32, ext[d] as u32])
}

/// Number of distinct points, counting at most `cap`.
fn count_distinct(points: &[DVec3], cap: usize) -> usize {
    let mut seen: Vec<DVec3> = Vec::with_capacity(cap);
    for p in points {
        if !seen.contains(p) {
            seen.push(*p);
            if seen.len() >= cap {
                break;
            }
        }
    }
    seen.len()
}
