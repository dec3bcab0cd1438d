//! Loading the input: format choice, dropping non-finite records (keeping file indices),
//! and resolving the viewpoint.

use crate::args::{InputArgs, ViewArgs};
use crate::error::CliError;
use pitsil_core::DVec3;
use pitsil_io::{Cloud, Format, ReadOptions, UpAxis};

/// A cloud read from a file, with its finite points ready for the core.
pub struct Loaded {
    /// The file's records and attributes.
    pub cloud: Cloud,
    /// Finite points and their file indices, when some records were not finite.
    filtered: Option<(Vec<DVec3>, Vec<u32>)>,
}

impl Loaded {
    /// The finite points, in file order.
    pub fn points(&self) -> &[DVec3] {
        match &self.filtered {
            Some((p, _)) => p,
            None => pitsil_core::as_dvec3(&self.cloud.positions),
        }
    }

    /// The finite points, mutable (for a hull that sorts them in place: after that they are
    /// no longer in file order, though the indices keep referring to it).
    pub fn points_mut(&mut self) -> &mut [DVec3] {
        match &mut self.filtered {
            Some((p, _)) => p,
            None => pitsil_core::as_dvec3_mut(&mut self.cloud.positions),
        }
    }

    /// File index of finite point `i`.
    pub fn file_index(&self, i: u32) -> u32 {
        match &self.filtered {
            Some((_, idx)) => idx[i as usize],
            None => i,
        }
    }

    /// Whether every record is a finite point (the points are the file's records, in order).
    pub fn all_finite(&self) -> bool {
        self.filtered.is_none()
    }

    /// Maps indices of finite points to file indices (ascending stays ascending).
    pub fn to_file_indices(&self, v: &[u32]) -> Vec<u32> {
        v.iter().map(|&i| self.file_index(i)).collect()
    }

    /// Number of records in the file.
    pub fn records(&self) -> usize {
        self.cloud.positions.len()
    }
}

/// Reads the input file named by `args`.
pub fn load(args: &InputArgs) -> Result<Loaded, CliError> {
    let path = &args.input;
    let format = match &args.format {
        Some(name) => Some(Format::from_name(name).ok_or_else(|| {
            CliError::Bad(format!(
                "--format {name}: unknown format (use ply, xyz, pts, obj, off, ptx, pcd, las, laz, e57, bin)"
            ))
        })?),
        None => None,
    };
    if args.bin_columns == Some(0) || args.bin_columns.is_some_and(|c| c < 3) {
        return Err(CliError::Bad("--bin-columns must be at least 3 (x, y, z)".into()));
    }
    let opts = ReadOptions {
        format,
        bin_columns: args.bin_columns,
    };
    let cloud = pitsil_io::read(path, &opts)?;
    if cloud.positions.len() >= u32::MAX as usize {
        return Err(CliError::Bad(format!(
            "{}: more than 4,294,967,294 points",
            path.display()
        )));
    }
    let all_finite = cloud.positions.iter().all(|p| p.iter().all(|c| c.is_finite()));
    let filtered = if all_finite {
        None
    } else {
        let mut pts = Vec::new();
        let mut idx = Vec::new();
        for (i, p) in cloud.positions.iter().enumerate() {
            if p.iter().all(|c| c.is_finite()) {
                pts.push(DVec3::from_array(*p));
                idx.push(i as u32);
            }
        }
        Some((pts, idx))
    };
    let loaded = Loaded { cloud, filtered };
    if loaded.points().is_empty() {
        return Err(CliError::Bad(format!(
            "{}: no point with finite coordinates",
            path.display()
        )));
    }
    Ok(loaded)
}

/// Parses `X,Y,Z` (finite numbers).
pub fn parse_point(flag: &str, s: &str) -> Result<DVec3, CliError> {
    let v = parse_list(flag, s)?;
    if v.len() != 3 {
        return Err(CliError::Bad(format!("{flag} {s}: expected three numbers X,Y,Z")));
    }
    Ok(DVec3::new(v[0], v[1], v[2]))
}

/// Parses a comma-separated list of finite numbers.
pub fn parse_list(flag: &str, s: &str) -> Result<Vec<f64>, CliError> {
    s.split(',')
        .map(|t| {
            let t = t.trim();
            match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(CliError::Bad(format!("{flag} {s}: '{t}' is not a finite number"))),
            }
        })
        .collect()
}

/// Bounding box of points.
pub fn bbox(points: &[DVec3]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for &p in points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo, hi)
}

pub use pitsil_io::DEFAULT_VIEW_DISTANCE;

/// Where the viewpoint came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ViewSource {
    /// `--viewpoint`.
    Given,
    /// `--view`.
    View,
    /// Neither: the default view.
    Default,
}

/// The viewpoint from `--viewpoint` or `--view` (azimuth about `up`), or the default view
/// (azimuth 0, elevation 0, distance 1.5 diagonals: looking from [`UpAxis::front`]).
pub fn viewpoint(view: &ViewArgs, points: &[DVec3], up: UpAxis) -> Result<(DVec3, ViewSource), CliError> {
    if let Some(s) = &view.viewpoint {
        return Ok((parse_point("--viewpoint", s)?, ViewSource::Given));
    }
    let (az, el, dist, src) = match &view.view {
        Some(s) => {
            let v = parse_list("--view", s)?;
            if !(2..=3).contains(&v.len()) {
                return Err(CliError::Bad(format!(
                    "--view {s}: expected AZIMUTH,ELEVATION[,DISTANCE]"
                )));
            }
            let d = v.get(2).copied().unwrap_or(DEFAULT_VIEW_DISTANCE);
            if d <= 0.0 {
                return Err(CliError::Bad(format!("--view {s}: the distance must be > 0")));
            }
            (v[0], v[1], d, ViewSource::View)
        }
        None => (0.0, 0.0, DEFAULT_VIEW_DISTANCE, ViewSource::Default),
    };
    let vp = pitsil_io::view_point(points.iter().map(|p| p.to_array()), az, el, dist, up)
        .map(DVec3::from_array)
        .ok_or_else(|| {
            CliError::Bad(format!(
                "the viewpoint of --view {az},{el},{dist} is beyond the range of f64 for this cloud; give --viewpoint X,Y,Z"
            ))
        })?;
    Ok((vp, src))
}
