//! Pen-and-ink style rendering of point clouds: dark antialiased round dots on white, as a
//! viewer at the eye sees them, single images or captioned side-by-side panels (like
//! Figure 1 of Katz & Tal 2013), as PNG, SVG or PDF.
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

mod camera;
mod dots;
mod font;
mod image;
mod panels;
mod pdf;
mod raster;
mod svg;
mod vector;

pub use camera::{bbox_center, Camera};
pub use dots::{
    auto_dot_radius, points_behind, render_layers, render_points, Layer, RenderOptions, AUTO_RADIUS_FACTOR,
    DEFAULT_INK, DOT_OPACITY, MAX_AUTO_RADIUS, MIN_AUTO_RADIUS,
};
pub use image::{decode_apng_frames, decode_png, encode_apng, encode_png, write_png, Image};
pub use panels::{caption_band_height, render_layered_panels, render_panels};
pub use pdf::{render_pdf, render_pdf_panels};
pub use svg::{render_svg, render_svg_panels};

/// Helpers shared by the unit tests of the rendering modules.
#[cfg(test)]
pub(crate) mod testing {
    use super::{Camera, Image, Layer, RenderOptions};
    use pitsil_core::DVec3;

    /// The 20x10 drawing the vector writers' golden tests draw: a pit at the centre in the
    /// default ink and, in a red ink, a silhouette point up-left of it and one behind the eye.
    pub(crate) struct TwoInkDrawing {
        pub(crate) opts: RenderOptions,
        pub(crate) camera: Camera,
        pits: [DVec3; 1],
        sils: [DVec3; 2],
    }

    impl TwoInkDrawing {
        pub(crate) fn new() -> TwoInkDrawing {
            let opts = RenderOptions {
                dot_radius: Some(2.0),
                fov_deg: 90.0,
                ..self::opts(20, 10)
            };
            let camera = Camera::look_at(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, &[], &opts);
            TwoInkDrawing {
                opts,
                camera,
                pits: [DVec3::ZERO],
                sils: [DVec3::new(-2.0, 1.0, 0.0), DVec3::new(0.0, 0.0, 20.0)],
            }
        }

        pub(crate) fn layers(&self) -> [Layer<'_>; 2] {
            [
                Layer::new(&self.pits),
                Layer {
                    points: &self.sils,
                    ink: [180, 30, 30],
                },
            ]
        }
    }

    pub(crate) fn opts(width: u32, height: u32) -> RenderOptions {
        RenderOptions {
            width,
            height,
            ..RenderOptions::default()
        }
    }

    pub(crate) fn dark_pixels(img: &Image, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| img.pixel(x, y)[0] < 250)
            .count()
    }
}
