//! The engine of the reinforcement-learning environments: a batch of N engagements of the
//! standard model, each a [`Stepper`] advanced one control interval per call with the
//! learners' actions and the opponent law's decision held over the interval. One batch
//! serves the single Gymnasium environment (N = 1), the native vector environment and the
//! PettingZoo environment (two learners). A call steps all N engagements with the GIL
//! released, in parallel; engagement j never depends on the others, on N or on the thread
//! count, so env j of a vector env seeded s plays the episodes of a single env seeded s + j.

use std::sync::Mutex;

use dogfight_core::episode::ValueStarts;
use dogfight_core::model::{Control, Lift, Model, Standard};
use dogfight_core::registry;
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
use dogfight_core::solve::engage::{EngageOptions, EngageProblem, EngageSolution, Update};
use dogfight_core::solve::open_loop::OpenLoop;
use dogfight_core::solve::stepper::{End, Stepper};
use dogfight_core::strategy::{Diagnostics, Strategy};
use dogfight_core::sweep::TerminalRanges;
use dogfight_core::{Flight, GameParams, Player, TerminalParams};
use dogfight_io::acmi::{write_acmi, AcmiOptions, Track};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray3};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::api::game;
use crate::value::fixed_value;
use crate::{array, err, flight_row};

/// Components of an observation (see `dogfight/envs/_spaces.py` for their meaning).
pub const OBS: usize = 15;
/// Below this many engagements a call runs on the calling thread.
const PARALLEL_FROM: usize = 16;
const HALF_PI: f64 = core::f64::consts::FRAC_PI_2;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<EnvBatch>()?;
    Ok(())
}

enum Start {
    /// Fresh Value starts per episode (`dogfight_core::episode`).
    Value(Box<ValueStarts>),
    /// One fixed start; `value` NaN when unknown, `terminal` and `duration` of its backward
    /// path when it came from one.
    Fixed {
        states: [[f64; 6]; 2],
        value: f64,
        path: Option<(TerminalParams, f64)>,
    },
}

/// A start: both states, its Value (NaN when unknown), its terminal parameters.
type Drawn = ([[f64; 6]; 2], f64, Option<TerminalParams>);

struct Config {
    learners: Vec<Player>,
    opponent: Option<String>,
    model: Standard,
    params: GameParams,
    opts: EngageOptions,
    start: Start,
    exit_penalty: f64,
    autoreset: bool,
    acmi: Option<String>,
}

#[derive(Default)]
struct Slot {
    seed: u64,
    episode: u64,
    started: bool,
    stepper: Option<Stepper<Standard, 6>>,
    opponent: Option<Box<dyn Strategy<Standard, 6>>>,
    value: f64,
    terminal: Option<TerminalParams>,
    replay: Option<OpenLoop<Standard, 6>>,
    pending_reset: bool,
    updates: Vec<Update<6>>,
    /// What the last call did: reward per learner, ended, reset.
    reward: [f64; 2],
    ended: bool,
    reset: bool,
    error: Option<String>,
    /// Each learner's observation after the last call, computed in the parallel part.
    obs: [[f32; OBS]; 2],
}

struct Batch {
    cfg: Config,
    slots: Vec<Slot>,
    pool: Option<rayon::ThreadPool>,
}

impl Config {
    /// The start of `slot`'s current episode.
    fn draw(&self, slot: &Slot) -> Result<Drawn, String> {
        match &self.start {
            Start::Value(v) => {
                let s = v.draw(slot.seed, slot.episode).map_err(|e| e.to_string())?;
                Ok((s.states, s.value, Some(s.terminal)))
            }
            Start::Fixed {
                states,
                value,
                path,
            } => Ok((*states, *value, path.map(|p| p.0))),
        }
    }

    /// The backward path of the current start, for open-loop replay.
    fn replay(&self, slot: &Slot) -> Option<OpenLoop<Standard, 6>> {
        let t = slot.terminal?;
        let d = match &self.start {
            Start::Value(_) => slot.value,
            Start::Fixed { path, .. } => (*path)?.1,
        };
        let r = self.params.capture_radius;
        let o = BackwardOptions {
            record: Record::Every(0.01),
            through_capture_sphere: true,
            ..BackwardOptions::default()
        };
        let bp = BackwardProblem::new(self.model.clone(), t.terminal_state(r), r, d, o).ok()?;
        Some(OpenLoop::new(self.model.clone(), &backward::solve(&bp)))
    }

    fn reset(&self, slot: &mut Slot) {
        slot.error = None;
        slot.pending_reset = false;
        slot.replay = None;
        slot.updates.clear();
        let (states, value, terminal) = match self.draw(slot) {
            Ok(x) => x,
            Err(e) => {
                slot.error = Some(e);
                return;
            }
        };
        slot.value = value;
        slot.terminal = terminal;
        let problem = match EngageProblem::from_states(
            self.model.clone(),
            states,
            self.params.capture_radius,
            self.opts,
        ) {
            Ok(p) => p,
            Err(e) => {
                slot.error = Some(e.to_string());
                return;
            }
        };
        slot.stepper = Some(Stepper::new(problem));
        slot.opponent = match self.opponent.as_deref() {
            None => None,
            Some("open-loop") => {
                slot.replay = self.replay(slot);
                match slot.replay.clone() {
                    Some(o) => Some(Box::new(o)),
                    None => {
                        slot.error =
                            Some("opponent: open-loop needs a start with a backward path".into());
                        return;
                    }
                }
            }
            Some(name) => Some(registry::standard_law(name, "opponent").expect("checked")),
        };
        slot.reward = [0.0; 2];
        slot.ended = slot.stepper.as_ref().is_some_and(|s| s.end().is_some());
        slot.reset = true;
        slot.pending_reset = slot.ended && self.autoreset;
    }

    /// One call's work for `slot` with the learners' `actions` (already checked finite).
    fn step(&self, slot: &mut Slot, actions: &[[f64; 2]]) {
        slot.reset = false;
        slot.reward = [0.0; 2];
        if slot.pending_reset {
            slot.episode += 1;
            self.reset(slot);
            return;
        }
        let Some(st) = slot.stepper.as_mut() else {
            return;
        };
        if st.end().is_some() {
            slot.ended = true;
            return;
        }
        let mut u = [Lift::default(); 2];
        for (who, a) in self.learners.iter().zip(actions) {
            let cl_max = self.model.aircraft[who.index()].cl_max;
            u[who.index()] = Lift {
                cl: a[0].clamp(-1.0, 1.0) * cl_max,
                mu: a[1].clamp(-1.0, 1.0) * HALF_PI,
            };
        }
        let mut diag = [Diagnostics::default(); 2];
        if let Some(law) = slot.opponent.as_mut() {
            let me = if self.learners[0] == Player::Pursuer {
                Player::Evader
            } else {
                Player::Pursuer
            };
            let d = st.decide(law.as_mut(), me);
            u[me.index()] = d.control;
            diag[me.index()] = d.diagnostics;
        }
        let t0 = st.t();
        if self.acmi.is_some() {
            slot.updates.push(Update {
                t: t0,
                state: *st.states(),
                controls: u.map(Control::from),
                diagnostics: diag,
                range: st.range(),
            });
        }
        let end = st.step(u).cloned();
        let dt = st.t() - t0;
        for (k, who) in self.learners.iter().enumerate() {
            // The payoff is the time to capture: the evader gains it, the pursuer loses it.
            slot.reward[k] = -who.sign() * dt;
            if let Some(End::LeftDomain { player, .. }) = &end {
                slot.reward[k] += if player == who { -1.0 } else { 1.0 } * self.exit_penalty;
            }
        }
        slot.ended = end.is_some();
        if slot.ended {
            slot.pending_reset = self.autoreset;
            if let Some(pattern) = &self.acmi {
                if let Err(e) = self.write_acmi(slot, pattern) {
                    slot.error = Some(e);
                }
            }
        }
    }

    fn write_acmi(&self, slot: &Slot, pattern: &str) -> Result<(), String> {
        let st = slot.stepper.as_ref().expect("stepped");
        let end = st.end().expect("ended");
        let (min_range, min_range_time) = st.min_range();
        let sol = EngageSolution {
            outcome: end.outcome(),
            capture_time: st.capture_time(),
            end_time: st.t(),
            min_range,
            min_range_time,
            updates: slot.updates.clone(),
            final_state: *st.states(),
            started_inside: st.started_inside(),
            stop_detail: end.detail(),
            fallbacks: Default::default(),
        };
        let names = Player::BOTH.map(|w| {
            if self.learners.contains(&w) {
                "learner".to_string()
            } else {
                self.opponent.clone().unwrap_or_default()
            }
        });
        let label = format!("episode {}", slot.episode);
        let track = Track::from_engage(&self.model, &label, [&names[0], &names[1]], &sol);
        let path = pattern
            .replace("{episode}", &slot.episode.to_string())
            .replace("{seed}", &slot.seed.to_string());
        let file = std::fs::File::create(&path).map_err(|e| format!("acmi_path: {path}: {e}"))?;
        let title = format!("dogfight: seed {}, episode {}", slot.seed, slot.episode);
        write_acmi(
            std::io::BufWriter::new(file),
            &[track],
            &title,
            0.0,
            &AcmiOptions::default(),
        )
        .map_err(|e| format!("acmi_path: {path}: {e}"))
    }

    /// The observation of `me` (`dogfight/envs/_spaces.py` documents each component).
    fn observe(&self, slot: &Slot, me: Player) -> [f32; OBS] {
        let Some(st) = slot.stepper.as_ref() else {
            return [0.0; OBS];
        };
        let y = st.states();
        let (i, j) = (me.index(), 1 - me.index());
        let kin = st.kinematics();
        let (own, opp) = (&kin[i], &kin[j]);
        let (s, c) = y[i][5].sin_cos();
        let frame = |a: [f64; 3]| [c * a[0] + s * a[1], c * a[1] - s * a[0], a[2]];
        let dr = frame([
            opp.pos[0] - own.pos[0],
            opp.pos[1] - own.pos[1],
            opp.pos[2] - own.pos[2],
        ]);
        let dv = frame([
            opp.vel[0] - own.vel[0],
            opp.vel[1] - own.vel[1],
            opp.vel[2] - own.vel[2],
        ]);
        let range = (dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]).sqrt();
        let rate = if range > 0.0 {
            (dr[0] * dv[0] + dr[1] * dv[1] + dr[2] * dv[2]) / range
        } else {
            0.0
        };
        let big_r = self.params.capture_radius;
        let (sd, cd) = (y[j][5] - y[i][5]).sin_cos();
        [
            y[i][3] / 1000.0,
            y[i][4] / HALF_PI,
            y[j][3] / 1000.0,
            y[j][4] / HALF_PI,
            cd,
            sd,
            dr[0] / big_r,
            dr[1] / big_r,
            dr[2] / big_r,
            dv[0] / 1000.0,
            dv[1] / 1000.0,
            dv[2] / 1000.0,
            range / big_r,
            rate / 1000.0,
            st.t() / self.opts.max_time,
        ]
        .map(|v| v as f32)
    }
}

impl Batch {
    /// `f` on every engagement (in parallel from [`PARALLEL_FROM`] on), each followed by its
    /// learners' observations, so that nothing per engagement is left to the serial part.
    fn run(&mut self, f: impl Fn(&Config, usize, &mut Slot) + Sync) {
        let f = |cfg: &Config, j: usize, s: &mut Slot| {
            f(cfg, j, s);
            for (k, who) in cfg.learners.iter().enumerate() {
                s.obs[k] = cfg.observe(s, *who);
            }
        };
        let cfg = &self.cfg;
        if self.slots.len() < PARALLEL_FROM {
            for (j, s) in self.slots.iter_mut().enumerate() {
                f(cfg, j, s);
            }
            return;
        }
        let work = |slots: &mut Vec<Slot>| {
            slots
                .par_iter_mut()
                .enumerate()
                .for_each(|(j, s)| f(cfg, j, s))
        };
        match &self.pool {
            Some(p) => p.install(|| work(&mut self.slots)),
            None => work(&mut self.slots),
        }
    }

    fn first_error(&self) -> PyResult<()> {
        match self.slots.iter().find_map(|s| s.error.clone()) {
            Some(e) => Err(err(e)),
            None => Ok(()),
        }
    }
}

/// N engagements stepped together (module docs). Built by the Python environments.
#[pyclass(module = "dogfight._core")]
pub struct EnvBatch {
    inner: Mutex<Batch>,
    n: usize,
    learners: usize,
}

fn lock(m: &Mutex<Batch>) -> std::sync::MutexGuard<'_, Batch> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

#[pymethods]
impl EnvBatch {
    /// `agent`: "pursuer", "evader" or "both"; `opponent`: a law of the standard model (None
    /// with two learners); `start`: None for Value starts, or the two start flights
    /// [[x, y, z, v, gamma, chi]] x 2 with the backward `path` (S1..S7, T) they came from.
    #[new]
    #[pyo3(signature = (num_envs, agent, opponent, control_dt, max_time, clmax, durations, start, path, exit_penalty, autoreset, threads, acmi_path))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_envs: usize,
        agent: &str,
        opponent: Option<String>,
        control_dt: f64,
        max_time: f64,
        clmax: f64,
        durations: (f64, f64),
        start: Option<[[f64; 6]; 2]>,
        path: Option<(Vec<f64>, f64)>,
        exit_penalty: f64,
        autoreset: bool,
        threads: Option<usize>,
        acmi_path: Option<String>,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(err("num_envs: must be at least 1"));
        }
        let learners = match agent {
            "pursuer" => vec![Player::Pursuer],
            "evader" => vec![Player::Evader],
            "both" => vec![Player::Pursuer, Player::Evader],
            other => {
                return Err(err(format!(
                    "agent: unknown agent '{other}' (expected pursuer or evader)"
                )))
            }
        };
        let params = game(clmax)?;
        if let Some(o) = &opponent {
            registry::check_fits(o, dogfight_core::model::ModelKind::Standard, "opponent")
                .map_err(err)?;
        }
        let opts = EngageOptions {
            dt: control_dt,
            max_time,
            ..EngageOptions::default()
        };
        opts.validate()
            .map_err(|e| err(e.to_string().replacen("dt:", "control_dt:", 1)))?;
        if !(exit_penalty.is_finite() && exit_penalty >= 0.0) {
            return Err(err(format!(
                "exit_penalty: must not be negative, got {exit_penalty}"
            )));
        }
        let model = Standard::new(&params);
        let start = match start {
            None => Start::Value(Box::new(
                ValueStarts::new(params, TerminalRanges::default(), durations).map_err(err)?,
            )),
            Some(f) => {
                let flights: [Flight; 2] = f.map(|a| Flight {
                    pos: [a[0], a[1], a[2]],
                    speed: a[3],
                    gamma: a[4],
                    chi: a[5],
                });
                let mut states = [[0.0; 6]; 2];
                for who in Player::BOTH {
                    let i = who.index();
                    states[i] = model
                        .state(who, &flights[i], &format!("start.{}", who.name()))
                        .map_err(err)?;
                }
                EngageProblem::from_states(model.clone(), states, params.capture_radius, opts)
                    .map_err(err)?;
                let path = match path {
                    Some((t, d)) => Some((
                        TerminalParams::new(
                            t.as_slice()
                                .try_into()
                                .map_err(|_| err("start.terminal: needs seven numbers S1..S7"))?,
                        ),
                        d,
                    )),
                    None => None,
                };
                Start::Fixed {
                    states,
                    value: path.map_or(f64::NAN, |(t, d)| fixed_value(&params, t, d)),
                    path,
                }
            }
        };
        if opponent.as_deref() == Some("open-loop")
            && matches!(start, Start::Fixed { path: None, .. })
        {
            return Err(err(
                "opponent: open-loop replays the start's backward path: give start as a backward result",
            ));
        }
        let pool = match threads {
            None => None,
            Some(0) => return Err(err("threads: must be at least 1")),
            Some(k) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(k)
                    .build()
                    .map_err(err)?,
            ),
        };
        let n_learners = learners.len();
        let cfg = Config {
            learners,
            opponent,
            model,
            params,
            opts,
            start,
            exit_penalty,
            autoreset,
            acmi: acmi_path,
        };
        Ok(EnvBatch {
            inner: Mutex::new(Batch {
                cfg,
                slots: (0..num_envs).map(|_| Slot::default()).collect(),
                pool,
            }),
            n: num_envs,
            learners: n_learners,
        })
    }

    /// Resets the engagements whose `seeds` entry is not None... : `seeds[j]` Some(s) starts
    /// episode 0 of seed s, None the next episode of the current seed (the first reset needs
    /// a seed); `mask[j]` false leaves engagement j alone. Returns the observations.
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seeds: Vec<Option<u64>>,
        mask: Vec<bool>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if seeds.len() != self.n || mask.len() != self.n {
            return Err(err(format!(
                "seed: needs one entry per engagement ({})",
                self.n
            )));
        }
        let mut b = lock(&self.inner);
        for (j, s) in b.slots.iter().enumerate() {
            if mask[j] && seeds[j].is_none() && !s.started {
                return Err(err("seed: the first reset needs a seed"));
            }
        }
        let batch = &mut *b;
        py.detach(|| {
            batch.run(|cfg, j, slot| {
                if !mask[j] {
                    slot.reset = false;
                    return;
                }
                match seeds[j] {
                    Some(s) => {
                        slot.seed = s;
                        slot.episode = 0;
                    }
                    None => slot.episode += 1,
                }
                slot.started = true;
                cfg.reset(slot);
            })
        });
        b.first_error()?;
        self.observations(py, &b)
    }

    /// Steps every engagement with `actions` of shape (N, learners, 2) in [-1, 1]
    /// (C_L / C_Lmax, bank / 90 deg; clipped). Returns (observations, rewards, terminated,
    /// truncated, ended, reset); `info()` tells the rest.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: PyReadonlyArray3<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
    )> {
        let a = actions.as_array();
        if a.shape() != [self.n, self.learners, 2] {
            return Err(err(format!(
                "action: must have shape ({}, {}, 2), got {:?}",
                self.n,
                self.learners,
                a.shape()
            )));
        }
        let mut acts = vec![[[0.0; 2]; 2]; self.n];
        for ((j, k, c), v) in a.indexed_iter() {
            if !v.is_finite() {
                return Err(err(format!(
                    "action: must be finite numbers, got {v} (engagement {j})"
                )));
            }
            acts[j][k][c] = *v;
        }
        let mut b = lock(&self.inner);
        if b.slots.iter().any(|s| !s.started) {
            return Err(err("step: call reset before step"));
        }
        let nl = self.learners;
        let batch = &mut *b;
        py.detach(|| batch.run(|cfg, j, slot| cfg.step(slot, &acts[j][..nl])));
        b.first_error()?;
        let obs = self.observations(py, &b)?;
        let mut rew = Vec::with_capacity(self.n * nl);
        let (mut term, mut trunc, mut ended, mut reset) = (
            Vec::with_capacity(self.n),
            Vec::with_capacity(self.n),
            Vec::with_capacity(self.n),
            Vec::with_capacity(self.n),
        );
        for s in &b.slots {
            rew.extend(&s.reward[..nl]);
            let end = if s.reset {
                None
            } else {
                s.stepper.as_ref().and_then(|st| st.end())
            };
            term.push(matches!(end, Some(End::Captured)));
            trunc.push(end.is_some() && !matches!(end, Some(End::Captured)));
            ended.push(s.ended && !s.reset);
            reset.push(s.reset);
        }
        Ok((
            obs,
            array(py, rew, &[self.n, nl])?,
            PyArray1::from_vec(py, term).into_any(),
            PyArray1::from_vec(py, trunc).into_any(),
            PyArray1::from_vec(py, ended).into_any(),
            PyArray1::from_vec(py, reset).into_any(),
        ))
    }

    /// `step` for one engagement with one learner (the single environment's fast path):
    /// returns (observation, reward, terminated, truncated, ended).
    fn step1<'py>(
        &self,
        py: Python<'py>,
        a0: f64,
        a1: f64,
    ) -> PyResult<(Bound<'py, PyAny>, f64, bool, bool, bool)> {
        if self.n != 1 || self.learners != 1 {
            return Err(err("step1: for one engagement with one learner"));
        }
        for v in [a0, a1] {
            if !v.is_finite() {
                return Err(err(format!("action: must be finite numbers, got {v}")));
            }
        }
        let mut b = lock(&self.inner);
        if !b.slots[0].started {
            return Err(err("step: call reset before step"));
        }
        let batch = &mut *b;
        let (cfg, slot) = (&batch.cfg, &mut batch.slots[0]);
        cfg.step(slot, &[[a0, a1]]);
        if let Some(e) = slot.error.clone() {
            return Err(err(e));
        }
        let obs = PyArray1::from_slice(py, &cfg.observe(slot, cfg.learners[0])).into_any();
        let end = slot.stepper.as_ref().and_then(|st| st.end());
        let term = matches!(end, Some(End::Captured));
        Ok((
            obs,
            slot.reward[0],
            term,
            end.is_some() && !term,
            slot.ended,
        ))
    }

    /// Per engagement: (value, terminal S1..S7, seed, episode, t, capture_time, min_range,
    /// outcome), outcome 0 running, 1 captured, 2 timeout, 3 left the domain, 4 integrator
    /// failure; NaN where unknown.
    #[allow(clippy::type_complexity)]
    fn info<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Vec<u64>,
        Vec<u64>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Vec<u8>,
    )> {
        let b = lock(&self.inner);
        let s = &b.slots;
        let nan = f64::NAN;
        fn st(x: &Slot) -> Option<&Stepper<Standard, 6>> {
            x.stepper.as_ref()
        }
        Ok((
            PyArray1::from_vec(py, s.iter().map(|x| x.value).collect()).into_any(),
            array(
                py,
                s.iter()
                    .flat_map(|x| x.terminal.map_or([nan; 7], |t| t.to_array()))
                    .collect(),
                &[self.n, 7],
            )?,
            s.iter().map(|x| x.seed).collect(),
            s.iter().map(|x| x.episode).collect(),
            PyArray1::from_vec(py, s.iter().map(|x| st(x).map_or(nan, |t| t.t())).collect())
                .into_any(),
            PyArray1::from_vec(
                py,
                s.iter()
                    .map(|x| st(x).and_then(|t| t.capture_time()).unwrap_or(nan))
                    .collect(),
            )
            .into_any(),
            PyArray1::from_vec(
                py,
                s.iter()
                    .map(|x| st(x).map_or(nan, |t| t.min_range().0))
                    .collect(),
            )
            .into_any(),
            s.iter()
                .map(|x| match st(x).and_then(|t| t.end()) {
                    None => 0,
                    Some(End::Captured) => 1,
                    Some(End::Timeout) => 2,
                    Some(End::LeftDomain { .. }) => 3,
                    Some(End::IntegratorFailure { .. }) => 4,
                })
                .collect(),
        ))
    }

    /// Both aircraft of engagement `j` as flight rows (x, y, z, vx, vy, vz, v, gamma, chi),
    /// and its time.
    fn flights<'py>(&self, py: Python<'py>, j: usize) -> PyResult<(Bound<'py, PyAny>, f64)> {
        let b = lock(&self.inner);
        let st = b
            .slots
            .get(j)
            .and_then(|s| s.stepper.as_ref())
            .ok_or_else(|| err("env: not reset"))?;
        let m = &b.cfg.model;
        let rows: Vec<f64> = Player::BOTH
            .iter()
            .flat_map(|&w| flight_row(&m.flight(w, &st.states()[w.index()])))
            .collect();
        Ok((array(py, rows, &[2, 9])?, st.t()))
    }

    /// The action (C_L / C_Lmax, bank / 90 deg) of `who`'s open-loop minimax control at time
    /// `t` of engagement `j`'s extremal (Eqs 4-98..4-101 at t_f), or None when the start has
    /// no backward path.
    fn minimax_action(&self, j: usize, who: &str, t: f64) -> PyResult<Option<(f64, f64)>> {
        let who = match who {
            "pursuer" => Player::Pursuer,
            "evader" => Player::Evader,
            o => {
                return Err(err(format!(
                    "agent: unknown agent '{o}' (expected pursuer or evader)"
                )))
            }
        };
        let mut b = lock(&self.inner);
        let batch = &mut *b;
        let slot = batch
            .slots
            .get_mut(j)
            .ok_or_else(|| err("env: no such engagement"))?;
        if slot.replay.is_none() {
            slot.replay = batch.cfg.replay(slot);
        }
        let Some(rep) = &slot.replay else {
            return Ok(None);
        };
        let y = rep.path_at(t);
        let i = who.index();
        let m = &batch.cfg.model;
        let u = m
            .optimal_control_limit(who, &y[2 * i], &y[2 * i + 1])
            .unwrap_or_default();
        Ok(Some((u.cl / m.aircraft[i].cl_max, u.mu / HALF_PI)))
    }
}

impl EnvBatch {
    fn observations<'py>(&self, py: Python<'py>, b: &Batch) -> PyResult<Bound<'py, PyAny>> {
        let mut obs: Vec<f32> = Vec::with_capacity(self.n * self.learners * OBS);
        for s in &b.slots {
            for o in &s.obs[..b.cfg.learners.len()] {
                obs.extend(o);
            }
        }
        let a = PyArray1::from_vec(py, obs);
        Ok(a.reshape(vec![self.n, self.learners, OBS])?.into_any())
    }
}
