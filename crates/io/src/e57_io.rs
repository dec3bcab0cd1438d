//! E57 through the `e57` crate: every point cloud, posed into the file frame.

use crate::attributes::{Attrs, Ty};
use crate::cloud::{Cloud, Scan};
use crate::error::{Fail, PResult};
use crate::pcd::quat_to_matrix;
use crate::Format;
use std::io::{Read, Seek};

/// Reads every point cloud (scan) of an E57 file. Cartesian or spherical coordinates, with the
/// scan pose applied; invalid or direction-only points become NaN. Colour becomes
/// red/green/blue u8 (0-255 over the file's colour limits), intensity stays f32 in 0..1
/// (normalized over the file's intensity limits), structured scans also keep `row` and `column`.
pub(crate) fn read_e57<R: Read + Seek>(source: R, file_len: u64) -> PResult<Cloud> {
    let mut reader =
        e57::E57Reader::new(source).map_err(|e| Fail::bad(format!("not a valid E57 file: {e}")))?;
    let pcs = reader.pointclouds();
    if pcs.is_empty() {
        return Err(Fail::bad("E57 file has no point cloud (data3D is empty)"));
    }
    let total: u64 = pcs.iter().map(|p| p.records).fold(0u64, u64::saturating_add);
    // Points are bit-packed; at least one bit per point and coordinate.
    if total > file_len.saturating_mul(8) {
        return Err(Fail::bad(format!(
            "E57 file says {total} points but has only {file_len} bytes"
        )));
    }
    let any_colour = pcs.iter().any(|p| p.has_color());
    let any_int = pcs.iter().any(|p| p.has_intensity());
    let any_rc = pcs.iter().any(|p| p.has_row_column());
    let mut attrs = Attrs::default();
    if any_int {
        attrs.push_field("intensity".into(), Ty::F32);
    }
    if any_colour {
        for c in ["red", "green", "blue"] {
            attrs.push_field(c.into(), Ty::U8);
        }
    }
    if any_rc {
        attrs.push_field("row".into(), Ty::I32);
        attrs.push_field("column".into(), Ty::I32);
    }
    let cap = (total as usize).min(file_len as usize);
    let mut positions: Vec<[f64; 3]> = Vec::with_capacity(cap);
    let mut data: Vec<u8> = Vec::with_capacity(cap.saturating_mul(attrs.stride));
    let mut scans = Vec::new();
    for pc in &pcs {
        let start = positions.len();
        let mut rd = reader
            .pointcloud_simple(pc)
            .map_err(|e| Fail::bad(format!("cannot read E57 point cloud: {e}")))?;
        rd.intensity_to_color(false);
        rd.apply_pose(true);
        rd.spherical_to_cartesian(true);
        for p in rd {
            let p = p.map_err(|e| Fail::bad(format!("cannot read E57 points: {e}")))?;
            positions.push(match p.cartesian {
                e57::CartesianCoordinate::Valid { x, y, z } => [x, y, z],
                _ => [f64::NAN; 3],
            });
            if any_int {
                data.extend_from_slice(&p.intensity.unwrap_or(0.0).to_le_bytes());
            }
            if any_colour {
                let c = p.color.as_ref();
                for v in [c.map(|c| c.red), c.map(|c| c.green), c.map(|c| c.blue)] {
                    data.push((v.unwrap_or(0.0).clamp(0.0, 1.0) * 255.0).round() as u8);
                }
            }
            if any_rc {
                data.extend_from_slice(&(p.row.clamp(i32::MIN as i64, i32::MAX as i64) as i32).to_le_bytes());
                data.extend_from_slice(
                    &(p.column.clamp(i32::MIN as i64, i32::MAX as i64) as i32).to_le_bytes(),
                );
            }
        }
        let len = positions.len() - start;
        let grid = if pc.has_row_column() {
            pc.index_bounds.as_ref().and_then(|b| {
                let w = b.column_max? - b.column_min.unwrap_or(0) + 1;
                let h = b.row_max? - b.row_min.unwrap_or(0) + 1;
                (w > 0 && h > 0).then_some((w as usize, h as usize))
            })
        } else {
            None
        };
        let (sensor, rotation) = match &pc.transform {
            Some(t) => (
                Some([t.translation.x, t.translation.y, t.translation.z]),
                Some(quat_to_matrix(
                    t.rotation.w,
                    t.rotation.x,
                    t.rotation.y,
                    t.rotation.z,
                )),
            ),
            // Without a pose, a scan in spherical coordinates or on a row/column grid is in its
            // sensor's frame: the sensor is at the origin.
            None if pc.has_spherical() || pc.has_row_column() => (Some([0.0; 3]), None),
            None => (None, None),
        };
        scans.push(Scan {
            name: pc.name.clone(),
            start,
            len,
            sensor,
            rotation,
            grid,
        });
    }
    attrs.data = data;
    let mut cloud = Cloud::new(Format::E57, positions, attrs, Ty::F64);
    if scans.len() == 1 {
        cloud.grid = scans[0].grid;
    }
    // Keep the scans only when they say something about a sensor or a grid.
    if scans.iter().any(|s| s.sensor.is_some() || s.grid.is_some()) {
        cloud.scans = scans;
    }
    Ok(cloud)
}
