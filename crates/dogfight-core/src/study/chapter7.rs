//! Chapter VII of the thesis reproduced, as one value.
//!
//! For each of Runs 1-4 ([`THESIS_RUNS`], Appendix C):
//! - 10 s of backward minimax integration from the run's terminal parameters with each model
//!   (standard, Eqs 3-14..3-19 and 4-45..4-50; zero-g, Ch. V; spherical vectogram, Ch. VI),
//!   through the capture sphere as the thesis's figures are (Figs 3-30);
//! - both aircraft flown forward from the standard model's start with the pseudo-optimal law
//!   (Eqs 7-1..7-9) and its two variations (bang lift; energy-based F, Eqs 7-10, 7-11), each
//!   as printed (smallest positive root of 6-95, sign of R + D tau^2/2 kept, Eqs 6-96..6-98)
//!   and once more under the validity rule R + D tau^2/2 > 0 (`pseudo-valid`, ...);
//! - the sensitivity of the pseudo-law capture time to the update interval ([`DTS`]) and to
//!   C_Lmax ([`CLMAXES`], start states recomputed);
//! - the jumps of the time-to-go ([`crate::kind::path::is_jump`]) and the thesis's printed
//!   numbers beside ours ([`THESIS`]).
//!
//! Each case is computed once: the dt table's first column and the C_Lmax table's 0.75
//! column are the main pseudo flight itself. The standard model is integrated twice, once
//! recording every step (the figure) and once on a 0.01 s grid (the open-loop replay); the
//! records differ, the integration steps and so the start are the same. The paths stay in
//! [`Chapter7::paths`] so that figures and CSV files are drawn from memory.
//!
//! Nothing is tuned toward the thesis's numbers.
//!
//! ```no_run
//! use dogfight_core::study::chapter7;
//! use dogfight_core::GameParams;
//! let ch7 = chapter7::run(&GameParams::default()).unwrap();
//! // Run 1: the pseudo law captures within 0.1 s of the thesis's 10.0 s
//! assert!(ch7.runs[0].agrees());
//! ```

use serde::Serialize;

use super::map;
use crate::error::Error;
use crate::game::THESIS_RUNS;
use crate::kind::path::jumps;
use crate::model::{Control, Model, Standard, Vectogram, ZeroG};
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, BackwardSolution, Record};
use crate::solve::engage::{simulate, EngageOptions, EngageProblem, EngageSolution};
use crate::solve::open_loop::OpenLoop;
use crate::strategy::pseudo::{Pseudo, Variant};
use crate::{GameParams, Player, TerminalParams};

/// Seconds integrated backward from each run's terminal state (the thesis's figures).
pub const DURATION: f64 = 10.0;
/// Control update interval of the forward flights, s.
pub const FORWARD_DT: f64 = 0.01;
/// The update intervals of the sensitivity table, s.
pub const DTS: [f64; 4] = [0.01, 0.05, 0.1, 0.2];
/// The C_Lmax values of the sensitivity table.
pub const CLMAXES: [f64; 4] = [0.74, 0.75, 0.76, 0.77];
/// Capture times within this of the thesis's agree, s (the thesis prints one decimal).
pub const AGREEMENT_TOL: f64 = 0.1;
/// Relative agreement of our backward start states with an independent SciPy DOP853
/// integration at the same tolerances (`bench/scipy_backward.py`, BENCHMARKS.md): a
/// measurement outside this program, cited.
pub const SCIPY_START_AGREEMENT: f64 = 1e-9;

/// A value of the time-to-go the thesis prints before and after a jump.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThesisJump {
    /// Before, s.
    pub from: f64,
    /// After, s.
    pub to: f64,
    /// Near this time of the engagement, s.
    pub at: f64,
}

/// The numbers Chapter VII prints.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThesisValues {
    /// Capture times with the pseudo-optimal law, Runs 1-4 (None: no capture), s.
    pub value: [Option<f64>; 4],
    /// With the first variation (bang lift), s.
    pub bang: [Option<f64>; 4],
    /// With the second variation (energy-based F), s.
    pub energy: [Option<f64>; 4],
    /// Run 2: the time-to-go at the start, s.
    pub run2_time_to_go_start: f64,
    /// Run 2: the jump of the time-to-go.
    pub run2_jump: ThesisJump,
    /// Run 2: the evader's C_L at the start with the pseudo law.
    pub run2_evader_cl_pseudo: f64,
    /// Run 2: the evader's C_L at the start, open loop.
    pub run2_evader_cl_open_loop: f64,
    /// Run 3: the jump of the time-to-go ("after" `at`).
    pub run3_jump: ThesisJump,
    /// Run 3: the closest approach, ft (no capture).
    pub run3_closest_approach: f64,
    /// Run 3: when, s.
    pub run3_closest_time: f64,
}

/// Chapter VII's printed values.
pub const THESIS: ThesisValues = ThesisValues {
    value: [Some(10.0), Some(6.0), None, Some(10.1)],
    bang: [Some(10.8), None, None, Some(8.7)],
    energy: [Some(10.0), None, None, Some(7.6)],
    run2_time_to_go_start: 46.89,
    run2_jump: ThesisJump {
        from: 48.04,
        to: 6.83,
        at: 0.6,
    },
    run2_evader_cl_pseudo: 0.70,
    run2_evader_cl_open_loop: 0.75,
    run3_jump: ThesisJump {
        from: 1.11,
        to: 104.20,
        at: 9.0,
    },
    run3_closest_approach: 5014.0,
    run3_closest_time: 10.0,
};

/// Whether ours agrees with the thesis: both no capture, or both captured within `tol` s.
pub fn agrees(thesis: Option<f64>, ours: Option<f64>, tol: f64) -> bool {
    match (thesis, ours) {
        (None, None) => true,
        (Some(a), Some(b)) => (a - b).abs() <= tol,
        _ => false,
    }
}

/// A jump of the pursuer's time-to-go between two consecutive updates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Jump {
    /// The update before, s.
    pub t_before: f64,
    /// The time-to-go there (None: no valid root), s.
    pub tau_before: Option<f64>,
    /// The update after, s.
    pub t_after: f64,
    /// The time-to-go there, s.
    pub tau_after: Option<f64>,
}

/// A change of the number of positive roots of the pursuer's (6-95) between two
/// consecutive updates (the root structure: 1 or 3 for D > 0, 0 or 2 valid for D < 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootChange {
    /// The update after the change, s.
    pub t: f64,
    /// Positive roots (with multiplicity, valid or not) at the update before.
    pub before: usize,
    /// At the update after.
    pub after: usize,
}

/// One forward flight, both aircraft on the same law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Forward {
    /// `pseudo`, `pseudo-bang`, `pseudo-energy` or one of their `-valid` forms.
    pub law: &'static str,
    /// How it ended (`Outcome::name`).
    pub outcome: &'static str,
    /// Capture time, s.
    pub capture_time: Option<f64>,
    /// Closest approach, ft.
    pub min_range: f64,
    /// When, s.
    pub min_range_time: f64,
    /// The pursuer's time-to-go at the start, s.
    pub time_to_go_start: Option<f64>,
    /// The evader's time-to-go at the start, s (the same root: both players solve (6-95)
    /// for the same r, v and D).
    pub evader_time_to_go_start: Option<f64>,
    /// R + D tau^2/2 at the pursuer's time-to-go at the start, ft (its sign is the sign
    /// of l = (r + v tau)/(R + D tau^2/2) against r + v tau).
    pub denominator_start: Option<f64>,
    /// Every real root of (6-95) for the pursuer at the start, s.
    pub roots_start: Vec<f64>,
    /// The evader's C_L at the start.
    pub evader_cl_start: f64,
    /// The pursuer's C_L at the start.
    pub pursuer_cl_start: f64,
    /// Jumps of the pursuer's time-to-go.
    pub jumps: Vec<Jump>,
    /// Changes of the number of positive roots of the pursuer's (6-95).
    pub root_changes: Vec<RootChange>,
    /// The time of the last update, s.
    pub t_last: f64,
    /// Every real root of the pursuer's (6-95) at the last update, s.
    pub roots_last: Vec<f64>,
    /// Largest distance over the first 10 s (or until capture) of each aircraft from its
    /// open-loop minimax path at the same time, ft, `[pursuer, evader]`.
    pub max_distance_from_open_loop: [f64; 2],
}

/// One model's 10 s backward path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BackwardRow {
    /// The model's name.
    pub model: &'static str,
    /// Why it ended (`Stop`'s text).
    pub stop: String,
    /// Seconds integrated.
    pub duration: f64,
    /// First entry into the capture sphere, s before t_f (negative).
    pub entered_capture_sphere: Option<f64>,
    /// Largest |H| along the path.
    pub hamiltonian_max_abs: f64,
    /// Drift of H_P.
    pub pursuer_hamiltonian_drift: f64,
    /// Drift of H_E.
    pub evader_hamiltonian_drift: f64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
}

fn backward_row<const N: usize, M: Model<N>>(sol: &BackwardSolution<N>) -> BackwardRow {
    BackwardRow {
        model: M::NAME,
        stop: sol.stop.to_string(),
        duration: sol.duration,
        entered_capture_sphere: sol.entered_capture_sphere,
        hamiltonian_max_abs: sol.invariants.hamiltonian_max_abs,
        pursuer_hamiltonian_drift: sol.invariants.pursuer_hamiltonian_drift,
        evader_hamiltonian_drift: sol.invariants.evader_hamiltonian_drift,
        rhs_evaluations: sol.stats.n_rhs,
    }
}

/// The thesis's numbers for one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunThesis {
    /// With the pseudo law, s.
    pub value: Option<f64>,
    /// Bang lift, s.
    pub bang: Option<f64>,
    /// Energy F, s.
    pub energy: Option<f64>,
}

/// One run of Chapter VII.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// 1..=4.
    pub run: usize,
    /// S1..S7.
    pub terminal: [f64; 7],
    /// Standard, zero-g, vectogram.
    pub backward: Vec<BackwardRow>,
    /// The open-loop evader's C_L at the start.
    pub open_loop_evader_cl_start: f64,
    /// The open-loop pursuer's C_L at the start.
    pub open_loop_pursuer_cl_start: f64,
    /// Pseudo, bang, energy, as printed (Eqs 6-96..6-98).
    pub forward: Vec<Forward>,
    /// The same three under the validity rule (`pseudo-valid`, `pseudo-bang-valid`,
    /// `pseudo-energy-valid`).
    pub forward_valid: Vec<Forward>,
    /// Per law: the flight as printed is the flight under the validity rule, update for
    /// update (every root the printed law took was valid).
    pub identical_to_valid: Vec<bool>,
    /// The thesis's numbers.
    pub thesis: RunThesis,
}

impl Run {
    /// The pseudo-law flight.
    pub fn pseudo(&self) -> &Forward {
        &self.forward[0]
    }

    /// The bang-lift flight.
    pub fn bang(&self) -> &Forward {
        &self.forward[1]
    }

    /// The energy-F flight.
    pub fn energy(&self) -> &Forward {
        &self.forward[2]
    }

    /// The `pseudo-valid` flight.
    pub fn pseudo_valid(&self) -> &Forward {
        &self.forward_valid[0]
    }

    /// The pseudo law's capture time agrees with the thesis ([`AGREEMENT_TOL`]).
    pub fn agrees(&self) -> bool {
        agrees(self.thesis.value, self.pseudo().capture_time, AGREEMENT_TOL)
    }

    /// How many of the two variations agree with the thesis.
    pub fn variations_agreeing(&self) -> usize {
        usize::from(agrees(
            self.thesis.bang,
            self.bang().capture_time,
            AGREEMENT_TOL,
        )) + usize::from(agrees(
            self.thesis.energy,
            self.energy().capture_time,
            AGREEMENT_TOL,
        ))
    }
}

/// The sensitivity tables: pseudo-law capture times, one row per run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Update intervals, s.
    pub dt: Vec<f64>,
    /// Capture times per run and interval, s.
    pub dt_capture_times: Vec<Vec<Option<f64>>>,
    /// C_Lmax values.
    pub cl_max: Vec<f64>,
    /// Capture times per run and C_Lmax (start states recomputed), s.
    pub cl_max_capture_times: Vec<Vec<Option<f64>>>,
}

/// The paths of one run, kept for figures, CSV files and recordings.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPaths {
    /// The standard model.
    pub standard_model: Standard,
    /// Its 10 s backward path, every step.
    pub standard: BackwardSolution<6>,
    /// The zero-g model (speeds from the terminal state).
    pub zero_g_model: ZeroG,
    /// Its path.
    pub zero_g: BackwardSolution<5>,
    /// The vectogram model (forces from the terminal state).
    pub vectogram_model: Vectogram,
    /// Its path.
    pub vectogram: BackwardSolution<6>,
    /// `[x_P, x_E]` of the standard model 10 s before capture.
    pub start: [[f64; 6]; 2],
    /// The pseudo, bang and energy flights from `start`, as printed.
    pub forward: Vec<EngageSolution<6>>,
    /// The same under the validity rule.
    pub forward_valid: Vec<EngageSolution<6>>,
}

impl RunPaths {
    /// The pseudo-law flight.
    pub fn pseudo(&self) -> &EngageSolution<6> {
        &self.forward[0]
    }
}

/// The model parameters and settings the study used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settings {
    /// Both aircraft, g and R.
    pub params: GameParams,
    /// Backward duration, s.
    pub duration: f64,
    /// Forward update interval, s.
    pub forward_dt: f64,
    /// Relative tolerance of the integrations.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// [`AGREEMENT_TOL`].
    pub agreement_tol: f64,
    /// [`SCIPY_START_AGREEMENT`].
    pub scipy_start_agreement: f64,
}

/// Chapter VII reproduced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chapter7 {
    /// What was used.
    pub settings: Settings,
    /// Runs 1-4.
    pub runs: Vec<Run>,
    /// The dt and C_Lmax tables.
    pub sensitivity: Sensitivity,
    /// The thesis's printed numbers.
    pub thesis: ThesisValues,
    /// The paths, for figures (not serialised).
    #[serde(skip)]
    pub paths: Vec<RunPaths>,
}

impl Chapter7 {
    /// The runs (1-based) whose pseudo-law capture time agrees with the thesis.
    pub fn matched(&self) -> Vec<usize> {
        self.runs
            .iter()
            .filter(|r| r.agrees())
            .map(|r| r.run)
            .collect()
    }

    /// Variation outcomes (of 8) that agree with the thesis.
    pub fn variations_agreeing(&self) -> usize {
        self.runs.iter().map(Run::variations_agreeing).sum()
    }

    /// The four start states `[x_P, x_E]`.
    pub fn starts(&self) -> Vec<[[f64; 6]; 2]> {
        self.paths.iter().map(|p| p.start).collect()
    }
}

fn cl(c: &Control) -> f64 {
    match c {
        Control::Lift { cl, .. } => *cl,
        Control::Direction(_) => f64::NAN,
    }
}

/// The standard model's 10 s backward path of run `run` (0-based) recorded every 0.01 s,
/// for the open-loop replay.
fn open_loop_path(params: &GameParams, run: usize) -> Result<BackwardSolution<6>, Error> {
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[run]).terminal_state(r);
    let opts = BackwardOptions {
        record: Record::Every(0.01),
        ..Default::default()
    };
    let bp = BackwardProblem::new(Standard::new(params), t, r, DURATION, opts)?;
    Ok(backward::solve(&bp))
}

/// The states `[x_P, x_E]` 10 s before capture on the standard model's backward path of
/// each thesis run (the starts of the forward flights and of the optimal-play study).
pub fn starts(params: &GameParams) -> Result<Vec<[[f64; 6]; 2]>, Error> {
    let r = params.capture_radius;
    let opts = BackwardOptions {
        record: Record::Ends,
        ..Default::default()
    };
    THESIS_RUNS
        .iter()
        .map(|s| {
            let t = TerminalParams::new(*s).terminal_state(r);
            let bp = BackwardProblem::new(Standard::new(params), t, r, DURATION, opts)?;
            let sol = backward::solve(&bp);
            Ok([sol.start.y[0], sol.start.y[2]])
        })
        .collect()
}

/// The pseudo-law flight (both players, [`FORWARD_DT`]) of run `run` (0-based) from its
/// 10 s start: the engagement `capture-region` reduces.
pub fn pseudo_flight(params: &GameParams, run: usize) -> Result<EngageSolution<6>, Error> {
    let sol = open_loop_path(params, run)?;
    let case = Case::new(params, sol);
    Ok(case.fly(Pseudo::new(Variant::Pseudo), FORWARD_DT)?.1)
}

struct Case {
    model: Standard,
    start: [[f64; 6]; 2],
    open_loop: OpenLoop<Standard, 6>,
    capture_radius: f64,
}

impl Case {
    fn new(params: &GameParams, sol: BackwardSolution<6>) -> Self {
        let model = Standard::new(params);
        Case {
            start: [sol.start.y[0], sol.start.y[2]],
            open_loop: OpenLoop::new(model.clone(), &sol),
            model,
            capture_radius: params.capture_radius,
        }
    }

    fn fly(&self, law: Pseudo, dt: f64) -> Result<(Forward, EngageSolution<6>), Error> {
        let opts = EngageOptions {
            dt,
            ..Default::default()
        };
        let ep =
            EngageProblem::from_states(self.model.clone(), self.start, self.capture_radius, opts)?;
        let (mut p, mut e) = (law, law);
        let sol = simulate(&ep, &mut p, &mut e);
        let first = &sol.updates[0];
        let denominator_start = first.diagnostics[0].time_to_go.map(|tau| {
            let [fp, fe] = law.forces(&self.model, &self.start[0], &self.start[1]);
            self.capture_radius + 0.5 * (fp - fe) * tau * tau
        });
        let mut dmax = [0.0f64; 2];
        for u in sol.updates.iter().filter(|u| u.t <= DURATION) {
            let ol = self.open_loop.path_at(u.t);
            for who in Player::BOTH {
                let i = who.index();
                let d: f64 = (0..3)
                    .map(|k| (u.state[i][k] - ol[2 * i][k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                dmax[i] = dmax[i].max(d);
            }
        }
        let series: Vec<(f64, Option<f64>)> = sol
            .updates
            .iter()
            .map(|u| (u.t, u.diagnostics[0].time_to_go))
            .collect();
        let jumps = jumps(&series)
            .into_iter()
            .map(|i| Jump {
                t_before: series[i - 1].0,
                tau_before: series[i - 1].1,
                t_after: series[i].0,
                tau_after: series[i].1,
            })
            .collect();
        let roots = |u: &crate::solve::engage::Update<6>| -> Vec<f64> {
            u.diagnostics[0]
                .roots
                .map(|r| r.as_slice().to_vec())
                .unwrap_or_default()
        };
        let positive = |u| roots(u).iter().filter(|&&x| x > 0.0).count();
        let root_changes = sol
            .updates
            .windows(2)
            .filter_map(|w| {
                let (before, after) = (positive(&w[0]), positive(&w[1]));
                (before != after).then_some(RootChange {
                    t: w[1].t,
                    before,
                    after,
                })
            })
            .collect();
        let last = sol.updates.last().unwrap_or(first);
        let f = Forward {
            law: law.variant_name(),
            outcome: sol.outcome.name(),
            capture_time: sol.capture_time,
            min_range: sol.min_range,
            min_range_time: sol.min_range_time,
            time_to_go_start: first.diagnostics[0].time_to_go,
            evader_time_to_go_start: first.diagnostics[1].time_to_go,
            denominator_start,
            roots_start: first.diagnostics[0]
                .roots
                .map(|r| r.as_slice().to_vec())
                .unwrap_or_default(),
            evader_cl_start: cl(&first.controls[1]),
            pursuer_cl_start: cl(&first.controls[0]),
            jumps,
            root_changes,
            t_last: last.t,
            roots_last: roots(last),
            max_distance_from_open_loop: dmax,
        };
        Ok((f, sol))
    }
}

/// Everything of run `run` (0-based): the run, its paths, its dt row and its C_Lmax row.
type RunOutput = (Run, RunPaths, Vec<Option<f64>>, Vec<Option<f64>>);

fn run_one(params: &GameParams, run: usize) -> Result<RunOutput, Error> {
    let r = params.capture_radius;
    let s = THESIS_RUNS[run];
    let t = TerminalParams::new(s).terminal_state(r);
    // Backward, every model, as the thesis's figures (the path is reported even where it
    // passes inside the capture sphere, with the entry time).
    let through = BackwardOptions {
        through_capture_sphere: true,
        ..Default::default()
    };
    let standard_model = Standard::new(params);
    let standard = backward::solve(&BackwardProblem::new(
        standard_model.clone(),
        t,
        r,
        DURATION,
        through,
    )?);
    let zero_g_model = ZeroG::from_terminal(params, &t);
    let zero_g = backward::solve(&BackwardProblem::new(
        zero_g_model.clone(),
        t,
        r,
        DURATION,
        through,
    )?);
    let vectogram_model = Vectogram::from_terminal(params, &t);
    let vectogram = backward::solve(&BackwardProblem::new(
        vectogram_model.clone(),
        t,
        r,
        DURATION,
        through,
    )?);
    let rows = vec![
        backward_row::<6, Standard>(&standard),
        backward_row::<5, ZeroG>(&zero_g),
        backward_row::<6, Vectogram>(&vectogram),
    ];

    let ol = open_loop_path(params, run)?;
    let ol_cl = [cl(&ol.start.controls[0]), cl(&ol.start.controls[1])];
    let case = Case::new(params, ol);
    let mut forwards = Vec::new();
    let mut flights = Vec::new();
    let mut forwards_valid = Vec::new();
    let mut flights_valid = Vec::new();
    for v in [Variant::Pseudo, Variant::Bang, Variant::Energy] {
        let (f, sol) = case.fly(Pseudo::new(v), FORWARD_DT)?;
        forwards.push(f);
        flights.push(sol);
        let (f, sol) = case.fly(Pseudo::valid(v), FORWARD_DT)?;
        forwards_valid.push(f);
        flights_valid.push(sol);
    }

    // Sensitivity: dt (pseudo law), and C_Lmax (backward and forward redone); the settings
    // of the main flight are not flown again.
    let mut dt_row = Vec::new();
    for dt in DTS {
        dt_row.push(if dt == FORWARD_DT {
            forwards[0].capture_time
        } else {
            case.fly(Pseudo::new(Variant::Pseudo), dt)?.0.capture_time
        });
    }
    let mut cl_row = Vec::new();
    for c in CLMAXES {
        let p = params.with_cl_max(c);
        cl_row.push(if p == *params {
            forwards[0].capture_time
        } else {
            let other = Case::new(&p, open_loop_path(&p, run)?);
            other
                .fly(Pseudo::new(Variant::Pseudo), FORWARD_DT)?
                .0
                .capture_time
        });
    }

    let out = Run {
        run: run + 1,
        terminal: s,
        backward: rows,
        open_loop_evader_cl_start: ol_cl[1],
        open_loop_pursuer_cl_start: ol_cl[0],
        forward: forwards,
        forward_valid: forwards_valid,
        identical_to_valid: flights
            .iter()
            .zip(&flights_valid)
            .map(|(a, b)| a == b)
            .collect(),
        thesis: RunThesis {
            value: THESIS.value[run],
            bang: THESIS.bang[run],
            energy: THESIS.energy[run],
        },
    };
    let paths = RunPaths {
        standard_model,
        standard,
        zero_g_model,
        zero_g,
        vectogram_model,
        vectogram,
        start: case.start,
        forward: flights,
        forward_valid: flights_valid,
    };
    Ok((out, paths, dt_row, cl_row))
}

/// Runs the reproduction with `params` (validated first).
pub fn run(params: &GameParams) -> Result<Chapter7, Error> {
    params.validate()?;
    let runs: Vec<usize> = (0..THESIS_RUNS.len()).collect();
    let outs = map(&runs, |&k| run_one(params, k))
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let ode = EngageOptions::default().ode;
    let mut ch = Chapter7 {
        settings: Settings {
            params: *params,
            duration: DURATION,
            forward_dt: FORWARD_DT,
            rtol: ode.rtol,
            atol: ode.atol,
            agreement_tol: AGREEMENT_TOL,
            scipy_start_agreement: SCIPY_START_AGREEMENT,
        },
        runs: Vec::new(),
        sensitivity: Sensitivity {
            dt: DTS.to_vec(),
            dt_capture_times: Vec::new(),
            cl_max: CLMAXES.to_vec(),
            cl_max_capture_times: Vec::new(),
        },
        thesis: THESIS,
        paths: Vec::new(),
    };
    for (run, paths, dt_row, cl_row) in outs {
        ch.runs.push(run);
        ch.paths.push(paths);
        ch.sensitivity.dt_capture_times.push(dt_row);
        ch.sensitivity.cl_max_capture_times.push(cl_row);
    }
    Ok(ch)
}
