//! Building a cloud from per-point columns (what callers that hold arrays, such as the Python
//! package, write with [`crate::write`]).

use crate::attributes::{Attrs, Ty};
use crate::cloud::Cloud;
use crate::Format;

impl Cloud {
    /// A cloud of `positions` with per-point attribute columns `(name, values)`, one value per
    /// position (a shorter column is padded with 0, extra values are ignored). Colour columns
    /// (`red`, `green`, `blue`, `alpha`, `r`, `g`, `b`, `a`) whose values are all integers in
    /// 0..=255 are stored as `u8`, every other column as `f64`. `format` is only the format
    /// reported by [`Cloud::info`].
    ///
    /// ```
    /// use pitsil_io::{Cloud, Format};
    /// let c = Cloud::from_columns(
    ///     Format::Ply,
    ///     vec![[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]],
    ///     vec![("intensity".to_string(), vec![0.5, 7.0])],
    /// );
    /// assert_eq!(c.attribute_names(), ["intensity"]);
    /// assert_eq!(c.attribute_values("intensity"), Some(vec![0.5, 7.0]));
    /// ```
    pub fn from_columns(format: Format, positions: Vec<[f64; 3]>, columns: Vec<(String, Vec<f64>)>) -> Cloud {
        let n = positions.len();
        let (names, values): (Vec<String>, Vec<Vec<f64>>) = columns.into_iter().unzip();
        Cloud::new(format, positions, Attrs::from_columns(names, values, n), Ty::F64)
    }
}
