//! `pitsil reduce`.

use super::outputs::{check_cloud_format, check_outputs, check_size, json_point, print_json};
use super::plan::{plan_groups, reduce_options, run_groups};
use crate::args::ReduceArgs;
use crate::drawing;
use crate::error::CliError;
use crate::input::load;
use crate::memory::memory_plan;
use crate::output::{write_atomic, write_cloud, write_indices};
use crate::progress::{show_progress, Stage};
use pitsil_core::GammaChoice;
use std::io::Write;
use std::time::Instant;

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
