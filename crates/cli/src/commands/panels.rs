//! `pitsil render`: the paper's Fig. 1 panels (input / visible / every k-th visible / result).

use super::outputs::check_size;
use super::plan::{plan_groups, reduce_options, run_groups};
use crate::args::RenderArgs;
use crate::drawing::{self, DrawingFormat};
use crate::error::CliError;
use crate::input::load;
use crate::memory::memory_plan;
use crate::output::{check_output, write_bytes};
use crate::progress::show_progress;
use crate::render::{self, Camera, Layer};
use pitsil_core::DVec3;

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
