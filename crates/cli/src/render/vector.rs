//! A drawing as vector shapes, laid out once for the SVG and PDF writers: the page size, each
//! panel's dots (the PNG's camera, projection, dot radius and inks), captions and the lines
//! between panels, all in pixels with `y` down.

use super::dots::Dots;
use super::panels::caption_band_height;
use super::{Camera, Layer, RenderOptions};

/// A caption, centred on `(x, y)`.
pub(super) struct Caption<'a> {
    /// The text.
    pub text: &'a str,
    /// Centre, pixels from the left of the page.
    pub x: f64,
    /// Centre, pixels from the top of the page.
    pub y: f64,
    /// Font size in pixels.
    pub font_px: f64,
}

/// One panel of a page.
pub(super) struct Panel<'a> {
    /// Left edge in pixels; the panel's dots are shifted right by it.
    pub x0: u32,
    /// The projected dots, one list per layer.
    pub dots: Dots,
    /// The ink of each layer of `dots`.
    pub inks: Vec<[u8; 3]>,
    /// The caption below the panel, if any.
    pub caption: Option<Caption<'a>>,
    /// Whether a one-pixel line separates the panel from the one on its left.
    pub separator: bool,
}

impl Panel<'_> {
    /// The non-empty layers: ink and dots.
    pub(super) fn layers(&self) -> impl Iterator<Item = ([u8; 3], &[[f32; 2]])> {
        self.inks
            .iter()
            .zip(&self.dots.layers)
            .filter(|(_, pts)| !pts.is_empty())
            .map(|(&ink, pts)| (ink, pts.as_slice()))
    }
}

/// A white page of `width x height` pixels with its panels, left to right.
pub(super) struct VectorPage<'a> {
    /// Page width in pixels.
    pub width: u32,
    /// Page height in pixels.
    pub height: u32,
    /// The panels.
    pub panels: Vec<Panel<'a>>,
}

fn panel<'a>(layers: &[Layer<'_>], camera: &Camera, opts: &RenderOptions, x0: u32) -> Panel<'a> {
    let (width, height) = opts.size();
    Panel {
        x0,
        dots: Dots::project(layers, camera, opts, width, height),
        inks: layers.iter().map(|l| l.ink).collect(),
        caption: None,
        separator: false,
    }
}

impl<'a> VectorPage<'a> {
    /// One `opts.width x opts.height` drawing of `layers`, as
    /// [`render_layers`](super::render_layers) draws it.
    pub(super) fn single(layers: &[Layer<'_>], camera: &Camera, opts: &RenderOptions) -> VectorPage<'a> {
        let (width, height) = opts.size();
        VectorPage {
            width,
            height,
            panels: vec![panel(layers, camera, opts, 0)],
        }
    }

    /// Side-by-side captioned panels laid out like
    /// [`render_layered_panels`](super::render_layered_panels): each caption centred in the
    /// band below its panel, a line between two panels. No panels give an empty page of one
    /// panel's size.
    pub(super) fn panels(
        panels: &'a [(String, &[Layer<'_>])],
        camera: &Camera,
        opts: &RenderOptions,
    ) -> VectorPage<'a> {
        let (width, height) = opts.size();
        let captions: Vec<&str> = panels.iter().map(|(c, _)| c.as_str()).collect();
        let band = caption_band_height(width, &captions);
        let font_px = (f64::from(band) * 0.45).max(8.0);
        let laid = panels
            .iter()
            .enumerate()
            .map(|(i, (caption, layers))| {
                let x0 = i as u32 * width;
                Panel {
                    caption: (!caption.is_empty()).then(|| Caption {
                        text: caption,
                        x: f64::from(x0) + 0.5 * f64::from(width),
                        y: f64::from(height) + 0.5 * f64::from(band),
                        font_px,
                    }),
                    separator: i > 0,
                    ..panel(layers, camera, opts, x0)
                }
            })
            .collect();
        VectorPage {
            width: width * panels.len().max(1) as u32,
            height: height + band,
            panels: laid,
        }
    }

    /// Number of dots on the page.
    pub(super) fn dot_count(&self) -> usize {
        self.panels.iter().map(|p| p.dots.count()).sum()
    }
}
