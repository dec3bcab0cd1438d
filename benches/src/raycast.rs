//! Exact-enough ground-truth visibility of mesh vertices by ray casting.
//!
//! A bounding-volume hierarchy over the triangles (median split of the centroids along the
//! longest axis, leaves of at most [`LEAF_SIZE`] triangles, nodes in one flat array) answers
//! any-hit segment queries with the Möller–Trumbore ray–triangle test in `f64`.
//!
//! **Ground truth**: vertex `v` is visible from `C` iff the segment from `C` to `v` hits no
//! triangle at a parameter `t < 1 − T_EPS` (`t = 0` at `C`, `t = 1` at `v`), ignoring the
//! triangles incident to `v`.
//!
//! Tolerance: [`T_EPS`] `= 1e−6` is relative to `‖v − C‖`, which is 2–3 bounding-box diagonals in
//! the benchmarks, so it ignores hits within ~3e−6 diagonals of `v`. That is ~10⁹ times the
//! rounding error of `t` in `f64` (so a triangle passing through `v` itself, such as a
//! non-incident sliver sharing `v`'s position, does not hide it) and ~100 times smaller than the
//! vertex spacing of the densest mesh here (~4e−4 diagonals for the 437k dragon), so every real
//! occluder, including the next ring of triangles around a grazing vertex, is still counted.
//! Triangle edges count as part of the triangle (`u, v ≥ 0`, `u + v ≤ 1`): rays through an edge
//! are hidden, as they would be by one of the two triangles sharing it.

use crate::mesh::Mesh;
use crate::sampling::SurfaceSample;
use pitsil_core::DVec3;
use rayon::prelude::*;

/// Largest number of triangles in a leaf.
///
/// ```
/// assert!(pitsil_benches::raycast::LEAF_SIZE >= 1);
/// ```
pub const LEAF_SIZE: usize = 4;

/// Hits at `t ≥ 1 − T_EPS` along the segment from the viewpoint to a vertex are ignored.
///
/// ```
/// assert!(pitsil_benches::raycast::T_EPS < 1e-3);
/// ```
pub const T_EPS: f64 = 1e-6;

/// One BVH node: a box and either two children (`count == 0`, left child at `index`, right
/// child at `index + 1`) or a leaf (`count > 0` triangles from `index` in the order array).
#[derive(Clone, Copy, Debug)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    index: u32,
    count: u32,
}

/// A BVH over a mesh's triangles for any-hit segment queries.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::raycast::Bvh;
/// use pitsil_core::DVec3;
/// // A unit square in the plane z = 0.
/// let square = Mesh {
///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
///     triangles: vec![[0, 1, 2], [0, 2, 3]],
/// };
/// let bvh = Bvh::new(&square);
/// assert!(bvh.occluded(DVec3::new(0.5, 0.5, 1.0), DVec3::new(0.0, 0.0, -2.0), 1.0, u32::MAX));
/// ```
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle corners, in leaf order.
    tris: Vec<[DVec3; 3]>,
    /// Vertex indices of each triangle, in leaf order.
    ids: Vec<[u32; 3]>,
}

impl Bvh {
    /// Builds the hierarchy over `mesh`'s triangles.
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_benches::raycast::Bvh;
    /// use pitsil_core::DVec3;
    /// // A unit square in the plane z = 0.
    /// let square = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
    ///     triangles: vec![[0, 1, 2], [0, 2, 3]],
    /// };
    /// let bvh = Bvh::new(&square);
    /// // A segment beside the square hits nothing.
    /// assert!(!bvh.occluded(DVec3::new(2.0, 0.5, 1.0), DVec3::new(0.0, 0.0, -2.0), 1.0, u32::MAX));
    /// ```
    pub fn new(mesh: &Mesh) -> Self {
        let n = mesh.triangles.len();
        let corners = |t: &[u32; 3]| t.map(|i| mesh.vertices[i as usize]);
        let cent: Vec<DVec3> = mesh
            .triangles
            .iter()
            .map(|t| {
                let c = corners(t);
                (c[0] + c[1] + c[2]) / 3.0
            })
            .collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = vec![Node {
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            index: 0,
            count: 0,
        }];
        // Work list of (node, start, end) ranges of `order`.
        let mut work = vec![(0usize, 0usize, n)];
        while let Some((node, s, e)) = work.pop() {
            let mut lo = DVec3::splat(f64::INFINITY);
            let mut hi = DVec3::splat(f64::NEG_INFINITY);
            let mut clo = lo;
            let mut chi = hi;
            for &t in &order[s..e] {
                for p in corners(&mesh.triangles[t as usize]) {
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
                clo = clo.min(cent[t as usize]);
                chi = chi.max(cent[t as usize]);
            }
            nodes[node].lo = lo;
            nodes[node].hi = hi;
            let ext = chi - clo;
            if e - s <= LEAF_SIZE || ext.max_element() <= 0.0 {
                nodes[node].index = s as u32;
                nodes[node].count = (e - s) as u32;
                continue;
            }
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = s + (e - s) / 2;
            order[s..e].select_nth_unstable_by(mid - s, |&a, &b| {
                cent[a as usize][axis].total_cmp(&cent[b as usize][axis])
            });
            let left = nodes.len();
            nodes[node].index = left as u32;
            nodes[node].count = 0;
            let blank = nodes[node];
            nodes.push(blank);
            nodes.push(blank);
            work.push((left, s, mid));
            work.push((left + 1, mid, e));
        }
        let tris = order
            .iter()
            .map(|&t| corners(&mesh.triangles[t as usize]))
            .collect();
        let ids = order.iter().map(|&t| mesh.triangles[t as usize]).collect();
        Bvh { nodes, tris, ids }
    }

    /// Does the segment `origin + t·dir`, `0 < t < t_max`, hit a triangle not incident to
    /// vertex `skip` (pass `u32::MAX` to skip none)?
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_benches::raycast::Bvh;
    /// use pitsil_core::DVec3;
    /// // A unit square in the plane z = 0.
    /// let square = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
    ///     triangles: vec![[0, 1, 2], [0, 2, 3]],
    /// };
    /// let bvh = Bvh::new(&square);
    /// let (o, d) = (DVec3::new(0.5, 0.5, 1.0), DVec3::new(0.0, 0.0, -2.0));
    /// assert!(bvh.occluded(o, d, 1.0, u32::MAX));
    /// // The segment stops before the square.
    /// assert!(!bvh.occluded(o, d, 0.4, u32::MAX));
    /// ```
    pub fn occluded(&self, origin: DVec3, dir: DVec3, t_max: f64, skip: u32) -> bool {
        self.occluded_except(origin, dir, t_max, |ids| ids.contains(&skip))
    }

    /// Does the segment `origin + t·dir`, `0 < t < t_max`, hit a triangle (given by its vertex
    /// indices) for which `skip` is false?
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_benches::raycast::Bvh;
    /// use pitsil_core::DVec3;
    /// // A unit square in the plane z = 0.
    /// let square = Mesh {
    ///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
    ///     triangles: vec![[0, 1, 2], [0, 2, 3]],
    /// };
    /// let bvh = Bvh::new(&square);
    /// let (o, d) = (DVec3::new(0.25, 0.1, 1.0), DVec3::new(0.0, 0.0, -2.0));
    /// assert!(bvh.occluded_except(o, d, 1.0, |_| false));
    /// // Skipping the triangle it crosses.
    /// assert!(!bvh.occluded_except(o, d, 1.0, |ids| *ids == [0, 1, 2]));
    /// ```
    pub fn occluded_except(
        &self,
        origin: DVec3,
        dir: DVec3,
        t_max: f64,
        skip: impl Fn(&[u32; 3]) -> bool,
    ) -> bool {
        self.hit(origin, dir, t_max, skip, true).is_some()
    }

    /// The smallest `t`, `0 < t < t_max`, at which the ray `origin + t·dir` hits a triangle
    /// (given by its vertex indices) for which `skip` is false, if any.
    ///
    /// ```
    /// use pitsil_benches::mesh::Mesh;
    /// use pitsil_benches::raycast::Bvh;
    /// use pitsil_core::DVec3;
    /// // Two unit squares, in the planes z = 0 and z = 0.5.
    /// let c = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
    /// let lift = DVec3::new(0.0, 0.0, 0.5);
    /// let sheets = Mesh {
    ///     vertices: c.iter().copied().chain(c.iter().map(|&p| p + lift)).collect(),
    ///     triangles: vec![[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]],
    /// };
    /// let bvh = Bvh::new(&sheets);
    /// let (o, d) = (DVec3::new(0.25, 0.1, 1.0), DVec3::new(0.0, 0.0, -1.0));
    /// assert_eq!(bvh.first_hit_except(o, d, 10.0, |_| false), Some(0.5));
    /// // Skipping the upper sheet, the lower one is hit.
    /// assert_eq!(bvh.first_hit_except(o, d, 10.0, |ids| ids[0] >= 4), Some(1.0));
    /// assert_eq!(bvh.first_hit_except(o, d, 0.4, |_| false), None);
    /// ```
    pub fn first_hit_except(
        &self,
        origin: DVec3,
        dir: DVec3,
        t_max: f64,
        skip: impl Fn(&[u32; 3]) -> bool,
    ) -> Option<f64> {
        self.hit(origin, dir, t_max, skip, false)
    }

    /// The traversal behind both queries: the nearest hit below `t_max` (shrinking `t_max` as
    /// hits are found), or the first one found when `any`.
    fn hit(
        &self,
        origin: DVec3,
        dir: DVec3,
        mut t_max: f64,
        skip: impl Fn(&[u32; 3]) -> bool,
        any: bool,
    ) -> Option<f64> {
        if self.tris.is_empty() {
            return None;
        }
        let inv = DVec3::ONE / dir;
        let mut stack = [0u32; 64];
        let mut sp = 1;
        let mut found = None;
        while sp > 0 {
            sp -= 1;
            let node = self.nodes[stack[sp] as usize];
            if !slab_hit(node.lo, node.hi, origin, inv, t_max) {
                continue;
            }
            if node.count > 0 {
                let s = node.index as usize;
                for k in s..s + node.count as usize {
                    if skip(&self.ids[k]) {
                        continue;
                    }
                    if let Some(t) = ray_triangle(origin, dir, &self.tris[k]) {
                        if t > 0.0 && t < t_max {
                            if any {
                                return Some(t);
                            }
                            t_max = t;
                            found = Some(t);
                        }
                    }
                }
            } else {
                stack[sp] = node.index;
                stack[sp + 1] = node.index + 1;
                sp += 2;
            }
        }
        found
    }
}

/// Does the segment `origin + t·dir`, `t ∈ [0, t_max]`, meet the box? (`inv` = `1/dir`.)
#[inline]
fn slab_hit(lo: DVec3, hi: DVec3, origin: DVec3, inv: DVec3, t_max: f64) -> bool {
    let a = (lo - origin) * inv;
    let b = (hi - origin) * inv;
    // NaN (0·∞ for a ray in a box face plane) is discarded by min/max in favour of the other side.
    let t0 = a.min(b).max_element().max(0.0);
    let t1 = a.max(b).min_element().min(t_max);
    t0 <= t1
}

/// Möller–Trumbore: the parameter `t` at which `origin + t·dir` meets the triangle (edges
/// included), or `None` when it misses or is parallel to the triangle's plane.
///
/// ```
/// use pitsil_benches::raycast::ray_triangle;
/// use pitsil_core::DVec3;
/// let tri = [DVec3::ZERO, DVec3::X, DVec3::Y];
/// let t = ray_triangle(DVec3::new(0.2, 0.2, 1.0), DVec3::new(0.0, 0.0, -1.0), &tri);
/// assert!((t.unwrap() - 1.0).abs() < 1e-12);
/// assert_eq!(ray_triangle(DVec3::new(2.0, 2.0, 1.0), DVec3::new(0.0, 0.0, -1.0), &tri), None);
/// ```
#[inline]
pub fn ray_triangle(origin: DVec3, dir: DVec3, tri: &[DVec3; 3]) -> Option<f64> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - tri[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(q) * inv)
}

/// Ground-truth visibility of every vertex of `mesh` from `viewpoint` (see the module docs),
/// computed in parallel.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::raycast::{ground_truth, Bvh};
/// use pitsil_core::DVec3;
/// // A unit square in the plane z = 0.
/// let square = Mesh {
///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
///     triangles: vec![[0, 1, 2], [0, 2, 3]],
/// };
/// let bvh = Bvh::new(&square);
/// // Every corner is visible from above, none is hidden.
/// assert_eq!(ground_truth(&square, &bvh, DVec3::new(0.5, 0.5, 3.0)), vec![true; 4]);
/// ```
pub fn ground_truth(mesh: &Mesh, bvh: &Bvh, viewpoint: DVec3) -> Vec<bool> {
    mesh.vertices
        .par_iter()
        .enumerate()
        .map(|(i, &v)| !bvh.occluded(viewpoint, v - viewpoint, 1.0 - T_EPS, i as u32))
        .collect()
}

/// Ground-truth visibility of a surface sample from `viewpoint`: sample `i` is visible iff the
/// segment from the viewpoint to its clean source point hits no triangle before
/// `t = 1 − T_EPS`, ignoring its own triangle. For a noisy sample this is the visibility the
/// scanned surface point would have had, whatever the noise did to it. Computed in parallel.
///
/// ```
/// use pitsil_benches::mesh::Mesh;
/// use pitsil_benches::raycast::{sample_ground_truth, Bvh};
/// use pitsil_benches::sampling::{sample_surface, Noise};
/// use pitsil_core::DVec3;
/// // A unit square in the plane z = 0.
/// let square = Mesh {
///     vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
///     triangles: vec![[0, 1, 2], [0, 2, 3]],
/// };
/// let bvh = Bvh::new(&square);
/// let s = sample_surface(&square, 100, 1, Noise::Normal(0.01));
/// // The clean samples lie on the square: all visible from either side.
/// assert!(sample_ground_truth(&square, &bvh, &s, DVec3::new(0.5, 0.5, -3.0)).iter().all(|&v| v));
/// ```
pub fn sample_ground_truth(mesh: &Mesh, bvh: &Bvh, sample: &SurfaceSample, viewpoint: DVec3) -> Vec<bool> {
    sample
        .clean
        .par_iter()
        .zip(&sample.triangle)
        .map(|(&p, &t)| {
            let own = mesh.triangles[t as usize];
            !bvh.occluded_except(viewpoint, p - viewpoint, 1.0 - T_EPS, |ids| *ids == own)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Mesh {
        let vertices = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        // Two triangles per face: (x=0), (x=1), (y=0), (y=1), (z=0), (z=1).
        let quads = [
            [0, 2, 6, 4],
            [1, 3, 7, 5],
            [0, 1, 5, 4],
            [2, 3, 7, 6],
            [0, 1, 3, 2],
            [4, 5, 7, 6],
        ];
        let triangles = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        Mesh { vertices, triangles }
    }

    /// An icosphere of radius 1 with `levels` subdivisions (vertices projected to the sphere).
    fn icosphere(levels: usize) -> Mesh {
        let t = (1.0 + 5f64.sqrt()) / 2.0;
        let mut v: Vec<DVec3> = [
            (-1.0, t, 0.0),
            (1.0, t, 0.0),
            (-1.0, -t, 0.0),
            (1.0, -t, 0.0),
            (0.0, -1.0, t),
            (0.0, 1.0, t),
            (0.0, -1.0, -t),
            (0.0, 1.0, -t),
            (t, 0.0, -1.0),
            (t, 0.0, 1.0),
            (-t, 0.0, -1.0),
            (-t, 0.0, 1.0),
        ]
        .iter()
        .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
        .collect();
        let mut f: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..levels {
            let mut mid = std::collections::HashMap::new();
            let mut m = |a: u32, b: u32, v: &mut Vec<DVec3>| {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    v.push(((v[a as usize] + v[b as usize]) / 2.0).normalize());
                    (v.len() - 1) as u32
                })
            };
            let mut g = Vec::new();
            for [a, b, c] in f {
                let (ab, bc, ca) = (m(a, b, &mut v), m(b, c, &mut v), m(c, a, &mut v));
                g.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            f = g;
        }
        Mesh {
            vertices: v,
            triangles: f,
        }
    }

    #[test]
    fn sphere_normals_point_out_and_umbrella_is_convex() {
        let mut m = icosphere(2);
        for flip in [false, true] {
            if flip {
                m.triangles.iter_mut().for_each(|t| t.swap(1, 2));
            }
            let n = m.vertex_normals();
            let u = m.umbrella();
            for (i, p) in m.vertices.iter().enumerate() {
                assert!(n[i].dot(*p) > 0.99, "flip {flip}: vertex {i}");
                assert!(u[i].dot(n[i]) < 0.0);
            }
        }
    }

    #[test]
    fn moller_trumbore_basics() {
        let tri = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let t = ray_triangle(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z * 2.0, &tri).unwrap();
        assert!((t - 0.5).abs() < 1e-15);
        assert!(ray_triangle(DVec3::new(0.6, 0.6, 1.0), -DVec3::Z, &tri).is_none());
        assert!(ray_triangle(DVec3::new(0.2, 0.2, 1.0), DVec3::X, &tri).is_none());
    }

    #[test]
    fn cube_near_face_visible_far_face_hidden() {
        let m = cube();
        let bvh = Bvh::new(&m);
        let gt = ground_truth(&m, &bvh, DVec3::new(5.0, 0.3, 0.2));
        // Corners with x = 1 (odd indices) are visible, those with x = 0 hidden.
        assert_eq!(gt, (0..8).map(|i| i & 1 == 1).collect::<Vec<_>>());
        // From a corner direction, 7 of the 8 corners are visible.
        let gt = ground_truth(&m, &bvh, DVec3::splat(4.0));
        assert_eq!(gt.iter().filter(|&&g| g).count(), 7);
        assert!(!gt[0]);
    }

    #[test]
    fn noisy_sphere_samples_take_the_clean_visibility() {
        use crate::sampling::{sample_surface, Noise};
        let m = icosphere(4);
        let bvh = Bvh::new(&m);
        let c = DVec3::new(0.3, -0.4, 2.5);
        let s = sample_surface(&m, 5000, 1, Noise::Normal(0.01));
        let gt = sample_ground_truth(&m, &bvh, &s, c);
        let mut checked = 0;
        for (p, &g) in s.clean.iter().zip(&gt) {
            let h = p.dot(c) - 1.0;
            if h.abs() > 0.15 {
                assert_eq!(g, h > 0.0, "{p}");
                checked += 1;
            }
        }
        assert!(checked > 3500, "{checked}");
    }

    #[test]
    fn sphere_visibility_matches_the_horizon() {
        let m = icosphere(4);
        let bvh = Bvh::new(&m);
        let c = DVec3::new(0.3, -0.4, 2.5);
        let gt = ground_truth(&m, &bvh, c);
        // A point p of the unit sphere is visible from C iff p·C > 1 (it lies before the horizon).
        // The mesh is an inscribed polyhedron with edges of ~0.08 rad, so allow a band of 0.15.
        let mut checked = 0;
        for (p, &g) in m.vertices.iter().zip(&gt) {
            let s = p.dot(c) - 1.0;
            if s > 0.15 {
                assert!(g, "{p} should be visible");
                checked += 1;
            } else if s < -0.15 {
                assert!(!g, "{p} should be hidden");
                checked += 1;
            }
        }
        assert!(checked > m.vertices.len() * 3 / 4);
        // Brute force agrees with the BVH everywhere.
        for (i, &p) in m.vertices.iter().enumerate() {
            let brute = m.triangles.iter().any(|t| {
                !t.contains(&(i as u32))
                    && ray_triangle(c, p - c, &t.map(|k| m.vertices[k as usize]))
                        .is_some_and(|t| t > 0.0 && t < 1.0 - T_EPS)
            });
            assert_eq!(brute, !gt[i], "vertex {i}");
        }
    }
}
