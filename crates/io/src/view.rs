//! Viewpoints given as a view around a cloud: azimuth about the up axis and elevation from the
//! plane normal to it (degrees), around the bounding-box centre of the finite points, at a
//! distance in bounding-box diagonals. This is the geometry of `pitsil reduce --view
//! AZ,EL[,DIST]` and of its default view `0,0,1.5`, in a library crate so that every front end
//! (CLI, Python) computes the same point.

use crate::UpAxis;

/// Default view distance, in bounding-box diagonals from its centre.
///
/// ```
/// assert_eq!(pitsil_io::DEFAULT_VIEW_DISTANCE, 1.5);
/// ```
pub const DEFAULT_VIEW_DISTANCE: f64 = 1.5;

/// The viewpoint at `azimuth_deg`, `elevation_deg` (degrees) and `distance` bounding-box
/// diagonals from the centre of the bounding box of the finite rows of `positions`, with `up`
/// as the up axis (the direction is [`UpAxis::view_direction`]).
///
/// With +Y up, azimuth 0, elevation 0 looks from +Z toward −Z; azimuth 90 looks from +X;
/// elevation 90 from +Y. Rows with a NaN or infinite coordinate are ignored. `None` when no
/// row is finite, when `distance` is not a finite number > 0, or when the viewpoint is beyond
/// the range of f64. The diagonal is computed scaled, so extents near `f64::MAX` do not
/// overflow; a single point (zero extent) uses the smallest positive f64 as its diagonal.
///
/// ```
/// use pitsil_io::{view_point, UpAxis, DEFAULT_VIEW_DISTANCE};
/// let pts = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [f64::NAN, 0.0, 0.0]];
/// let vp = view_point(pts, 0.0, 0.0, DEFAULT_VIEW_DISTANCE, UpAxis::Y).unwrap();
/// assert_eq!(vp[0], 0.5);
/// assert_eq!(vp[1], 0.5);
/// assert!((vp[2] - (0.5 + 1.5 * 3f64.sqrt())).abs() < 1e-12);
/// // Z up: azimuth 0 looks from +X, level with the centre.
/// let side = view_point(pts, 0.0, 0.0, 1.0, UpAxis::Z).unwrap();
/// assert!(side[0] > 1.0 && (side[2] - 0.5).abs() < 1e-12);
/// assert_eq!(view_point(pts, 0.0, 0.0, -1.0, UpAxis::Y), None);
/// ```
pub fn view_point(
    positions: impl IntoIterator<Item = [f64; 3]>,
    azimuth_deg: f64,
    elevation_deg: f64,
    distance: f64,
    up: UpAxis,
) -> Option<[f64; 3]> {
    if !(distance > 0.0 && distance.is_finite() && azimuth_deg.is_finite() && elevation_deg.is_finite()) {
        return None;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut any = false;
    for p in positions.into_iter().filter(|p| p.iter().all(|c| c.is_finite())) {
        any = true;
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if !any {
        return None;
    }
    let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let m = ext[0].max(ext[1]).max(ext[2]);
    let diag = if m > 0.0 {
        m * ext.iter().map(|e| (e / m) * (e / m)).sum::<f64>().sqrt()
    } else {
        f64::MIN_POSITIVE
    };
    let dir = up.view_direction(azimuth_deg, elevation_deg);
    let vp = [0, 1, 2].map(|k| (lo[k] + hi[k]) * 0.5 + dir[k] * distance * diag);
    vp.iter().all(|c| c.is_finite()).then_some(vp)
}
