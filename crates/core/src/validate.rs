//! The hull validator: one check used by unit tests, differential tests and fuzz targets.
//!
//! [`check_hull`] verifies, with exact predicates only:
//! 1. every triangle has three distinct, in-range, non-collinear corners;
//! 2. closed 2-manifold: each directed edge appears once and its reverse (its twin) once, and the
//!    triangles around every vertex form one fan;
//! 3. Euler characteristic `V − E + F = 2`;
//! 4. exact local convexity: across every edge, the opposite corner of the neighbour is on or
//!    below the triangle's plane;
//! 5. every input point is on or behind every triangle;
//! 6. the reported vertices are exactly the extreme points and their exact duplicates: a corner of
//!    the triangulation is extreme when it is not in the convex hull of its neighbours (tested by
//!    Carathéodory: no segment, triangle or tetrahedron of neighbours holds it).
//!
//! The brute-force extremeness test [`is_extreme_brute_force`] is the independent oracle used by
//! the differential tests on small sets.

use crate::hull::ConvexHull;
use crate::predicates::{above, collinear, coordinate_key, Plane};
use glam::DVec3;
use std::cmp::Ordering;
use std::collections::HashMap;

/// Checks `hull` against `points` (see the module docs); `Err` says what failed.
///
/// ```
/// use pitsil_core::{validate::check_hull, ConvexHull, DVec3};
/// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(0.2)];
/// let hull = ConvexHull::new(&pts).unwrap();
/// check_hull(&pts, &hull).unwrap();
/// ```
pub fn check_hull(points: &[DVec3], hull: &ConvexHull) -> Result<(), String> {
    let n = points.len();
    let tris = &hull.triangles;
    if tris.len() < 4 {
        return Err(format!("{} triangles: a closed hull has at least 4", tris.len()));
    }
    // 1. Triangles.
    for (f, t) in tris.iter().enumerate() {
        if t.iter().any(|&v| v as usize >= n) {
            return Err(format!("triangle {f} has an out-of-range corner {t:?}"));
        }
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(format!("triangle {f} repeats a corner {t:?}"));
        }
        let [a, b, c] = t.map(|v| points[v as usize]);
        if collinear(a, b, c) {
            return Err(format!("triangle {f} {t:?} is degenerate (collinear corners)"));
        }
    }
    // 2. Directed edges and twins.
    let mut edges: HashMap<(u32, u32), (usize, usize)> = HashMap::with_capacity(3 * tris.len());
    for (f, t) in tris.iter().enumerate() {
        for i in 0..3 {
            let e = (t[i], t[(i + 1) % 3]);
            if edges.insert(e, (f, i)).is_some() {
                return Err(format!("directed edge {e:?} appears twice: not a 2-manifold"));
            }
        }
    }
    for &(u, v) in edges.keys() {
        if !edges.contains_key(&(v, u)) {
            return Err(format!("edge ({u}, {v}) has no twin: the surface is not closed"));
        }
    }
    // One fan per vertex: walking around a vertex through twins visits all its triangles.
    let mut incident: HashMap<u32, usize> = HashMap::new();
    for t in tris {
        for &v in t {
            *incident.entry(v).or_default() += 1;
        }
    }
    for (&v, &count) in &incident {
        let (f0, _) = tris
            .iter()
            .enumerate()
            .find(|(_, t)| t.contains(&v))
            .map(|(f, t)| (f, *t))
            .unwrap_or((0, [0; 3]));
        let mut f = f0;
        let mut steps = 0;
        loop {
            let t = tris[f];
            let i = t.iter().position(|&x| x == v).unwrap_or(0);
            // Edge into v is (t[i-1], v); cross it to the neighbour.
            let prev = t[(i + 2) % 3];
            let (g, _) = edges[&(v, prev)];
            f = g;
            steps += 1;
            if f == f0 || steps > count {
                break;
            }
        }
        if steps != count {
            return Err(format!(
                "vertex {v} has {count} triangles but one fan of {steps}: not a manifold vertex"
            ));
        }
    }
    // 3. Euler characteristic.
    let (v, e, f) = (incident.len() as i64, (edges.len() / 2) as i64, tris.len() as i64);
    if v - e + f != 2 {
        return Err(format!(
            "Euler characteristic V - E + F = {v} - {e} + {f} = {} (expected 2)",
            v - e + f
        ));
    }
    // 4. Local convexity.
    for (&(u, w), &(fi, i)) in &edges {
        let t = tris[fi];
        let (g, j) = edges[&(w, u)];
        let d = tris[g][(j + 2) % 3];
        let [a, b, c] = t.map(|x| points[x as usize]);
        if above(a, b, c, points[d as usize]) == Ordering::Greater {
            return Err(format!("edge ({u}, {w}) of triangle {fi} (corner {i}) is reflex"));
        }
    }
    // 5. Containment.
    for (fi, t) in tris.iter().enumerate() {
        let [a, b, c] = t.map(|x| points[x as usize]);
        let plane = Plane::new(a, b, c);
        for (pi, &p) in points.iter().enumerate() {
            let s = plane.test(p).certain.unwrap_or_else(|| above(a, b, c, p));
            if s == Ordering::Greater {
                return Err(format!("point {pi} is outside triangle {fi} {t:?}"));
            }
        }
    }
    // 6. Vertex set.
    let mut neighbours: HashMap<u32, Vec<u32>> = HashMap::new();
    for &(u, w) in edges.keys() {
        neighbours.entry(u).or_default().push(w);
    }
    let key = coordinate_key;
    let mut extreme_coords = std::collections::HashSet::new();
    for (&v, nb) in &neighbours {
        let nbp: Vec<DVec3> = nb.iter().map(|&w| points[w as usize]).collect();
        if !in_hull_of(points[v as usize], &nbp) {
            extreme_coords.insert(key(points[v as usize]));
        }
    }
    let mut reported = vec![false; n];
    for w in hull.vertices.windows(2) {
        if w[0] >= w[1] {
            return Err("vertices are not strictly ascending".into());
        }
    }
    for &v in &hull.vertices {
        match reported.get_mut(v as usize) {
            Some(r) => *r = true,
            None => return Err(format!("vertex {v} out of range")),
        }
    }
    for (i, &p) in points.iter().enumerate() {
        let expected = extreme_coords.contains(&key(p));
        if expected != reported[i] {
            return Err(format!(
                "point {i} {p:?} is {}extreme but {}reported",
                if expected { "" } else { "not " },
                if reported[i] { "" } else { "not " }
            ));
        }
    }
    Ok(())
}

/// Exact: does `p` lie in the closed convex hull of `set`? (Carathéodory: some segment,
/// triangle or tetrahedron of `set` contains it.) Cost O(|set|⁴): for small sets only.
///
/// ```
/// use pitsil_core::{validate::in_hull_of, DVec3};
/// let tet = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// assert!(in_hull_of(DVec3::splat(0.2), &tet));
/// assert!(in_hull_of(DVec3::new(0.5, 0.0, 0.0), &tet));
/// assert!(!in_hull_of(DVec3::ONE, &tet));
/// ```
pub fn in_hull_of(p: DVec3, set: &[DVec3]) -> bool {
    let m = set.len();
    if set.contains(&p) {
        return true;
    }
    if separated(p, set) {
        return false;
    }
    for i in 0..m {
        for j in i + 1..m {
            if on_segment(p, set[i], set[j]) {
                return true;
            }
            for k in j + 1..m {
                if in_triangle(p, set[i], set[j], set[k]) {
                    return true;
                }
                for l in k + 1..m {
                    if in_tetrahedron(p, set[i], set[j], set[k], set[l]) {
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// Exact brute-force oracle: is point `i` an extreme point of `points` (or an exact duplicate
/// of one)? A point is extreme when it is not in the hull of the points with other coordinates.
///
/// ```
/// use pitsil_core::{validate::is_extreme_brute_force, DVec3};
/// let pts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(0.2), DVec3::X];
/// let ext: Vec<bool> = (0..pts.len()).map(|i| is_extreme_brute_force(&pts, i)).collect();
/// assert_eq!(ext, vec![true, true, true, true, false, true]);
/// ```
pub fn is_extreme_brute_force(points: &[DVec3], i: usize) -> bool {
    let p = points[i];
    let others: Vec<DVec3> = points.iter().copied().filter(|&q| q != p).collect();
    !in_hull_of(p, &others)
}

/// A quick exact certificate that `p` is outside `conv(set)`: a plane through `p` (spanned by
/// `p` and two rounded points beside it, so the plane itself is exact) with every point of `set`
/// strictly on one side. The normal is guessed from the centroid; when the guess fails the caller
/// falls back to the full Carathéodory enumeration.
fn separated(p: DVec3, set: &[DVec3]) -> bool {
    if set.is_empty() {
        return true;
    }
    let centroid = set.iter().fold(DVec3::ZERO, |a, &q| a + q) / set.len() as f64;
    let w = p - centroid;
    if w.length_squared() == 0.0 || !w.is_finite() {
        return false;
    }
    let u = w.any_orthonormal_vector();
    let v = w.normalize().cross(u);
    let scale = set.iter().map(|&q| (q - p).length()).fold(0.0, f64::max);
    let (b, c) = (p + u * scale, p + v * scale);
    if collinear(p, b, c) {
        return false;
    }
    let first = above(p, b, c, set[0]);
    first != Ordering::Equal && set.iter().all(|&q| above(p, b, c, q) == first)
}

fn on_segment(p: DVec3, a: DVec3, b: DVec3) -> bool {
    if !collinear(a, b, p) || a == b {
        return false;
    }
    (0..3).all(|k| (a[k].min(b[k])..=a[k].max(b[k])).contains(&p[k]))
}

/// 2D orientation of the projection that drops axis `drop`.
fn orient_proj(a: DVec3, b: DVec3, c: DVec3, drop: usize) -> f64 {
    let (u, v) = match drop {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    robust::orient2d(
        robust::Coord { x: a[u], y: a[v] },
        robust::Coord { x: b[u], y: b[v] },
        robust::Coord { x: c[u], y: c[v] },
    )
}

fn in_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    if collinear(a, b, c) || above(a, b, c, p) != Ordering::Equal {
        return false;
    }
    // Project along an axis where the triangle stays non-degenerate (exactly).
    let Some(drop) = (0..3).find(|&d| orient_proj(a, b, c, d) != 0.0) else {
        return false;
    };
    let s = orient_proj(a, b, c, drop).signum();
    [
        orient_proj(a, b, p, drop),
        orient_proj(b, c, p, drop),
        orient_proj(c, a, p, drop),
    ]
    .iter()
    .all(|&o| o * s >= 0.0)
}

fn in_tetrahedron(p: DVec3, a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> bool {
    let s = above(a, b, c, d);
    if s == Ordering::Equal {
        return false;
    }
    let ok = |o: Ordering| o == s || o == Ordering::Equal;
    ok(above(a, b, c, p)) && ok(above(a, d, b, p)) && ok(above(b, d, c, p)) && ok(above(c, d, a, p))
}
