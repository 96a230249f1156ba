//! `envelope`: the standard model's Value over a slice of starts (issue 16), as
//! `dogfight envelope` computes it: the scenario parsed and validated by dogfight-io's
//! `envelope::job_from_toml` (so errors are the CLI's one-line messages), solved and verified
//! by dogfight-core's `study::envelope` on a rayon pool with the GIL released; the results do
//! not depend on the thread count. The cells come back as flat arrays in the order of
//! `envelope.csv` (x fastest), the summary as the text of `summary.json`.

use dogfight_core::study::envelope::{Cell, EnvelopeSolution};
use dogfight_io::envelope::{job_from_toml, read_job, solve_job, EnvelopeJob};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::{array, dict, err};

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(envelope, m)?)?;
    Ok(())
}

/// A Python value (dict, list, tuple, str, bool, int, float) as TOML; `path` names it in
/// errors.
fn to_toml(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v
            .extract()
            .map_err(|_| err(format!("{path}: integer out of range, got {v}")))?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| err(format!("{path}: keys must be strings, got {k}")))?;
            let sub = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            t.insert(key, to_toml(&x, &sub)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (k, x) in v.try_iter()?.enumerate() {
            a.push(to_toml(&x?, &format!("{path}[{k}]"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    let what = if path.is_empty() { "scenario" } else { path };
    Err(err(format!(
        "{what}: cannot be written in TOML, got {}",
        v.get_type().name()?
    )))
}

/// The job of a scenario file's path or of a dict of its tables.
fn job(scenario: &Bound<'_, PyAny>) -> PyResult<EnvelopeJob> {
    if let Ok(d) = scenario.cast::<PyDict>() {
        let text = match to_toml(d.as_any(), "")? {
            toml::Value::Table(t) => toml::to_string(&t).map_err(err)?,
            _ => unreachable!("a dict is a table"),
        };
        return job_from_toml(&text, "<dict>").map_err(err);
    }
    let path: std::path::PathBuf = scenario.extract().map_err(|_| {
        err(format!(
            "scenario: must be a path to a TOML file or a dict of its tables, got {}",
            scenario
                .get_type()
                .name()
                .map_or("?".into(), |n| n.to_string())
        ))
    })?;
    read_job(&path).map_err(err)
}

fn opt(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

fn names<'py>(
    py: Python<'py>,
    cells: &[Cell],
    f: impl Fn(&Cell) -> String,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyList::new(py, cells.iter().map(f))?.into_any())
}

/// The cells as flat arrays (x fastest), the laws, the summary (the text of summary.json,
/// with the timings).
fn result<'py>(
    py: Python<'py>,
    job: &EnvelopeJob,
    s: &EnvelopeSolution,
    summary_text: String,
) -> PyResult<Bound<'py, PyDict>> {
    let p = &job.problem;
    let n = s.cells.len();
    let l = s.laws.len();
    let axis = |a: &dogfight_core::study::envelope::Axis| -> Vec<f64> {
        (0..a.n).map(|i| a.at(i)).collect()
    };
    let ext = |c: &Cell| c.extremal;
    let mut terminal = Vec::with_capacity(7 * n);
    let mut laws = Vec::with_capacity(l * n);
    let mut losses = Vec::with_capacity(6 * l * n);
    for c in &s.cells {
        match ext(c) {
            Some(e) => terminal.extend(e.terminal),
            None => terminal.extend([f64::NAN; 7]),
        }
        laws.extend(c.laws.iter().map(|t| opt(*t)));
        for k in 0..l {
            let x = c.losses.get(k).copied().flatten();
            losses.extend([
                opt(x.and_then(|x| x.pursuer_loss)),
                opt(x.and_then(|x| x.evader_loss)),
                opt(x.and_then(|x| x.pursuer_time)),
                opt(x.and_then(|x| x.evader_time)),
                opt(x.map(|x| x.pursuer_fallback)),
                opt(x.map(|x| x.evader_fallback)),
            ]);
        }
    }
    let ints = |f: &dyn Fn(&Cell) -> i64| -> Vec<i64> { s.cells.iter().map(f).collect() };
    let floats = |f: &dyn Fn(&Cell) -> f64| -> Vec<f64> { s.cells.iter().map(f).collect() };
    dict(
        py,
        vec![
            ("x", PyArray1::from_vec(py, axis(p.x())).into_any()),
            ("y", PyArray1::from_vec(py, axis(p.y())).into_any()),
            (
                "cell_x",
                PyArray1::from_vec(py, floats(&|c| c.x)).into_any(),
            ),
            (
                "cell_y",
                PyArray1::from_vec(py, floats(&|c| c.y)).into_any(),
            ),
            (
                "class",
                names(py, &s.cells, |c| c.class.name().to_string())?,
            ),
            (
                "value",
                PyArray1::from_vec(py, floats(&|c| opt(c.value()))).into_any(),
            ),
            (
                "folds",
                PyArray1::from_vec(py, ints(&|c| ext(c).map_or(-1, |e| e.folds as i64))).into_any(),
            ),
            ("s", array(py, terminal, &[n, 7])?),
            (
                "method",
                names(py, &s.cells, |c| {
                    ext(c).map_or(String::new(), |e| e.method.name().to_string())
                })?,
            ),
            (
                "wave",
                PyArray1::from_vec(py, ints(&|c| ext(c).map_or(-1, |e| e.wave as i64))).into_any(),
            ),
            (
                "reason",
                names(py, &s.cells, |c| c.reason.clone().unwrap_or_default())?,
            ),
            (
                "capturing_law",
                names(py, &s.cells, |c| {
                    c.evidence
                        .as_ref()
                        .and_then(|v| v.capturing.as_ref())
                        .map_or(String::new(), |(l, _)| l.clone())
                })?,
            ),
            ("laws", PyList::new(py, &s.laws)?.into_any()),
            ("law_times", array(py, laws, &[n, l])?),
            ("losses", array(py, losses, &[n, l, 6])?),
            (
                "vectogram",
                PyArray1::from_vec(py, floats(&|c| opt(c.vectogram))).into_any(),
            ),
            ("summary", summary_text.into_pyobject(py)?.into_any()),
        ],
    )
}

/// `dogfight envelope --scenario FILE` without the files: the slice's cells and summary.
#[pyfunction]
#[pyo3(signature = (scenario, threads=None))]
fn envelope<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let job = job(scenario)?;
    if threads == Some(0) {
        return Err(err("threads: must be at least 1"));
    }
    let run = py.detach(|| solve_job(&job, threads)).map_err(err)?;
    let sol = &run.solution;
    let doc = dogfight_io::envelope::summary_with_timings(&job, &run);
    let text = serde_json::to_string(&doc).map_err(err)?;
    result(py, &job, sol, text)
}
