//! `pitsil hull`, `pitsil visible` and `pitsil occluding`: one operator each.

use super::errors::{hull_error, operator_error};
use super::outputs::{check_cloud_format, check_outputs, json_point, print_json, write_selection};
use crate::args::{HullArgs, OccludingArgs, VisibleArgs};
use crate::drawing;
use crate::error::CliError;
use crate::input::{self, load, parse_point, ViewSource};
use crate::output::{write_atomic, write_indices};
use crate::progress::{note, show_progress, Stage};
use pitsil_core::hull::HullBuilder;
use pitsil_core::Inversion;
use std::io::Write;
use std::time::Instant;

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
    let t = Instant::now();
    let stage = Stage::start(show_progress(&a.input), "hidden point removal");
    let hpr_with = |inv: Inversion| pitsil_core::hpr(pts, vp, inv).map(|v| (inv, v));
    let (inversion, v) = match (a.radius, a.gamma) {
        (Some(radius), _) => hpr_with(Inversion::SphericalFlip { radius }),
        (None, Some(gamma)) => hpr_with(Inversion::Exponential { gamma }),
        // The visible set `reduce` takes (on a noisy cloud, varied by the γ field).
        (None, None) => {
            pitsil_core::reduce::auto_visible(pts, vp).map(|(gamma, v)| (Inversion::Exponential { gamma }, v))
        }
    }
    .map_err(|e| operator_error(inp, e, pts))?;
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
