//! Thin parts of a mesh: the local thickness at each vertex, measured by casting a ray from the
//! vertex along its inward normal to the first triangle it meets (triangles incident to the
//! vertex ignored). Arms, ears, handles, the walls around holes and the rims of open surfaces
//! are thin; the accuracy benchmarks score HPR on them separately, since that is where too weak
//! a γ leaks hidden points (the depth gap behind a thin part is small).

use crate::mesh::Mesh;
use crate::raycast::Bvh;
use crate::sampling::SurfaceSample;
use pitsil_core::DVec3;
use rayon::prelude::*;

/// A vertex is thin when its thickness is below this fraction of the bounding-box diagonal.
///
/// ```
/// assert!(pitsil_benches::thickness::THIN_FRACTION < 0.1);
/// ```
pub const THIN_FRACTION: f64 = 0.05;

/// The thickness at each vertex of `mesh`: the distance from the vertex along its inward normal
/// ([`Mesh::vertex_normals`], negated) to the first triangle not incident to it;
/// `f64::INFINITY` where the ray leaves the mesh (the outer side of an open surface) or the
/// normal is zero. Computed in parallel.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::raycast::Bvh;
/// use pitsil_benches::thickness::vertex_thickness;
/// use pitsil_core::DVec3;
/// // A closed box 1 x 1 x 0.1: every corner is 0.1 thick (its normal leans along all three axes,
/// // so the ray meets the opposite face a little further away).
/// let v: Vec<DVec3> = (0..8)
///     .map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, 0.1 * (i >> 2 & 1) as f64))
///     .collect();
/// let t = [[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4], [2, 6, 3], [3, 6, 7],
///          [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]];
/// let slab = Mesh { vertices: v, triangles: t.to_vec() };
/// let th = vertex_thickness(&slab, &Bvh::new(&slab));
/// assert!(th.iter().all(|&d| d > 0.1 && d < 0.2), "{th:?}");
/// ```
pub fn vertex_thickness(mesh: &Mesh, bvh: &Bvh) -> Vec<f64> {
    let normals = mesh.vertex_normals();
    mesh.vertices
        .par_iter()
        .zip(&normals)
        .enumerate()
        .map(|(i, (&v, &n))| {
            if n == DVec3::ZERO {
                return f64::INFINITY;
            }
            let i = i as u32;
            bvh.first_hit_except(v, -n, f64::INFINITY, |ids| ids.contains(&i))
                .unwrap_or(f64::INFINITY)
        })
        .collect()
}

/// Which vertices of `mesh` are thin: thickness ([`vertex_thickness`]) below
/// [`THIN_FRACTION`] × `diagonal`.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::raycast::Bvh;
/// use pitsil_benches::thickness::thin_vertices;
/// use pitsil_core::DVec3;
/// // A tetrahedron is thick everywhere relative to its size.
/// let m = Mesh {
///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
/// };
/// assert_eq!(thin_vertices(&m, &Bvh::new(&m), 3f64.sqrt()), vec![false; 4]);
/// ```
pub fn thin_vertices(mesh: &Mesh, bvh: &Bvh, diagonal: f64) -> Vec<bool> {
    let limit = THIN_FRACTION * diagonal;
    vertex_thickness(mesh, bvh)
        .into_iter()
        .map(|t| t < limit)
        .collect()
}

/// Which samples of a surface sample are thin: those whose source triangle has at least two thin
/// corners (`thin` from [`thin_vertices`]).
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::sampling::{sample_surface, Noise};
/// use pitsil_benches::thickness::thin_samples;
/// use pitsil_core::DVec3;
/// let square = Mesh {
///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
///     triangles: vec![[0, 1, 2], [0, 2, 3]],
/// };
/// let s = sample_surface(&square, 100, 1, Noise::None);
/// // Corners 0 and 2 are thin: both triangles have two thin corners.
/// assert!(thin_samples(&square, &s, &[true, false, true, false]).iter().all(|&t| t));
/// assert!(thin_samples(&square, &s, &[true, false, false, false]).iter().all(|&t| !t));
/// ```
pub fn thin_samples(mesh: &Mesh, sample: &SurfaceSample, thin: &[bool]) -> Vec<bool> {
    sample
        .triangle
        .iter()
        .map(|&t| {
            mesh.triangles[t as usize]
                .iter()
                .filter(|&&i| thin[i as usize])
                .count()
                >= 2
        })
        .collect()
}
