//! Drawings of a reduction (`reduce --render`, `render -o`, `turntable`): the output format from
//! the extension, the up axis, dot size and inks, and the note about points behind the viewer.

use crate::args::{ColorBy, DrawArgs, InputArgs, ViewArgs};
use crate::error::CliError;
use crate::input::Loaded;
use crate::output::write_bytes;
use crate::progress::note;
use crate::render::{self, Camera, Image, Layer, RenderOptions, DEFAULT_INK};
use pitsil_core::DVec3;
use pitsil_io::{Cloud, UpAxis};
use std::path::Path;

/// The ink of silhouette points with `--color-by level`: a brick red that stays distinct from
/// the near-black pits in print and on screen.
pub const SILHOUETTE_INK: [u8; 3] = [190, 40, 30];

/// Largest `--dot-size`.
const MAX_DOT_SIZE: f64 = 100.0;

/// What a drawing is written as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrawingFormat {
    /// A raster image.
    Png,
    /// A vector drawing, one `<circle>` per point.
    Svg,
    /// A vector drawing, one filled circle per point.
    Pdf,
}

/// The format named by `path`'s extension; anything but `.png`, `.svg` and `.pdf` is a usage
/// error.
pub fn drawing_format(flag: &str, path: &Path) -> Result<DrawingFormat, CliError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "png" => Ok(DrawingFormat::Png),
        "svg" => Ok(DrawingFormat::Svg),
        "pdf" => Ok(DrawingFormat::Pdf),
        _ => Err(CliError::Bad(format!(
            "{flag} {}: unknown drawing format: use an extension .png, .svg or .pdf",
            path.display()
        ))),
    }
}

/// Checks `--dot-size`.
pub fn check_draw_args(d: &DrawArgs) -> Result<(), CliError> {
    if let Some(r) = d.dot_size {
        if !(r > 0.0 && r <= MAX_DOT_SIZE) {
            return Err(CliError::Bad(format!(
                "--dot-size {r}: the dot radius must be > 0 and at most {MAX_DOT_SIZE} pixels"
            )));
        }
    }
    Ok(())
}

/// The up axis (`--up` or the file's default, then said in a note).
pub fn up_axis(input: &InputArgs, up: Option<UpAxis>, cloud: &Cloud) -> UpAxis {
    match up {
        Some(u) => u,
        None => {
            let u = cloud.up();
            note(
                input,
                &format!(
                    "up axis {u} (the default for {} files; --up to change)",
                    cloud.format
                ),
            );
            u
        }
    }
}

/// The up axis for a command with view arguments: notes it when a drawing is made or `--view`
/// turns about it.
pub fn view_up(input: &InputArgs, view: &ViewArgs, cloud: &Cloud, drawing: bool) -> UpAxis {
    if drawing || view.view.is_some() || view.up.is_some() {
        up_axis(input, view.up, cloud)
    } else {
        cloud.up()
    }
}

/// Render options for a `size x size` drawing with `up` at the top.
pub fn render_options(size: u32, up: UpAxis, d: &DrawArgs) -> RenderOptions {
    RenderOptions {
        width: size,
        height: size,
        dot_radius: d.dot_size,
        up: DVec3::from_array(up.vector()),
        ..RenderOptions::default()
    }
}

/// The selected points split into the layers `--color-by` asks for: all in one ink, or pits
/// (no silhouette level) near-black under silhouettes in [`SILHOUETTE_INK`]. `selected` and
/// `sil_level` are per record of `positions`.
pub fn selected_layers(
    positions: &[[f64; 3]],
    selected: &[u8],
    sil_level: &[u8],
    color_by: ColorBy,
) -> Vec<(Vec<DVec3>, [u8; 3])> {
    let pick = |keep: &dyn Fn(usize) -> bool| -> Vec<DVec3> {
        (0..selected.len())
            .filter(|&i| selected[i] != 0 && keep(i))
            .map(|i| DVec3::from_array(positions[i]))
            .collect()
    };
    match color_by {
        ColorBy::None => vec![(pick(&|_| true), DEFAULT_INK)],
        ColorBy::Level => vec![
            (pick(&|i| sil_level[i] == 0), DEFAULT_INK),
            (pick(&|i| sil_level[i] != 0), SILHOUETTE_INK),
        ],
    }
}

/// The selection of a reduction ready to draw: its ink sets ([`selected_layers`]) and the camera
/// at `eye` framed on the whole cloud, as `reduce --render` and every turntable frame draw it.
pub struct Selection {
    /// Point sets with their inks.
    pub sets: Vec<(Vec<DVec3>, [u8; 3])>,
    /// The camera.
    pub camera: Camera,
}

impl Selection {
    /// The selected records of `loaded` (`selected`, `sil_level` per record) seen from `eye`.
    pub fn new(
        loaded: &Loaded,
        selected: &[u8],
        sil_level: &[u8],
        color_by: ColorBy,
        eye: DVec3,
        ro: &RenderOptions,
    ) -> Selection {
        Selection {
            sets: selected_layers(&loaded.cloud.positions, selected, sil_level, color_by),
            camera: Camera::frame_cloud(eye, loaded.points(), ro),
        }
    }

    /// The layers to draw.
    pub fn layers(&self) -> Vec<Layer<'_>> {
        as_layers(&self.sets)
    }
}

/// Borrowed [`Layer`]s of [`selected_layers`].
pub fn as_layers(sets: &[(Vec<DVec3>, [u8; 3])]) -> Vec<Layer<'_>> {
    sets.iter()
        .map(|(points, ink)| Layer { points, ink: *ink })
        .collect()
}

/// Notes how many drawn points are behind the viewer (and so left out of the drawing).
pub fn note_behind(input: &InputArgs, layers: &[Layer<'_>], camera: &Camera) {
    let behind: usize = layers
        .iter()
        .map(|l| render::points_behind(l.points, camera))
        .sum();
    if behind > 0 {
        note(
            input,
            &format!("{behind} of the points to draw are behind the viewer and not drawn"),
        );
    }
}

/// Draws `layers` through `camera` into `path` as PNG, SVG or PDF.
pub fn write_drawing(
    path: &Path,
    format: DrawingFormat,
    layers: &[Layer<'_>],
    camera: &Camera,
    ro: &RenderOptions,
) -> Result<(), CliError> {
    match format {
        DrawingFormat::Png => {
            let img: Image = render::render_layers(layers, camera, ro);
            write_bytes(path, &render::encode_png(&img))
        }
        DrawingFormat::Svg => write_bytes(path, render::render_svg(layers, camera, ro).as_bytes()),
        DrawingFormat::Pdf => write_bytes(path, &render::render_pdf(layers, camera, ro)),
    }
}
