//! The batched and grid functions: backward_batch (`dogfight sweep backward` on given
//! terminal parameters), random_terminals (the sweep's random design) and capture_region
//! (`dogfight capture-region`'s classification), in parallel with the GIL released.

use dogfight_core::kind::{capture_margin, classify, Axis, KindParams, Reduced};
use dogfight_core::model::{ModelKind, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::BackwardOptions;
use dogfight_core::sweep::{self, BackwardSummary, Design, Draw, TerminalRanges};
use dogfight_core::{GameParams, TerminalParams};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use crate::api::{game, kind};
use crate::{array, dict, err, rows7, vec1};

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(backward_batch, m)?)?;
    m.add_function(wrap_pyfunction!(random_terminals, m)?)?;
    m.add_function(wrap_pyfunction!(capture_region, m)?)?;
    Ok(())
}

fn summarise(kind: ModelKind, p: &GameParams, draw: Draw, duration: f64) -> BackwardSummary {
    let (r, o) = (p.capture_radius, BackwardOptions::default());
    match kind {
        ModelKind::Standard => sweep::backward_summary(|_| Standard::new(p), draw, r, duration, &o),
        ModelKind::ZeroG => {
            sweep::backward_summary(|t| ZeroG::from_terminal(p, t), draw, r, duration, &o)
        }
        ModelKind::Vectogram => {
            sweep::backward_summary(|t| Vectogram::from_terminal(p, t), draw, r, duration, &o)
        }
    }
}

/// Runs `f` over 0..n on `threads` workers (None: rayon's global pool) with the GIL
/// released; results in input order.
pub(crate) fn par_map<T: Send>(
    py: Python<'_>,
    n: usize,
    threads: Option<usize>,
    f: impl Fn(usize) -> T + Sync + Send,
) -> PyResult<Vec<T>> {
    let pool = match threads {
        Some(0) => return Err(err("threads: must be at least 1")),
        Some(k) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .map_err(err)?,
        ),
        None => None,
    };
    Ok(py.detach(|| {
        let run = || (0..n).into_par_iter().map(&f).collect::<Vec<T>>();
        match &pool {
            Some(p) => p.install(run),
            None => run(),
        }
    }))
}

/// `dogfight sweep backward` on given terminal parameters: one summary row per trajectory.
#[pyfunction]
#[pyo3(signature = (terminals, durations, model="standard", clmax=0.75, threads=None))]
fn backward_batch<'py>(
    py: Python<'py>,
    terminals: PyReadonlyArray2<'py, f64>,
    durations: PyReadonlyArray1<'py, f64>,
    model: &str,
    clmax: f64,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = kind(model)?;
    let params = game(clmax)?;
    let rows = rows7(&terminals, "terminals")?;
    let d = vec1(&durations);
    if d.len() != rows.len() {
        return Err(err(format!(
            "duration: must be a number or an array of one per row ({} rows), got {} values",
            rows.len(),
            d.len()
        )));
    }
    for (i, row) in rows.iter().enumerate() {
        for (k, v) in row.iter().enumerate() {
            if !v.is_finite() {
                return Err(err(format!(
                    "terminals[{i}].s{}: must be a finite number, got {v}",
                    k + 1
                )));
            }
        }
        if !(d[i].is_finite() && d[i] > 0.0) {
            return Err(err(format!(
                "duration[{i}]: must be positive, got {}",
                d[i]
            )));
        }
    }
    let r = params.capture_radius;
    let out = par_map(py, rows.len(), threads, |i| {
        let t = TerminalParams::new(rows[i]);
        let draw = if t.validate().is_ok() && t.terminal_state(r).check_usable().is_ok() {
            Draw::Usable(t)
        } else {
            Draw::NotUsable(t)
        };
        summarise(kind, &params, draw, d[i])
    })?;
    summaries(py, &out)
}

fn summaries<'py>(py: Python<'py>, out: &[BackwardSummary]) -> PyResult<Bound<'py, PyDict>> {
    let n = out.len();
    let nan = f64::NAN;
    let mut terminal = Vec::with_capacity(7 * n);
    let mut start = Vec::with_capacity(12 * n);
    let (mut dur, mut hmax, mut pd, mut ed, mut ent, mut rhs) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let stop = PyList::empty(py);
    for s in out {
        terminal.extend(s.terminal.map_or([nan; 7], |t| t.to_array()));
        for who in 0..2 {
            let v = s.start.map_or([nan; 6], |f| {
                let a = &f[who];
                [a.pos[0], a.pos[1], a.pos[2], a.speed, a.gamma, a.chi]
            });
            start.extend(v);
        }
        dur.push(s.duration);
        stop.append(s.stop)?;
        hmax.push(s.invariants.map_or(nan, |v| v.hamiltonian_max_abs));
        pd.push(s.invariants.map_or(nan, |v| v.pursuer_hamiltonian_drift));
        ed.push(s.invariants.map_or(nan, |v| v.evader_hamiltonian_drift));
        ent.push(s.entered_capture_sphere.unwrap_or(nan));
        rhs.push(s.n_rhs as i64);
    }
    dict(
        py,
        vec![
            ("terminal", array(py, terminal, &[n, 7])?),
            ("duration", PyArray1::from_vec(py, dur).into_any()),
            ("stop", stop.into_any()),
            ("start", array(py, start, &[n, 2, 6])?),
            (
                "hamiltonian_max_abs",
                PyArray1::from_vec(py, hmax).into_any(),
            ),
            (
                "pursuer_hamiltonian_drift",
                PyArray1::from_vec(py, pd).into_any(),
            ),
            (
                "evader_hamiltonian_drift",
                PyArray1::from_vec(py, ed).into_any(),
            ),
            (
                "entered_capture_sphere",
                PyArray1::from_vec(py, ent).into_any(),
            ),
            ("rhs_evaluations", PyArray1::from_vec(py, rhs).into_any()),
        ],
    )
}

/// Rows 0..n of the sweep's random design with `seed` (`sweep backward --random n --seed
/// seed`): S1..S7 uniform over the default ranges, restricted to the usable part. A row
/// without a usable draw is NaN.
#[pyfunction]
#[pyo3(signature = (n, seed=1))]
fn random_terminals<'py>(py: Python<'py>, n: u64, seed: u64) -> PyResult<Bound<'py, PyAny>> {
    let ranges = TerminalRanges::default();
    let r = GameParams::default().capture_radius;
    let design = Design::Random { n, seed };
    let rows = par_map(py, n as usize, None, |i| {
        match design.draw(&ranges, i as u64, r) {
            Draw::Usable(t) | Draw::NotUsable(t) => t.to_array(),
            Draw::NoUsableDraw => [f64::NAN; 7],
        }
    })?;
    array(py, rows.concat(), &[n as usize, 7])
}

/// The vectogram game of kind (Eq. 6-95) over a grid of reduced starts (rho, v_r, v_t).
#[pyfunction]
#[pyo3(signature = (fp, fe, radius, rho, v_r, v_t))]
fn capture_region<'py>(
    py: Python<'py>,
    fp: f64,
    fe: f64,
    radius: f64,
    rho: (f64, f64, usize),
    v_r: (f64, f64, usize),
    v_t: (f64, f64, usize),
) -> PyResult<Bound<'py, PyDict>> {
    let p = KindParams::from_forces(radius, fp, fe).map_err(err)?;
    let ax = |name: &str, a: (f64, f64, usize)| Axis::new(name, a.0, a.1, a.2).map_err(err);
    let (ra, va, ta) = (ax("rho", rho)?, ax("v_r", v_r)?, ax("v_t", v_t)?);
    // rho > 0, v_t >= 0 and a bounded number of cells (counted without overflow), named as
    // this function's arguments.
    let axes = [ra, va, ta];
    dogfight_core::study::capture_region::check_axes(&axes).map_err(|e| {
        err(e.with_field_name(|f| match f {
            "grid.rho" => "rho".into(),
            "grid.vr" => "v_r".into(),
            "grid.vt" => "v_t".into(),
            other => other.replace("grid", "rho, v_r, v_t"),
        }))
    })?;
    let n = ra.n * va.n * ta.n;
    let cells = par_map(py, n, None, |k| {
        let (i, j, l) = (k / (va.n * ta.n), (k / ta.n) % va.n, k % ta.n);
        let s = Reduced::new(ra.at(i), va.at(j), ta.at(l));
        let c = classify(&p, &s);
        let margin = if p.d <= 0.0 {
            capture_margin(&p, &s)
        } else {
            f64::NAN
        };
        let tang = c.tangency.map_or(0.0, |t| match t {
            dogfight_core::kind::Tangency::Barrier => 1.0,
            dogfight_core::kind::Tangency::Jump => 2.0,
            dogfight_core::kind::Tangency::Fold => 3.0,
            dogfight_core::kind::Tangency::Cusp => 4.0,
        });
        [
            f64::from(c.class.code()),
            f64::from(c.valid_positive),
            c.value.unwrap_or(f64::NAN),
            margin,
            tang,
        ]
    })?;
    let col = |k: usize| -> Vec<f64> { cells.iter().map(|c| c[k]).collect() };
    let dims = [ra.n, va.n, ta.n];
    dict(
        py,
        vec![
            (
                "rho",
                PyArray1::from_vec(py, ra.values().collect()).into_any(),
            ),
            (
                "v_r",
                PyArray1::from_vec(py, va.values().collect()).into_any(),
            ),
            (
                "v_t",
                PyArray1::from_vec(py, ta.values().collect()).into_any(),
            ),
            ("class", array(py, col(0), &dims)?),
            ("valid_positive", array(py, col(1), &dims)?),
            ("value", array(py, col(2), &dims)?),
            ("capture_margin", array(py, col(3), &dims)?),
            ("tangency", array(py, col(4), &dims)?),
            ("d", p.d.into_pyobject(py)?.into_any()),
        ],
    )
}
