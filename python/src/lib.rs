//! `dogfight._core`: the Rust side of the `dogfight` Python package.
//!
//! Thin glue over dogfight-core: each function validates its arguments with the core's own
//! checks (so errors carry the core's one-line messages, the same the CLI prints), runs the
//! core solver, and hands back plain dicts of NumPy arrays; the Python package wraps them in
//! result classes (`python/dogfight/_results.py`). Batched calls release the GIL and run in
//! parallel (rayon), each item independent, results in input order.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

mod api;
mod batch;
mod env;
mod envelope;
mod value;

create_exception!(
    _core,
    Error,
    PyValueError,
    "Bad input to a dogfight solver: the message names the field and the reason (the same \
     one-line message as the dogfight command line)."
);

/// The core error as `dogfight.Error` (a `ValueError`).
pub(crate) fn err(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}

/// A C-contiguous f64 array of `dims` from row-major data.
pub(crate) fn array<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    dims: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray1::from_vec(py, data);
    Ok(a.reshape(dims.to_vec())?.into_any())
}

/// Flight columns of the CLI's CSV and JSON: x, y, z, vx, vy, vz, v, gamma, chi.
pub(crate) fn flight_row(f: &dogfight_core::Flight) -> [f64; 9] {
    let v = f.velocity();
    [
        f.pos[0], f.pos[1], f.pos[2], v[0], v[1], v[2], f.speed, f.gamma, f.chi,
    ]
}

/// A list of (key, value) into a dict.
pub(crate) fn dict<'py>(
    py: Python<'py>,
    items: Vec<(&str, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in items {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// Reads an (N, 7) array of terminal parameters.
pub(crate) fn rows7(a: &PyReadonlyArray2<'_, f64>, name: &str) -> PyResult<Vec<[f64; 7]>> {
    let v = a.as_array();
    if v.ncols() != 7 {
        return Err(err(format!(
            "{name}: must have shape (N, 7) (S1..S7 per row), got ({}, {})",
            v.nrows(),
            v.ncols()
        )));
    }
    Ok(v.rows()
        .into_iter()
        .map(|r| core::array::from_fn(|k| r[k]))
        .collect())
}

/// Reads an (N,) array.
pub(crate) fn vec1(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    api::register(m)?;
    batch::register(m)?;
    env::register(m)?;
    envelope::register(m)?;
    Ok(())
}
