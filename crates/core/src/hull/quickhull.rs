//! Quickhull: each face keeps the points strictly above it (its conflict list), and the
//! farthest of them is inserted next.
//!
//! Conflict lists are segments of one contiguous `u32` arena: the points of the faces an apex
//! sees are handed to the new faces of its cone by a counting sort into fresh segments, and the
//! arena is compacted when dead segments dominate. The new faces' planes are tested four at a
//! time ([`PlaneChunk`]); only uncertain ones go to the exact predicate.

use super::faces::{Surface, DEAD, NONE};
use super::{check_cancel, HullError, CANCEL_INTERVAL};
use crate::cancel::CancelToken;
use crate::predicates::{above, certain_sign, filter_bound, Plane};
use glam::DVec3;
use std::cmp::Ordering;

/// A face's conflict list, parallel to the faces.
#[derive(Clone, Copy)]
struct Conflicts {
    /// Segment in the arena.
    start: u32,
    len: u32,
    /// Conflict point farthest from the plane (next apex).
    furthest: u32,
}

/// The conflict list of a new face.
const NO_CONFLICTS: Conflicts = Conflicts {
    start: 0,
    len: 0,
    furthest: NONE,
};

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

/// A new face's plane (anchored at its first corner) and its three corners, for the exact test
/// of the points the filter leaves uncertain.
#[derive(Clone, Copy)]
struct HotPlane {
    plane: Plane,
    verts: [u32; 3],
}

/// Quickhull's scratch: the conflict lists and the planes of the faces made last.
#[derive(Default)]
pub(super) struct Quickhull {
    /// Each face's conflict list (indexed like the faces).
    conflicts: Vec<Conflicts>,
    /// The conflict lists' segments.
    arena: Vec<u32>,
    /// The arena's other buffer, for compaction.
    arena_spare: Vec<u32>,
    /// Points in live segments.
    live_conflicts: usize,
    /// Faces that may have conflicts, to take an apex from.
    work: Vec<u32>,
    /// The segments of the faces the apex sees, `(start, len)`.
    segments: Vec<(u32, u32)>,
    /// The planes of the faces made last (`Surface::cone`), in order.
    hot: Vec<HotPlane>,
    /// The same planes four at a time.
    chunks: Vec<PlaneChunk>,
    /// Planes the filter left uncertain for the point at hand.
    uncertain: Vec<u32>,
    /// The largest filtered distance above each new face so far.
    best: Vec<f64>,
    /// Conflicts found, `(point, new face's place in the cone)`, before they are stored.
    pending: Vec<(u32, u32)>,
    /// Per new face, the count and then the next slot of its segment.
    counts: Vec<u32>,
}

impl Quickhull {
    /// Builds the hull of `points` on `surface` (reset, empty) from the tetrahedron `s`.
    pub(super) fn build(
        &mut self,
        surface: &mut Surface,
        points: &[DVec3],
        s: [u32; 4],
        cancel: Option<&CancelToken>,
    ) -> Result<(), HullError> {
        self.conflicts.clear();
        self.arena.clear();
        self.arena_spare.clear();
        self.live_conflicts = 0;
        self.work.clear();
        surface.add_tetrahedron(points, s);
        self.conflicts.resize(4, NO_CONFLICTS);
        self.assign_to_tetrahedron(surface, points, s);
        check_cancel(cancel)?;
        let mut inserted = 0usize;
        while let Some(f) = self.work.pop() {
            let c = self.conflicts[f as usize];
            if surface.faces[f as usize].mark == DEAD || c.len == 0 {
                continue;
            }
            let apex = if c.furthest == NONE {
                self.arena[c.start as usize]
            } else {
                c.furthest
            };
            self.add_point(surface, points, f, apex)?;
            let garbage = self.arena.len() - self.live_conflicts;
            if garbage > self.live_conflicts && garbage > points.len() / 2 + 1024 {
                self.compact_arena(surface);
            }
            inserted += 1;
            if inserted % CANCEL_INTERVAL == 0 {
                check_cancel(cancel)?;
            }
        }
        Ok(())
    }

    /// Gives every point but the corners `s` to a face of the tetrahedron it is above.
    fn assign_to_tetrahedron(&mut self, surface: &mut Surface, points: &[DVec3], s: [u32; 4]) {
        self.prepare_planes(surface, points);
        let n = points.len() as u32;
        self.pending.clear();
        for p in 0..n {
            if s.contains(&p) {
                continue;
            }
            self.find_conflict_face(points, &surface.cone, &mut surface.candidates, p);
        }
        self.store_conflicts(&surface.cone);
    }

    /// Inserts `apex`, a conflict point of face `f0`: replaces the faces it sees by a cone and
    /// hands their conflict points to the new faces.
    fn add_point(
        &mut self,
        surface: &mut Surface,
        points: &[DVec3],
        f0: u32,
        apex: u32,
    ) -> Result<(), HullError> {
        surface.find_visible(points, f0, points[apex as usize]);
        // Remember the conflict segments, then free the visible faces.
        self.segments.clear();
        for &f in &surface.visible {
            let c = &mut self.conflicts[f as usize];
            if c.len > 0 {
                self.segments.push((c.start, c.len));
                self.live_conflicts -= c.len as usize;
                c.len = 0;
            }
        }
        surface.build_cone(points, apex)?;
        self.conflicts.resize(surface.faces.len(), NO_CONFLICTS);
        for &f in &surface.cone {
            self.conflicts[f as usize] = NO_CONFLICTS;
        }
        // Reassign the orphaned conflict points.
        self.prepare_planes(surface, points);
        self.pending.clear();
        for s in 0..self.segments.len() {
            let (start, len) = self.segments[s];
            for k in start..start + len {
                let p = self.arena[k as usize];
                if p != apex {
                    self.find_conflict_face(points, &surface.cone, &mut surface.candidates, p);
                }
            }
        }
        self.store_conflicts(&surface.cone);
        Ok(())
    }

    /// `self.hot` and `self.chunks`: the planes of the faces made last (`surface.cone`).
    fn prepare_planes(&mut self, surface: &Surface, points: &[DVec3]) {
        self.hot.clear();
        self.best.clear();
        for &f in &surface.cone {
            let face = &surface.faces[f as usize];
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

    /// Queues `p` as a conflict of new face `k` (of `cone`), `value` above its plane.
    #[inline]
    fn record_conflict(&mut self, cone: &[u32], p: u32, k: usize, value: f64) {
        self.pending.push((p, k as u32));
        // `!(value <= best)` also takes a NaN value (inputs whose products overflow), so a face
        // with conflicts always has a farthest point.
        if value > self.best[k] || value.is_nan() {
            self.best[k] = value;
            let f = cone[k] as usize;
            self.conflicts[f].furthest = p;
        }
    }

    /// Finds a new face (of `cone`) that `p` is strictly above and queues the conflict; a point
    /// above none is inside the new hull and dropped (into `candidates` when it is exactly on
    /// a plane). Four planes are filtered at a time; only the uncertain ones go to the exact
    /// predicate. The first face in horizon order wins: measured, this needs a third of the
    /// reassignments of starting at the last face hit, or of taking the face the point is
    /// farthest above.
    #[inline(always)]
    fn find_conflict_face(&mut self, points: &[DVec3], cone: &[u32], candidates: &mut Vec<u32>, p: u32) {
        let q = points[p as usize];
        let n_chunks = self.chunks.len();
        let k_n = self.hot.len();
        self.uncertain.clear();
        for c in 0..n_chunks {
            let ch = &self.chunks[c];
            let mut val = [0.0; 4];
            let mut bnd = [0.0; 4];
            for l in 0..4 {
                let w = DVec3::new(q.x - ch.ax[l], q.y - ch.ay[l], q.z - ch.az[l]);
                val[l] = ch.nx[l] * w.x + ch.ny[l] * w.y + ch.nz[l] * w.z;
                bnd[l] = filter_bound(ch.err[l], w);
            }
            let mut hit = usize::MAX;
            let mut unsure = 0u32;
            for l in (0..4).rev() {
                match certain_sign(val[l], bnd[l]) {
                    Some(Ordering::Greater) => hit = l,
                    Some(_) => {}
                    None => unsure |= 1 << l,
                }
            }
            if hit != usize::MAX {
                self.record_conflict(cone, p, 4 * c + hit, val[hit]);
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
                    self.record_conflict(cone, p, k, value);
                    return;
                }
                Ordering::Equal => zero = true,
                Ordering::Less => {}
            }
        }
        if zero {
            candidates.push(p);
        }
    }

    /// Moves the queued conflicts into fresh arena segments of the new faces (`cone`).
    fn store_conflicts(&mut self, cone: &[u32]) {
        let k = cone.len();
        self.counts.clear();
        self.counts.resize(k + 1, 0);
        for &(_, f) in &self.pending {
            self.counts[f as usize + 1] += 1;
        }
        let base = self.arena.len() as u32;
        for i in 0..k {
            self.counts[i + 1] += self.counts[i];
        }
        for (i, &f) in cone.iter().enumerate() {
            let c = &mut self.conflicts[f as usize];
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

    /// Copies the live segments to the spare arena, in the order of `self.work`, and swaps.
    fn compact_arena(&mut self, surface: &mut Surface) {
        let mut out = std::mem::take(&mut self.arena_spare);
        out.clear();
        out.reserve(self.live_conflicts);
        let stamp = surface.next_epoch();
        for &f in &self.work {
            let face = &mut surface.faces[f as usize];
            let c = &mut self.conflicts[f as usize];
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
}
