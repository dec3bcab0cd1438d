//! Exact incremental 3D quickhull (stub: being written).

use glam::DVec3;
use std::fmt;

/// Why a hull could not be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HullError {
    /// Point `index` has a NaN or infinite coordinate.
    NonFinite {
        /// Index of the first offending point.
        index: usize,
    },
    /// Fewer than 4 distinct points.
    TooFewPoints {
        /// Number of distinct points.
        distinct: usize,
    },
    /// All points lie on one line.
    Collinear,
    /// All points lie in one plane.
    Coplanar,
    /// More points than 32-bit indices can address.
    TooManyPoints {
        /// Number of points given.
        count: usize,
    },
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
            HullError::TooManyPoints { count } => {
                write!(
                    f,
                    "{count} points is more than the 4,294,967,294 a hull can index"
                )
            }
            HullError::Internal(m) => write!(f, "internal hull failure: {m}"),
        }
    }
}

impl std::error::Error for HullError {}

/// Reusable hull workspace.
#[derive(Default)]
pub struct HullBuilder {}

impl HullBuilder {
    /// Extreme points.
    pub fn vertices(&mut self, points: &[DVec3]) -> Result<Vec<u32>, HullError> {
        let _ = points;
        Err(HullError::Internal("not yet".into()))
    }
}

/// A convex hull.
pub struct ConvexHull {
    /// Vertex indices.
    pub vertices: Vec<u32>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

impl ConvexHull {
    /// Builds the hull of `points`.
    pub fn new(points: &[DVec3]) -> Result<Self, HullError> {
        let vertices = HullBuilder::default().vertices(points)?;
        Ok(ConvexHull {
            vertices,
            triangles: Vec::new(),
        })
    }
}

/// Indices of the extreme points.
pub fn hull_vertices(points: &[DVec3]) -> Result<Vec<u32>, HullError> {
    HullBuilder::default().vertices(points)
}
