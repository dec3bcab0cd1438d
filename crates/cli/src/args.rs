//! Command-line arguments (clap derive). Every value that may start with `-` (γ, viewpoints,
//! views) accepts both `--gamma -1e-5` and `--gamma=-1e-5`.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Make dense 3D point clouds readable from a viewpoint: hidden point removal (HPR), target point
/// occlusion (TPO), and the Katz & Tal (CVPR 2013) reduction to pits and silhouettes.
#[derive(Parser, Debug)]
#[command(name = "pitsil", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Reduce a cloud to pits and silhouettes seen from a viewpoint (the paper's method).
    Reduce(ReduceArgs),
    /// Points visible from a viewpoint (hidden point removal, γ < 0 or spherical flipping).
    Visible(VisibleArgs),
    /// Points that occlude a target from observers at infinity (TPO, 0 < γ < 1).
    Occluding(OccludingArgs),
    /// Exact convex hull vertices of a cloud.
    Hull(HullArgs),
    /// Side-by-side panels: input / visible / every k-th visible point / result (paper Fig. 1).
    Render(RenderArgs),
    /// Describe a point-cloud file: format, points, finite points, bounding box, grid, scans, up axis.
    Info(InfoArgs),
    /// An animated PNG turning around the cloud: frame k is the reduction from --view
    /// 360·k/N,ELEVATION,DISTANCE, drawn like `reduce --render`.
    Turntable(TurntableArgs),
}

/// Input file options shared by every command.
#[derive(Args, Debug, Clone)]
pub struct InputArgs {
    /// Input point cloud: PLY, XYZ/TXT/CSV, PTS, OBJ, OFF, PTX, PCD, LAS, LAZ, E57, BIN (.gz for
    /// text formats and PLY).
    #[arg(value_name = "IN")]
    pub input: PathBuf,
    /// Input format, instead of guessing it from the extension (ply, xyz, pts, obj, off, ptx, pcd,
    /// las, laz, e57, bin) [default: from the extension].
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Number of float32 columns of a raw .bin file (default 4: x, y, z, intensity as KITTI writes).
    #[arg(long, value_name = "N")]
    pub bin_columns: Option<usize>,
    /// No progress bars or notes on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Where the viewer stands.
#[derive(Args, Debug, Clone, Default)]
pub struct ViewArgs {
    /// Viewpoint X,Y,Z in the cloud's coordinates [default: the --view default, 0,0,1.5].
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        conflicts_with = "view"
    )]
    pub viewpoint: Option<String>,
    /// Viewpoint AZIMUTH,ELEVATION[,DISTANCE] in degrees around the bounding-box centre, at
    /// DISTANCE x the bounding-box diagonal (default 1.5): azimuth about the --up axis,
    /// elevation from the plane normal to it. With up +Y, azimuth 0 looks from +Z, azimuth 90
    /// from +X, elevation 90 from +Y above; with up +Z, azimuth 0 looks from +X, azimuth 90
    /// from +Y (the axes cycle x, y, z) [default: 0,0,1.5].
    #[arg(long, value_name = "AZ,EL[,DIST]", allow_hyphen_values = true)]
    pub view: Option<String>,
    /// The up axis: x, y, z, -x, -y or -z. The top of drawings, the axis --view's azimuth turns
    /// about [default: from the file: z for LAS/LAZ, E57, PTX and BIN; for PCD the sensor's
    /// orientation (an organized depth-camera frame is -y, else z); y for the others].
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub up: Option<pitsil_io::UpAxis>,
}

/// Output options shared by commands that write selected points.
#[derive(Args, Debug, Clone, Default)]
pub struct OutputArgs {
    /// Selected points, every per-point attribute kept; format from the extension (ply, xyz,
    /// txt, csv, las, laz).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Selected indices, 0-based in file order, ascending, one per line.
    #[arg(long, value_name = "OUT.txt")]
    pub indices: Option<PathBuf>,
    /// Write ASCII PLY instead of binary little-endian.
    #[arg(long)]
    pub ascii: bool,
}

/// `pitsil hull`.
#[derive(Args, Debug)]
pub struct HullArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// Hull vertex indices, 0-based in file order, ascending, one per line.
    #[arg(long, value_name = "OUT.txt")]
    pub indices: Option<PathBuf>,
    /// Hull triangles, outward-oriented, three 0-based file indices per line.
    #[arg(long, value_name = "OUT.txt")]
    pub triangles: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `pitsil visible`.
#[derive(Args, Debug)]
pub struct VisibleArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    #[command(flatten)]
    /// Viewpoint.
    pub view: ViewArgs,
    /// Exponential inversion γ < 0 (paper Eq. 1); default: automatic from the angular density, the
    /// visible set `reduce` takes (on a noisy cloud γv varies over the directions).
    #[arg(long, value_name = "G", allow_hyphen_values = true, conflicts_with = "radius")]
    pub gamma: Option<f64>,
    /// Use Katz 2007 spherical flipping with this radius instead (what Open3D and CloudCompare do)
    /// [default: none, exponential inversion].
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    pub radius: Option<f64>,
    #[command(flatten)]
    /// Outputs.
    pub out: OutputArgs,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `pitsil occluding`.
#[derive(Args, Debug)]
pub struct OccludingArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// Target point X,Y,Z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub target: String,
    /// TPO exponent, 0 < γ < 1.
    #[arg(long, value_name = "G", allow_hyphen_values = true)]
    pub gamma: f64,
    #[command(flatten)]
    /// Outputs.
    pub out: OutputArgs,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Parameter presets.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Automatic γv from the angular density, levels scaled with it (default).
    Auto,
    /// The paper's literal values: γv = −1e−5, e = 0.01,0.002,0.001, tones 1,0.5,0.25.
    Paper,
}

/// The reduction's parameters.
#[derive(Args, Debug, Clone)]
pub struct ReduceParams {
    /// γv of the visible set: a number < 0, or `auto` (default: auto, unless --preset paper).
    #[arg(long, value_name = "G|auto", allow_hyphen_values = true)]
    pub gamma_v: Option<String>,
    /// Parameter preset.
    #[arg(long, value_enum, default_value_t = Preset::Auto)]
    pub preset: Preset,
    /// Pit level divisors e_j (0 < e <= 1): level j uses γ = γv / e_j with a fixed --gamma-v (the
    /// paper), γ = −3e−3 · 0.01 / e_j with automatic γv [default: 0.01,0.002,0.001].
    #[arg(long, value_name = "a,b,c")]
    pub pit_e: Option<String>,
    /// Pit level tones (fraction kept per level) [default: 1,0.5,0.25].
    #[arg(long, value_name = "t1,t2,t3")]
    pub tones: Option<String>,
    /// Silhouette level divisors s_j (0 < s <= 1): level j uses TPO γ = −γv / s_j
    /// [default: 1,0.5,0.25].
    #[arg(long, value_name = "a,b,c")]
    pub sil_e: Option<String>,
    /// Silhouette level tones [default: 1,0.5,0.25].
    #[arg(long, value_name = "t1,t2,t3")]
    pub sil_tones: Option<String>,
    /// Seed of the per-point random draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Range data (one scan from one sensor): V = P, pits P \ HPR, silhouettes P \ TPO. Implied
    /// for single-sensor files (E57 scan with pose, PTX, organized PCD) unless --viewpoint or
    /// --view is given.
    #[arg(long)]
    pub range: bool,
    /// Treat the file as a generic cloud even if it holds range scans.
    #[arg(long, conflicts_with = "range")]
    pub no_range: bool,
}

/// `pitsil reduce`.
#[derive(Args, Debug)]
pub struct ReduceArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    #[command(flatten)]
    /// Viewpoint.
    pub view: ViewArgs,
    #[command(flatten)]
    /// Parameters.
    pub params: ReduceParams,
    #[command(flatten)]
    /// Outputs.
    pub out: OutputArgs,
    /// Per-point labels as CSV: index,visible,pit_level,sil_level,selected (one row per record).
    #[arg(long, value_name = "OUT.csv")]
    pub labels: Option<PathBuf>,
    /// Add visible, pit_level and sil_level properties to the -o output.
    #[arg(long)]
    pub with_labels: bool,
    /// Draw the selected points as the viewer sees them: OUT.png (raster), OUT.svg or OUT.pdf
    /// (vector, one circle per drawn point), the format from the extension.
    #[arg(long, value_name = "OUT.png|OUT.svg|OUT.pdf")]
    pub render: Option<PathBuf>,
    /// Image size in pixels for --render (1 to 16384).
    #[arg(long, default_value_t = 1024, value_name = "PX")]
    pub size: u32,
    #[command(flatten)]
    /// How the dots are drawn.
    pub draw: DrawArgs,
    /// Print a JSON run summary on stdout (counts per level, parameters, viewpoint, timings).
    #[arg(long)]
    pub json: bool,
    /// Reduce only the preview subsample, 1/F of the points (the same points for every view,
    /// drawn by --seed), with γv and levels chosen for its own density (the pit levels reading
    /// the whole cloud's noise), as the web demo's live previews: records outside it are not
    /// selected. 1 reduces the whole cloud.
    #[arg(long, default_value_t = 1, value_name = "F")]
    pub preview: usize,
}

/// `pitsil render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    #[command(flatten)]
    /// Viewpoint.
    pub view: ViewArgs,
    #[command(flatten)]
    /// Parameters.
    pub params: ReduceParams,
    /// Output with the four panels: OUT.png, OUT.svg or OUT.pdf, the format from the extension.
    #[arg(short, long, value_name = "OUT.png|OUT.svg|OUT.pdf")]
    pub output: PathBuf,
    /// Size of each panel in pixels (1 to 16384).
    #[arg(long, default_value_t = 640, value_name = "PX")]
    pub size: u32,
    #[command(flatten)]
    /// How the dots are drawn.
    pub draw: DrawArgs,
}

/// Which inks the dots get.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorBy {
    /// Every dot near-black (default).
    #[default]
    None,
    /// Two inks: silhouette points (silhouette level > 0) red, the other selected points (pits)
    /// near-black.
    Level,
}

/// How drawings place their dots.
#[derive(Args, Debug, Clone, Default)]
pub struct DrawArgs {
    /// Radius of the dots in pixels, PNG and SVG alike (0 < PX <= 100) [default: automatic,
    /// clamp(0.3·sqrt(width·height / points drawn), 0.6, 3)].
    #[arg(long, value_name = "PX")]
    pub dot_size: Option<f64>,
    /// Inks of the dots: none (all near-black) or level (silhouettes red, pits near-black).
    #[arg(long, value_enum, default_value_t = ColorBy::None)]
    pub color_by: ColorBy,
}

/// `pitsil turntable`.
#[derive(Args, Debug)]
pub struct TurntableArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// The up axis the turntable turns about: x, y, z, -x, -y or -z [default: from the file: z
    /// for LAS/LAZ, E57, PTX and BIN; for PCD the sensor's orientation (an organized
    /// depth-camera frame is -y, else z); y for the others].
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub up: Option<pitsil_io::UpAxis>,
    #[command(flatten)]
    /// Parameters.
    pub params: ReduceParams,
    /// Output animated PNG (APNG; viewers without APNG support show the first frame).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// Number of frames, evenly spaced over a full turn (1 to 3600).
    #[arg(long, default_value_t = 36, value_name = "N")]
    pub frames: u32,
    /// Elevation of every frame's viewpoint in degrees, from the plane normal to the up axis.
    #[arg(long, default_value_t = 20.0, value_name = "DEG", allow_hyphen_values = true)]
    pub elevation: f64,
    /// Distance of the viewpoints from the bounding-box centre, in bounding-box diagonals.
    #[arg(long, default_value_t = 1.5, value_name = "D")]
    pub distance: f64,
    /// Frame size in pixels (1 to 16384).
    #[arg(long, default_value_t = 512, value_name = "PX")]
    pub size: u32,
    /// Frames per second of the animation (0.1 to 100).
    #[arg(long, default_value_t = 12.0, value_name = "F")]
    pub fps: f64,
    #[command(flatten)]
    /// How the dots are drawn.
    pub draw: DrawArgs,
    /// Print {"frames": [{"azimuth", "elevation", "viewpoint": [x, y, z], "selected"}, ...]}
    /// on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `pitsil info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    #[command(flatten)]
    /// Input.
    pub input: InputArgs,
    /// Print one JSON object (keys include points, finite, bbox, grid, scans).
    #[arg(long)]
    pub json: bool,
}
