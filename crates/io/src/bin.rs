//! Raw float32 records (KITTI velodyne `.bin`: x, y, z, intensity; nuScenes `.pcd.bin`: five
//! columns).

use crate::attributes::{Attrs, Ty};
use crate::cloud::Cloud;
use crate::error::{Fail, PResult};
use crate::Format;

/// Reads raw float32 records (KITTI velodyne `.bin`: x, y, z, intensity).
pub(crate) fn read_bin(bytes: &[u8], columns: usize) -> PResult<Cloud> {
    if columns < 3 {
        return Err(Fail::bad(format!(
            "raw float32 layout needs at least 3 columns, got {columns}"
        )));
    }
    let rec = columns
        .checked_mul(4)
        .ok_or_else(|| Fail::bad("too many columns"))?;
    if !bytes.len().is_multiple_of(rec) {
        return Err(Fail::bad(format!(
            "file size {} is not a multiple of {rec} bytes ({columns} float32 columns); set the column count (bin_columns)",
            bytes.len()
        )));
    }
    let n = bytes.len() / rec;
    let names: Vec<String> = match columns {
        4 => vec!["intensity".into()],
        5 => vec!["intensity".into(), "ring".into()],
        6 => vec!["red".into(), "green".into(), "blue".into()],
        _ => (3..columns).map(|k| format!("field_{k}")).collect(),
    };
    let mut attrs = Attrs::default();
    for nm in names {
        attrs.push_field(nm, Ty::F32);
    }
    let mut positions = Vec::with_capacity(n);
    let mut data = Vec::with_capacity(n * (rec - 12));
    for r in bytes.chunks_exact(rec) {
        let f = |k: usize| f32::from_le_bytes([r[k], r[k + 1], r[k + 2], r[k + 3]]) as f64;
        positions.push([f(0), f(4), f(8)]);
        data.extend_from_slice(&r[12..]);
    }
    attrs.data = data;
    Ok(Cloud::new(Format::Bin, positions, attrs, Ty::F32))
}
