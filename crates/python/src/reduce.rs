//! The reduction's bindings: the `Reducer` class over `pitsil_core::reduce::CloudReducer`
//! (`pitsil.reduce` and `pitsil.preview` are a reducer's first call), and `CancelToken`.

use crate::{point3, points_of, reduce_err};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pitsil_core::cancel::CancelToken as CoreToken;
use pitsil_core::progressive::Preview;
use pitsil_core::reduce::{CloudReducer, Control};
use pitsil_core::{GammaChoice, Level, ReduceOptions, Reduction};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn levels(what: &str, e: Vec<f64>, tones: Vec<f64>) -> PyResult<Vec<Level>> {
    if e.len() != tones.len() {
        return Err(PyValueError::new_err(format!(
            "{what}: {} divisors but {} tones: give one tone per level",
            e.len(),
            tones.len()
        )));
    }
    Ok(e.into_iter().zip(tones).map(|(e, t)| Level::new(e, t)).collect())
}

/// The package's keyword arguments of a reduction, checked by `pitsil._reduce_options`, as one
/// tuple: `(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range)`.
#[derive(FromPyObject)]
pub(crate) struct OptionArgs(Option<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, u64, bool);

/// The options of the package's keyword arguments, validated.
fn options(args: OptionArgs) -> PyResult<ReduceOptions> {
    let OptionArgs(gamma_v, pit_e, tones, sil_e, sil_tones, seed, range) = args;
    let options = ReduceOptions {
        gamma_v: gamma_v.map_or(GammaChoice::Auto, GammaChoice::Fixed),
        pit_levels: levels("pit_e/tones", pit_e, tones)?,
        sil_levels: levels("sil_e/sil_tones", sil_e, sil_tones)?,
        seed,
        range,
        ..ReduceOptions::default()
    };
    options.validate().map_err(reduce_err)?;
    Ok(options)
}

create_exception!(
    _pitsil,
    Cancelled,
    PyException,
    "A reduction stopped because its CancelToken was cancelled (see ``pitsil.Cancelled``)."
);

/// A flag that stops the reductions given it (`pitsil.CancelToken`).
#[pyclass(module = "pitsil._pitsil", frozen)]
pub(crate) struct CancelToken(CoreToken);

#[pymethods]
impl CancelToken {
    #[new]
    fn new() -> Self {
        CancelToken(CoreToken::new())
    }

    fn cancel(&self) {
        self.0.cancel();
    }

    fn is_cancelled(&self) -> bool {
        self.0.is_cancelled()
    }
}

/// The core's token of an optional `CancelToken`, to move into the work that releases the GIL.
fn token_of(cancel: Option<PyRef<'_, CancelToken>>) -> Option<CoreToken> {
    cancel.map(|t| t.0.clone())
}

/// The `Control` of a call: no progress callback, the token if any.
fn control(token: Option<&CoreToken>) -> Control<'_> {
    Control {
        cancel: token,
        ..Control::default()
    }
}

/// A subsample factor of at least 1.
fn factor_of(factor: usize) -> PyResult<usize> {
    if factor == 0 {
        return Err(PyValueError::new_err("factor must be an integer >= 1, got 0"));
    }
    Ok(factor)
}

/// The fields of a `Reduction` as a dict.
fn reduction_dict<'py>(py: Python<'py>, r: Reduction) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("selected", r.selected_indices.into_pyarray(py))?;
    d.set_item("visible", r.visible.into_pyarray(py))?;
    d.set_item("pit_level", r.pit_level.into_pyarray(py))?;
    d.set_item("sil_level", r.sil_level.into_pyarray(py))?;
    d.set_item("gamma_v", r.gamma_v)?;
    d.set_item("pit_counts", r.pit_counts)?;
    d.set_item("sil_counts", r.sil_counts)?;
    Ok(d)
}

/// The fields of a `Preview` as a dict (its reduction as a dict of its own).
fn preview_dict<'py>(py: Python<'py>, p: Preview) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("subsample", p.subsample.into_pyarray(py))?;
    d.set_item("selected", p.selected_indices.into_pyarray(py))?;
    d.set_item("reduction", reduction_dict(py, p.reduction)?)?;
    Ok(d)
}

/// One cloud reduced from successive viewpoints, with what does not depend on the view kept
/// between calls (`pitsil.Reducer`).
#[pyclass(module = "pitsil._pitsil")]
pub(crate) struct Reducer {
    inner: CloudReducer<'static>,
}

#[pymethods]
impl Reducer {
    #[new]
    fn new(points: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        Ok(Reducer {
            inner: CloudReducer::from_vec(points_of(&points)?),
        })
    }

    fn __len__(&self) -> usize {
        self.inner.points().len()
    }

    /// A copy of the points as an (N, 3) array (for pickling).
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let points = self.inner.points();
        let flat: Vec<f64> = points.iter().flat_map(|p| p.to_array()).collect();
        flat.into_pyarray(py).reshape([points.len(), 3])
    }

    fn reduce<'py>(
        &mut self,
        py: Python<'py>,
        viewpoint: [f64; 3],
        options: OptionArgs,
        cancel: Option<PyRef<'py, CancelToken>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let vp = point3("viewpoint", viewpoint)?;
        let o = self::options(options)?;
        let token = token_of(cancel);
        let inner = &mut self.inner;
        let r = py
            .detach(|| inner.reduce_with(vp, &o, &control(token.as_ref())))
            .map_err(reduce_err)?;
        reduction_dict(py, r)
    }

    fn preview<'py>(
        &mut self,
        py: Python<'py>,
        viewpoint: [f64; 3],
        factor: usize,
        options: OptionArgs,
        cancel: Option<PyRef<'py, CancelToken>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let vp = point3("viewpoint", viewpoint)?;
        let factor = factor_of(factor)?;
        let o = self::options(options)?;
        let token = token_of(cancel);
        let inner = &mut self.inner;
        let p = py
            .detach(|| inner.preview_with(vp, &o, factor, &control(token.as_ref())))
            .map_err(reduce_err)?;
        preview_dict(py, p)
    }
}
