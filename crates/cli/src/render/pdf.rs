//! Vector drawings as PDF: the SVG's page ([`VectorPage`]) in one compressed content stream,
//! written with `pdf-writer`.
//!
//! One pixel of the drawing is one PDF point (1/72 inch), so a 1024 px drawing is a
//! 1024 x 1024 pt page (about 36 cm); it scales without loss when placed in a document. Each dot
//! is a filled circle: a zero-length line with round caps (`x y m x y l S`, line width the dot's
//! diameter, which the PDF specification paints as a disc), stroked on its own at opacity
//! [`DOT_OPACITY`] so that overlapping dots darken like the PNG's and the SVG's. Captions are
//! set in Helvetica (one of the standard fonts every PDF reader has, so no font is embedded).

use std::io::Write;

use flate2::write::ZlibEncoder;
use flate2::Compression;
use pdf_writer::types::LineCapStyle;
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, Str};

use super::panels::{CAPTION_INK, SEPARATOR};
use super::vector::VectorPage;
use super::{Camera, Layer, RenderOptions, DOT_OPACITY};

const CATALOG: Ref = Ref::new(1);
const PAGES: Ref = Ref::new(2);
const PAGE: Ref = Ref::new(3);
const CONTENT: Ref = Ref::new(4);
const DOT_STATE: Ref = Ref::new(5);
const FONT: Ref = Ref::new(6);
const DOT_STATE_NAME: Name<'static> = Name(b"Dots");
const FONT_NAME: Name<'static> = Name(b"F1");

/// Advance widths of Helvetica for the characters 32 (space) to 126 (`~`) in WinAnsiEncoding,
/// in 1/1000 of the font size (Adobe's font metrics).
const HELVETICA_WIDTHS: [u16; 95] = [
    278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278, // space to /
    556, 556, 556, 556, 556, 556, 556, 556, 556, 556, 278, 278, 584, 584, 584, 556, // 0 to ?
    1015, 667, 667, 722, 722, 667, 611, 778, 722, 278, 500, 667, 556, 833, 722, 778, // @ to O
    667, 778, 722, 667, 611, 722, 667, 944, 667, 667, 611, 278, 278, 278, 469, 556, // P to _
    333, 556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500, 222, 833, 556, 556, // ` to o
    556, 556, 333, 500, 278, 556, 500, 722, 500, 500, 500, 334, 260, 334, 584, // p to ~
];

/// Height of Helvetica's capitals and digits, as a fraction of the font size.
const HELVETICA_CAP_HEIGHT: f64 = 0.718;

/// `text` as WinAnsi bytes for the caption font: printable ASCII as is, anything else `?`.
fn caption_bytes(text: &str) -> Vec<u8> {
    text.chars()
        .map(|c| match c {
            ' '..='~' => c as u8,
            _ => b'?',
        })
        .collect()
}

/// Width of `bytes` (from [`caption_bytes`]) set in Helvetica at `size`.
fn helvetica_width(bytes: &[u8], size: f64) -> f64 {
    let units: u32 = bytes
        .iter()
        .map(|&b| u32::from(HELVETICA_WIDTHS[usize::from(b - b' ')]))
        .sum();
    f64::from(units) * size / 1000.0
}

/// `v` rounded to hundredths (the SVG's precision), which keeps the content stream short.
fn hundredths(v: f32) -> f32 {
    (v * 100.0).round() / 100.0
}

/// An sRGB colour as PDF's `0..1` components.
fn rgb(c: [u8; 3]) -> [f32; 3] {
    c.map(|v| f32::from(v) / 255.0)
}

/// The drawing operators of `page`, in image coordinates (`y` down, flipped once at the start).
fn content(page: &VectorPage<'_>) -> Vec<u8> {
    let (w, h) = (page.width as f32, page.height as f32);
    let mut c = Content::new();
    c.transform([1.0, 0.0, 0.0, -1.0, 0.0, h]);
    c.set_fill_rgb(1.0, 1.0, 1.0).rect(0.0, 0.0, w, h).fill_nonzero();
    for panel in &page.panels {
        let dx = panel.x0 as f32;
        c.save_state();
        c.set_parameters(DOT_STATE_NAME);
        c.set_line_cap(LineCapStyle::RoundCap);
        // The SVG's radius, to its precision.
        c.set_line_width(2.0 * hundredths(panel.dots.radius));
        for (ink, pts) in panel.layers() {
            let [r, g, b] = rgb(ink);
            c.set_stroke_rgb(r, g, b);
            for &[x, y] in pts {
                let (x, y) = (hundredths(x + dx), hundredths(y));
                c.move_to(x, y).line_to(x, y).stroke();
            }
        }
        c.restore_state();
        if let Some(cap) = &panel.caption {
            let text = caption_bytes(cap.text);
            let left = cap.x - 0.5 * helvetica_width(&text, cap.font_px);
            let baseline = cap.y + 0.5 * HELVETICA_CAP_HEIGHT * cap.font_px;
            let [r, g, b] = rgb(CAPTION_INK);
            c.set_fill_rgb(r, g, b);
            c.begin_text();
            c.set_font(FONT_NAME, cap.font_px as f32);
            // Undo the page's flip for the glyphs.
            c.set_text_matrix([1.0, 0.0, 0.0, -1.0, left as f32, baseline as f32]);
            c.show(Str(&text));
            c.end_text();
        }
        if panel.separator {
            let [r, g, b] = rgb(SEPARATOR);
            c.set_fill_rgb(r, g, b).rect(dx, 0.0, 1.0, h).fill_nonzero();
        }
    }
    c.finish().into_vec()
}

/// `data` zlib-compressed (PDF's `FlateDecode`).
fn deflate(data: &[u8]) -> Vec<u8> {
    let mut z = ZlibEncoder::new(Vec::with_capacity(data.len() / 3), Compression::default());
    // Writing into a Vec cannot fail.
    let _ = z.write_all(data);
    z.finish().unwrap_or_default()
}

/// The PDF file of `page`: one page of `page.width x page.height` points.
fn to_pdf(page: &VectorPage<'_>) -> Vec<u8> {
    let stream = deflate(&content(page));
    let has_text = page.panels.iter().any(|p| p.caption.is_some());
    let mut pdf = Pdf::new();
    pdf.catalog(CATALOG).pages(PAGES);
    pdf.pages(PAGES).kids([PAGE]).count(1);
    let mut p = pdf.page(PAGE);
    p.parent(PAGES)
        .media_box(Rect::new(0.0, 0.0, page.width as f32, page.height as f32))
        .contents(CONTENT);
    let mut resources = p.resources();
    resources.ext_g_states().pair(DOT_STATE_NAME, DOT_STATE);
    if has_text {
        resources.fonts().pair(FONT_NAME, FONT);
    }
    resources.finish();
    p.finish();
    pdf.stream(CONTENT, &stream).filter(Filter::FlateDecode);
    pdf.ext_graphics(DOT_STATE).stroking_alpha(DOT_OPACITY);
    if has_text {
        pdf.type1_font(FONT)
            .base_font(Name(b"Helvetica"))
            .encoding_predefined(Name(b"WinAnsiEncoding"));
    }
    pdf.finish()
}

/// A PDF drawing of `layers` as [`render_svg`](super::render_svg) draws them: a white page of
/// `opts.width x opts.height` points with one filled circle per drawn point (in front of the eye
/// and on the picture), in its layer's ink at opacity [`DOT_OPACITY`].
///
/// ```
/// use pitsil::render::{render_pdf, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 9.0)];
/// let opts = RenderOptions { width: 64, height: 48, ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &pts[..2], &opts);
/// let pdf = render_pdf(&[Layer::new(&pts)], &cam, &opts);
/// assert!(pdf.starts_with(b"%PDF-") && pdf.ends_with(b"%%EOF"));
/// ```
pub fn render_pdf(layers: &[Layer<'_>], camera: &Camera, opts: &RenderOptions) -> Vec<u8> {
    to_pdf(&VectorPage::single(layers, camera, opts))
}

/// Side-by-side panels as PDF, laid out like [`render_svg_panels`](super::render_svg_panels):
/// each panel's dots, its caption in Helvetica centred in the band below (characters outside
/// printable ASCII are set as `?`), thin grey lines between panels.
///
/// ```
/// use pitsil::render::{render_pdf_panels, Camera, Layer, RenderOptions};
/// use pitsil_core::DVec3;
/// let pts = [DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0)];
/// let opts = RenderOptions { width: 64, height: 48, ..RenderOptions::default() };
/// let cam = Camera::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, &pts, &opts);
/// let layers = [Layer::new(&pts)];
/// let pdf = render_pdf_panels(&[("a".to_string(), &layers[..]), ("b".to_string(), &layers[..])], &cam, &opts);
/// assert!(pdf.windows(9).any(|w| w == b"Helvetica"));
/// ```
pub fn render_pdf_panels(
    panels: &[(String, &[Layer<'_>])],
    camera: &Camera,
    opts: &RenderOptions,
) -> Vec<u8> {
    to_pdf(&VectorPage::panels(panels, camera, opts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::testing::{opts, TwoInkDrawing};
    use pitsil_core::DVec3;

    #[test]
    fn tiny_drawing_has_one_round_dot_per_svg_circle() {
        let d = TwoInkDrawing::new();
        let ops = String::from_utf8(content(&VectorPage::single(&d.layers(), &d.camera, &d.opts))).unwrap();
        // The same centres as the SVG golden drawing (cx 10, cy 5 and cx 9, cy 4.5), in the
        // page flipped to image coordinates, 4 px wide round-capped strokes, the inks in order.
        let expected = "1 0 0 -1 0 10 cm\n1 1 1 rg\n0 0 20 10 re\nf\nq\n/Dots gs\n1 J\n4 w\n\
             0.078431375 0.078431375 0.078431375 RG\n10 5 m\n10 5 l\nS\n\
             0.7058824 0.11764706 0.11764706 RG\n9 4.5 m\n9 4.5 l\nS\nQ";
        assert_eq!(ops, expected);
        let pdf = render_pdf(&d.layers(), &d.camera, &d.opts);
        let text = String::from_utf8_lossy(&pdf);
        assert!(text.contains("/MediaBox [0 0 20 10]"), "{text}");
        assert!(text.contains("/CA 0.85"), "{text}");
        assert!(!text.contains("/Font"), "no captions, no font: {text}");
    }

    #[test]
    fn captions_are_centred_in_helvetica() {
        assert_eq!(caption_bytes("a(é)"), b"a(?)");
        // i n p u t: 222 + 556 + 556 + 556 + 278.
        assert!((helvetica_width(b"input", 10.0) - 21.68).abs() < 1e-9);
        let o = RenderOptions {
            dot_radius: Some(1.0),
            ..opts(200, 100)
        };
        let c = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &[], &o);
        let pts = [DVec3::ZERO];
        let layers = [Layer::new(&pts)];
        let panels = [
            ("input".to_string(), &layers[..]),
            ("b)".to_string(), &layers[..]),
        ];
        let page = VectorPage::panels(&panels, &c, &o);
        let cap = page.panels[0].caption.as_ref().unwrap();
        let ops = String::from_utf8(content(&page)).unwrap();
        let left = cap.x - 0.5 * helvetica_width(b"input", cap.font_px);
        assert!(ops.contains(&format!("1 0 0 -1 {} ", left as f32)), "{ops}");
        assert!(ops.contains("(input) Tj") && ops.contains("(b\\)) Tj"), "{ops}");
        // The separator of the second panel.
        assert!(ops.contains(&format!("200 0 1 {} re", page.height)), "{ops}");
    }
}
