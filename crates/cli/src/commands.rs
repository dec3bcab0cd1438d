//! The subcommands.

use crate::args::{
    HullArgs, InfoArgs, InputArgs, OccludingArgs, OutputArgs, Preset, ReduceArgs, ReduceParams, RenderArgs,
    VisibleArgs,
};
use crate::drawing::{self, DrawingFormat};
use crate::error::CliError;
use crate::input::{self, load, parse_list, parse_point, Loaded, ViewSource};
use crate::memory::memory_plan;
use crate::output::{check_output, write_atomic, write_bytes, write_cloud, write_indices};
use crate::progress::{note, show_progress, Stage};
use crate::render::{self, Camera, Layer};
use pitsil_core::hull::{HullBuilder, HullError};
use pitsil_core::operators::OperatorError;
use pitsil_core::{DVec3, GammaChoice, Inversion, Level, ReduceError, ReduceOptions};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// A hint for hull failures on coordinates outside the range where the exact predicates work
/// (their products of three coordinate differences overflow or underflow f64).
fn range_hint(points: &[DVec3]) -> String {
    let (lo, hi) = input::bbox(points);
    let big = lo.abs().max(hi.abs()).max_element();
    let extent = (hi - lo).max_element();
    if big > 1e100 {
        format!(
            " (coordinates reach {big:e}: the exact geometric tests need magnitudes below about 1e100; rescale the cloud)"
        )
    } else if extent > 0.0 && extent < 1e-100 {
        format!(
            " (the cloud spans only {extent:e}: the exact geometric tests need extents above about 1e-100; rescale the cloud)"
        )
    } else {
        String::new()
    }
}

fn hull_error(input: &Path, e: HullError, points: &[DVec3]) -> CliError {
    match e {
        HullError::Internal(_) => CliError::Internal(format!("{}: {e}", input.display())),
        _ => CliError::Bad(format!("{}: {e}{}", input.display(), range_hint(points))),
    }
}

fn operator_error(input: &Path, e: OperatorError, points: &[DVec3]) -> CliError {
    match e {
        OperatorError::Hull(h) => hull_error(input, h, points),
        OperatorError::BadParameter(m) => CliError::Bad(m),
        OperatorError::ImageOutOfRange { index } => CliError::Bad(format!(
            "{}: {}",
            input.display(),
            OperatorError::ImageOutOfRange { index }
        )),
        OperatorError::NonFiniteViewpoint => {
            CliError::Bad(format!("{}: the viewpoint is not finite", input.display()))
        }
    }
}

fn reduce_error(input: &Path, e: ReduceError, points: &[DVec3]) -> CliError {
    match e {
        ReduceError::BadOption(m) => CliError::Bad(m),
        ReduceError::Operator(o) => operator_error(input, o, points),
        ReduceError::Cancelled => CliError::Internal("the reduction was cancelled".into()),
    }
}

fn check_outputs(input: &Path, outs: &[Option<&Path>], json: bool) -> Result<(), CliError> {
    if !json && outs.iter().all(|o| o.is_none()) {
        return Err(CliError::Bad(
            "nothing to write: give -o OUT and/or --indices OUT.txt (or --json for a summary)".into(),
        ));
    }
    for o in outs.iter().flatten() {
        check_output(o, input)?;
    }
    Ok(())
}

/// Checks up front that `-o` names a format pitsil can write.
fn check_cloud_format(out: &OutputArgs) -> Result<(), CliError> {
    let Some(p) = &out.output else { return Ok(()) };
    match pitsil_io::Format::from_path(p) {
        Some(f) if f.can_write() => Ok(()),
        Some(f) => Err(CliError::Bad(format!(
            "{}: cannot write {f}: output formats are ply, xyz, txt, csv, las and laz",
            p.display()
        ))),
        None => Err(CliError::Bad(format!(
            "{}: unknown output format: use an extension .ply, .xyz, .txt, .csv, .las or .laz",
            p.display()
        ))),
    }
}

fn write_selection(loaded: &Loaded, out: &OutputArgs, file_indices: &[u32]) -> Result<(), CliError> {
    if let Some(p) = &out.indices {
        write_indices(p, file_indices)?;
    }
    if let Some(p) = &out.output {
        let opts = pitsil_io::WriteOptions {
            format: None,
            ascii: out.ascii,
        };
        write_cloud(p, &loaded.cloud, file_indices, &[], &opts)?;
    }
    Ok(())
}

pub(crate) fn json_point(p: DVec3) -> serde_json::Value {
    serde_json::json!([p.x, p.y, p.z])
}

pub(crate) fn print_json(v: &serde_json::Value) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{v}").map_err(|e| CliError::Internal(format!("cannot write to stdout: {e}")))
}

/// Largest image side `--size` accepts.
const MAX_SIZE: u32 = 16384;

pub(crate) fn check_size(size: u32) -> Result<(), CliError> {
    if !(1..=MAX_SIZE).contains(&size) {
        return Err(CliError::Bad(format!(
            "--size {size}: the image size must be 1 to {MAX_SIZE} pixels"
        )));
    }
    Ok(())
}

/// `pitsil hull`.
pub fn hull(a: HullArgs) -> Result<(), CliError> {
    let inp = &a.input.input;
    check_outputs(inp, &[a.indices.as_deref(), a.triangles.as_deref()], a.json)?;
    let t0 = Instant::now();
    let mut loaded = load(&a.input)?;
    let t_read = t0.elapsed();
    let t1 = Instant::now();
    let stage = Stage::start(show_progress(&a.input), "convex hull");
    // The coordinates are not needed afterwards (only the indices, which keep referring to the
    // file's order), so the hull sorts them in place instead of a copy.
    let h = HullBuilder::new()
        .build_in_place(loaded.points_mut(), a.triangles.is_some())
        .map_err(|e| hull_error(inp, e, loaded.points()))?;
    stage.done();
    let t_hull = t1.elapsed();
    let vertices = loaded.to_file_indices(&h.vertices);
    if let Some(p) = &a.indices {
        write_indices(p, &vertices)?;
    }
    if let Some(p) = &a.triangles {
        write_atomic(p, |w| {
            for t in &h.triangles {
                let [x, y, z] = t.map(|v| loaded.file_index(v));
                writeln!(w, "{x} {y} {z}")?;
            }
            Ok(())
        })?;
    }
    if a.json {
        print_json(&serde_json::json!({
            "points": loaded.records(),
            "finite": loaded.points().len(),
            "vertices": vertices.len(),
            "triangles": h.triangles.len(),
            "seconds": { "read": t_read.as_secs_f64(), "hull": t_hull.as_secs_f64() },
        }))?;
    }
    Ok(())
}

/// `pitsil visible`.
pub fn visible(a: VisibleArgs) -> Result<(), CliError> {
    let inp = &a.input.input;
    check_outputs(inp, &[a.out.output.as_deref(), a.out.indices.as_deref()], a.json)?;
    check_cloud_format(&a.out)?;
    if let Some(g) = a.gamma {
        if !(g < 0.0 && g.is_finite()) {
            return Err(CliError::Bad(format!(
                "--gamma {g}: hidden point removal needs gamma < 0 (for 0 < gamma < 1 use `pitsil occluding`)"
            )));
        }
    }
    if let Some(r) = a.radius {
        if !(r > 0.0 && r.is_finite()) {
            return Err(CliError::Bad(format!(
                "--radius {r}: the flipping radius must be > 0"
            )));
        }
    }
    let loaded = load(&a.input)?;
    let pts = loaded.points();
    let up = drawing::view_up(&a.input, &a.view, &loaded.cloud, false);
    let (vp, src) = input::viewpoint(&a.view, pts, up)?;
    if src == ViewSource::Default {
        note(
            &a.input,
            &format!(
                "viewpoint {},{},{} (default view: --view 0,0,1.5)",
                vp.x, vp.y, vp.z
            ),
        );
    }
    let inversion = match (a.radius, a.gamma) {
        (Some(radius), _) => Inversion::SphericalFlip { radius },
        (None, Some(gamma)) => Inversion::Exponential { gamma },
        (None, None) => Inversion::Exponential {
            gamma: pitsil_core::gamma::auto_gamma(pts, vp),
        },
    };
    let t = Instant::now();
    let stage = Stage::start(show_progress(&a.input), "hidden point removal");
    let v = pitsil_core::hpr(pts, vp, inversion).map_err(|e| operator_error(inp, e, pts))?;
    stage.done();
    let secs = t.elapsed().as_secs_f64();
    let file_v = loaded.to_file_indices(&v);
    write_selection(&loaded, &a.out, &file_v)?;
    if a.json {
        let inv = match inversion {
            Inversion::Exponential { gamma } => serde_json::json!({ "gamma": gamma }),
            Inversion::SphericalFlip { radius } => serde_json::json!({ "radius": radius }),
        };
        print_json(&serde_json::json!({
            "points": loaded.records(), "finite": pts.len(), "visible": v.len(),
            "viewpoint": json_point(vp), "inversion": inv, "seconds": secs,
        }))?;
    }
    Ok(())
}

/// `pitsil occluding`.
pub fn occluding(a: OccludingArgs) -> Result<(), CliError> {
    let inp = &a.input.input;
    check_outputs(inp, &[a.out.output.as_deref(), a.out.indices.as_deref()], a.json)?;
    check_cloud_format(&a.out)?;
    let target = parse_point("--target", &a.target)?;
    if !(a.gamma > 0.0 && a.gamma < 1.0) {
        return Err(CliError::Bad(format!(
            "--gamma {}: target point occlusion needs 0 < gamma < 1 (for gamma < 0 use `pitsil visible`)",
            a.gamma
        )));
    }
    let loaded = load(&a.input)?;
    let t = Instant::now();
    let v = pitsil_core::tpo(loaded.points(), target, a.gamma)
        .map_err(|e| operator_error(inp, e, loaded.points()))?;
    let secs = t.elapsed().as_secs_f64();
    let file_v = loaded.to_file_indices(&v);
    write_selection(&loaded, &a.out, &file_v)?;
    if a.json {
        print_json(&serde_json::json!({
            "points": loaded.records(), "finite": loaded.points().len(), "occluding": v.len(),
            "target": json_point(target), "gamma": a.gamma, "seconds": secs,
        }))?;
    }
    Ok(())
}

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

/// One independent reduction: a set of points (finite-point indices of the file) seen from one place.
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

/// `pitsil reduce`.
pub fn reduce(a: ReduceArgs) -> Result<(), CliError> {
    let inp = &a.input.input;
    check_outputs(
        inp,
        &[
            a.out.output.as_deref(),
            a.out.indices.as_deref(),
            a.labels.as_deref(),
            a.render.as_deref(),
        ],
        a.json,
    )?;
    check_cloud_format(&a.out)?;
    if a.preview == 0 {
        return Err(CliError::Bad("--preview 0: the factor must be at least 1".into()));
    }
    let drawing_format = match &a.render {
        Some(p) => {
            check_size(a.size)?;
            drawing::check_draw_args(&a.draw)?;
            Some(drawing::drawing_format("--render", p)?)
        }
        None => None,
    };
    let options = reduce_options(&a.params)?;
    let t0 = Instant::now();
    let stage = Stage::start(show_progress(&a.input), "reading");
    let loaded = load(&a.input)?;
    stage.done();
    let t_read = t0.elapsed();
    let up = drawing::view_up(&a.input, &a.view, &loaded.cloud, a.render.is_some());
    let groups = plan_groups(&loaded, &a.view, up, &a.params, &a.input)?;
    let options = memory_plan(&a.input, loaded.points().len(), options)?;
    let t1 = Instant::now();
    let labels = run_groups(
        &loaded,
        &groups,
        &options,
        inp,
        show_progress(&a.input),
        a.preview,
    )?;
    let t_reduce = t1.elapsed();
    let selected: Vec<u32> = (0..labels.selected.len() as u32)
        .filter(|&i| labels.selected[i as usize] != 0)
        .collect();
    let t2 = Instant::now();
    let stage = Stage::start(show_progress(&a.input), "writing");
    if let Some(p) = &a.out.indices {
        write_indices(p, &selected)?;
    }
    if let Some(p) = &a.out.output {
        let extra = [
            pitsil_io::ExtraColumn {
                name: "visible",
                values: &labels.visible,
            },
            pitsil_io::ExtraColumn {
                name: "pit_level",
                values: &labels.pit_level,
            },
            pitsil_io::ExtraColumn {
                name: "sil_level",
                values: &labels.sil_level,
            },
        ];
        let extra: &[pitsil_io::ExtraColumn] = if a.with_labels { &extra } else { &[] };
        let opts = pitsil_io::WriteOptions {
            format: None,
            ascii: a.out.ascii,
        };
        write_cloud(p, &loaded.cloud, &selected, extra, &opts)?;
    }
    if let Some(p) = &a.labels {
        write_atomic(p, |w| {
            writeln!(w, "index,visible,pit_level,sil_level,selected")?;
            for i in 0..labels.selected.len() {
                writeln!(
                    w,
                    "{i},{},{},{},{}",
                    labels.visible[i], labels.pit_level[i], labels.sil_level[i], labels.selected[i]
                )?;
            }
            Ok(())
        })?;
    }
    if let (Some(p), Some(format)) = (&a.render, drawing_format) {
        let ro = drawing::render_options(a.size, up, &a.draw);
        let sel = drawing::Selection::new(
            &loaded,
            &labels.selected,
            &labels.sil_level,
            a.draw.color_by,
            groups[0].viewpoint,
            &ro,
        );
        let layers = sel.layers();
        drawing::note_behind(&a.input, &layers, &sel.camera);
        drawing::write_drawing(p, format, &layers, &sel.camera, &ro)?;
    }
    stage.done();
    let t_write = t2.elapsed();
    if a.json {
        let vis = labels.visible.iter().filter(|&&v| v != 0).count();
        print_json(&serde_json::json!({
            "points": loaded.records(),
            "finite": loaded.points().len(),
            "visible": vis,
            "selected": selected.len(),
            "kept_fraction": selected.len() as f64 / loaded.points().len() as f64,
            "pit_counts": labels.pit_counts,
            "sil_counts": labels.sil_counts,
            "parameters": {
                "gamma_v": labels.gamma_v,
                "gamma_v_mode": match options.gamma_v { GammaChoice::Auto => "auto", GammaChoice::Fixed(_) => "fixed" },
                "pit_e": options.pit_levels.iter().map(|l| l.e).collect::<Vec<_>>(),
                "pit_tones": options.pit_levels.iter().map(|l| l.tone).collect::<Vec<_>>(),
                "sil_e": options.sil_levels.iter().map(|l| l.e).collect::<Vec<_>>(),
                "sil_tones": options.sil_levels.iter().map(|l| l.tone).collect::<Vec<_>>(),
                "seed": options.seed,
                "range": groups.iter().any(|g| g.range),
            },
            "viewpoints": groups.iter().map(|g| json_point(g.viewpoint)).collect::<Vec<_>>(),
            "seconds": { "read": t_read.as_secs_f64(), "reduce": t_reduce.as_secs_f64(), "write": t_write.as_secs_f64() },
        }))?;
    }
    Ok(())
}

/// `pitsil render`: input / visible / every k-th visible point / result.
pub fn render(a: RenderArgs) -> Result<(), CliError> {
    let inp = &a.input.input;
    check_output(&a.output, inp)?;
    check_size(a.size)?;
    drawing::check_draw_args(&a.draw)?;
    let format = drawing::drawing_format("-o", &a.output)?;
    let options = reduce_options(&a.params)?;
    let loaded = load(&a.input)?;
    let up = drawing::view_up(&a.input, &a.view, &loaded.cloud, true);
    let groups = plan_groups(&loaded, &a.view, up, &a.params, &a.input)?;
    let options = memory_plan(&a.input, loaded.points().len(), options)?;
    let labels = run_groups(&loaded, &groups, &options, inp, show_progress(&a.input), 1)?;
    let pos = |i: usize| DVec3::from_array(loaded.cloud.positions[i]);
    let all: Vec<DVec3> = loaded.points().to_vec();
    let vis: Vec<DVec3> = (0..labels.visible.len())
        .filter(|&i| labels.visible[i] != 0)
        .map(pos)
        .collect();
    let result = drawing::selected_layers(
        &loaded.cloud.positions,
        &labels.selected,
        &labels.sil_level,
        a.draw.color_by,
    );
    let res_count: usize = result.iter().map(|(p, _)| p.len()).sum();
    let m = res_count.min(vis.len());
    let sub: Vec<DVec3> = (0..m).map(|i| vis[i * vis.len() / m.max(1)]).collect();
    let fmt = |n: usize| {
        let s = n.to_string();
        let mut out = String::new();
        for (i, c) in s.chars().enumerate() {
            if i > 0 && (s.len() - i).is_multiple_of(3) {
                out.push(',');
            }
            out.push(c);
        }
        out
    };
    let (l_all, l_vis, l_sub) = ([Layer::new(&all)], [Layer::new(&vis)], [Layer::new(&sub)]);
    let l_res = drawing::as_layers(&result);
    let panels: Vec<(String, &[Layer<'_>])> = vec![
        (format!("input: {} points", fmt(all.len())), &l_all),
        (format!("visible: {}", fmt(vis.len())), &l_vis),
        (format!("every k-th visible: {}", fmt(sub.len())), &l_sub),
        (format!("result: {}", fmt(res_count)), &l_res),
    ];
    let ro = drawing::render_options(a.size, up, &a.draw);
    let cam = Camera::frame_cloud(groups[0].viewpoint, &all, &ro);
    drawing::note_behind(&a.input, &l_all, &cam);
    match format {
        DrawingFormat::Png => write_bytes(
            &a.output,
            &render::encode_png(&render::render_layered_panels(&panels, &cam, &ro)),
        ),
        DrawingFormat::Svg => write_bytes(
            &a.output,
            render::render_svg_panels(&panels, &cam, &ro).as_bytes(),
        ),
        DrawingFormat::Pdf => write_bytes(&a.output, &render::render_pdf_panels(&panels, &cam, &ro)),
    }
}

/// `pitsil info`.
pub fn info(a: InfoArgs) -> Result<(), CliError> {
    let opts = pitsil_io::ReadOptions {
        format: match &a.input.format {
            Some(n) => Some(
                pitsil_io::Format::from_name(n)
                    .ok_or_else(|| CliError::Bad(format!("--format {n}: unknown format")))?,
            ),
            None => None,
        },
        bin_columns: a.input.bin_columns,
    };
    let cloud = pitsil_io::read(&a.input.input, &opts)?;
    let info = cloud.info();
    let mut out = std::io::stdout().lock();
    let r = if a.json {
        writeln!(out, "{}", info.to_json())
    } else {
        write!(out, "{info}")
    };
    r.map_err(|e| CliError::Internal(format!("cannot write to stdout: {e}")))
}
