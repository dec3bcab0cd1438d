//! [`read_cloud`]: the CLI's readers over a file's bytes, and the [`LoadedCloud`] they give.

use std::path::Path;
use wasm_bindgen::prelude::*;

/// A point cloud read from a file's bytes by [`read_cloud`].
#[wasm_bindgen]
pub struct LoadedCloud {
    pub(crate) inner: pitsil_io::Cloud,
}

#[wasm_bindgen]
impl LoadedCloud {
    /// Every record's xyz, interleaved, in file order (NaN where a record has no valid point).
    #[wasm_bindgen(getter)]
    pub fn positions(&self) -> Vec<f64> {
        self.inner.positions.iter().flatten().copied().collect()
    }
    /// Number of records.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> u32 {
        self.inner.positions.len() as u32
    }
    /// The records with finite coordinates (the points `pitsil reduce` reduces), xyz
    /// interleaved, in file order.
    ///
    /// ```
    /// let c = pitsil_wasm::read_cloud("a.xyz", b"1 2 3\nnan 0 0\n4 5 6\n").ok().unwrap();
    /// assert_eq!(c.length(), 3);
    /// assert_eq!(c.finite_positions(), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    /// assert_eq!(c.file_indices(), vec![0, 2]);
    /// ```
    #[wasm_bindgen(getter, js_name = finitePositions)]
    pub fn finite_positions(&self) -> Vec<f64> {
        self.finite_records().flat_map(|(_, p)| *p).collect()
    }
    /// The file index (record number) of each point of [`LoadedCloud::finite_positions`]: what
    /// maps a result's indices to the CLI's `--indices`.
    #[wasm_bindgen(getter, js_name = fileIndices)]
    pub fn file_indices(&self) -> Vec<u32> {
        self.finite_records().map(|(i, _)| i as u32).collect()
    }
    /// The format's short name (`ply`, `xyz`, `pcd`, ...).
    #[wasm_bindgen(getter)]
    pub fn format(&self) -> String {
        self.inner.format.name().to_string()
    }
    /// The sensor position stated by the file (PCD `VIEWPOINT`, ...), if any.
    #[wasm_bindgen(getter)]
    pub fn viewpoint(&self) -> Option<Vec<f64>> {
        self.inner.viewpoint().map(|v| v.to_vec())
    }
    /// The file's up axis as `pitsil info` reports it (`"z"` for LAS/LAZ, E57, PTX and KITTI
    /// `.bin`; from the sensor orientation for PCD; `"y"` for the others).
    ///
    /// ```
    /// let c = pitsil_wasm::read_cloud("a.xyz", b"1 2 3\n4 5 6\n").ok().unwrap();
    /// assert_eq!(c.up(), "y");
    /// ```
    #[wasm_bindgen(getter)]
    pub fn up(&self) -> String {
        self.inner.up().as_str().to_string()
    }
}

impl LoadedCloud {
    /// The records whose three coordinates are finite, with their file indices.
    fn finite_records(&self) -> impl Iterator<Item = (usize, &[f64; 3])> {
        self.inner
            .positions
            .iter()
            .enumerate()
            .filter(|(_, p)| p.iter().all(|c| c.is_finite()))
    }
}

/// [`read_cloud`] with Rust errors.
pub fn try_read_cloud(name: &str, bytes: &[u8]) -> Result<pitsil_io::Cloud, String> {
    let path = Path::new(name);
    let format = pitsil_io::Format::from_path(path).ok_or_else(|| {
        format!("{name}: unknown point-cloud format (use .ply, .xyz, .txt, .csv, .pts, .obj, .off, .ptx, .pcd or .bin, optionally .gz)")
    })?;
    let mut opts = pitsil_io::ReadOptions::default();
    if format == pitsil_io::Format::Bin && name.to_ascii_lowercase().ends_with(".pcd.bin") {
        opts.bin_columns = Some(5);
    }
    pitsil_io::read_bytes(path, bytes, format, &opts).map_err(|e| e.to_string())
}

/// Reads a point-cloud file's bytes with the CLI's readers; the format comes from `name`'s
/// extension as in the CLI. Throws the reader's message for a bad file.
#[wasm_bindgen(js_name = readCloud)]
pub fn read_cloud(name: &str, bytes: &[u8]) -> Result<LoadedCloud, JsError> {
    try_read_cloud(name, bytes)
        .map(|inner| LoadedCloud { inner })
        .map_err(|m| JsError::new(&m))
}
