//! [`Reduction`]: a reduction's labels and selection as typed arrays.

use wasm_bindgen::prelude::*;

/// Bit of [`Reduction::labels`]: the point is visible (in `V`).
pub const LABEL_VISIBLE: u8 = 1;
/// Bit of [`Reduction::labels`]: the point is in some pit level.
pub const LABEL_PIT: u8 = 2;
/// Bit of [`Reduction::labels`]: the point is in some silhouette level.
pub const LABEL_SIL: u8 = 4;
/// Bit of [`Reduction::labels`]: the point is selected.
pub const LABEL_SELECTED: u8 = 8;

/// The result of a reduction: per-point labels (one byte per point) and the selection.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Reduction {
    pub(crate) inner: pitsil_core::Reduction,
}

impl Reduction {
    /// The core's result.
    pub fn core(&self) -> &pitsil_core::Reduction {
        &self.inner
    }
}

fn to_u32(v: &[usize]) -> Vec<u32> {
    v.iter().map(|&c| c as u32).collect()
}

#[wasm_bindgen]
impl Reduction {
    /// γv actually used.
    #[wasm_bindgen(getter, js_name = gammaV)]
    pub fn gamma_v(&self) -> f64 {
        self.inner.gamma_v
    }
    /// 1 where the point is in `V`, else 0.
    #[wasm_bindgen(getter)]
    pub fn visible(&self) -> Vec<u8> {
        self.inner.visible.iter().map(|&b| b as u8).collect()
    }
    /// Smallest pit level (1-based) holding the point, 0 if none.
    #[wasm_bindgen(getter, js_name = pitLevel)]
    pub fn pit_level(&self) -> Vec<u8> {
        self.inner.pit_level.clone()
    }
    /// Smallest silhouette level (1-based) holding the point, 0 if none.
    #[wasm_bindgen(getter, js_name = silLevel)]
    pub fn sil_level(&self) -> Vec<u8> {
        self.inner.sil_level.clone()
    }
    /// 1 where the point is selected, else 0.
    #[wasm_bindgen(getter)]
    pub fn selected(&self) -> Vec<u8> {
        self.inner.selected.iter().map(|&b| b as u8).collect()
    }
    /// Packed labels, one byte per point: bit 0 visible, bit 1 pit, bit 2 silhouette,
    /// bit 3 selected.
    #[wasm_bindgen(getter)]
    pub fn labels(&self) -> Vec<u8> {
        let r = &self.inner;
        (0..r.visible.len())
            .map(|i| {
                (if r.visible[i] { LABEL_VISIBLE } else { 0 })
                    | (if r.pit_level[i] > 0 { LABEL_PIT } else { 0 })
                    | (if r.sil_level[i] > 0 { LABEL_SIL } else { 0 })
                    | (if r.selected[i] { LABEL_SELECTED } else { 0 })
            })
            .collect()
    }
    /// Indices of the selected points, ascending.
    #[wasm_bindgen(getter, js_name = selectedIndices)]
    pub fn selected_indices(&self) -> Vec<u32> {
        self.inner.selected_indices.clone()
    }
    /// Number of points in `V`.
    #[wasm_bindgen(getter, js_name = visibleCount)]
    pub fn visible_count(&self) -> u32 {
        self.inner.visible_count() as u32
    }
    /// Number of selected points.
    #[wasm_bindgen(getter, js_name = selectedCount)]
    pub fn selected_count(&self) -> u32 {
        self.inner.selected_indices.len() as u32
    }
    /// Size of each pit level's set (before tones).
    #[wasm_bindgen(getter, js_name = pitCounts)]
    pub fn pit_counts(&self) -> Vec<u32> {
        to_u32(&self.inner.pit_counts)
    }
    /// Size of each silhouette level's set (before tones).
    #[wasm_bindgen(getter, js_name = silCounts)]
    pub fn sil_counts(&self) -> Vec<u32> {
        to_u32(&self.inner.sil_counts)
    }
    /// Kept points per pit level.
    #[wasm_bindgen(getter, js_name = pitKept)]
    pub fn pit_kept(&self) -> Vec<u32> {
        to_u32(&self.inner.pit_kept)
    }
    /// Kept points per silhouette level.
    #[wasm_bindgen(getter, js_name = silKept)]
    pub fn sil_kept(&self) -> Vec<u32> {
        to_u32(&self.inner.sil_kept)
    }
}
