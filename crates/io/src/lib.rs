//! Point-cloud readers and writers for pitsil.
//!
//! [`read()`] loads PLY, XYZ/TXT/CSV, PTS, OBJ, OFF, PTX, PCD, raw float32 `.bin`, and (with the
//! default features `las` and `e57`) LAS/LAZ and E57 into a [`Cloud`]: one position per file
//! record (invalid records are NaN, never dropped), every other per-point attribute, organized
//! grids and the scans' sensor poses. [`write()`] writes a selection of records to PLY, XYZ/CSV or
//! LAS/LAZ keeping every attribute, plus extra `u8` label columns.
//!
//! `.gz` on any text format or PLY is decompressed.
//!
//! Conventions worth knowing:
//! - PTS: the leading count must match the points that follow (several count-prefixed blocks
//!   are accepted); a wrong count is an error naming the line.
//! - PTX: the 4x4 matrix is row-vector (`[x y z 1] * M`, translation in the last row);
//!   `0 0 0` points are invalid and become NaN; the sensor is the matrix applied to the scanner
//!   origin (its translation). Points come column by column; `grid` is (columns, rows).
//! - PCD: packed `rgb`/`rgba` fields become `red`, `green`, `blue` (`alpha`) u8 attributes;
//!   fields with COUNT > 1 become `name_0`, `name_1`, ...
//! - Raw `.bin`: 4 float32 columns (KITTI: x, y, z, intensity) unless
//!   [`ReadOptions::bin_columns`] says otherwise; `*.pcd.bin` (nuScenes) defaults to 5
//!   (x, y, z, intensity, ring). 6 columns are named x, y, z, red, green, blue (SUN RGB-D).
//! - PLY: an element named `vertex` (or else the first element with an `x` property) holds the
//!   points; it must have `x`, `y` and `z` (2D files with only x, y are bad input, as are files
//!   with no vertex element); list properties of the vertex element are skipped; other elements
//!   (faces, tristrips, range_grid, ...) are skipped. A `range_grid` element with
//!   `obj_info num_cols` / `num_rows` gives `grid`. Binary files are streamed from disk.
//! - E57: every point cloud is read, posed into the file frame; each becomes a [`Scan`] whose
//!   sensor is the pose translation, or the origin for an unposed scan with spherical
//!   coordinates or a row/column grid (its own sensor frame); `grid` is (columns, rows).
//!   Scans are listed only when one of them has a sensor or a grid.
//! - PCD: a file with a VIEWPOINT line or an organized cloud (HEIGHT > 1) gets one scan whose
//!   sensor is the VIEWPOINT translation and whose rotation its quaternion (the origin and the
//!   identity when VIEWPOINT is absent); an organized cloud also gets `grid` (WIDTH, HEIGHT).
//! - LAS/LAZ: positions are the scaled coordinates; attributes are the standard fields plus the
//!   extra bytes described by Extra Bytes VLRs (raw, unscaled values); the original records
//!   are kept so LAS/LAZ output is byte-exact per record.
//! - A panic inside the `las` or `e57` crates is caught and reported as bad input.

use std::path::Path;

mod attributes;
mod bin;
mod cloud;
mod columns;
#[cfg(feature = "e57")]
mod e57_io;
mod error;
mod info;
#[cfg(feature = "las")]
mod las_io;
mod pcd;
mod ply;
mod staged;
mod text;
mod up;
mod view;
mod write;

pub use cloud::{Cloud, Scan};
pub use error::IoError;
pub use info::Info;
pub use staged::StagedFile;
pub use up::{ParseUpAxisError, UpAxis};
pub use view::{view_point, DEFAULT_VIEW_DISTANCE};
pub use write::{write, write_to_file};

use error::Fail;

/// A point-cloud file format.
///
/// ```
/// use pitsil_io::Format;
/// assert_eq!(Format::from_name("PLY"), Some(Format::Ply));
/// assert_eq!(Format::Laz.to_string(), "laz");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Stanford PLY (ASCII, binary little or big endian).
    Ply,
    /// Text columns: `.xyz`, `.txt`, `.csv`.
    Xyz,
    /// Text columns with a leading point count.
    Pts,
    /// Wavefront OBJ (vertices only).
    Obj,
    /// Object File Format (vertices only).
    Off,
    /// Leica PTX (one or more scans with poses).
    Ptx,
    /// Point Cloud Library PCD.
    Pcd,
    /// ASPRS LAS.
    Las,
    /// LAS compressed with LASzip.
    Laz,
    /// ASTM E57.
    E57,
    /// Raw little-endian float32 records (KITTI velodyne).
    Bin,
}

impl Format {
    /// Every format.
    ///
    /// ```
    /// use pitsil_io::Format;
    /// assert_eq!(Format::ALL.len(), 11);
    /// assert!(Format::ALL.iter().all(|f| Format::from_name(f.name()) == Some(*f)));
    /// ```
    pub const ALL: [Format; 11] = [
        Format::Ply,
        Format::Xyz,
        Format::Pts,
        Format::Obj,
        Format::Off,
        Format::Ptx,
        Format::Pcd,
        Format::Las,
        Format::Laz,
        Format::E57,
        Format::Bin,
    ];

    /// The format named by a path's extension (case-insensitive; a trailing `.gz` is looked
    /// through), `None` when unknown.
    ///
    /// ```
    /// use pitsil_io::Format;
    /// use std::path::Path;
    /// assert_eq!(Format::from_path(Path::new("scan.XYZ.gz")), Some(Format::Xyz));
    /// assert_eq!(Format::from_path(Path::new("frame.bin")), Some(Format::Bin));
    /// assert_eq!(Format::from_path(Path::new("notes.doc")), None);
    /// ```
    pub fn from_path(p: &Path) -> Option<Format> {
        let name = p.file_name()?.to_str()?.to_ascii_lowercase();
        let name = name.strip_suffix(".gz").unwrap_or(&name);
        let ext = Path::new(name).extension()?.to_str()?;
        Format::from_name(ext)
    }

    /// The format for a name or extension such as `ply`, `xyz`, `txt`, `csv`, `las`
    /// (case-insensitive).
    ///
    /// ```
    /// use pitsil_io::Format;
    /// assert_eq!(Format::from_name(".csv"), Some(Format::Xyz));
    /// assert_eq!(Format::from_name("e57"), Some(Format::E57));
    /// assert_eq!(Format::from_name("jpg"), None);
    /// ```
    pub fn from_name(s: &str) -> Option<Format> {
        let s = s.trim().trim_start_matches('.').to_ascii_lowercase();
        Some(match s.as_str() {
            "ply" => Format::Ply,
            "xyz" | "txt" | "csv" | "asc" => Format::Xyz,
            "pts" => Format::Pts,
            "obj" => Format::Obj,
            "off" => Format::Off,
            "ptx" => Format::Ptx,
            "pcd" => Format::Pcd,
            "las" => Format::Las,
            "laz" => Format::Laz,
            "e57" => Format::E57,
            "bin" => Format::Bin,
            _ => return None,
        })
    }

    /// Short lowercase name (also the usual extension).
    ///
    /// ```
    /// assert_eq!(pitsil_io::Format::Pcd.name(), "pcd");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            Format::Ply => "ply",
            Format::Xyz => "xyz",
            Format::Pts => "pts",
            Format::Obj => "obj",
            Format::Off => "off",
            Format::Ptx => "ptx",
            Format::Pcd => "pcd",
            Format::Las => "las",
            Format::Laz => "laz",
            Format::E57 => "e57",
            Format::Bin => "bin",
        }
    }

    /// Whether [`write()`] can produce this format (PLY, XYZ and, with the `las` feature,
    /// LAS/LAZ).
    ///
    /// ```
    /// use pitsil_io::Format;
    /// assert!(Format::Ply.can_write() && Format::Xyz.can_write());
    /// assert!(!Format::E57.can_write() && !Format::Pcd.can_write());
    /// ```
    pub fn can_write(&self) -> bool {
        matches!(self, Format::Ply | Format::Xyz)
            || (cfg!(feature = "las") && matches!(self, Format::Las | Format::Laz))
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Options of [`read()`].
///
/// ```
/// use pitsil_io::{read_bytes, Format, ReadOptions};
/// use std::path::Path;
/// // One raw record of five float32 columns (x, y, z, intensity, ring), as nuScenes writes.
/// let record: Vec<u8> = [1.0f32, 2.0, 3.0, 0.5, 7.0].iter().flat_map(|v| v.to_le_bytes()).collect();
/// let opts = ReadOptions { format: None, bin_columns: Some(5) };
/// let cloud = read_bytes(Path::new("frame.bin"), &record, Format::Bin, &opts).unwrap();
/// assert_eq!(cloud.positions, vec![[1.0, 2.0, 3.0]]);
/// assert_eq!(cloud.attribute_names(), ["intensity", "ring"]);
/// ```
#[derive(Clone, Debug, Default)]
pub struct ReadOptions {
    /// Format to use instead of the one named by the extension.
    pub format: Option<Format>,
    /// Number of float32 columns of a raw `.bin` file (default 4; 5 for `*.pcd.bin`).
    pub bin_columns: Option<usize>,
}

/// Options of [`write()`].
///
/// ```
/// use pitsil_io::{write, Cloud, Format, WriteOptions};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("out.ply");
/// let cloud = Cloud::from_positions(Format::Xyz, vec![[1.0, 2.0, 3.0]]);
/// write(&path, &cloud, &[0], &[], &WriteOptions { format: None, ascii: true }).unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("format ascii 1.0"));
/// ```
#[derive(Clone, Debug, Default)]
pub struct WriteOptions {
    /// Format to use instead of the one named by the extension.
    pub format: Option<Format>,
    /// Write ASCII PLY instead of binary little-endian PLY.
    pub ascii: bool,
}

/// An extra `u8` column to write, one value per input record (indexed by record).
///
/// ```
/// use pitsil_io::{write, Cloud, ExtraColumn, Format, WriteOptions};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("labelled.csv");
/// let cloud = Cloud::from_positions(Format::Xyz, vec![[0.0; 3], [1.0, 0.0, 0.0]]);
/// let selected = ExtraColumn { name: "selected", values: &[0, 1] };
/// write(&path, &cloud, &[0, 1], &[selected], &WriteOptions::default()).unwrap();
/// let text = std::fs::read_to_string(&path).unwrap();
/// assert_eq!(text.lines().next(), Some("x,y,z,selected"));
/// ```
#[derive(Clone, Copy, Debug)]
pub struct ExtraColumn<'a> {
    /// Property name.
    pub name: &'a str,
    /// One value per record of the cloud.
    pub values: &'a [u8],
}

fn is_gz(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"))
}

fn unknown_format(path: &Path) -> IoError {
    let ext = path
        .extension()
        .map(|e| format!("'.{}'", e.to_string_lossy()))
        .unwrap_or_else(|| "(none)".to_string());
    let known: Vec<&str> = Format::ALL.iter().map(|f| f.name()).collect();
    IoError::bad(
        path,
        format!(
            "unknown point-cloud format: extension {ext} (known: {}, txt, csv; .gz for text and PLY)",
            known.join(", ")
        ),
    )
}

/// Reads a point-cloud file; the format comes from `opts.format` or the extension.
///
/// ```
/// use pitsil_io::{read, ReadOptions};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("square.xyz");
/// std::fs::write(&path, "0 0 0\n1 0 0\n1 1 0\nnan 0 0\n").unwrap();
/// let cloud = read(&path, &ReadOptions::default()).unwrap();
/// assert_eq!((cloud.len(), cloud.finite_count()), (4, 3));
/// let err = read(&dir.path().join("missing.ply"), &ReadOptions::default()).unwrap_err();
/// assert!(err.is_bad_input() && err.to_string().contains("no such file"), "{err}");
/// ```
pub fn read(path: &Path, opts: &ReadOptions) -> Result<Cloud, IoError> {
    let meta = std::fs::metadata(path).map_err(|e| IoError::from_read_io(path, &e))?;
    if meta.is_dir() {
        return Err(IoError::bad(path, "is a directory, not a point-cloud file"));
    }
    let format = opts
        .format
        .or_else(|| Format::from_path(path))
        .ok_or_else(|| unknown_format(path))?;
    if meta.len() == 0 {
        return Err(IoError::bad(path, "empty file"));
    }
    let mut opts = opts.clone();
    if format == Format::Bin && opts.bin_columns.is_none() {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        if name.ends_with(".pcd.bin") {
            opts.bin_columns = Some(5);
        }
    }
    let gz = is_gz(path);
    if !gz && format == Format::Ply {
        let f = std::fs::File::open(path).map_err(|e| IoError::from_read_io(path, &e))?;
        let mut r = std::io::BufReader::with_capacity(1 << 16, f);
        if let Some(c) = ply::read_ply_stream(&mut r, meta.len()).map_err(|e| IoError::from_fail(path, e))? {
            return Ok(c);
        }
    }
    #[cfg(feature = "las")]
    if !gz && matches!(format, Format::Las | Format::Laz) {
        let f = std::fs::File::open(path).map_err(|e| IoError::from_read_io(path, &e))?;
        return guarded("LAS", || {
            las_io::read_las(std::io::BufReader::new(f), meta.len(), format)
        })
        .map_err(|e| IoError::from_fail(path, e));
    }
    #[cfg(feature = "e57")]
    if !gz && format == Format::E57 {
        let f = std::fs::File::open(path).map_err(|e| IoError::from_read_io(path, &e))?;
        return guarded("E57", || e57_io::read_e57(std::io::BufReader::new(f), meta.len()))
            .map_err(|e| IoError::from_fail(path, e));
    }
    let bytes = std::fs::read(path).map_err(|e| IoError::from_read_io(path, &e))?;
    read_bytes(path, &bytes, format, &opts)
}

/// Reads a point cloud held in memory (gzip data is detected and decompressed);
/// `name_for_errors` only names the data in error messages.
///
/// ```
/// use pitsil_io::{read_bytes, Format, ReadOptions};
/// use std::path::Path;
/// let cloud = read_bytes(Path::new("mem.xyz"), b"0 0 0\n1 2 3\n", Format::Xyz, &ReadOptions::default()).unwrap();
/// assert_eq!(cloud.positions[1], [1.0, 2.0, 3.0]);
/// assert!(read_bytes(Path::new("mem.xyz"), b"", Format::Xyz, &ReadOptions::default()).is_err());
/// ```
pub fn read_bytes(
    name_for_errors: &Path,
    bytes: &[u8],
    format: Format,
    opts: &ReadOptions,
) -> Result<Cloud, IoError> {
    let path = name_for_errors;
    if bytes.is_empty() {
        return Err(IoError::bad(path, "empty file"));
    }
    if bytes.starts_with(&[0x1f, 0x8b]) {
        use std::io::Read;
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(bytes)
            .read_to_end(&mut out)
            .map_err(|e| IoError::bad(path, format!("cannot decompress gzip data: {e}")))?;
        if out.is_empty() {
            return Err(IoError::bad(path, "empty file (after gzip decompression)"));
        }
        return parse(path, &out, format, opts);
    }
    parse(path, bytes, format, opts)
}

/// Runs a third-party decoder (the ply-rs header parser, `las`, `e57`), turning a panic inside
/// it into an error.
pub(crate) fn guarded<T>(what: &str, f: impl FnOnce() -> Result<T, Fail>) -> Result<T, Fail> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|_| {
        Err(Fail::bad(format!(
            "the {what} decoder failed on this file (it is probably malformed)"
        )))
    })
}

fn parse(path: &Path, bytes: &[u8], format: Format, opts: &ReadOptions) -> Result<Cloud, IoError> {
    let r: Result<Cloud, Fail> = match format {
        Format::Ply => ply::read_ply(bytes),
        Format::Xyz => text::read_xyz(bytes, false),
        Format::Pts => text::read_xyz(bytes, true),
        Format::Obj => text::read_obj(bytes),
        Format::Off => text::read_off(bytes),
        Format::Ptx => text::read_ptx(bytes),
        Format::Pcd => pcd::read_pcd(bytes),
        Format::Bin => bin::read_bin(bytes, opts.bin_columns.unwrap_or(4)),
        #[cfg(feature = "las")]
        Format::Las | Format::Laz => guarded("LAS", || {
            las_io::read_las(std::io::Cursor::new(bytes.to_vec()), bytes.len() as u64, format)
        }),
        #[cfg(feature = "e57")]
        Format::E57 => guarded("E57", || {
            e57_io::read_e57(std::io::Cursor::new(bytes), bytes.len() as u64)
        }),
        #[allow(unreachable_patterns)]
        other => Err(Fail::bad(format!(
            "{} support is not built in (enable the pitsil-io feature `{}`)",
            other.name(),
            if other == Format::E57 { "e57" } else { "las" }
        ))),
    };
    r.map_err(|e| IoError::from_fail(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_from_paths_and_names() {
        let f = |p: &str| Format::from_path(Path::new(p));
        assert_eq!(f("a/b.PLY"), Some(Format::Ply));
        assert_eq!(f("d.ply.gz"), Some(Format::Ply));
        assert_eq!(f("x.csv"), Some(Format::Xyz));
        assert_eq!(f("x.txt"), Some(Format::Xyz));
        assert_eq!(f("n.pcd.bin"), Some(Format::Bin));
        assert_eq!(f("x.gz"), None);
        assert_eq!(f("x"), None);
        assert_eq!(f("x.doc"), None);
        for fmt in Format::ALL {
            assert_eq!(Format::from_name(fmt.name()), Some(fmt));
        }
        assert_eq!(Format::from_name("LAZ"), Some(Format::Laz));
    }
}

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
