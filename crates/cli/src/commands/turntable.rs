//! `pitsil turntable`: an animated PNG of the reduction seen from viewpoints turning about the up
//! axis. Frames are reduced in parallel (one frame per worker, each reduction sequential), so
//! the output is the same for any thread count.

use super::outputs::{check_size, json_point, print_json};
use super::plan::{plan_groups, reduce_options, run_groups, FileLabels};
use crate::args::{TurntableArgs, ViewArgs};
use crate::drawing;
use crate::error::CliError;
use crate::input::load;
use crate::memory::memory_plan;
use crate::output::{check_output, write_bytes};
use crate::render::{self, Image};
use rayon::prelude::*;

/// Most frames a turntable may have.
const MAX_FRAMES: u32 = 3600;

/// The azimuth of frame `k` of `n`, in degrees: `360·k/n`.
fn azimuth(k: u32, n: u32) -> f64 {
    360.0 * f64::from(k) / f64::from(n)
}

/// `pitsil turntable`.
pub fn turntable(a: TurntableArgs) -> Result<(), CliError> {
    let inp = &a.input.input;
    check_output(&a.output, inp)?;
    if drawing::drawing_format("-o", &a.output)? != drawing::DrawingFormat::Png {
        return Err(CliError::Bad(format!(
            "-o {}: a turntable is an animated PNG: use an extension .png",
            a.output.display()
        )));
    }
    check_size(a.size)?;
    drawing::check_draw_args(&a.draw)?;
    if !(1..=MAX_FRAMES).contains(&a.frames) {
        return Err(CliError::Bad(format!(
            "--frames {}: the number of frames must be 1 to {MAX_FRAMES}",
            a.frames
        )));
    }
    if !a.elevation.is_finite() || a.elevation.abs() > 90.0 {
        return Err(CliError::Bad(format!(
            "--elevation {}: must be between -90 and 90 degrees",
            a.elevation
        )));
    }
    if !(a.distance.is_finite() && a.distance > 0.0) {
        return Err(CliError::Bad(format!(
            "--distance {}: must be a finite number > 0",
            a.distance
        )));
    }
    if !(a.fps.is_finite() && (0.1..=100.0).contains(&a.fps)) {
        return Err(CliError::Bad(format!("--fps {}: must be 0.1 to 100", a.fps)));
    }
    if a.params.range {
        return Err(CliError::Bad(
            "--range: a turntable looks from around the cloud, not from a sensor".into(),
        ));
    }
    let mut options = reduce_options(&a.params)?;
    let loaded = load(&a.input)?;
    let up = drawing::up_axis(&a.input, a.up, &loaded.cloud);
    // One frame per worker: each reduction runs its hulls one after another.
    options = memory_plan(&a.input, loaded.points().len(), options)?;
    options.parallel = false;
    let views: Vec<ViewArgs> = (0..a.frames)
        .map(|k| ViewArgs {
            viewpoint: None,
            view: Some(format!("{},{},{}", azimuth(k, a.frames), a.elevation, a.distance)),
            up: Some(up),
        })
        .collect();
    let quiet = crate::args::InputArgs {
        quiet: true,
        ..a.input.clone()
    };
    let ro = drawing::render_options(a.size, up, &a.draw);
    let bar = (!a.input.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let b = indicatif::ProgressBar::new(u64::from(a.frames));
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("turntable [{bar:30}] {pos}/{len} frames {elapsed}")
        {
            b.set_style(style);
        }
        b
    });
    let frames: Vec<(Image, pitsil_core::DVec3, usize)> = views
        .par_iter()
        .map(|view| -> Result<_, CliError> {
            let groups = plan_groups(&loaded, view, up, &a.params, &quiet)?;
            let labels: FileLabels = run_groups(&loaded, &groups, &options, inp, false, 1)?;
            let eye = groups[0].viewpoint;
            let sel = drawing::Selection::new(
                &loaded,
                &labels.selected,
                &labels.sil_level,
                a.draw.color_by,
                eye,
                &ro,
            );
            let img = render::render_layers(&sel.layers(), &sel.camera, &ro);
            if let Some(b) = &bar {
                b.inc(1);
            }
            let selected = sel.sets.iter().map(|(p, _)| p.len()).sum();
            Ok((img, eye, selected))
        })
        .collect::<Result<_, _>>()?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let images: Vec<Image> = frames.iter().map(|(img, _, _)| img.clone()).collect();
    let delay_ms = (1000.0 / a.fps).round().clamp(1.0, 65535.0) as u16;
    let bytes = render::encode_apng(&images, delay_ms).map_err(|e| {
        CliError::Internal(format!(
            "{}: cannot encode the animation: {e}",
            a.output.display()
        ))
    })?;
    write_bytes(&a.output, &bytes)?;
    if a.json {
        let list: Vec<serde_json::Value> = frames
            .iter()
            .enumerate()
            .map(|(k, (_, vp, selected))| {
                serde_json::json!({
                    "azimuth": azimuth(k as u32, a.frames),
                    "elevation": a.elevation,
                    "viewpoint": json_point(*vp),
                    "selected": selected,
                })
            })
            .collect();
        print_json(&serde_json::json!({ "up": up.as_str(), "frames": list }))?;
    }
    Ok(())
}
