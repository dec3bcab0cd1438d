//! The triangulated surface both constructions grow: faces with twin half-edges, the search for
//! the faces a new point sees, the cone that replaces them, and the final pass that reads off
//! the vertices.
//!
//! Faces are 64-byte structs in one array (corners, twin half-edges, plane, visit mark, flat
//! edges); half-edge `4f + i` runs from corner `i` to corner `i + 1` of face `f`. Dead faces go
//! to a free list; visits are marked with epochs instead of cleared marks.

use super::compact_mask;
use super::HullError;
use crate::predicates::{above, certain_sign, coordinate_key, filter_bound, is_certain, Plane};
use glam::DVec3;
use std::cmp::Ordering;

/// No face, vertex or point.
pub(super) const NONE: u32 = u32::MAX;

/// `Face::mark` of a dead face (visit epochs are multiples of 4, at least 4).
pub(super) const DEAD: u32 = 1;

/// Half-edge `e` (0 to 2, from corner `e` to corner `e + 1`) of face `f`, as `4f + e`: a shift
/// and a mask take it apart again (no division by 3 in the hot loops).
#[inline(always)]
pub(super) fn he(f: u32, e: usize) -> u32 {
    (f << 2) | e as u32
}

/// The face of half-edge `h`.
#[inline(always)]
pub(super) fn he_face(h: u32) -> u32 {
    h >> 2
}

/// The edge (0 to 2) of half-edge `h` within its face.
#[inline(always)]
pub(super) fn he_edge(h: u32) -> usize {
    (h & 3) as usize
}

/// A placeholder for face slots about to be written.
pub(super) const UNUSED_FACE: Face = Face {
    v: [NONE; 3],
    twin: [NONE; 3],
    n: DVec3::ZERO,
    err: 0.0,
    mark: DEAD,
    flat: 0,
};

/// One triangle of the hull under construction: one 64-byte cache line (plain data, so that
/// the face array's memory can serve as the presort's scratch first).
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C, align(64))]
pub(super) struct Face {
    /// Corners, counter-clockwise seen from outside.
    pub(super) v: [u32; 3],
    /// Twin half-edge of each edge `v[i] -> v[i+1]`, as [`he`]`(face, edge)`.
    pub(super) twin: [u32; 3],
    /// Plane normal `(v1 − v0)×(v2 − v0)` in f64 (the filter may be anchored at any corner).
    pub(super) n: DVec3,
    /// Filter error scale, see [`Plane`].
    pub(super) err: f64,
    /// Visit epoch, or [`DEAD`].
    pub(super) mark: u32,
    /// Bit `i`: the faces on both sides of edge `i` are coplanar (exactly). Kept on both sides.
    pub(super) flat: u32,
}

/// The surface under construction and the scratch of its updates.
#[derive(Default)]
pub(super) struct Surface {
    /// Faces (array of structs: a visibility test touches one or two cache lines).
    pub(super) faces: Vec<Face>,
    /// Dead faces' slots, to be taken again.
    free: Vec<u32>,
    /// The current visit epoch (see [`Surface::next_epoch`]).
    epoch: u32,
    /// The faces the last visibility search found.
    pub(super) visible: Vec<u32>,
    /// Horizon edges `[a, b, twin, flat]` (flat: the apex is on the twin's plane).
    horizon: Vec<[u32; 4]>,
    /// The visibility search's faces to come back to: `[face, next edge, edges left after it]`.
    stack: Vec<[u32; 3]>,
    /// The faces made last: the tetrahedron's, or the last cone's (face `i` on horizon edge `i`).
    pub(super) cone: Vec<u32>,
    /// Points dropped with an exact zero against a face: the only ones that may be exact
    /// duplicates of vertices.
    pub(super) candidates: Vec<u32>,
}

impl Surface {
    /// An empty surface with room for a hull of `n` points.
    pub(super) fn reset(&mut self, n: usize) {
        self.faces.clear();
        self.reserve(n);
        self.free.clear();
        self.epoch = 0;
        self.candidates.clear();
    }

    /// Room for every face a hull of `n` points can have (natively).
    fn reserve(&mut self, n: usize) {
        // A hull of n points has at most 2n − 4 faces, and the faces of one insertion are freed
        // before its new ones are taken: with room for 2n, the face array never moves. Natively
        // this reserves address space only; wasm memory is committed when grown, so there it
        // grows on demand.
        if !cfg!(target_arch = "wasm32") {
            self.faces.reserve((2 * n + 8).saturating_sub(self.faces.len()));
        }
    }

    /// Makes the face array, emptied and with room for a hull of `n` points, hold at least
    /// `bytes` of scratch: the presort and the gather of [`super::HullBuilder::build_in_place`]
    /// use that memory before the faces grow into it.
    pub(super) fn lend(&mut self, n: usize, bytes: usize) {
        self.faces.clear();
        self.reserve(n);
        self.faces
            .resize(bytes.div_ceil(std::mem::size_of::<Face>()), UNUSED_FACE);
    }

    /// The face array's memory as `u32` scratch (empty unless [`Surface::lend`] filled it:
    /// every build starts its faces afresh).
    pub(super) fn scratch(&mut self) -> &mut [u32] {
        bytemuck::cast_slice_mut(&mut self.faces)
    }

    /// The first `len` points' worth of the face array's memory (after [`Surface::lend`]).
    pub(super) fn point_scratch(&mut self, len: usize) -> &mut [DVec3] {
        let bytes = bytemuck::cast_slice_mut::<Face, u8>(&mut self.faces);
        bytemuck::cast_slice_mut(&mut bytes[..len * std::mem::size_of::<DVec3>()])
    }

    /// Exact sign of `p` against face `f`'s plane, through the filter.
    #[inline(always)]
    pub(super) fn side(&self, points: &[DVec3], f: u32, p: DVec3) -> Ordering {
        let face = &self.faces[f as usize];
        face_side(face, points, points[face.v[0] as usize], p)
    }

    /// The four faces (0 to 3) of the tetrahedron `s`, outward and linked (also the cone).
    pub(super) fn add_tetrahedron(&mut self, points: &[DVec3], s: [u32; 4]) {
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
        for v in [[a, b, c], [a, d, b], [b, d, c], [c, d, a]] {
            let p = Plane::new(
                points[v[0] as usize],
                points[v[1] as usize],
                points[v[2] as usize],
            );
            self.faces.push(Face {
                v,
                twin: [NONE; 3],
                n: p.n,
                err: p.err,
                mark: 0,
                flat: 0,
            });
        }
        // Link twins by matching reversed directed edges.
        for f in 0..4 {
            for i in 0..3 {
                let (u, v) = (self.faces[f].v[i], self.faces[f].v[(i + 1) % 3]);
                for g in 0..4 {
                    for j in 0..3 {
                        if self.faces[g].v[j] == v && self.faces[g].v[(j + 1) % 3] == u {
                            self.faces[f].twin[i] = he(g as u32, j);
                        }
                    }
                }
            }
        }
        self.cone.clear();
        self.cone.extend(0..4);
    }

    /// Depth-first search of the faces that `q` is strictly above, from `f0` (which it must be
    /// above): fills `self.visible` and `self.horizon`, the directed edges `a -> b` of visible
    /// faces whose twin `t` is not visible, in order around the visible region (counter-clockwise
    /// seen from outside: each edge starts where the one before it ends, the last one ends where
    /// the first starts). Each face's edges are taken in their cyclic order, starting after the
    /// edge the search came in by.
    pub(super) fn find_visible(&mut self, points: &[DVec3], f0: u32, q: DVec3) {
        const NEXT: [u32; 3] = [1, 2, 0];
        let vis = self.next_epoch();
        let below = vis + 1;
        let on = vis + 2;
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
    /// [`Surface::find_visible`]), linked to each other and to the rest, in place of the
    /// visible faces; the new faces are `self.cone`, face `i` on horizon edge `i`.
    pub(super) fn build_cone(&mut self, points: &[DVec3], apex: u32) -> Result<(), HullError> {
        let k = self.horizon.len();
        if k < 3 {
            return Err(HullError::Internal(format!("horizon of {k} edges")));
        }
        // The slots: the visible faces (last found first), then faces freed before (last freed
        // first), then new ones at the end of the array. Visible faces left over are freed.
        let m = self.visible.len();
        self.cone.clear();
        for idx in 0..k {
            let slot = if idx < m {
                self.visible[m - 1 - idx]
            } else if let Some(f) = self.free.pop() {
                f
            } else {
                self.faces.push(UNUSED_FACE);
                (self.faces.len() - 1) as u32
            };
            self.cone.push(slot);
        }
        for i in 0..m.saturating_sub(k) {
            let f = self.visible[i];
            self.faces[f as usize].mark = DEAD;
            self.free.push(f);
        }
        let q = points[apex as usize];
        // Face `i` is `(a_i, b_i, apex)`; its plane is that of `(apex, a_i, b_i)`, from
        // `u = a_i − q` and `v = b_i − q = a_{i+1} − q`: each difference is computed once, in a
        // window of three horizon edges that wraps around.
        let horizon = &mut self.horizon;
        horizon.push(horizon[0]);
        horizon.push(horizon[1]);
        let faces = &mut self.faces;
        let cone = &self.cone;
        let mut prev = cone[k - 1];
        let mut u = points[horizon[0][0] as usize] - q;
        let mut v = points[horizon[1][0] as usize] - q;
        // Whether edge b -> apex of the previous face is flat (it is edge apex -> a here).
        let mut prev_flat = 0u32;
        let nexts = cone[1..].iter().chain(std::iter::once(&cone[0]));
        for ((win, &nf), &next) in horizon.windows(3).zip(cone).zip(nexts) {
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
            let on_plane = if is_certain(plane.n.dot(w), filter_bound(plane.err, w)) {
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
        faces[cone[0] as usize].flat |= prev_flat << 2;
        horizon.truncate(k);
        Ok(())
    }

    /// A fresh visit epoch `e`, returned: marks `e`, `e + 1` and `e + 2` are unused by any face.
    pub(super) fn next_epoch(&mut self) -> u32 {
        self.epoch = self.epoch.wrapping_add(4);
        if self.epoch < 4 {
            for f in &mut self.faces {
                if f.mark != DEAD {
                    f.mark = 0;
                }
            }
            self.epoch = 4;
        }
        self.epoch
    }

    /// The hull's vertices (and its triangles when `want_triangles`) from the finished surface.
    pub(super) fn finish(&self, points: &[DVec3], want_triangles: bool) -> super::ConvexHull {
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
        super::ConvexHull { vertices, triangles }
    }

    /// Points that had an exact zero when dropped may be exact duplicates of extreme points.
    fn mark_duplicates(&self, points: &[DVec3], is_vertex: &mut [bool]) {
        if self.candidates.is_empty() {
            return;
        }
        use std::collections::HashMap;
        let mut by_coord: HashMap<[u64; 3], Vec<u32>> = HashMap::new();
        for &c in &self.candidates {
            if !is_vertex[c as usize] {
                by_coord
                    .entry(coordinate_key(points[c as usize]))
                    .or_default()
                    .push(c);
            }
        }
        for i in 0..points.len() {
            if is_vertex[i] {
                if let Some(list) = by_coord.remove(&coordinate_key(points[i])) {
                    for c in list {
                        is_vertex[c as usize] = true;
                    }
                }
            }
        }
    }
}

/// Exact sign of `p` against `face`'s plane through the filter anchored at `corner`, the
/// coordinates of any corner of the face (the bound of [`Plane`] holds for every corner: the
/// exact value `N·(p − corner)` is the same for all three).
#[inline(always)]
pub(super) fn face_side(face: &Face, points: &[DVec3], corner: DVec3, p: DVec3) -> Ordering {
    // `Plane::test`'s arithmetic, branching on the outcome directly.
    let w = p - corner;
    match certain_sign(face.n.dot(w), filter_bound(face.err, w)) {
        Some(s) => s,
        None => exact_side(points, face.v, p),
    }
}

/// The exact predicate behind the faces' filter (rarely needed: kept out of line).
#[cold]
#[inline(never)]
pub(super) fn exact_side(points: &[DVec3], v: [u32; 3], p: DVec3) -> Ordering {
    above(
        points[v[0] as usize],
        points[v[1] as usize],
        points[v[2] as usize],
        p,
    )
}
