//! Drawing points as antialiased round dots: the options, the automatic dot size, inks.

use pitsil_core::DVec3;

use super::raster::Canvas;
use super::{Camera, Image};

/// The ink of the dots unless a [`Layer`] says otherwise: a near-black grey.
///
/// ```
/// use pitsil::render::{Layer, DEFAULT_INK};
/// assert_eq!(Layer::new(&[]).ink, DEFAULT_INK);
/// ```
pub const DEFAULT_INK: [u8; 3] = [20, 20, 20];

/// Opacity of one dot at full coverage; overlapping dots multiply, so piles of dots go
/// darker than single ones.
///
/// ```
/// assert!(pitsil::render::DOT_OPACITY < 1.0); // overlapping dots go darker
/// ```
pub const DOT_OPACITY: f32 = 0.85;

/// Smallest automatic dot radius, in pixels.
///
/// ```
/// use pitsil::render::{auto_dot_radius, MIN_AUTO_RADIUS};
/// assert_eq!(auto_dot_radius(1024, 1024, 10_000_000), MIN_AUTO_RADIUS);
/// ```
pub const MIN_AUTO_RADIUS: f64 = 0.6;

/// Largest automatic dot radius, in pixels.
///
/// ```
/// use pitsil::render::{auto_dot_radius, MAX_AUTO_RADIUS};
/// assert_eq!(auto_dot_radius(1024, 1024, 3), MAX_AUTO_RADIUS);
/// ```
pub const MAX_AUTO_RADIUS: f64 = 3.0;

/// Factor `k` of the automatic dot radius `k * sqrt(area / n)`.
///
/// ```
/// use pitsil::render::{auto_dot_radius, AUTO_RADIUS_FACTOR};
/// // 10,000 dots on 1000 x 1000: spacing 10 px, radius 3 px at the factor 0.3.
/// assert_eq!(auto_dot_radius(1000, 1000, 10_000), (AUTO_RADIUS_FACTOR * 10.0).min(3.0));
/// ```
pub const AUTO_RADIUS_FACTOR: f64 = 0.3;

/// How an image is rendered.
///
/// ```
/// use pitsil::render::RenderOptions;
/// use pitsil_core::DVec3;
/// let o = RenderOptions { width: 800, height: 600, dot_radius: Some(1.5), up: DVec3::Z, ..RenderOptions::default() };
/// assert_eq!((o.width, o.height, o.margin), (800, 600, RenderOptions::default().margin));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Width of the image (of each panel, for [`render_panels`](super::render_panels)) in pixels; at least 1 is used.
    pub width: u32,
    /// Height of the image (of each panel, without its caption band) in pixels; at least 1
    /// is used.
    pub height: u32,
    /// Vertical field of view in degrees, used by [`Camera::look_at`] only when the framing
    /// points do not determine one (no points in front of the eye, or all on the view axis).
    /// Clamped to `[1, 170]`; not finite means 40.
    pub fov_deg: f64,
    /// Radius of the dots in pixels; `None` (or a value that is not finite and positive)
    /// picks it from the image size and the number of points drawn ([`auto_dot_radius`]).
    pub dot_radius: Option<f64>,
    /// Fraction of the image width (height) left blank on the left and right (top and
    /// bottom) by the framing of [`Camera::look_at`]. Clamped to `[0, 0.45]`.
    pub margin: f64,
    /// The world direction [`Camera::look_at`] puts at the top of the image (projected onto
    /// the image plane); not finite or zero means +Y.
    pub up: DVec3,
}

impl Default for RenderOptions {
    /// 1024x1024, automatic dot size, 40° fallback field of view, 5% margins, +Y up.
    fn default() -> Self {
        RenderOptions {
            width: 1024,
            height: 1024,
            fov_deg: 40.0,
            dot_radius: None,
            margin: 0.05,
            up: DVec3::Y,
        }
    }
}

impl RenderOptions {
    pub(super) fn size(&self) -> (u32, u32) {
        (self.width.max(1), self.height.max(1))
    }
}

/// One set of points drawn in one ink.
///
/// ```
/// use pitsil::render::{render_layers, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let (pits, rim) = ([DVec3::new(-0.5, 0.0, 0.0)], [DVec3::new(0.5, 0.0, 0.0)]);
/// let layers = [Layer::new(&pits), Layer { points: &rim, ink: [170, 40, 30] }];
/// let opts = RenderOptions { width: 40, height: 20, dot_radius: Some(2.0), ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &[pits[0], rim[0]], &opts);
/// let img = render_layers(&layers, &cam, &opts);
/// let [x, y] = cam.project(rim[0], 40, 20).unwrap();
/// let [r, g, _] = img.pixel(x as u32, y as u32);
/// assert!(r > g, "the rim dot is red");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Layer<'a> {
    /// The points.
    pub points: &'a [DVec3],
    /// The colour of their dots ([`DEFAULT_INK`] for the usual near-black).
    pub ink: [u8; 3],
}

impl<'a> Layer<'a> {
    /// `points` in the default ink.
    ///
    /// ```
    /// use pitsil::render::{Layer, DEFAULT_INK};
    /// let pts = [pitsil_core::DVec3::ZERO];
    /// let l = Layer::new(&pts);
    /// assert_eq!((l.points.len(), l.ink), (1, DEFAULT_INK));
    /// ```
    pub fn new(points: &'a [DVec3]) -> Layer<'a> {
        Layer {
            points,
            ink: DEFAULT_INK,
        }
    }
}

/// The automatic dot radius in pixels for `n` points drawn on a `width x height` image:
/// `clamp(0.3 * sqrt(width * height / n), 0.6, 3.0)` (3.0 for `n = 0`).
///
/// ```
/// use pitsil::render::auto_dot_radius;
/// assert_eq!(auto_dot_radius(100, 100, 0), 3.0);
/// assert!((auto_dot_radius(1000, 1000, 40_000) - 1.5).abs() < 1e-12);
/// ```
pub fn auto_dot_radius(width: u32, height: u32, n: usize) -> f64 {
    if n == 0 {
        return MAX_AUTO_RADIUS;
    }
    let area = f64::from(width) * f64::from(height);
    (AUTO_RADIUS_FACTOR * (area / n as f64).sqrt()).clamp(MIN_AUTO_RADIUS, MAX_AUTO_RADIUS)
}

/// Draws `points` as the viewer at the camera's eye sees them: near-black antialiased round
/// dots on white, darkening where they overlap. Points behind the eye (or not finite) are
/// skipped; no depth order is needed since all dots are alike. The dot size is
/// `opts.dot_radius` or [`auto_dot_radius`] of the number of points drawn.
///
/// ```
/// use pitsil::render::{render_points, Camera, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::ZERO];
/// let opts = RenderOptions { width: 21, height: 21, dot_radius: Some(3.0), ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &pts, &opts);
/// let img = render_points(&pts, &cam, &opts);
/// assert!(img.pixel(10, 10)[0] < 100); // a dark dot at the centre
/// assert_eq!(img.pixel(0, 0), [255, 255, 255]); // white elsewhere
/// ```
pub fn render_points(points: &[DVec3], camera: &Camera, opts: &RenderOptions) -> Image {
    render_layers(&[Layer::new(points)], camera, opts)
}

/// Like [`render_points`], for several sets of points each in its own ink, drawn in order
/// (later layers over earlier ones; inks multiply where dots overlap). The automatic dot
/// size counts the points of all layers.
///
/// ```
/// use pitsil::render::{render_layers, render_points, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::ZERO, DVec3::X];
/// let opts = RenderOptions { width: 32, height: 32, ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.5, 0.0, 5.0), DVec3::new(0.5, 0.0, 0.0), &pts, &opts);
/// // One layer in the default ink draws what render_points draws.
/// assert_eq!(render_layers(&[Layer::new(&pts)], &cam, &opts), render_points(&pts, &cam, &opts));
/// ```
pub fn render_layers(layers: &[Layer<'_>], camera: &Camera, opts: &RenderOptions) -> Image {
    let (width, height) = opts.size();
    let canvas = draw_layers(layers, camera, opts, width, height);
    Image {
        width,
        height,
        rgb: canvas.to_rgb8(),
    }
}

/// The dots of a drawing: each layer's points in image coordinates (in front of the eye and
/// near enough to the image to touch it), and the dot radius. The one projection the PNG and
/// the SVG share.
pub(super) struct Dots {
    /// Per layer, the projected points, in the layer's order.
    pub layers: Vec<Vec<[f32; 2]>>,
    /// Radius in pixels.
    pub radius: f32,
}

impl Dots {
    /// Projects `layers` for an image of `width x height`.
    pub(super) fn project(
        layers: &[Layer<'_>],
        camera: &Camera,
        opts: &RenderOptions,
        width: u32,
        height: u32,
    ) -> Dots {
        let (f, cx, cy) = camera.intrinsics(width, height);
        // Generous bound on the dot radius for the projection-time visibility test.
        let slack = opts
            .dot_radius
            .filter(|r| r.is_finite())
            .unwrap_or(MAX_AUTO_RADIUS)
            .max(MAX_AUTO_RADIUS)
            + 1.0;
        let (w, h) = (f64::from(width), f64::from(height));
        let (eye, forward, right, up) = (camera.eye(), camera.forward(), camera.right(), camera.up());
        let projected: Vec<Vec<[f32; 2]>> = layers
            .iter()
            .map(|layer| {
                layer
                    .points
                    .iter()
                    .filter_map(|&p| {
                        let d = p - eye;
                        let z = d.dot(forward);
                        if z.is_nan() || z <= 0.0 {
                            return None;
                        }
                        let x = cx + f * d.dot(right) / z;
                        let y = cy - f * d.dot(up) / z;
                        // Also rejects NaN.
                        let inside = x > -slack && x < w + slack && y > -slack && y < h + slack;
                        inside.then_some([x as f32, y as f32])
                    })
                    .collect()
            })
            .collect();
        let n: usize = projected.iter().map(Vec::len).sum();
        let radius = match opts.dot_radius {
            Some(r) if r.is_finite() && r > 0.0 => r,
            _ => auto_dot_radius(width, height, n),
        } as f32;
        Dots {
            layers: projected,
            radius,
        }
    }

    /// Number of dots.
    pub(super) fn count(&self) -> usize {
        self.layers.iter().map(Vec::len).sum()
    }
}

/// The absorption of one dot of `ink` at full coverage, per channel.
fn absorption(ink: [u8; 3]) -> [f32; 3] {
    ink.map(|c| DOT_OPACITY * (1.0 - f32::from(c) / 255.0))
}

pub(super) fn draw_layers(
    layers: &[Layer<'_>],
    camera: &Camera,
    opts: &RenderOptions,
    width: u32,
    height: u32,
) -> Canvas {
    let dots = Dots::project(layers, camera, opts, width, height);
    let mut canvas = Canvas::new(width, height);
    for (layer, pts) in layers.iter().zip(&dots.layers) {
        let absorb = absorption(layer.ink);
        for &[x, y] in pts {
            canvas.splat(x, y, dots.radius, absorb);
        }
    }
    canvas
}

/// How many of `points` are finite and not strictly in front of the camera's eye: the ones
/// a drawing leaves out because they are behind the viewer.
///
/// ```
/// use pitsil::render::{points_behind, Camera, RenderOptions};
/// use pitsil_core::DVec3;
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &[], &RenderOptions::default());
/// let pts = [DVec3::ZERO, DVec3::new(0.0, 0.0, 9.0)];
/// assert_eq!(points_behind(&pts, &cam), 1);
/// ```
pub fn points_behind(points: &[DVec3], camera: &Camera) -> usize {
    points
        .iter()
        .filter(|&&p| p.is_finite() && (p - camera.eye()).dot(camera.forward()) <= 0.0)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::testing::opts;

    #[test]
    fn default_options() {
        let o = RenderOptions::default();
        assert_eq!((o.width, o.height, o.dot_radius), (1024, 1024, None));
    }

    #[test]
    fn points_behind_the_camera_are_skipped() {
        let o = RenderOptions {
            dot_radius: Some(2.0),
            ..opts(64, 64)
        };
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &[], &o);
        // Mirror images through the eye would land on the image if not skipped.
        let behind: Vec<DVec3> = (0..50)
            .map(|i| DVec3::new(0.1 * (i % 7) as f64, 0.05 * i as f64, 9.0))
            .collect();
        let img = render_points(&behind, &c, &o);
        assert!(img.rgb.iter().all(|&v| v == 255));
        let mut all = behind.clone();
        all.push(DVec3::ZERO);
        all.push(DVec3::new(0.0, 0.0, 5.0)); // at the eye itself
        all.push(DVec3::splat(f64::INFINITY));
        let img = render_points(&all, &c, &o);
        assert_eq!(img, render_points(&[DVec3::ZERO], &c, &o));
        assert!(img.pixel(32, 32)[0] < 100);
    }

    #[test]
    fn auto_dot_radius_rule() {
        assert_eq!(auto_dot_radius(1024, 1024, 0), 3.0);
        assert_eq!(auto_dot_radius(1024, 1024, 100), 3.0);
        assert_eq!(auto_dot_radius(1024, 1024, 1_000_000), 0.6);
        let r = auto_dot_radius(1024, 1024, 35_947);
        assert!((r - 0.3 * (1024.0f64 * 1024.0 / 35_947.0).sqrt()).abs() < 1e-12);
        assert!(r > 1.5 && r < 1.7, "{r}");
    }

    #[test]
    fn dense_dots_go_dark_sparse_ones_stay_light() {
        let o = RenderOptions {
            dot_radius: Some(1.0),
            ..opts(100, 100)
        };
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &[], &o);
        let p = DVec3::new(-0.5, 0.0, 0.0);
        let one = render_points(&[p], &c, &o);
        let many = render_points(&[p; 6], &c, &o);
        let [x, y] = c.project(p, 100, 100).unwrap();
        let (x, y) = (x as u32, y as u32);
        assert!(one.pixel(x, y)[0] > 40, "a single dot is dark grey, not black");
        assert!(many.pixel(x, y)[0] < 3, "piled dots go black");
    }

    #[test]
    fn layers_use_their_ink() {
        let o = RenderOptions {
            dot_radius: Some(3.0),
            ..opts(40, 40)
        };
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &[], &o);
        let pts = [DVec3::ZERO];
        let img = render_layers(
            &[Layer {
                points: &pts,
                ink: [200, 0, 0],
            }],
            &c,
            &o,
        );
        let [r, g, b] = img.pixel(20, 20);
        assert!(r > 180 && g < 60 && b < 60, "{r} {g} {b}");
    }
}
