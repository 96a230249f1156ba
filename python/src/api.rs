//! The solver functions backward, simulate and solve (the batched ones are in batch.rs).
//! Each mirrors the CLI command of the same name (same problem, same
//! defaults, same validation order), so that its numbers equal the CLI's bit for bit.

use dogfight_core::model::{Control, Model, ModelKind, Standard, Vectogram, ZeroG};
use dogfight_core::registry;
use dogfight_core::solve::backward::{
    self as bw, BackwardOptions, BackwardProblem, BackwardSolution, Record,
};
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
use dogfight_core::solve::open_loop::OpenLoop;
use dogfight_core::solve::shoot::{
    saddle_index, Extremal, ShootOptions, Shooter, SolveError, SADDLE_RULE,
};
use dogfight_core::strategy::Strategy;
use dogfight_core::{Error as CoreError, Flight, GameParams, Player, TerminalParams};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::{array, dict, err, flight_row};

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(backward, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(strategies, m)?)?;
    Ok(())
}

/// Both aircraft's constants with C_Lmax set, validated (`pursuer.cl_max: ...`).
pub(crate) fn game(clmax: f64) -> PyResult<GameParams> {
    let p = GameParams::default().with_cl_max(clmax);
    p.validate().map_err(err)?;
    Ok(p)
}

pub(crate) fn kind(model: &str) -> PyResult<ModelKind> {
    model.parse::<ModelKind>().map_err(err)
}

fn terminal7(terminal: Vec<f64>) -> PyResult<TerminalParams> {
    let s: [f64; 7] = terminal.as_slice().try_into().map_err(|_| {
        err(CoreError::field(
            "terminal",
            format!("needs exactly seven numbers S1..S7, got {}", terminal.len()),
        ))
    })?;
    let t = TerminalParams::new(s);
    t.validate().map_err(err)?;
    Ok(t)
}

fn control_cells(c: &Control, out: &mut Vec<f64>) {
    match c {
        Control::Lift { cl, mu } => out.extend([*cl, *mu]),
        Control::Direction(l) => out.extend(l),
    }
}

fn control_names(c: &Control) -> Vec<&'static str> {
    match c {
        Control::Lift { .. } => vec!["cl", "mu"],
        Control::Direction(_) => vec!["l1", "l2", "l3"],
    }
}

fn backward_dict<'py, const N: usize, M: Model<N>>(
    py: Python<'py>,
    model: &M,
    sol: &BackwardSolution<N>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = sol.samples.len();
    let nc = control_names(&sol.terminal.controls[0]).len();
    let (mut t, mut fl, mut co, mut ct, mut hp, mut he, mut h) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n * 18),
        Vec::with_capacity(n * 2 * N),
        Vec::with_capacity(n * 2 * nc),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for s in &sol.samples {
        t.push(s.t);
        for who in Player::BOTH {
            fl.extend(flight_row(&model.flight(who, s.state(who))));
            co.extend(s.costate(who));
            control_cells(&s.controls[who.index()], &mut ct);
        }
        hp.push(s.h_p);
        he.push(s.h_e);
        h.push(s.hamiltonian());
    }
    let ends = |s: &bw::Sample<N>| -> Vec<f64> {
        Player::BOTH
            .iter()
            .flat_map(|&w| flight_row(&model.flight(w, s.state(w))))
            .collect()
    };
    let inv = &sol.invariants;
    dict(
        py,
        vec![
            ("model", M::NAME.into_pyobject(py)?.into_any()),
            ("duration", sol.duration.into_pyobject(py)?.into_any()),
            ("stop", sol.stop.name().into_pyobject(py)?.into_any()),
            (
                "stop_detail",
                sol.stop.to_string().into_pyobject(py)?.into_any(),
            ),
            (
                "entered_capture_sphere",
                sol.entered_capture_sphere.into_pyobject(py)?.into_any(),
            ),
            ("t", PyArray1::from_vec(py, t).into_any()),
            ("flights", array(py, fl, &[n, 2, 9])?),
            ("costates", array(py, co, &[n, 2, N])?),
            ("controls", array(py, ct, &[n, 2, nc])?),
            ("h_p", PyArray1::from_vec(py, hp).into_any()),
            ("h_e", PyArray1::from_vec(py, he).into_any()),
            ("hamiltonian", PyArray1::from_vec(py, h).into_any()),
            ("start", array(py, ends(&sol.start), &[2, 9])?),
            ("terminal_state", array(py, ends(&sol.terminal), &[2, 9])?),
            (
                "state_names",
                M::STATE_NAMES.to_vec().into_pyobject(py)?.into_any(),
            ),
            (
                "control_names",
                control_names(&sol.terminal.controls[0])
                    .into_pyobject(py)?
                    .into_any(),
            ),
            (
                "invariants",
                dict(
                    py,
                    vec![
                        (
                            "hamiltonian_max_abs",
                            inv.hamiltonian_max_abs.into_pyobject(py)?.into_any(),
                        ),
                        (
                            "pursuer_hamiltonian_drift",
                            inv.pursuer_hamiltonian_drift.into_pyobject(py)?.into_any(),
                        ),
                        (
                            "evader_hamiltonian_drift",
                            inv.evader_hamiltonian_drift.into_pyobject(py)?.into_any(),
                        ),
                    ],
                )?
                .into_any(),
            ),
            (
                "stats",
                dict(
                    py,
                    vec![
                        (
                            "rhs_evaluations",
                            sol.stats.n_rhs.into_pyobject(py)?.into_any(),
                        ),
                        (
                            "accepted_steps",
                            sol.stats.n_accepted.into_pyobject(py)?.into_any(),
                        ),
                        (
                            "rejected_steps",
                            sol.stats.n_rejected.into_pyobject(py)?.into_any(),
                        ),
                    ],
                )?
                .into_any(),
            ),
        ],
    )
}

fn run_backward<'py, const N: usize, M: Model<N>>(
    py: Python<'py>,
    model: M,
    terminal: &TerminalParams,
    params: &GameParams,
    duration: f64,
    options: BackwardOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let r = params.capture_radius;
    // What the CLI's JSON adds for a replay (game, aircraft, integrator, limits): the same
    // function, so `BackwardResult.json()` equals `backward --json`.
    let replay = dogfight_io::output::replay_settings(params, &options).to_string();
    let problem = BackwardProblem::new(model, terminal.terminal_state(r), r, duration, options)
        .map_err(err)?;
    let sol = py.detach(|| bw::solve(&problem));
    let d = backward_dict(py, problem.model(), &sol)?;
    d.set_item("replay_json", replay)?;
    Ok(d)
}

/// `dogfight backward`: the open-loop minimax path from S1..S7 (Eqs 4-82..4-93), integrated
/// backward for `duration` s (Ch. IV-VI).
#[pyfunction]
#[pyo3(signature = (terminal, duration, model="standard", clmax=0.75, through_capture_sphere=false, sample_dt=None))]
fn backward<'py>(
    py: Python<'py>,
    terminal: Vec<f64>,
    duration: f64,
    model: &str,
    clmax: f64,
    through_capture_sphere: bool,
    sample_dt: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    // The CLI's order: model, terminal, game constants, then the problem.
    let kind = kind(model)?;
    let terminal = terminal7(terminal)?;
    let params = game(clmax)?;
    let options = BackwardOptions {
        record: sample_dt.map_or(Record::Steps, Record::Every),
        through_capture_sphere,
        ..BackwardOptions::default()
    };
    let t = terminal.terminal_state(params.capture_radius);
    match kind {
        ModelKind::Standard => run_backward(
            py,
            Standard::new(&params),
            &terminal,
            &params,
            duration,
            options,
        ),
        ModelKind::ZeroG => run_backward(
            py,
            ZeroG::from_terminal(&params, &t),
            &terminal,
            &params,
            duration,
            options,
        ),
        ModelKind::Vectogram => run_backward(
            py,
            Vectogram::from_terminal(&params, &t),
            &terminal,
            &params,
            duration,
            options,
        ),
    }
}

fn flights_of(f: [[f64; 6]; 2]) -> [Flight; 2] {
    f.map(|a| Flight {
        pos: [a[0], a[1], a[2]],
        speed: a[3],
        gamma: a[4],
        chi: a[5],
    })
}

type Law<M, const N: usize> = Box<dyn Strategy<M, N>>;

#[allow(clippy::too_many_arguments)]
fn run_simulate<'py, const N: usize, M: Model<N> + 'static>(
    py: Python<'py>,
    model: M,
    flights: [Flight; 2],
    params: &GameParams,
    opts: EngageOptions,
    names: [&str; 2],
    replay: Option<(TerminalParams, f64)>,
    law: fn(&str, &str) -> Result<Law<M, N>, CoreError>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = params.capture_radius;
    let problem = EngageProblem::new(model.clone(), flights, r, opts).map_err(err)?;
    let mut laws: Vec<Law<M, N>> = Vec::with_capacity(2);
    for (name, field) in names.iter().zip(["pursuer", "evader"]) {
        match (*name, replay) {
            ("open-loop", Some((t, d))) => {
                let o = BackwardOptions {
                    record: Record::Every(0.01),
                    through_capture_sphere: true,
                    ..Default::default()
                };
                let bp = BackwardProblem::new(model.clone(), t.terminal_state(r), r, d, o)
                    .map_err(err)?;
                let sol = py.detach(|| bw::solve(&bp));
                laws.push(Box::new(OpenLoop::new(model.clone(), &sol)));
            }
            _ => laws.push(law(name, field).map_err(err)?),
        }
    }
    let mut e = laws.pop().expect("two laws");
    let mut p = laws.pop().expect("two laws");
    let sol = py.detach(|| engage::simulate(&problem, p.as_mut(), e.as_mut()));
    let m = problem.model();
    let n = sol.updates.len();
    let nc = sol
        .updates
        .first()
        .map_or(2, |u| control_names(&u.controls[0]).len());
    let (mut t, mut fl, mut ct, mut rg, mut ttg, mut roots, mut fb) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n * 18),
        Vec::with_capacity(n * 2 * nc),
        Vec::with_capacity(n),
        Vec::with_capacity(n * 2),
        Vec::with_capacity(n * 8),
        Vec::with_capacity(n * 2),
    );
    for u in &sol.updates {
        t.push(u.t);
        for who in Player::BOTH {
            let i = who.index();
            fl.extend(flight_row(&m.flight(who, &u.state[i])));
            control_cells(&u.controls[i], &mut ct);
            let d = &u.diagnostics[i];
            ttg.push(d.time_to_go.unwrap_or(f64::NAN));
            let r = d.roots.map(|r| r.as_slice().to_vec()).unwrap_or_default();
            roots.extend((0..4).map(|k| r.get(k).copied().unwrap_or(f64::NAN)));
            fb.push(f64::from(u8::from(d.fallback)));
        }
        rg.push(u.range);
    }
    let fin: Vec<f64> = Player::BOTH
        .iter()
        .flat_map(|&w| flight_row(&m.flight(w, &sol.final_state[w.index()])))
        .collect();
    dict(
        py,
        vec![
            ("outcome", sol.outcome.name().into_pyobject(py)?.into_any()),
            (
                "capture_time",
                sol.capture_time.into_pyobject(py)?.into_any(),
            ),
            ("min_range", sol.min_range.into_pyobject(py)?.into_any()),
            (
                "min_range_time",
                sol.min_range_time.into_pyobject(py)?.into_any(),
            ),
            ("end_time", sol.end_time.into_pyobject(py)?.into_any()),
            (
                "started_inside",
                sol.started_inside.into_pyobject(py)?.to_owned().into_any(),
            ),
            ("stop_detail", sol.stop_detail.into_pyobject(py)?.into_any()),
            ("model", M::NAME.into_pyobject(py)?.into_any()),
            ("pursuer", names[0].into_pyobject(py)?.into_any()),
            ("evader", names[1].into_pyobject(py)?.into_any()),
            ("dt", opts.dt.into_pyobject(py)?.into_any()),
            ("t", PyArray1::from_vec(py, t).into_any()),
            ("flights", array(py, fl, &[n, 2, 9])?),
            ("controls", array(py, ct, &[n, 2, nc])?),
            ("range", PyArray1::from_vec(py, rg).into_any()),
            ("time_to_go", array(py, ttg, &[n, 2])?),
            ("roots", array(py, roots, &[n, 2, 4])?),
            ("fallback", array(py, fb, &[n, 2])?),
            ("final_state", array(py, fin, &[2, 9])?),
            (
                "control_names",
                sol.updates
                    .first()
                    .map_or(vec!["cl", "mu"], |u| control_names(&u.controls[0]))
                    .into_pyobject(py)?
                    .into_any(),
            ),
        ],
    )
}

/// `dogfight simulate`: a forward engagement of two feedback laws (Ch. VII), controls
/// recomputed every `dt` and held, capture located by event location.
#[pyfunction]
#[pyo3(signature = (flights, model, terminal, backward_duration, pursuer, evader, dt, max_time, clmax))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    flights: [[f64; 6]; 2],
    model: &str,
    terminal: Option<Vec<f64>>,
    backward_duration: Option<f64>,
    pursuer: &str,
    evader: &str,
    dt: f64,
    max_time: f64,
    clmax: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let params = game(clmax)?;
    let kind = kind(model)?;
    registry::check_fits(pursuer, kind, "pursuer").map_err(err)?;
    registry::check_fits(evader, kind, "evader").map_err(err)?;
    let opts = EngageOptions {
        dt,
        max_time,
        ..EngageOptions::default()
    };
    opts.validate().map_err(err)?;
    let terminal = match terminal {
        Some(t) => Some(TerminalParams::new(t.as_slice().try_into().map_err(
            |_| err(CoreError::field("terminal", "needs seven numbers S1..S7")),
        )?)),
        None => None,
    };
    let flights = flights_of(flights);
    // The terminal speeds fix the zero-g speeds and the vectogram force when known (as the
    // CLI's simulate does).
    let speeds = match &terminal {
        Some(t) => {
            let ts = t.terminal_state(params.capture_radius);
            [ts.pursuer.speed, ts.evader.speed]
        }
        None => [flights[0].speed, flights[1].speed],
    };
    let replay = terminal.zip(backward_duration);
    let names = [pursuer, evader];
    match kind {
        ModelKind::Standard => run_simulate(
            py,
            Standard::new(&params),
            flights,
            &params,
            opts,
            names,
            replay,
            registry::standard_law,
        ),
        ModelKind::ZeroG => run_simulate(
            py,
            ZeroG::new([params.pursuer, params.evader], speeds),
            flights,
            &params,
            opts,
            names,
            replay,
            registry::zero_g_law,
        ),
        ModelKind::Vectogram => run_simulate(
            py,
            Vectogram::from_speeds(&params, speeds),
            flights,
            &params,
            opts,
            names,
            replay,
            registry::vectogram_law,
        ),
    }
}

fn extremal_dict<'py>(py: Python<'py>, e: &Extremal) -> PyResult<Bound<'py, PyDict>> {
    let lift = |u: &dogfight_core::model::Lift| -> PyResult<Bound<'py, PyAny>> {
        Ok(dict(
            py,
            vec![
                ("cl", u.cl.into_pyobject(py)?.into_any()),
                ("mu", u.mu.into_pyobject(py)?.into_any()),
            ],
        )?
        .into_any())
    };
    let conj = match e.conjugate {
        Some(c) => dict(
            py,
            vec![
                ("pursuer", c.pursuer.into_pyobject(py)?.into_any()),
                ("evader", c.evader.into_pyobject(py)?.into_any()),
            ],
        )?
        .into_any(),
        None => py.None().into_bound(py),
    };
    let ver = match e.verification {
        Some(v) => dict(
            py,
            vec![
                ("capture_time", v.capture_time.into_pyobject(py)?.into_any()),
                (
                    "capture_time_error",
                    v.capture_time_error.into_pyobject(py)?.into_any(),
                ),
                (
                    "hamiltonian_max_abs",
                    v.hamiltonian_max_abs.into_pyobject(py)?.into_any(),
                ),
                (
                    "hamiltonian_drift",
                    v.hamiltonian_drift.into_pyobject(py)?.into_any(),
                ),
                (
                    "start_mismatch",
                    v.start_mismatch.into_pyobject(py)?.into_any(),
                ),
                ("passed", v.passed.into_pyobject(py)?.to_owned().into_any()),
            ],
        )?
        .into_any(),
        None => py.None().into_bound(py),
    };
    let method = match e.method {
        dogfight_core::solve::shoot::Method::Warm => "warm",
        dogfight_core::solve::shoot::Method::Chord => "chord",
        dogfight_core::solve::shoot::Method::Newton => "newton",
        dogfight_core::solve::shoot::Method::Continuation => "continuation",
        dogfight_core::solve::shoot::Method::Branch => "branch",
        dogfight_core::solve::shoot::Method::Homotopy => "homotopy",
    };
    dict(
        py,
        vec![
            (
                "terminal",
                e.terminal.to_array().to_vec().into_pyobject(py)?.into_any(),
            ),
            ("duration", e.duration.into_pyobject(py)?.into_any()),
            ("residual", e.residual.into_pyobject(py)?.into_any()),
            ("iterations", e.iterations.into_pyobject(py)?.into_any()),
            ("method", method.into_pyobject(py)?.into_any()),
            ("folds", e.folds.into_pyobject(py)?.into_any()),
            ("conjugate_points", conj),
            (
                "open_loop_saddle",
                e.conjugate.map(|c| c.none()).into_pyobject(py)?.into_any(),
            ),
            ("verification", ver),
            (
                "controls",
                dict(
                    py,
                    vec![
                        ("pursuer", lift(&e.controls[0])?),
                        ("evader", lift(&e.controls[1])?),
                    ],
                )?
                .into_any(),
            ),
        ],
    )
}

/// `dogfight solve`: the open-loop minimax trajectory of the standard model through a given
/// start, by shooting on (S1..S7, T) (Ch. IV, Ch. VIII).
#[pyfunction]
#[pyo3(signature = (flights, clmax, all, deadline, max_iterations))]
fn solve<'py>(
    py: Python<'py>,
    flights: [[f64; 6]; 2],
    clmax: f64,
    all: bool,
    deadline: Option<f64>,
    max_iterations: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let params = game(clmax)?;
    let mut opts = ShootOptions::default();
    if let Some(t) = deadline {
        if !(t.is_finite() && t > 0.0) {
            return Err(err(format!("deadline: must be positive, got {t}")));
        }
        opts.deadline = Some(std::time::Duration::from_secs_f64(t.min(3600.0)));
    }
    if let Some(n) = max_iterations {
        if n == 0 {
            return Err(err("max_iterations: must be at least 1"));
        }
        opts.budget.max_iterations = n;
    }
    let model = Standard::new(&params);
    let flights = flights_of(flights);
    let mut states = [[0.0; 6]; 2];
    for who in Player::BOTH {
        let i = who.index();
        states[i] = model.state(who, &flights[i], who.name()).map_err(err)?;
    }
    let shooter = Shooter::new(model, params.capture_radius, opts).map_err(err)?;
    let t0 = std::time::Instant::now();
    let result = py.detach(|| {
        if all {
            shooter.solve_all(&states)
        } else {
            shooter.solve(&states).map(|e| vec![e])
        }
    });
    let seconds = t0.elapsed().as_secs_f64();
    let out = PyDict::new(py);
    out.set_item("seconds", seconds)?;
    out.set_item("saddle_rule", SADDLE_RULE)?;
    match result {
        Ok(found) => {
            out.set_item("converged", true)?;
            out.set_item("saddle", saddle_index(&found))?;
            let list = PyList::empty(py);
            for e in &found {
                list.append(extremal_dict(py, e)?)?;
            }
            out.set_item("extremals", list)?;
        }
        Err(SolveError::Invalid(e)) => return Err(err(e)),
        Err(e) => {
            out.set_item("converged", false)?;
            out.set_item("reason", e.reason())?;
            out.set_item("message", e.to_string())?;
        }
    }
    Ok(out)
}

/// The feedback laws by name: (name, models, description).
#[pyfunction]
fn strategies() -> Vec<(&'static str, Vec<&'static str>, &'static str)> {
    registry::STRATEGIES
        .iter()
        .map(|e| {
            (
                e.name,
                e.models.iter().map(|k| k.name()).collect(),
                e.description,
            )
        })
        .collect()
}
