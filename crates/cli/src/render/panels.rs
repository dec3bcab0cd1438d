//! Side-by-side captioned panels (paper Fig. 1).

use pitsil_core::DVec3;

use super::dots::draw_layers;
use super::font;
use super::{Camera, Image, Layer, RenderOptions};

/// Colour of the caption text.
pub(super) const CAPTION_INK: [u8; 3] = [30, 30, 30];

/// Colour of the one-pixel line between two panels.
pub(super) const SEPARATOR: [u8; 3] = [205, 205, 205];

/// Side-by-side panels, one per `(caption, points)`, left to right, all seen through the
/// same camera (frame it on the input cloud), each `opts.width x opts.height` with its
/// caption centred in a band below it (e.g. `"input: 35,947 points"`). Each panel picks its
/// own automatic dot size from its own point count. Thin grey lines separate the panels.
///
/// The result is `panels.len() * width` wide and `height + caption_band_height(..)` tall;
/// no panels at all gives one empty, uncaptioned panel.
///
/// ```
/// use pitsil::render::{caption_band_height, render_panels, Camera, RenderOptions};
/// use pitsil_core::DVec3;
/// let all = [DVec3::ZERO, DVec3::X, DVec3::Y];
/// let some = &all[..1];
/// let opts = RenderOptions { width: 120, height: 80, ..RenderOptions::default() };
/// let cam = Camera::frame_cloud(DVec3::new(0.5, 0.5, 5.0), &all, &opts);
/// let img = render_panels(&[("input".into(), &all[..]), ("result".into(), some)], &cam, &opts);
/// assert_eq!(img.width, 240);
/// assert_eq!(img.height, 80 + caption_band_height(120, &["input", "result"]));
/// ```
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
///
/// ```
/// use pitsil::render::{render_layered_panels, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let (pits, rim) = ([DVec3::ZERO], [DVec3::X]);
/// let layers = [Layer::new(&pits), Layer { points: &rim, ink: [170, 40, 30] }];
/// let opts = RenderOptions { width: 60, height: 40, ..RenderOptions::default() };
/// let cam = Camera::frame_cloud(DVec3::new(0.5, 0.0, 5.0), &[pits[0], rim[0]], &opts);
/// let img = render_layered_panels(&[("result".to_string(), &layers[..])], &cam, &opts);
/// assert_eq!(img.width, 60);
/// ```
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
///
/// ```
/// use pitsil::render::caption_band_height;
/// assert_eq!(caption_band_height(200, &[]), 0);
/// assert!(caption_band_height(200, &["input: 35,947 points"]) > 0);
/// ```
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::render_points;
    use crate::render::testing::{dark_pixels, opts};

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
}
