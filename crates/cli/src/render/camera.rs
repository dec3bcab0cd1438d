//! The perspective pinhole camera and its framing of a cloud.

use pitsil_core::DVec3;

use super::RenderOptions;

/// Vertical field of view used when [`RenderOptions::fov_deg`] is not a usable angle.
const FALLBACK_FOV_DEG: f64 = 40.0;

/// The widest field of view framing may produce (degrees, vertical or horizontal).
const MAX_FRAMING_FOV_DEG: f64 = 170.0;

/// A perspective pinhole camera at `eye` looking at `target`.
///
/// The image plane's "up" is [`RenderOptions::up`] projected onto it; when the view direction
/// is within about 8° of that axis, the next axis in the cycle x → y → z → x takes its place
/// (+Z for up +Y, +X for up +Z, with the up axis's sign). The principal point is the image centre, so `target` projects
/// there. The focal length is chosen by [`Camera::look_at`] for an image of a given size;
/// rendered at another size, the image is scaled to fit (`min` of the two ratios) and stays
/// centred.
///
/// ```
/// use pitsil::render::{Camera, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
/// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
/// // The target projects to the image centre.
/// assert_eq!(cam.project(DVec3::ZERO, 100, 100), Some([50.0, 50.0]));
/// // Points behind the eye are not drawn.
/// assert_eq!(cam.project(DVec3::new(0.0, 0.0, 20.0), 100, 100), None);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    eye: DVec3,
    target: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    /// Focal length in pixels for an image of `width x height`.
    focal_px: f64,
    width: u32,
    height: u32,
}

impl Camera {
    /// A camera at `eye` looking at `target` (typically the bounding-box centre of the
    /// cloud), with the focal length chosen so that every finite point of `frame_points` in
    /// front of the eye projects inside an image of `opts.width x opts.height` with
    /// `opts.margin` blank on each side. Pass the *input* cloud as `frame_points` so that all
    /// panels of a figure share one framing.
    ///
    /// When `frame_points` fixes no focal length (none in front of the eye, or all on the
    /// view axis), the vertical field of view is `opts.fov_deg`. The framing never widens the
    /// field of view past 170°: points nearly beside the eye may then fall outside. If `eye`
    /// equals `target` (or either is not finite) the camera looks along −Z.
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// // Both corners land inside the 5% margins.
    /// for p in pts {
    ///     let [x, y] = cam.project(p, 100, 100).unwrap();
    ///     assert!((4.9..=95.1).contains(&x) && (4.9..=95.1).contains(&y), "{x} {y}");
    /// }
    /// ```
    pub fn look_at(eye: DVec3, target: DVec3, frame_points: &[DVec3], opts: &RenderOptions) -> Camera {
        let (width, height) = opts.size();
        let mut forward = (target - eye).normalize_or_zero();
        if !forward.is_finite() || forward == DVec3::ZERO {
            forward = DVec3::NEG_Z;
        }
        let up_axis = opts.up.normalize_or_zero();
        let up_axis = if up_axis.is_finite() && up_axis != DVec3::ZERO {
            up_axis
        } else {
            DVec3::Y
        };
        let world_up = if forward.dot(up_axis).abs() > 0.99 {
            // The next axis after the dominant one of `up`, with its sign.
            let k = up_axis.abs().max_position();
            let mut next = DVec3::ZERO;
            next[(k + 1) % 3] = up_axis[k].signum();
            next
        } else {
            up_axis
        };
        let right = forward.cross(world_up).normalize();
        let up = right.cross(forward);

        let margin = if opts.margin.is_finite() {
            opts.margin.clamp(0.0, 0.45)
        } else {
            0.0
        };
        let half_w = 0.5 * f64::from(width) * (1.0 - 2.0 * margin);
        let half_h = 0.5 * f64::from(height) * (1.0 - 2.0 * margin);
        // Largest tangent of the angle off the axis, horizontally and vertically.
        let (mut tx, mut ty) = (0.0f64, 0.0f64);
        for &p in frame_points {
            let d = p - eye;
            let z = d.dot(forward);
            if !d.is_finite() || z <= 0.0 {
                continue;
            }
            tx = tx.max(d.dot(right).abs() / z);
            ty = ty.max(d.dot(up).abs() / z);
        }
        let fov = if opts.fov_deg.is_finite() {
            opts.fov_deg.clamp(1.0, 170.0)
        } else {
            FALLBACK_FOV_DEG
        };
        let fallback = 0.5 * f64::from(height) / (0.5 * fov.to_radians()).tan();
        let fit = (half_w / tx).min(half_h / ty);
        let max_tan = (0.5 * MAX_FRAMING_FOV_DEG.to_radians()).tan();
        let widest = (0.5 * f64::from(width) / max_tan).max(0.5 * f64::from(height) / max_tan);
        let focal_px = if fit.is_finite() && fit > 0.0 {
            fit.max(widest)
        } else {
            fallback
        };
        Camera {
            eye,
            target,
            forward,
            right,
            up,
            focal_px,
            width,
            height,
        }
    }

    /// [`Camera::look_at`] the centre of the bounding box of `cloud`'s finite points, framed on
    /// `cloud` itself (the origin if it has no finite point).
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let cloud = [DVec3::new(2.0, 0.0, 0.0), DVec3::new(4.0, 2.0, 0.0)];
    /// let cam = Camera::frame_cloud(DVec3::new(3.0, 1.0, 10.0), &cloud, &RenderOptions::default());
    /// assert_eq!(cam.target(), DVec3::new(3.0, 1.0, 0.0));
    /// ```
    pub fn frame_cloud(eye: DVec3, cloud: &[DVec3], opts: &RenderOptions) -> Camera {
        Camera::look_at(eye, bbox_center(cloud).unwrap_or(DVec3::ZERO), cloud, opts)
    }

    /// The eye (centre of projection).
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// assert_eq!(cam.eye(), DVec3::new(0.0, 0.0, 10.0));
    /// ```
    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    /// The point the camera looks at; it projects to the image centre.
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// assert_eq!(cam.target(), DVec3::ZERO);
    /// ```
    pub fn target(&self) -> DVec3 {
        self.target
    }

    /// Unit view direction.
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// assert_eq!(cam.forward(), DVec3::NEG_Z);
    /// ```
    pub fn forward(&self) -> DVec3 {
        self.forward
    }

    /// Unit vector of the image's "right" in world space.
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// assert!((cam.right() - DVec3::X).length() < 1e-12);
    /// ```
    pub fn right(&self) -> DVec3 {
        self.right
    }

    /// Unit vector of the image's "up" in world space.
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// assert!((cam.up() - DVec3::Y).length() < 1e-12);
    /// ```
    pub fn up(&self) -> DVec3 {
        self.up
    }

    /// Focal length in pixels, for an image of the size given to [`Camera::look_at`].
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// // The corners at ±1, 10 units away, fill 90% of 100 px: focal length 450 px.
    /// assert!((cam.focal_px() - 450.0).abs() < 1e-9, "{}", cam.focal_px());
    /// ```
    pub fn focal_px(&self) -> f64 {
        self.focal_px
    }

    /// Vertical field of view in degrees, for the size given to [`Camera::look_at`].
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// let fov = cam.vertical_fov_deg();
    /// assert!((fov - 2.0 * (50.0 / cam.focal_px()).atan().to_degrees()).abs() < 1e-9);
    /// ```
    pub fn vertical_fov_deg(&self) -> f64 {
        2.0 * (0.5 * f64::from(self.height) / self.focal_px).atan().to_degrees()
    }

    /// Where `p` lands in an image of `width x height`: continuous pixel coordinates
    /// `[x, y]` from the top-left corner (pixel `(i, j)` covers `[i, i+1) x [j, j+1)`).
    /// `None` if `p` is not strictly in front of the eye or not finite. The result may lie
    /// outside the image.
    ///
    /// ```
    /// use pitsil::render::{Camera, RenderOptions};
    /// use pitsil_core::DVec3;
    /// let pts = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
    /// let opts = RenderOptions { width: 100, height: 100, ..RenderOptions::default() };
    /// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &pts, &opts);
    /// let [x, y] = cam.project(DVec3::new(1.0, 1.0, 0.0), 100, 100).unwrap();
    /// assert!(x > 50.0 && y < 50.0); // right and up of the centre
    /// ```
    pub fn project(&self, p: DVec3, width: u32, height: u32) -> Option<[f64; 2]> {
        let (f, cx, cy) = self.intrinsics(width.max(1), height.max(1));
        let d = p - self.eye;
        let z = d.dot(self.forward);
        if !d.is_finite() || z <= 0.0 {
            return None;
        }
        Some([cx + f * d.dot(self.right) / z, cy - f * d.dot(self.up) / z])
    }

    /// Focal length and principal point for an image of `width x height`.
    pub(super) fn intrinsics(&self, width: u32, height: u32) -> (f64, f64, f64) {
        let scale =
            (f64::from(width) / f64::from(self.width)).min(f64::from(height) / f64::from(self.height));
        (
            self.focal_px * scale,
            0.5 * f64::from(width),
            0.5 * f64::from(height),
        )
    }
}

/// The centre of the axis-aligned bounding box of the finite points, `None` if there are none.
///
/// ```
/// use pitsil::render::bbox_center;
/// use pitsil_core::DVec3;
/// let pts = [DVec3::ZERO, DVec3::new(2.0, 4.0, 6.0), DVec3::splat(f64::NAN)];
/// assert_eq!(bbox_center(&pts), Some(DVec3::new(1.0, 2.0, 3.0)));
/// assert_eq!(bbox_center(&[]), None);
/// ```
pub fn bbox_center(points: &[DVec3]) -> Option<DVec3> {
    let mut finite = points.iter().copied().filter(|p| p.is_finite());
    let first = finite.next()?;
    let (lo, hi) = finite.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::render_points;
    use crate::render::testing::{dark_pixels, opts};

    #[test]
    fn camera_basis_is_orthonormal_and_up_is_robust() {
        let o = opts(100, 100);
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &[], &o);
        assert!((c.forward() - DVec3::NEG_Z).length() < 1e-12);
        assert!((c.right() - DVec3::X).length() < 1e-12);
        assert!((c.up() - DVec3::Y).length() < 1e-12);
        // Looking straight down: up falls back to +Z.
        let c = Camera::look_at(DVec3::new(0.0, 7.0, 0.0), DVec3::ZERO, &[], &o);
        assert!((c.up() - DVec3::Z).length() < 1e-12, "{:?}", c.up());
        for c in [
            c,
            Camera::look_at(DVec3::new(3.0, -2.0, 1.0), DVec3::new(0.5, 0.1, -0.3), &[], &o),
        ] {
            let (f, r, u) = (c.forward(), c.right(), c.up());
            for v in [f, r, u] {
                assert!((v.length() - 1.0).abs() < 1e-12);
            }
            assert!(f.dot(r).abs() < 1e-12 && f.dot(u).abs() < 1e-12 && r.dot(u).abs() < 1e-12);
            // Right-handed: right x up = -forward (the camera looks down its -z).
            assert!((r.cross(u) + f).length() < 1e-12);
        }
        // Degenerate eye == target: looks along -Z.
        let c = Camera::look_at(DVec3::ONE, DVec3::ONE, &[], &o);
        assert_eq!(c.forward(), DVec3::NEG_Z);
    }

    #[test]
    fn up_follows_the_options() {
        let z_up = RenderOptions {
            up: DVec3::Z,
            ..opts(100, 100)
        };
        // Looking along -Y with Z up: +Z at the top, +X to the right.
        let c = Camera::look_at(DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO, &[], &z_up);
        assert!((c.up() - DVec3::Z).length() < 1e-12, "{:?}", c.up());
        assert!((c.right() - DVec3::NEG_X).length() < 1e-12, "{:?}", c.right());
        let [_, y_top] = c.project(DVec3::new(0.0, 0.0, 1.0), 100, 100).unwrap();
        let [_, y_bottom] = c.project(DVec3::new(0.0, 0.0, -1.0), 100, 100).unwrap();
        assert!(y_top < y_bottom);
        // Looking straight down -Z with Z up: +X is the image's up.
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &[], &z_up);
        assert!((c.up() - DVec3::X).length() < 1e-12, "{:?}", c.up());
    }

    #[test]
    fn projection_lands_on_expected_pixels() {
        // fov 90° on a 200x100 image: focal = 50 px.
        let o = RenderOptions {
            width: 200,
            height: 100,
            fov_deg: 90.0,
            ..RenderOptions::default()
        };
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &[], &o);
        assert!((c.focal_px() - 50.0).abs() < 1e-9);
        assert!((c.vertical_fov_deg() - 90.0).abs() < 1e-9);
        let at = |p: DVec3| c.project(p, 200, 100).unwrap();
        assert_eq!(at(DVec3::ZERO), [100.0, 50.0]);
        // 1 unit right at depth 10: 5 px right; 2 units up: 10 px up.
        let [x, y] = at(DVec3::new(1.0, 2.0, 0.0));
        assert!((x - 105.0).abs() < 1e-9 && (y - 40.0).abs() < 1e-9, "{x} {y}");
        // Twice as deep, half as far from the centre.
        let [x, y] = at(DVec3::new(-4.0, -2.0, -10.0));
        assert!((x - 90.0).abs() < 1e-9 && (y - 55.0).abs() < 1e-9, "{x} {y}");
        // Rendering at half the size scales the projection.
        let [x, y] = c.project(DVec3::new(1.0, 2.0, 0.0), 100, 50).unwrap();
        assert!((x - 52.5).abs() < 1e-9 && (y - 20.0).abs() < 1e-9, "{x} {y}");
        // Behind the eye, on the eye plane, or not finite: no projection.
        assert_eq!(c.project(DVec3::new(0.0, 0.0, 11.0), 200, 100), None);
        assert_eq!(c.project(DVec3::new(1.0, 0.0, 10.0), 200, 100), None);
        assert_eq!(c.project(DVec3::new(f64::NAN, 0.0, 0.0), 200, 100), None);

        // A dot drawn at a projected point darkens exactly that spot.
        let o = RenderOptions {
            dot_radius: Some(1.5),
            ..o
        };
        let img = render_points(&[DVec3::new(1.0, 2.0, 0.0)], &c, &o);
        assert!(img.pixel(105, 40)[0] < 100);
        assert!(img.pixel(104, 39)[0] < 100);
        assert_eq!(
            dark_pixels(&img, 0, 0, 200, 100),
            dark_pixels(&img, 101, 36, 109, 44)
        );
    }

    #[test]
    fn framing_fits_the_whole_cloud_with_the_margin() {
        let cloud: Vec<DVec3> = (0..1000)
            .map(|i| {
                let t = i as f64 * 0.37;
                DVec3::new(3.0 * t.sin(), 1.5 * (1.3 * t).cos(), 2.0 * (0.7 * t).sin())
            })
            .collect();
        let o = RenderOptions {
            width: 300,
            height: 200,
            margin: 0.1,
            ..RenderOptions::default()
        };
        let eye = DVec3::new(4.0, 3.0, 9.0);
        let c = Camera::look_at(eye, DVec3::ZERO, &cloud, &o);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &p in &cloud {
            let [x, y] = c.project(p, 300, 200).unwrap();
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        let eps = 1e-6;
        assert!(x0 >= 30.0 - eps && x1 <= 270.0 + eps && y0 >= 20.0 - eps && y1 <= 180.0 + eps);
        // ...and tightly: one side touches the margin.
        let touch = (x0 - 30.0)
            .abs()
            .min((270.0 - x1).abs())
            .min((y0 - 20.0).abs())
            .min((180.0 - y1).abs());
        assert!(touch < 1e-6, "{x0} {x1} {y0} {y1}");
        // Points behind the eye are ignored by the framing.
        let mut with_behind = cloud.clone();
        with_behind.push(eye + (eye - DVec3::ZERO));
        assert_eq!(Camera::look_at(eye, DVec3::ZERO, &with_behind, &o), c);
    }

    #[test]
    fn bbox_center_and_frame_cloud() {
        assert_eq!(bbox_center(&[]), None);
        assert_eq!(bbox_center(&[DVec3::splat(f64::NAN)]), None);
        let pts = [
            DVec3::new(0.0, -2.0, 1.0),
            DVec3::new(4.0, 2.0, 3.0),
            DVec3::splat(f64::INFINITY),
        ];
        assert_eq!(bbox_center(&pts), Some(DVec3::new(2.0, 0.0, 2.0)));
        let o = opts(50, 50);
        let eye = DVec3::new(2.0, 0.0, 20.0);
        assert_eq!(
            Camera::frame_cloud(eye, &pts, &o),
            Camera::look_at(eye, DVec3::new(2.0, 0.0, 2.0), &pts, &o)
        );
    }
}
