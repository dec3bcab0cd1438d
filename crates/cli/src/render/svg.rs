//! Vector drawings: the same dots as the PNG (same camera, projection, dot radius and inks), one
//! `<circle>` per drawn point, for print.

use std::fmt::Write;

use super::panels::{CAPTION_INK, SEPARATOR};
use super::vector::VectorPage;
use super::{Camera, Layer, RenderOptions, DOT_OPACITY};

/// `#rrggbb`.
fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Text with `&`, `<`, `>` and `"` escaped for XML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SVG text of `page`: per panel, one group per layer in its ink at opacity
/// [`DOT_OPACITY`] with one `<circle>` per dot, then the caption, then the separator.
fn to_svg(page: &VectorPage<'_>) -> String {
    let (width, height) = (page.width, page.height);
    let mut out = String::with_capacity(64 * page.dot_count() + 512);
    let _ = write!(
        out,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\">\n\
         <rect width=\"{width}\" height=\"{height}\" fill=\"#ffffff\"/>\n"
    );
    for panel in &page.panels {
        let (dx, r) = (panel.x0 as f32, panel.dots.radius);
        for (ink, pts) in panel.layers() {
            let _ = writeln!(out, "<g fill=\"{}\" fill-opacity=\"{DOT_OPACITY}\">", hex(ink));
            for &[x, y] in pts {
                let _ = writeln!(out, "<circle cx=\"{:.2}\" cy=\"{y:.2}\" r=\"{r:.2}\"/>", x + dx);
            }
            out.push_str("</g>\n");
        }
        if let Some(c) = &panel.caption {
            let _ = writeln!(
                out,
                "<text x=\"{}\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"{:.1}\" \
                 text-anchor=\"middle\" dominant-baseline=\"middle\" fill=\"{}\">{}</text>",
                c.x,
                c.y,
                c.font_px,
                hex(CAPTION_INK),
                escape(c.text)
            );
        }
        if panel.separator {
            let _ = writeln!(
                out,
                "<rect x=\"{}\" y=\"0\" width=\"1\" height=\"{height}\" fill=\"{}\"/>",
                panel.x0,
                hex(SEPARATOR)
            );
        }
    }
    out.push_str("</svg>\n");
    out
}

/// An SVG drawing of `layers` as [`render_layers`](super::render_layers) draws them: an
/// `opts.width x opts.height` white page with one `<circle>` per drawn point (in front of the
/// eye and on the picture), grouped per layer in its ink at opacity [`DOT_OPACITY`].
///
/// ```
/// use pitsil::render::{render_svg, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 9.0)];
/// let opts = RenderOptions { width: 64, height: 48, ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &pts[..2], &opts);
/// let svg = render_svg(&[Layer::new(&pts)], &cam, &opts);
/// assert!(svg.starts_with("<?xml"));
/// assert_eq!(svg.matches("<circle").count(), 2); // the third point is behind the eye
/// ```
pub fn render_svg(layers: &[Layer<'_>], camera: &Camera, opts: &RenderOptions) -> String {
    to_svg(&VectorPage::single(layers, camera, opts))
}

/// Side-by-side panels as SVG, laid out like
/// [`render_layered_panels`](super::render_layered_panels): each panel's dots, its caption as
/// `<text>` centred in the band below, thin grey lines between panels.
///
/// ```
/// use pitsil::render::{render_svg_panels, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0)];
/// let opts = RenderOptions { width: 64, height: 48, ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &pts, &opts);
/// let layers = [Layer::new(&pts)];
/// let svg = render_svg_panels(&[("a & b".to_string(), &layers[..]), ("c".to_string(), &layers[..1])], &cam, &opts);
/// assert_eq!(svg.matches("<circle").count(), 4);
/// assert!(svg.contains(">a &amp; b</text>"));
/// ```
pub fn render_svg_panels(panels: &[(String, &[Layer<'_>])], camera: &Camera, opts: &RenderOptions) -> String {
    to_svg(&VectorPage::panels(panels, camera, opts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::testing::{opts, TwoInkDrawing};
    use pitsil_core::DVec3;

    #[test]
    fn circles_sit_where_the_png_draws_dots() {
        let o = RenderOptions {
            dot_radius: Some(1.5),
            fov_deg: 90.0,
            ..opts(200, 100)
        };
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &[], &o);
        let p = [DVec3::new(1.0, 2.0, 0.0)];
        let svg = render_svg(
            &[Layer {
                points: &p,
                ink: [200, 0, 16],
            }],
            &c,
            &o,
        );
        assert!(
            svg.contains("<circle cx=\"105.00\" cy=\"40.00\" r=\"1.50\"/>"),
            "{svg}"
        );
        assert!(svg.contains("fill=\"#c80010\""), "{svg}");
        assert!(svg.contains("width=\"200\" height=\"100\""));
    }

    #[test]
    fn tiny_drawing_matches_its_golden_text() {
        let d = TwoInkDrawing::new();
        let svg = render_svg(&d.layers(), &d.camera, &d.opts);
        let golden = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20\" height=\"10\" viewBox=\"0 0 20 10\">\n\
<rect width=\"20\" height=\"10\" fill=\"#ffffff\"/>\n\
<g fill=\"#141414\" fill-opacity=\"0.85\">\n\
<circle cx=\"10.00\" cy=\"5.00\" r=\"2.00\"/>\n\
</g>\n\
<g fill=\"#b41e1e\" fill-opacity=\"0.85\">\n\
<circle cx=\"9.00\" cy=\"4.50\" r=\"2.00\"/>\n\
</g>\n\
</svg>\n";
        assert_eq!(svg, golden);
    }
}
