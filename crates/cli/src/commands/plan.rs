//! What a reduction runs: the options from the arguments, the groups (the whole cloud from one
//! viewpoint, or each range scan from its sensor), and their labels mapped back to file records.
//! `reduce`, `render` and `turntable` share it.

use super::errors::reduce_error;
use crate::args::{InputArgs, Preset, ReduceParams};
use crate::error::CliError;
use crate::input::{self, parse_list, Loaded, ViewSource};
use crate::progress::note;
use pitsil_core::{DVec3, GammaChoice, Level, ReduceError, ReduceOptions};
use std::path::Path;

fn levels(
    flag_e: &str,
    e: &Option<String>,
    flag_t: &str,
    t: &Option<String>,
    default: &[Level],
) -> Result<Vec<Level>, CliError> {
    let es = match e {
        Some(s) => parse_list(flag_e, s)?,
        None => default.iter().map(|l| l.e).collect(),
    };
    let ts = match t {
        Some(s) => parse_list(flag_t, s)?,
        None => {
            let d: Vec<f64> = default.iter().map(|l| l.tone).collect();
            // Default tones follow the number of levels: 1, 0.5, 0.25, ... halving.
            (0..es.len())
                .map(|j| d.get(j).copied().unwrap_or_else(|| 0.5f64.powi(j as i32)))
                .collect()
        }
    };
    if let Some(e) = es.iter().find(|&&e| !(e > 0.0 && e <= 1.0)) {
        return Err(CliError::Bad(format!(
            "{flag_e}: divisor {e} is out of range; each must satisfy 0 < e <= 1"
        )));
    }
    if let Some(t) = ts.iter().find(|&&t| !(0.0..=1.0).contains(&t)) {
        return Err(CliError::Bad(format!(
            "{flag_t}: tone {t} is out of range; each must satisfy 0 <= tone <= 1"
        )));
    }
    if es.len() != ts.len() {
        return Err(CliError::Bad(format!(
            "{flag_e} has {} values but {flag_t} has {}: give one tone per level",
            es.len(),
            ts.len()
        )));
    }
    Ok(es
        .into_iter()
        .zip(ts)
        .map(|(e, tone)| Level { e, tone })
        .collect())
}

/// Builds the core options from the command line.
pub(crate) fn reduce_options(p: &ReduceParams) -> Result<ReduceOptions, CliError> {
    let mut o = match p.preset {
        Preset::Paper => ReduceOptions::paper(),
        Preset::Auto => ReduceOptions::default(),
    };
    if let Some(g) = &p.gamma_v {
        o.gamma_v = if g.eq_ignore_ascii_case("auto") {
            GammaChoice::Auto
        } else {
            let v: f64 = g
                .trim()
                .parse()
                .map_err(|_| CliError::Bad(format!("--gamma-v {g}: expected a number < 0 or 'auto'")))?;
            if !(v < 0.0 && v.is_finite()) {
                return Err(CliError::Bad(format!(
                    "--gamma-v {g}: must be a finite number < 0 (or 'auto')"
                )));
            }
            GammaChoice::Fixed(v)
        };
    }
    o.pit_levels = levels("--pit-e", &p.pit_e, "--tones", &p.tones, &o.pit_levels)?;
    o.sil_levels = levels("--sil-e", &p.sil_e, "--sil-tones", &p.sil_tones, &o.sil_levels)?;
    o.seed = p.seed;
    o.validate().map_err(|e| CliError::Bad(e.to_string()))?;
    Ok(o)
}

/// `pitsil_core::reduce` with a progress bar that advances after each hull (V, then every
/// cascade level).
fn reduce_with_progress(
    pts: &[DVec3],
    vp: DVec3,
    o: &ReduceOptions,
    show: bool,
) -> Result<pitsil_core::Reduction, ReduceError> {
    let bar = show.then(|| {
        let b = indicatif::ProgressBar::new(pitsil_core::reduce::cascade_jobs(o).len() as u64 + 1);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} hulls {elapsed}")
        {
            b.set_style(style);
        }
        b.set_message("visible set, pits and silhouettes");
        b
    });
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let r = pitsil_core::reduce::reduce_with_progress(pts, vp, o, &tick);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    r
}

/// One independent reduction: a set of points (finite-point indices of the file) seen from one
/// place.
pub(crate) struct Group {
    /// Finite-point indices (into `Loaded::points`), ascending.
    pub members: Option<Vec<u32>>,
    pub viewpoint: DVec3,
    pub range: bool,
    pub seed_offset: u64,
}

/// Labels per file record.
pub(crate) struct FileLabels {
    pub visible: Vec<u8>,
    pub pit_level: Vec<u8>,
    pub sil_level: Vec<u8>,
    pub selected: Vec<u8>,
    pub gamma_v: Vec<f64>,
    pub pit_counts: Vec<usize>,
    pub sil_counts: Vec<usize>,
}

pub(crate) fn plan_groups(
    loaded: &Loaded,
    view: &crate::args::ViewArgs,
    up: pitsil_io::UpAxis,
    p: &ReduceParams,
    quiet: &InputArgs,
) -> Result<Vec<Group>, CliError> {
    let pts = loaded.points();
    let sensors: Vec<&pitsil_io::Scan> = loaded.cloud.scans.iter().filter(|s| s.sensor.is_some()).collect();
    let explicit = view.viewpoint.is_some() || view.view.is_some();
    if !explicit && !p.no_range && loaded.cloud.is_range_data() {
        // Range data: each scan from its own sensor.
        if sensors.len() == 1 && loaded.cloud.scans.len() == 1 {
            let s = sensors[0].sensor.unwrap_or_default();
            note(
                quiet,
                &format!("range scan: sensor at {},{},{} (range mode)", s[0], s[1], s[2]),
            );
            return Ok(vec![Group {
                members: None,
                viewpoint: DVec3::from_array(s),
                range: true,
                seed_offset: 0,
            }]);
        }
        let mut groups = Vec::new();
        let mut k = 0u32;
        for (si, scan) in loaded.cloud.scans.iter().enumerate() {
            let (start, end) = (scan.start as u32, (scan.start + scan.len) as u32);
            let mut members = Vec::new();
            while (k as usize) < pts.len() && loaded.file_index(k) < end {
                if loaded.file_index(k) >= start {
                    members.push(k);
                }
                k += 1;
            }
            let Some(s) = scan.sensor else {
                return Err(CliError::Bad(format!(
                    "{}: scan {} has no sensor position; give --viewpoint or --no-range",
                    quiet.input.display(),
                    si + 1
                )));
            };
            if !members.is_empty() {
                groups.push(Group {
                    members: Some(members),
                    viewpoint: DVec3::from_array(s),
                    range: true,
                    seed_offset: si as u64,
                });
            }
        }
        note(
            quiet,
            &format!(
                "{} range scans: each reduced from its own sensor (range mode)",
                groups.len()
            ),
        );
        return Ok(groups);
    }
    if p.range && !explicit {
        return Err(CliError::Bad(format!(
            "{}: --range needs --viewpoint at the sensor (the file gives no sensor position)",
            quiet.input.display()
        )));
    }
    let (vp, src) = input::viewpoint(view, pts, up)?;
    if src == ViewSource::Default {
        note(
            quiet,
            &format!(
                "viewpoint {},{},{} (default view: --view 0,0,1.5)",
                vp.x, vp.y, vp.z
            ),
        );
    }
    Ok(vec![Group {
        members: None,
        viewpoint: vp,
        range: p.range,
        seed_offset: 0,
    }])
}

/// Reduces every group and gathers the labels per file record. `preview` > 1 reduces only each
/// group's preview subsample ([`pitsil_core::progressive::reduce_preview`], 1/`preview` of its
/// points): the records outside it get zero labels.
pub(crate) fn run_groups(
    loaded: &Loaded,
    groups: &[Group],
    options: &ReduceOptions,
    input: &Path,
    show: bool,
    preview: usize,
) -> Result<FileLabels, CliError> {
    let n = loaded.records();
    let mut l = FileLabels {
        visible: vec![0; n],
        pit_level: vec![0; n],
        sil_level: vec![0; n],
        selected: vec![0; n],
        gamma_v: Vec::new(),
        pit_counts: vec![0; options.pit_levels.len()],
        sil_counts: vec![0; options.sil_levels.len()],
    };
    let all = loaded.points();
    for g in groups {
        let subset: Vec<DVec3>;
        let pts: &[DVec3] = match &g.members {
            Some(m) => {
                subset = m.iter().map(|&i| all[i as usize]).collect();
                &subset
            }
            None => all,
        };
        let opts = ReduceOptions {
            range: g.range,
            seed: options.seed.wrapping_add(g.seed_offset),
            ..options.clone()
        };
        let r = if preview > 1 {
            let p = pitsil_core::progressive::reduce_preview(pts, g.viewpoint, &opts, preview)
                .map_err(|e| reduce_error(input, e, pts))?;
            preview_labels(&p, pts.len())
        } else {
            reduce_with_progress(pts, g.viewpoint, &opts, show).map_err(|e| reduce_error(input, e, pts))?
        };
        l.gamma_v.push(r.gamma_v);
        for (j, c) in r.pit_counts.iter().enumerate() {
            l.pit_counts[j] += c;
        }
        for (j, c) in r.sil_counts.iter().enumerate() {
            l.sil_counts[j] += c;
        }
        if g.members.is_none() && loaded.all_finite() {
            // The group is the whole file, record for record.
            l.visible = r.visible.iter().map(|&v| u8::from(v)).collect();
            l.selected = r.selected.iter().map(|&v| u8::from(v)).collect();
            l.pit_level = r.pit_level;
            l.sil_level = r.sil_level;
            continue;
        }
        for i in 0..pts.len() {
            let local = match &g.members {
                Some(m) => m[i],
                None => i as u32,
            };
            let f = loaded.file_index(local) as usize;
            l.visible[f] = r.visible[i] as u8;
            l.pit_level[f] = r.pit_level[i];
            l.sil_level[f] = r.sil_level[i];
            l.selected[f] = r.selected[i] as u8;
        }
    }
    Ok(l)
}

/// A preview's labels spread over the `n` points it was drawn from (zero outside the subsample).
fn preview_labels(p: &pitsil_core::progressive::Preview, n: usize) -> pitsil_core::Reduction {
    let mut r = pitsil_core::Reduction {
        gamma_v: p.reduction.gamma_v,
        visible: vec![false; n],
        pit_level: vec![0; n],
        sil_level: vec![0; n],
        selected: vec![false; n],
        selected_indices: p.selected_indices.clone(),
        ..p.reduction.clone()
    };
    for (k, &i) in p.subsample.iter().enumerate() {
        let i = i as usize;
        r.visible[i] = p.reduction.visible[k];
        r.pit_level[i] = p.reduction.pit_level[k];
        r.sil_level[i] = p.reduction.sil_level[k];
        r.selected[i] = p.reduction.selected[k];
    }
    r
}
