//! The native module `pitsil._pitsil`: a thin PyO3 layer over `pitsil-core` and `pitsil-io`.
//!
//! Every function takes C-contiguous `float64` arrays of shape (N, 3) that the Python package
//! (`python/pitsil/__init__.py`) has already checked and converted (shape, dtype, finiteness,
//! naming the first bad row), copies them, releases the GIL while the core works, and returns
//! numpy arrays. Errors become Python exceptions: bad input `ValueError`, unreadable files
//! `ValueError`/`OSError`, a cancelled reduction `pitsil.Cancelled`, internal failures
//! `RuntimeError`. Nothing here can panic on input.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pitsil_core::hull::{HullBuilder, HullError};
use pitsil_core::{DVec3, Inversion, OperatorError, ReduceError};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

mod reduce;

/// A Python exception for a hull failure: `RuntimeError` for a bug, `ValueError` otherwise.
fn hull_err(e: HullError) -> PyErr {
    match e {
        HullError::Internal(_) => PyRuntimeError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn operator_err(e: OperatorError) -> PyErr {
    match e {
        OperatorError::Hull(h) => hull_err(h),
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn reduce_err(e: ReduceError) -> PyErr {
    match e {
        ReduceError::Operator(o) => operator_err(o),
        ReduceError::BadOption(_) => PyValueError::new_err(e.to_string()),
        ReduceError::Cancelled => reduce::Cancelled::new_err(e.to_string()),
    }
}

fn io_err(e: pitsil_io::IoError) -> PyErr {
    if e.is_bad_input() {
        PyValueError::new_err(e.to_string())
    } else {
        PyOSError::new_err(e.to_string())
    }
}

/// Copies an (N, 3) float64 array (checked by the Python layer; checked again here) into points.
fn points_of(a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<DVec3>> {
    let shape = a.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "points must have shape (N, 3), got {shape:?}"
        )));
    }
    if shape[0] >= u32::MAX as usize {
        return Err(PyValueError::new_err(format!(
            "{} points is more than the 4,294,967,294 pitsil indexes",
            shape[0]
        )));
    }
    let view = a.as_array();
    Ok(view
        .rows()
        .into_iter()
        .map(|r| DVec3::new(r[0], r[1], r[2]))
        .collect())
}

fn point3(what: &str, p: [f64; 3]) -> PyResult<DVec3> {
    let v = DVec3::from_array(p);
    if !v.is_finite() {
        return Err(PyValueError::new_err(format!(
            "{what} must be three finite numbers, got {p:?}"
        )));
    }
    Ok(v)
}

fn indices<'py>(py: Python<'py>, v: Vec<u32>) -> Bound<'py, PyArray1<u32>> {
    v.into_pyarray(py)
}

/// Visible indices (hidden point removal) from `viewpoint`: exponential inversion with `gamma`,
/// spherical flipping with `radius`, or, when both are None, the visible set `reduce` takes with
/// the automatic γv (`pitsil_core::reduce::auto_visible`).
#[pyfunction]
#[pyo3(signature = (points, viewpoint, gamma=None, radius=None))]
fn hpr<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    viewpoint: [f64; 3],
    gamma: Option<f64>,
    radius: Option<f64>,
) -> PyResult<Bound<'py, PyArray1<u32>>> {
    let pts = points_of(&points)?;
    let vp = point3("viewpoint", viewpoint)?;
    if gamma.is_some() && radius.is_some() {
        return Err(PyValueError::new_err("give gamma or radius, not both"));
    }
    let v = py
        .detach(|| match (radius, gamma) {
            (Some(radius), _) => pitsil_core::hpr(&pts, vp, Inversion::SphericalFlip { radius }),
            (None, Some(gamma)) => pitsil_core::hpr(&pts, vp, Inversion::Exponential { gamma }),
            // The visible set `reduce` takes (on a noisy cloud, varied by the γ field).
            (None, None) => pitsil_core::reduce::auto_visible(&pts, vp).map(|(_, v)| v),
        })
        .map_err(operator_err)?;
    Ok(indices(py, v))
}

/// Indices of the points occluding `target` (target point occlusion, 0 < gamma < 1).
#[pyfunction]
fn tpo<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    target: [f64; 3],
    gamma: f64,
) -> PyResult<Bound<'py, PyArray1<u32>>> {
    let pts = points_of(&points)?;
    let t = point3("target", target)?;
    let v = py
        .detach(|| pitsil_core::tpo(&pts, t, gamma))
        .map_err(operator_err)?;
    Ok(indices(py, v))
}

/// The automatic γv of `points` seen from `viewpoint` (what `hpr` and `reduce` use by default).
#[pyfunction]
fn auto_gamma(py: Python<'_>, points: PyReadonlyArray2<'_, f64>, viewpoint: [f64; 3]) -> PyResult<f64> {
    let pts = points_of(&points)?;
    let vp = point3("viewpoint", viewpoint)?;
    Ok(py.detach(|| pitsil_core::gamma::auto_gamma(&pts, vp)))
}

/// Exact hull vertices (ascending), and the outward triangles (M, 3) when asked for.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn hull<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    triangles: bool,
) -> PyResult<(Bound<'py, PyArray1<u32>>, Option<Bound<'py, PyArray2<u32>>>)> {
    let mut pts = points_of(&points)?;
    let h = py
        .detach(|| HullBuilder::new().build_in_place(&mut pts, triangles))
        .map_err(hull_err)?;
    let tri = if triangles {
        let flat: Vec<u32> = h.triangles.iter().flatten().copied().collect();
        let a = Array2::from_shape_vec((h.triangles.len(), 3), flat)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Some(a.into_pyarray(py))
    } else {
        None
    };
    Ok((indices(py, h.vertices), tri))
}

/// The viewpoint of a view around the bounding box of the finite rows (`pitsil reduce --view`).
#[pyfunction]
fn view_point(
    positions: PyReadonlyArray2<'_, f64>,
    azimuth: f64,
    elevation: f64,
    distance: f64,
    up: &str,
) -> PyResult<[f64; 3]> {
    let up: pitsil_io::UpAxis = up
        .parse()
        .map_err(|e: pitsil_io::ParseUpAxisError| PyValueError::new_err(format!("up: {e}")))?;
    let pts = points_of(&positions)?;
    pitsil_io::view_point(pts.iter().map(|p| p.to_array()), azimuth, elevation, distance, up).ok_or_else(
        || {
            PyValueError::new_err(format!(
                "no viewpoint for azimuth {azimuth}, elevation {elevation}, distance {distance}: \
             the distance must be a finite number > 0, some point must be finite, and the \
             viewpoint must lie within the range of f64"
            ))
        },
    )
}

/// Reads a point-cloud file: a dict with `points` (N, 3), `attributes`, `scans`, `format`,
/// `grid`, `viewpoint`, `up` and `range_data`.
#[pyfunction]
fn read(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let cloud = py
        .detach(|| pitsil_io::read(&path, &pitsil_io::ReadOptions::default()))
        .map_err(io_err)?;
    let n = cloud.len();
    let flat: Vec<f64> = cloud.positions.iter().flatten().copied().collect();
    let pts = Array2::from_shape_vec((n, 3), flat).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let attrs = PyDict::new(py);
    for name in cloud.attribute_names() {
        if let Some(v) = cloud.attribute_values(&name) {
            attrs.set_item(&name, v.into_pyarray(py))?;
        }
    }
    let scans = cloud
        .scans
        .iter()
        .map(|s| {
            let d = PyDict::new(py);
            d.set_item("name", s.name.clone())?;
            d.set_item("start", s.start)?;
            d.set_item("stop", s.start + s.len)?;
            d.set_item("sensor", s.sensor)?;
            d.set_item("rotation", s.rotation)?;
            d.set_item("grid", s.grid)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let d = PyDict::new(py);
    d.set_item("points", pts.into_pyarray(py))?;
    d.set_item("attributes", attrs)?;
    d.set_item("scans", scans)?;
    d.set_item("format", cloud.format.name())?;
    d.set_item("grid", cloud.grid)?;
    d.set_item("viewpoint", cloud.viewpoint())?;
    d.set_item("up", cloud.up().as_str())?;
    d.set_item("range_data", cloud.is_range_data())?;
    Ok(d)
}

/// Writes points and float64 attribute columns (one value per point) in the CLI's output formats.
#[pyfunction]
#[pyo3(signature = (path, points, names, columns, ascii=false))]
fn write(
    py: Python<'_>,
    path: PathBuf,
    points: PyReadonlyArray2<'_, f64>,
    names: Vec<String>,
    columns: Vec<PyReadonlyArray1<'_, f64>>,
    ascii: bool,
) -> PyResult<()> {
    let pts = points_of(&points)?;
    let n = pts.len();
    if names.len() != columns.len() {
        return Err(PyValueError::new_err("one name per attribute column"));
    }
    let mut cols = Vec::with_capacity(columns.len());
    for (name, c) in names.into_iter().zip(&columns) {
        let v = c.as_array().to_vec();
        if v.len() != n {
            return Err(PyValueError::new_err(format!(
                "attribute '{name}' has {} values for {n} points",
                v.len()
            )));
        }
        cols.push((name, v));
    }
    let rows: Vec<[f64; 3]> = pts.iter().map(|p| p.to_array()).collect();
    let opts = pitsil_io::WriteOptions { format: None, ascii };
    py.detach(|| {
        let format = pitsil_io::Format::from_path(&path).unwrap_or(pitsil_io::Format::Ply);
        let cloud = pitsil_io::Cloud::from_columns(format, rows, cols);
        let all: Vec<u32> = (0..n as u32).collect();
        pitsil_io::write(&path, &cloud, &all, &[], &opts)
    })
    .map_err(io_err)
}

/// The native part of the `pitsil` package (use `pitsil`, not this module).
#[pymodule]
fn _pitsil(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(hpr, m)?)?;
    m.add_function(wrap_pyfunction!(tpo, m)?)?;
    m.add_function(wrap_pyfunction!(auto_gamma, m)?)?;
    m.add_function(wrap_pyfunction!(hull, m)?)?;
    m.add_class::<reduce::Reducer>()?;
    m.add_class::<reduce::CancelToken>()?;
    m.add("Cancelled", m.py().get_type::<reduce::Cancelled>())?;
    m.add_function(wrap_pyfunction!(view_point, m)?)?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(write, m)?)?;
    m.add("DEFAULT_VIEW_DISTANCE", pitsil_io::DEFAULT_VIEW_DISTANCE)?;
    Ok(())
}
