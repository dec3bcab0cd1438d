//! Pen-and-ink style rendering of point clouds: dark antialiased round dots on white, as a
//! viewer at the eye sees them, single images or captioned side-by-side panels (like
//! Figure 1 of Katz & Tal 2013), and PNG output.
//!
//! Everything here is a pure function of its inputs except [`write_png`].
//!
//! ```
//! use pitsil::render::{render_points, Camera, RenderOptions};
//! use pitsil_core::DVec3;
//!
//! let pts = vec![DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0)];
//! let opts = RenderOptions { width: 64, height: 48, ..RenderOptions::default() };
//! let eye = DVec3::new(0.0, 0.0, 5.0);
//! let camera = Camera::look_at(eye, DVec3::ZERO, &pts, &opts);
//! let img = render_points(&pts, &camera, &opts);
//! assert_eq!((img.width, img.height, img.rgb.len()), (64, 48, 64 * 48 * 3));
//! ```
//!
//! # Dot size
//!
//! Unless [`RenderOptions::dot_radius`] fixes it, the dot radius in pixels is
//! [`auto_dot_radius`]: `clamp(0.3 * sqrt(width * height / n), 0.6, 3.0)`, where `n` is the
//! number of points actually drawn (in front of the camera and inside the image). The mean
//! spacing of `n` dots spread over the whole image is `sqrt(width * height / n)`; a cloud
//! framed with a margin covers roughly a third to a half of the image, so its dots are spaced
//! about 0.6 of that and a radius of 0.3 of it leaves white between the dots of flat, evenly
//! sampled parts while dots crowd and merge where many points project close together
//! (concavities, grazing silhouettes). Fewer points get bigger dots, up to 3 px; a million
//! points on 1024x1024 get the minimum, 0.6 px.

mod font;
mod raster;

use std::io::{self, Write};
use std::path::Path;

use pitsil_core::DVec3;

use raster::Canvas;

/// The ink of the dots unless a [`Layer`] says otherwise: a near-black grey.
pub const DEFAULT_INK: [u8; 3] = [20, 20, 20];

/// Opacity of one dot at full coverage; overlapping dots multiply, so piles of dots go
/// darker than single ones.
pub const DOT_OPACITY: f32 = 0.85;

/// Colour of the caption text.
const CAPTION_INK: [u8; 3] = [30, 30, 30];

/// Colour of the one-pixel line between two panels.
const SEPARATOR: [u8; 3] = [205, 205, 205];

/// Smallest automatic dot radius, in pixels.
pub const MIN_AUTO_RADIUS: f64 = 0.6;

/// Largest automatic dot radius, in pixels.
pub const MAX_AUTO_RADIUS: f64 = 3.0;

/// Factor `k` of the automatic dot radius `k * sqrt(area / n)`.
pub const AUTO_RADIUS_FACTOR: f64 = 0.3;

/// Vertical field of view used when [`RenderOptions::fov_deg`] is not a usable angle.
const FALLBACK_FOV_DEG: f64 = 40.0;

/// The widest field of view framing may produce (degrees, vertical or horizontal).
const MAX_FRAMING_FOV_DEG: f64 = 170.0;

/// How an image is rendered.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Width of the image (of each panel, for [`render_panels`]) in pixels; at least 1 is used.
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
}

impl Default for RenderOptions {
    /// 1024x1024, automatic dot size, 40° fallback field of view, 5% margins.
    fn default() -> Self {
        RenderOptions {
            width: 1024,
            height: 1024,
            fov_deg: 40.0,
            dot_radius: None,
            margin: 0.05,
        }
    }
}

impl RenderOptions {
    fn size(&self) -> (u32, u32) {
        (self.width.max(1), self.height.max(1))
    }
}

/// An 8-bit RGB image, row-major, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 3` bytes: red, green, blue of each pixel.
    pub rgb: Vec<u8>,
}

impl Image {
    /// A white image.
    pub fn new_white(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            rgb: vec![255; width as usize * height as usize * 3],
        }
    }

    /// The colour of pixel (`x`, `y`), `x` from the left and `y` from the top.
    ///
    /// # Panics
    /// If the pixel is outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the image"
        );
        let o = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[o], self.rgb[o + 1], self.rgb[o + 2]]
    }
}

/// A perspective pinhole camera at `eye` looking at `target`.
///
/// The image plane's "up" is world +Y projected onto it, or world +Z when the view direction
/// is within about 8° of ±Y. The principal point is the image centre, so `target` projects
/// there. The focal length is chosen by [`Camera::look_at`] for an image of a given size;
/// rendered at another size, the image is scaled to fit (`min` of the two ratios) and stays
/// centred.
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
    pub fn look_at(eye: DVec3, target: DVec3, frame_points: &[DVec3], opts: &RenderOptions) -> Camera {
        let (width, height) = opts.size();
        let mut forward = (target - eye).normalize_or_zero();
        if !forward.is_finite() || forward == DVec3::ZERO {
            forward = DVec3::NEG_Z;
        }
        let world_up = if forward.y.abs() > 0.99 {
            DVec3::Z
        } else {
            DVec3::Y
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
    pub fn frame_cloud(eye: DVec3, cloud: &[DVec3], opts: &RenderOptions) -> Camera {
        Camera::look_at(eye, bbox_center(cloud).unwrap_or(DVec3::ZERO), cloud, opts)
    }

    /// The eye (centre of projection).
    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    /// The point the camera looks at; it projects to the image centre.
    pub fn target(&self) -> DVec3 {
        self.target
    }

    /// Unit view direction.
    pub fn forward(&self) -> DVec3 {
        self.forward
    }

    /// Unit vector of the image's "right" in world space.
    pub fn right(&self) -> DVec3 {
        self.right
    }

    /// Unit vector of the image's "up" in world space.
    pub fn up(&self) -> DVec3 {
        self.up
    }

    /// Focal length in pixels, for an image of the size given to [`Camera::look_at`].
    pub fn focal_px(&self) -> f64 {
        self.focal_px
    }

    /// Vertical field of view in degrees, for the size given to [`Camera::look_at`].
    pub fn vertical_fov_deg(&self) -> f64 {
        2.0 * (0.5 * f64::from(self.height) / self.focal_px).atan().to_degrees()
    }

    /// Where `p` lands in an image of `width x height`: continuous pixel coordinates
    /// `[x, y]` from the top-left corner (pixel `(i, j)` covers `[i, i+1) x [j, j+1)`).
    /// `None` if `p` is not strictly in front of the eye or not finite. The result may lie
    /// outside the image.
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
    fn intrinsics(&self, width: u32, height: u32) -> (f64, f64, f64) {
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
pub fn bbox_center(points: &[DVec3]) -> Option<DVec3> {
    let mut finite = points.iter().copied().filter(|p| p.is_finite());
    let first = finite.next()?;
    let (lo, hi) = finite.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
    Some(0.5 * (lo + hi))
}

/// One set of points drawn in one ink.
#[derive(Clone, Copy, Debug)]
pub struct Layer<'a> {
    /// The points.
    pub points: &'a [DVec3],
    /// The colour of their dots ([`DEFAULT_INK`] for the usual near-black).
    pub ink: [u8; 3],
}

impl<'a> Layer<'a> {
    /// `points` in the default ink.
    pub fn new(points: &'a [DVec3]) -> Layer<'a> {
        Layer {
            points,
            ink: DEFAULT_INK,
        }
    }
}

/// The automatic dot radius in pixels for `n` points drawn on a `width x height` image:
/// `clamp(0.3 * sqrt(width * height / n), 0.6, 3.0)` (3.0 for `n = 0`).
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
pub fn render_points(points: &[DVec3], camera: &Camera, opts: &RenderOptions) -> Image {
    render_layers(&[Layer::new(points)], camera, opts)
}

/// Like [`render_points`], for several sets of points each in its own ink, drawn in order
/// (later layers over earlier ones; inks multiply where dots overlap). The automatic dot
/// size counts the points of all layers.
pub fn render_layers(layers: &[Layer<'_>], camera: &Camera, opts: &RenderOptions) -> Image {
    let (width, height) = opts.size();
    let canvas = draw_layers(layers, camera, opts, width, height);
    Image {
        width,
        height,
        rgb: canvas.to_rgb8(),
    }
}

fn draw_layers(
    layers: &[Layer<'_>],
    camera: &Camera,
    opts: &RenderOptions,
    width: u32,
    height: u32,
) -> Canvas {
    let (f, cx, cy) = camera.intrinsics(width, height);
    // Generous bound on the dot radius for the projection-time visibility test.
    let slack = opts
        .dot_radius
        .filter(|r| r.is_finite())
        .unwrap_or(MAX_AUTO_RADIUS)
        .max(MAX_AUTO_RADIUS)
        + 1.0;
    let (w, h) = (f64::from(width), f64::from(height));
    let projected: Vec<Vec<[f32; 2]>> = layers
        .iter()
        .map(|layer| {
            layer
                .points
                .iter()
                .filter_map(|&p| {
                    let d = p - camera.eye;
                    let z = d.dot(camera.forward);
                    if z.is_nan() || z <= 0.0 {
                        return None;
                    }
                    let x = cx + f * d.dot(camera.right) / z;
                    let y = cy - f * d.dot(camera.up) / z;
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
    let mut canvas = Canvas::new(width, height);
    for (layer, pts) in layers.iter().zip(&projected) {
        let absorb = layer.ink.map(|c| DOT_OPACITY * (1.0 - f32::from(c) / 255.0));
        for &[x, y] in pts {
            canvas.splat(x, y, radius, absorb);
        }
    }
    canvas
}

/// Side-by-side panels, one per `(caption, points)`, left to right, all seen through the
/// same camera (frame it on the input cloud), each `opts.width x opts.height` with its
/// caption centred in a band below it (e.g. `"input: 35,947 points"`). Each panel picks its
/// own automatic dot size from its own point count. Thin grey lines separate the panels.
///
/// The result is `panels.len() * width` wide and `height + caption_band_height(..)` tall;
/// no panels at all gives one empty, uncaptioned panel.
pub fn render_panels(panels: &[(String, &[DVec3])], camera: &Camera, opts: &RenderOptions) -> Image {
    let layers: Vec<[Layer<'_>; 1]> = panels.iter().map(|(_, pts)| [Layer::new(pts)]).collect();
    let layered: Vec<(String, &[Layer<'_>])> = panels
        .iter()
        .zip(&layers)
        .map(|((caption, _), l)| (caption.clone(), &l[..]))
        .collect();
    render_layered_panels(&layered, camera, opts)
}

/// Like [`render_panels`], with each panel drawn from several [`Layer`]s (e.g. pits in
/// black and silhouettes tinted).
pub fn render_layered_panels(
    panels: &[(String, &[Layer<'_>])],
    camera: &Camera,
    opts: &RenderOptions,
) -> Image {
    let (width, height) = opts.size();
    if panels.is_empty() {
        return Image::new_white(width, height + caption_band_height(width, &[]));
    }
    let captions: Vec<&str> = panels.iter().map(|(c, _)| c.as_str()).collect();
    let scale = caption_scale(width, &captions);
    let band = band_height(scale);
    let total_w = width as usize * panels.len();
    let mut img = Image::new_white(total_w as u32, height + band);
    for (i, (caption, layers)) in panels.iter().enumerate() {
        let panel = draw_layers(layers, camera, opts, width, height).to_rgb8();
        let x0 = i * width as usize;
        let row_bytes = width as usize * 3;
        for y in 0..height as usize {
            let dst = (y * total_w + x0) * 3;
            img.rgb[dst..dst + row_bytes].copy_from_slice(&panel[y * row_bytes..(y + 1) * row_bytes]);
        }
        let tw = i64::from(font::text_width(caption, scale));
        let tx = x0 as i64 + (i64::from(width) - tw).max(0) / 2;
        let ty = i64::from(height) + i64::from(pad(scale));
        // Clip the caption to its own panel.
        let mut cell = Image::new_white(width, band);
        font::draw_text(
            &mut cell,
            tx - x0 as i64,
            ty - i64::from(height),
            caption,
            scale,
            CAPTION_INK,
        );
        for y in 0..band as usize {
            let dst = ((height as usize + y) * total_w + x0) * 3;
            img.rgb[dst..dst + row_bytes].copy_from_slice(&cell.rgb[y * row_bytes..(y + 1) * row_bytes]);
        }
        if i > 0 {
            font::fill_rect(&mut img, x0 as i64, 0, 1, i64::from(height + band), SEPARATOR);
        }
    }
    img
}

/// Height in pixels of the caption band [`render_panels`] puts below panels `width` pixels
/// wide with these captions (0 when there are no captions or all are empty).
pub fn caption_band_height(width: u32, captions: &[&str]) -> u32 {
    if captions.iter().all(|c| c.is_empty()) {
        0
    } else {
        band_height(caption_scale(width, captions))
    }
}

/// The caption text scale: about `width / 340` (1 to 4), reduced (to no less than 1) until
/// the longest caption fits its panel.
fn caption_scale(width: u32, captions: &[&str]) -> u32 {
    if captions.iter().all(|c| c.is_empty()) {
        return 0;
    }
    let mut s = ((f64::from(width) / 340.0).round() as u32).clamp(1, 4);
    let longest = captions.iter().map(|c| c.chars().count()).max().unwrap_or(0);
    let sample = "m".repeat(longest);
    while s > 1 && font::text_width(&sample, s) + 2 * pad(s) > width {
        s -= 1;
    }
    s
}

fn pad(scale: u32) -> u32 {
    4 * scale
}

fn band_height(scale: u32) -> u32 {
    font::GLYPH_HEIGHT * scale + 2 * pad(scale)
}

/// Encodes `img` as an 8-bit RGB PNG.
///
/// # Panics
/// If the image is empty or `rgb` does not hold `width * height * 3` bytes.
pub fn encode_png(img: &Image) -> Vec<u8> {
    try_encode_png(img).unwrap_or_else(|e| panic!("cannot encode the image as PNG: {e}"))
}

fn try_encode_png(img: &Image) -> io::Result<Vec<u8>> {
    let expected = img.width as usize * img.height as usize * 3;
    if img.width == 0 || img.height == 0 || img.rgb.len() != expected {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "a {}x{} image needs {expected} bytes, has {}",
                img.width,
                img.height,
                img.rgb.len()
            ),
        ));
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, img.width, img.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer.write_image_data(&img.rgb).map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)?;
    Ok(out)
}

/// Writes `img` as a PNG file at `path`, through a temporary file in the same folder that is
/// renamed into place, so that a failure leaves no partial file at `path`.
pub fn write_png(path: &Path, img: &Image) -> io::Result<()> {
    let bytes = try_encode_png(img)?;
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} names no file", path.display()),
        )
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(&bytes)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(width: u32, height: u32) -> RenderOptions {
        RenderOptions {
            width,
            height,
            ..RenderOptions::default()
        }
    }

    fn dark_pixels(img: &Image, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| img.pixel(x, y)[0] < 250)
            .count()
    }

    fn decode(bytes: &[u8]) -> Image {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        Image {
            width: info.width,
            height: info.height,
            rgb: buf,
        }
    }

    #[test]
    fn default_options() {
        let o = RenderOptions::default();
        assert_eq!((o.width, o.height, o.dot_radius), (1024, 1024, None));
    }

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

    #[test]
    fn panel_layout_and_captions() {
        let o = RenderOptions {
            dot_radius: Some(2.0),
            ..opts(120, 90)
        };
        let pts: Vec<DVec3> = (0..30)
            .map(|i| DVec3::new(i as f64 * 0.1 - 1.5, (i as f64).sin(), 0.0))
            .collect();
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 6.0), DVec3::ZERO, &pts, &o);
        let panels = vec![
            ("input: 30 points".to_string(), &pts[..]),
            ("every 3rd".to_string(), &pts[..10]),
        ];
        let img = render_panels(&panels, &c, &o);
        let band = caption_band_height(120, &["input: 30 points", "every 3rd"]);
        assert!(band > 0);
        assert_eq!((img.width, img.height), (2 * 120, 90 + band));
        assert_eq!(img.rgb.len(), (img.width * img.height * 3) as usize);
        // Each panel shows its points, each caption band has ink.
        for i in 0..2 {
            assert!(dark_pixels(&img, i * 120 + 1, 0, (i + 1) * 120, 90) > 10);
            assert!(
                dark_pixels(&img, i * 120 + 1, 90, (i + 1) * 120, 90 + band) > 20,
                "caption {i}"
            );
        }
        // Panel 0 equals the single-image rendering.
        let single = render_points(&pts, &c, &o);
        for y in 0..90 {
            for x in 0..120 {
                assert_eq!(img.pixel(x, y), single.pixel(x, y));
            }
        }
        // Empty captions: no band.
        let bare = vec![(String::new(), &pts[..])];
        assert_eq!(render_panels(&bare, &c, &o).height, 90);
        // No panels: one blank panel.
        let none = render_panels(&[], &c, &o);
        assert_eq!((none.width, none.height), (120, 90));
        assert!(none.rgb.iter().all(|&v| v == 255));
    }

    #[test]
    fn caption_scale_shrinks_to_fit() {
        assert_eq!(caption_scale(1024, &["input: 35,947 points"]), 3);
        let long = "a".repeat(60);
        assert_eq!(caption_scale(1024, &[&long]), 2);
        assert_eq!(caption_scale(256, &["input: 35,947 points"]), 1);
        assert_eq!(caption_scale(100, &[&long]), 1);
    }

    #[test]
    fn png_round_trips() {
        let mut img = Image::new_white(7, 5);
        for (i, v) in img.rgb.iter_mut().enumerate() {
            *v = (i * 37 % 256) as u8;
        }
        let bytes = encode_png(&img);
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(decode(&bytes), img);

        let dir = std::env::temp_dir().join(format!("pitsil-render-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.png");
        write_png(&path, &img).unwrap();
        assert_eq!(decode(&std::fs::read(&path).unwrap()), img);
        // Only the final file is left in the folder.
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.png")]);
        // A broken image fails without touching the existing file.
        let broken = Image {
            width: 3,
            height: 3,
            rgb: vec![0; 5],
        };
        assert!(write_png(&path, &broken).is_err());
        assert_eq!(decode(&std::fs::read(&path).unwrap()), img);
        assert!(write_png(&dir.join("missing-folder").join("x.png"), &img).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
