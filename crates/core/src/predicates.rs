//! Exact orientation signs: a fast floating-point filter in front of `robust`'s adaptive
//! exact `orient3d`.
//!
//! Convention: for a triangle `(a, b, c)` with normal `N = (b−a)×(c−a)`, [`above`] is the exact
//! sign of `N·(d−a)`: positive when `d` is on the side `N` points to (outside for an outward,
//! counter-clockwise triangle). `robust::orient3d(a, b, c, d)` is the negation of that value.
//!
//! The plane filter ([`Plane`]) stores `N` computed in floating point and a bound on its error,
//! so one test costs a subtraction, a dot product and a bound; only tests whose value lies inside
//! the bound are decided by the exact predicate. The bound is derived in `ARCHITECTURE.md` and
//! tested against the exact predicate on near-degenerate fixtures.

use glam::DVec3;
use std::cmp::Ordering;

/// Unit roundoff of f64 (2^−53).
const EPS: f64 = f64::EPSILON * 0.5;

/// Relative error factor of the plane filter. The worst case is `8ε + O(ε²)`
/// (see `ARCHITECTURE.md`); 10ε leaves room for the `O(ε²)` terms and the rounding of the bound.
pub(crate) const PLANE_ERR: f64 = 10.0 * EPS;

/// Smallest bound the filter trusts: below it, products may have underflowed and the exact
/// predicate decides.
pub(crate) const TINY: f64 = 1e-280;

#[inline]
fn coord(p: DVec3) -> robust::Coord3D<f64> {
    robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Exact sign of `((b−a)×(c−a))·(d−a)` (positive: `d` above the counter-clockwise triangle).
///
/// ```
/// use pitsil_core::{predicates::above, DVec3};
/// use std::cmp::Ordering;
/// let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
/// assert_eq!(above(a, b, c, DVec3::Z), Ordering::Greater);
/// assert_eq!(above(a, b, c, DVec3::new(0.3, 0.3, 0.0)), Ordering::Equal);
/// ```
#[inline]
pub fn above(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> Ordering {
    let det = robust::orient3d(coord(a), coord(b), coord(c), coord(d));
    0.0.partial_cmp(&det).unwrap_or(Ordering::Equal)
}

/// Exact test: are `a`, `b`, `c` collinear (including coincident)?
///
/// ```
/// use pitsil_core::{predicates::collinear, DVec3};
/// assert!(collinear(DVec3::ZERO, DVec3::ONE, DVec3::splat(0.1)));
/// assert!(!collinear(DVec3::ZERO, DVec3::X, DVec3::Y));
/// ```
pub fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    let o = |p: DVec3, q: DVec3, r: DVec3| {
        robust::orient2d(
            robust::Coord { x: p.x, y: p.y },
            robust::Coord { x: q.x, y: q.y },
            robust::Coord { x: r.x, y: r.y },
        )
    };
    let yz = |p: DVec3| DVec3::new(p.y, p.z, 0.0);
    let zx = |p: DVec3| DVec3::new(p.z, p.x, 0.0);
    o(a, b, c) == 0.0 && o(yz(a), yz(b), yz(c)) == 0.0 && o(zx(a), zx(b), zx(c)) == 0.0
}

/// A triangle's supporting plane with a floating-point filter for [`above`].
///
/// ```
/// use pitsil_core::{predicates::Plane, DVec3};
/// use std::cmp::Ordering;
/// let p = Plane::new(DVec3::ZERO, DVec3::X, DVec3::Y);
/// assert_eq!(p.n, DVec3::Z);
/// assert_eq!(p.test(DVec3::new(0.3, 0.3, 1e-300)).certain, None); // too close: exact test decides
/// assert_eq!(p.test(DVec3::new(0.3, 0.3, 1.0)).certain, Some(Ordering::Greater));
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Plane {
    /// First vertex `a`.
    pub a: DVec3,
    /// `N = (b−a)×(c−a)` rounded to f64.
    pub n: DVec3,
    /// `PLANE_ERR · max_i(|u_j||v_k| + |u_k||v_j|)`: the filter's error scale.
    pub err: f64,
}

/// Result of a filtered plane test: the sign when certain, and the approximate value.
///
/// ```
/// use pitsil_core::{predicates::{above, Plane}, DVec3};
/// let (a, b, c, d) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(0.2, 0.2, -2.0));
/// let t = Plane::new(a, b, c).test(d);
/// assert_eq!(t.certain, Some(above(a, b, c, d)));
/// assert!(t.value < 0.0);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct PlaneTest {
    /// `Some(sign)` when the filter is certain, `None` when the exact predicate must decide.
    pub certain: Option<Ordering>,
    /// The floating-point value of `N·(d−a)` (for ranking, never for signs).
    pub value: f64,
}

impl Plane {
    /// The plane of the triangle `(a, b, c)`.
    ///
    /// ```
    /// use pitsil_core::{predicates::Plane, DVec3};
    /// let p = Plane::new(DVec3::ZERO, DVec3::X, DVec3::Y);
    /// assert_eq!(p.n, DVec3::Z);
    /// ```
    #[inline]
    pub fn new(a: DVec3, b: DVec3, c: DVec3) -> Self {
        Self::from_differences(a, b - a, c - a)
    }

    /// The plane of the triangle `(a, b, c)` from `u = b − a` and `v = c − a` as rounded to
    /// f64 (for callers that already hold them): the same plane as [`Plane::new`].
    ///
    /// ```
    /// use pitsil_core::{predicates::Plane, DVec3};
    /// let (a, b, c) = (DVec3::ONE, DVec3::new(2.0, 1.0, 1.0), DVec3::new(1.0, 3.0, 1.0));
    /// let p = Plane::from_differences(a, b - a, c - a);
    /// assert_eq!((p.n, p.err), (Plane::new(a, b, c).n, Plane::new(a, b, c).err));
    /// ```
    #[inline(always)]
    pub fn from_differences(a: DVec3, u: DVec3, v: DVec3) -> Self {
        let n = u.cross(v);
        let ua = u.abs();
        let va = v.abs();
        let px = ua.y * va.z + ua.z * va.y;
        let py = ua.z * va.x + ua.x * va.z;
        let pz = ua.x * va.y + ua.y * va.x;
        // Plain comparisons (one instruction each): the terms are never NaN for finite input.
        let m = if px > py { px } else { py };
        let m = if m > pz { m } else { pz };
        Plane {
            a,
            n,
            err: PLANE_ERR * m,
        }
    }

    /// Filtered sign of `N·(d−a)`.
    ///
    /// ```
    /// use pitsil_core::{predicates::Plane, DVec3};
    /// use std::cmp::Ordering;
    /// let p = Plane::new(DVec3::ZERO, DVec3::X, DVec3::Y);
    /// assert_eq!(p.test(DVec3::Z).certain, Some(Ordering::Greater));
    /// assert_eq!(p.test(DVec3::new(0.2, 0.2, 0.0)).certain, None);
    /// ```
    #[inline(always)]
    pub fn test(&self, d: DVec3) -> PlaneTest {
        let w = d - self.a;
        let value = self.n.dot(w);
        let certain = certain_sign(value, filter_bound(self.err, w));
        PlaneTest { certain, value }
    }
}

/// The filter's bound on the error of `N·w` for a plane of error scale `err` (see [`Plane`]):
/// `err·‖w‖₁`.
#[inline(always)]
pub(crate) fn filter_bound(err: f64, w: DVec3) -> f64 {
    err * (w.x.abs() + w.y.abs() + w.z.abs())
}

/// The sign of a filtered `value` when its error `bound` decides it: `value` is outside
/// `[−bound, bound]` and the bound is above [`TINY`]. `None`: the exact predicate must decide.
#[inline(always)]
pub(crate) fn certain_sign(value: f64, bound: f64) -> Option<Ordering> {
    if value > bound && bound > TINY {
        Some(Ordering::Greater)
    } else if value < -bound && bound > TINY {
        Some(Ordering::Less)
    } else {
        None
    }
}

/// Whether the filter decides the sign of `value` against its error `bound` (the sign is then
/// that of `value`): [`certain_sign`]`(value, bound).is_some()`, in the form that needs no sign.
#[inline(always)]
pub(crate) fn is_certain(value: f64, bound: f64) -> bool {
    bound > TINY && value.abs() > bound
}

/// A hash key of a point's exact coordinates: equal keys exactly when the points are equal
/// (`-0.0` and `0.0` are one key).
#[inline]
pub(crate) fn coordinate_key(p: DVec3) -> [u64; 3] {
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tiny deterministic generator for test inputs.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn check(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> bool {
        let exact = above(a, b, c, d);
        let t = Plane::new(a, b, c).test(d);
        if let Some(s) = t.certain {
            assert_eq!(s, exact, "filter wrong for {a:?} {b:?} {c:?} {d:?}");
            true
        } else {
            false
        }
    }

    #[test]
    fn filter_agrees_with_exact_on_near_coplanar_points() {
        let mut g = Lcg(17);
        let mut decided = 0;
        let total = 200_000;
        for k in 0..total {
            let a = DVec3::new(g.next(), g.next(), g.next());
            let b = DVec3::new(g.next(), g.next(), g.next());
            let c = DVec3::new(g.next(), g.next(), g.next());
            let (s, t) = (g.next() * 4.0 - 2.0, g.next() * 4.0 - 2.0);
            let on = a + (b - a) * s + (c - a) * t;
            // Perturb by a few ulps up to large offsets.
            let scale = 10f64.powi(-(k % 18));
            let d = on + DVec3::new(g.next() - 0.5, g.next() - 0.5, g.next() - 0.5) * scale;
            if check(a, b, c, d) {
                decided += 1;
            }
        }
        assert!(decided > total / 2);
    }

    #[test]
    fn filter_on_points_of_a_thin_spherical_shell() {
        let mut g = Lcg(5);
        for _ in 0..100_000 {
            let mut pt = || {
                let v = DVec3::new(g.next() - 0.5, g.next() - 0.5, g.next() - 0.5).normalize();
                v * (1.0 - 1e-5 * g.next())
            };
            let (a, b, c, d) = (pt(), pt(), pt(), pt());
            check(a, b, c, d);
        }
    }

    #[test]
    fn filter_on_exactly_coplanar_lattice_points() {
        for i in 0..2000 {
            let f = |k: i32| DVec3::new((k % 7) as f64, ((k / 7) % 5) as f64, 0.0) * 0.1 + DVec3::Z * 3.0;
            let (a, b, c, d) = (f(i), f(i * 3 + 1), f(i * 7 + 2), f(i * 11 + 5));
            assert_eq!(above(a, b, c, d), Ordering::Equal);
            assert!(Plane::new(a, b, c).test(d).certain.is_none());
        }
    }
}
