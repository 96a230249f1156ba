//! Forward engagements (Ch. VII): both aircraft flown from an initial state, each under a
//! feedback law recomputed every `dt` seconds and held in between (the thesis's "short time
//! interval"); the motion between updates is integrated accurately (DOP853) and capture,
//! |r_E - r_P| = R, is located by event location inside the interval, not on the update grid.
//!
//! Outcomes:
//! - `captured`: the range reached R (the capture time is located to rounding). A start
//!   already inside or on the sphere is captured at t = 0 and flagged `started_inside`.
//! - `escaped`: at an update the range is opening (dr/dt > 0) and the vectogram quartic
//!   (6-95), evaluated with each aircraft's maximum specific lift force F = k_D V^2 C_Lmax
//!   (Eq. 7-6; the vectogram model's own F), has no valid time-to-go or one longer than the
//!   time left before `max_time`. Rationale: the range is growing and the best available
//!   closed-form estimate of how long capture would still take does not fit in the budget,
//!   so the engagement is over as a pursuit; this is what the thesis reports for Runs 2 and 3
//!   of its variations ("capture failed to occur").
//! - `timeout`: `max_time` reached without either.
//! - `stopped`: the path left the model's domain (speed limits, |gamma| near 90 degrees) or a
//!   value turned non-finite; `stop_detail` says which.
//!
//! Open-loop strategies (`Strategy::is_open_loop`) are evaluated continuously, at every
//! right-hand-side evaluation, since they are functions of time only.

use serde::Serialize;

use crate::error::{positive, Error};
use crate::geom::dot;
use crate::model::{Control, Flight, Model};
use crate::ode::{self, EventFn, OdeSystem, StepView, StopReason};
use crate::pair::Pair as Named;
use crate::quartic::time_to_go;
use crate::solve::limits::{domain_margins, Limits};
use crate::solve::stepper::{range, Approach, Watch};
use crate::solve::Solved;
use crate::strategy::{Diagnostics, Observation, Strategy};
use crate::Player;

/// How to fly an engagement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngageOptions {
    /// Interval between control updates, s.
    pub dt: f64,
    /// Longest engagement, s.
    pub max_time: f64,
    /// Integrator settings for the motion between updates.
    pub ode: ode::Options,
    /// Domain limits.
    pub limits: Limits,
}

impl Default for EngageOptions {
    fn default() -> Self {
        EngageOptions {
            dt: 0.01,
            max_time: 60.0,
            ode: ode::Options::default(),
            limits: Limits::default(),
        }
    }
}

/// The most control updates one engagement may take, `max_time / dt`: a bound on its work
/// and on the updates it keeps, checked by [`EngageOptions::validate`] before any work.
pub const MAX_UPDATES: f64 = 1e6;

impl EngageOptions {
    /// Checks every field: `dt` and `max_time` positive, `dt` at most `max_time`, at most
    /// [`MAX_UPDATES`] updates.
    pub fn validate(&self) -> Result<(), Error> {
        positive("dt", self.dt)?;
        positive("max_time", self.max_time)?;
        if self.dt > self.max_time {
            return Err(Error::field(
                "dt",
                format!(
                    "{} s is longer than max_time = {} s (the controls would never be updated)",
                    crate::error::num(self.dt),
                    crate::error::num(self.max_time)
                ),
            ));
        }
        let n = self.max_time / self.dt;
        if n > MAX_UPDATES {
            return Err(Error::field(
                "dt",
                format!(
                    "max_time / dt = {} s / {} s = {} control updates, more than {MAX_UPDATES:e}; \
                     use a larger dt or a shorter max_time",
                    crate::error::num(self.max_time),
                    crate::error::num(self.dt),
                    crate::error::num(n.ceil()),
                ),
            ));
        }
        self.ode.validate()?;
        crate::solve::limits::check_tolerances(&self.ode)?;
        self.limits.validate()
    }
}

/// How an engagement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The range reached R.
    Captured,
    /// The range is opening and no capture fits in the time left (module docs).
    Escaped,
    /// `max_time` reached.
    Timeout,
    /// The path left the model's domain.
    Stopped,
}

impl Outcome {
    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Captured => "captured",
            Outcome::Escaped => "escaped",
            Outcome::Timeout => "timeout",
            Outcome::Stopped => "stopped",
        }
    }
}

/// The state and decisions at one control update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update<const N: usize> {
    /// Time since the start, s.
    pub t: f64,
    /// `[x_P, x_E]`.
    pub state: [[f64; N]; 2],
    /// The controls chosen (held until the next update, or live for open-loop laws).
    pub controls: [Control; 2],
    /// What each law computed.
    pub diagnostics: [Diagnostics; 2],
    /// Range |r_E - r_P|, ft.
    pub range: f64,
}

/// A flown engagement.
#[derive(Debug, Clone, PartialEq)]
pub struct EngageSolution<const N: usize> {
    /// How it ended.
    pub outcome: Outcome,
    /// When the range reached R.
    pub capture_time: Option<f64>,
    /// When it ended (capture, escape decision, timeout, or stop).
    pub end_time: f64,
    /// Least range seen (located between updates by the zero of dr/dt), ft.
    pub min_range: f64,
    /// When.
    pub min_range_time: f64,
    /// Every update.
    pub updates: Vec<Update<N>>,
    /// `[x_P, x_E]` at `end_time`.
    pub final_state: [[f64; N]; 2],
    /// The start was already inside (or on) the capture sphere.
    pub started_inside: bool,
    /// Why it stopped, for `Outcome::Stopped`.
    pub stop_detail: Option<String>,
    /// `[pursuer, evader]`: the updates at which each law used its documented fallback
    /// ([`Diagnostics::fallback`]), counted over [`updates`](Self::updates).
    pub fallbacks: [Fallbacks; 2],
}

/// How often one law fell back during an engagement (e.g. no valid root of the quartic
/// (6-95) for the vectogram-based laws, or no converged solve for `optimal`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Fallbacks {
    /// Updates at which the law used its fallback.
    pub updates: usize,
    /// The time of the first of them, s.
    pub first: Option<f64>,
}

impl<const N: usize> Update<N> {
    /// `[x_P, x_E]`, named.
    pub fn states(&self) -> Named<[f64; N]> {
        self.state.into()
    }
}

impl<const N: usize> EngageSolution<N> {
    /// `[x_P, x_E]` at `end_time`, named.
    pub fn final_states(&self) -> Named<[f64; N]> {
        self.final_state.into()
    }

    /// Counts the laws' fallbacks at an update, and keeps the update if `keep`.
    fn record(&mut self, u: Update<N>, keep: bool) {
        for (f, d) in self.fallbacks.iter_mut().zip(&u.diagnostics) {
            if d.fallback {
                f.updates += 1;
                f.first.get_or_insert(u.t);
            }
        }
        if keep {
            self.updates.push(u);
        }
    }
}

/// An engagement: a model, both initial states, R and options.
#[derive(Debug, Clone)]
pub struct EngageProblem<M, const N: usize> {
    model: M,
    initial: [[f64; N]; 2],
    capture_radius: f64,
    options: EngageOptions,
}

impl<M: Model<N>, const N: usize> EngageProblem<M, N> {
    /// Validates the options and the initial flight conditions (named `pursuer.*`,
    /// `evader.*` in errors).
    pub fn new(
        model: M,
        initial: [Flight; 2],
        capture_radius: f64,
        options: EngageOptions,
    ) -> Result<Self, Error> {
        options.validate()?;
        positive("capture_radius", capture_radius)?;
        let mut x = [[0.0; N]; 2];
        for who in Player::BOTH {
            let i = who.index();
            x[i] = model.state(who, &initial[i], who.name())?;
        }
        Self::from_states(model, x, capture_radius, options)
    }

    /// From model states `[x_P, x_E]` (checked against the domain limits).
    pub fn from_states(
        model: M,
        initial: [[f64; N]; 2],
        capture_radius: f64,
        options: EngageOptions,
    ) -> Result<Self, Error> {
        options.validate()?;
        positive("capture_radius", capture_radius)?;
        for who in Player::BOTH {
            let x = &initial[who.index()];
            if x.iter().any(|v| !v.is_finite()) {
                return Err(Error::field(
                    who.name(),
                    "the initial state has a non-finite value",
                ));
            }
            let m = domain_margins(&model, who, x, &options.limits);
            for (v, field) in m.iter().zip(crate::solve::limits::LIMIT_FIELDS) {
                if *v <= 0.0 {
                    return Err(Error::field(
                        format!("{}.{field}", who.name()),
                        format!("the initial state is outside limits.{field}"),
                    ));
                }
            }
        }
        Ok(EngageProblem {
            model,
            initial,
            capture_radius,
            options,
        })
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// `[x_P, x_E]` at t = 0.
    pub fn initial(&self) -> &[[f64; N]; 2] {
        &self.initial
    }

    /// The options.
    pub fn options(&self) -> &EngageOptions {
        &self.options
    }

    /// R.
    pub fn capture_radius(&self) -> f64 {
        self.capture_radius
    }

    /// `[x_P, x_E]` at t = 0, named.
    pub fn initial_states(&self) -> Named<[f64; N]> {
        self.initial.into()
    }

    /// Flies the engagement ([`simulate`]) and keeps the problem with its solution.
    pub fn simulate(
        &self,
        pursuer: &mut dyn Strategy<M, N>,
        evader: &mut dyn Strategy<M, N>,
    ) -> Solved<Self, EngageSolution<N>> {
        Solved::new(self.clone(), simulate(self, pursuer, evader))
    }
}

type Pair<const N: usize> = [[f64; N]; 2];

fn relative<M: Model<N>, const N: usize>(m: &M, y: &Pair<N>) -> ([f64; 3], [f64; 3]) {
    crate::model::relative(m, &y[0], &y[1])
}

fn observe<'a, M: Model<N>, const N: usize>(
    m: &'a M,
    t: f64,
    me: Player,
    y: &'a Pair<N>,
    capture_radius: f64,
) -> Observation<'a, M, N> {
    let i = me.index();
    Observation {
        t,
        me,
        own: &y[i],
        opponent: &y[1 - i],
        model: m,
        capture_radius,
        kinematics: None,
    }
}

/// Both aircraft's dynamics under held (or live open-loop) controls.
struct Flyer<'a, 'b, M: Model<N>, const N: usize> {
    model: &'a M,
    capture_radius: f64,
    held: [Option<M::Held>; 2],
    laws: [&'b mut dyn Strategy<M, N>; 2],
}

impl<M: Model<N>, const N: usize> OdeSystem<Pair<N>> for Flyer<'_, '_, M, N> {
    #[inline]
    fn rhs(&mut self, t: f64, y: &Pair<N>, dy: &mut Pair<N>) {
        for who in Player::BOTH {
            let i = who.index();
            dy[i] = match &self.held[i] {
                Some(u) => self.model.dynamics_held(who, &y[i], u),
                None => {
                    let obs = observe(self.model, t, who, y, self.capture_radius);
                    let u = self.laws[i].decide(&obs).control;
                    self.model.dynamics(who, &y[i], &u)
                }
            };
        }
    }
}

/// Flies the engagement with `pursuer` and `evader` laws, keeping every update.
pub fn simulate<M: Model<N>, const N: usize>(
    problem: &EngageProblem<M, N>,
    pursuer: &mut dyn Strategy<M, N>,
    evader: &mut dyn Strategy<M, N>,
) -> EngageSolution<N> {
    fly(problem, pursuer, evader, true, [false; 2])
}

/// What [`simulate_with`] keeps and when it stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Flying {
    /// Keep every update ([`EngageSolution::updates`]; else it is empty).
    pub keep_updates: bool,
    /// `[pursuer, evader]`: end the engagement as `stopped` at the first update where that
    /// law uses its fallback ([`Diagnostics::fallback`]), instead of flying the fallback
    /// (`fallback = "none"`).
    pub stop_on_fallback: [bool; 2],
}

/// [`simulate`] with the choices of [`Flying`].
pub fn simulate_with<M: Model<N>, const N: usize>(
    problem: &EngageProblem<M, N>,
    pursuer: &mut dyn Strategy<M, N>,
    evader: &mut dyn Strategy<M, N>,
    how: Flying,
) -> EngageSolution<N> {
    fly(
        problem,
        pursuer,
        evader,
        how.keep_updates,
        how.stop_on_fallback,
    )
}

/// [`simulate`] without keeping the updates ([`EngageSolution::updates`] is empty; the
/// fallback counts are kept): the same outcome, times and ranges in constant memory, for
/// outputs that need no path (summaries, sweep rows).
pub fn simulate_summary<M: Model<N>, const N: usize>(
    problem: &EngageProblem<M, N>,
    pursuer: &mut dyn Strategy<M, N>,
    evader: &mut dyn Strategy<M, N>,
) -> EngageSolution<N> {
    fly(problem, pursuer, evader, false, [false; 2])
}

fn fly<M: Model<N>, const N: usize>(
    problem: &EngageProblem<M, N>,
    pursuer: &mut dyn Strategy<M, N>,
    evader: &mut dyn Strategy<M, N>,
    keep: bool,
    strict: [bool; 2],
) -> EngageSolution<N> {
    let m = &problem.model;
    let opts = &problem.options;
    let big_r = problem.capture_radius;
    let r2 = big_r * big_r;
    let mut y = problem.initial;
    let r0 = range(&y);
    let mut sol = EngageSolution {
        outcome: Outcome::Timeout,
        capture_time: None,
        end_time: 0.0,
        min_range: r0,
        min_range_time: 0.0,
        updates: match keep {
            true => Vec::with_capacity((opts.max_time / opts.dt).ceil().min(1e5) as usize + 1),
            false => Vec::new(),
        },
        final_state: y,
        started_inside: false,
        stop_detail: None,
        fallbacks: [Fallbacks::default(); 2],
    };
    let mut flyer = Flyer {
        model: m,
        capture_radius: big_r,
        held: [None, None],
        laws: [pursuer, evader],
    };
    let decide_all = |flyer: &mut Flyer<'_, '_, M, N>, t: f64, y: &Pair<N>| {
        let mut controls = [Control::Direction([0.0; 3]); 2];
        let mut diagnostics = [Diagnostics::default(); 2];
        for who in Player::BOTH {
            let i = who.index();
            let obs = observe(m, t, who, y, big_r);
            let d = flyer.laws[i].decide(&obs);
            flyer.held[i] = (!flyer.laws[i].is_open_loop()).then(|| flyer.model.hold(&d.control));
            controls[i] = d.control.into();
            diagnostics[i] = d.diagnostics;
        }
        (controls, diagnostics)
    };

    if r0 <= big_r {
        let (controls, diagnostics) = decide_all(&mut flyer, 0.0, &y);
        sol.record(
            Update {
                t: 0.0,
                state: y,
                controls,
                diagnostics,
                range: r0,
            },
            keep,
        );
        sol.outcome = Outcome::Captured;
        sol.capture_time = Some(0.0);
        sol.started_inside = true;
        return sol;
    }

    let mut watches = Watch::all(m, r2, opts.limits);
    let mut ode_opts = opts.ode;
    let n_updates = (opts.max_time / opts.dt).ceil() as u64;
    let mut t = 0.0;
    for k in 1..=n_updates {
        let (controls, diagnostics) = decide_all(&mut flyer, t, &y);
        if let Some(who) = Player::BOTH
            .into_iter()
            .find(|w| strict[w.index()] && diagnostics[w.index()].fallback)
        {
            sol.record(
                Update {
                    t,
                    state: y,
                    controls,
                    diagnostics,
                    range: range(&y),
                },
                keep,
            );
            sol.outcome = Outcome::Stopped;
            sol.stop_detail = Some(format!(
                "the {who}'s law needed its fallback at t = {t:.4} s (fallback = \"none\")"
            ));
            sol.end_time = t;
            sol.final_state = y;
            return sol;
        }
        sol.record(
            Update {
                t,
                state: y,
                controls,
                diagnostics,
                range: range(&y),
            },
            keep,
        );
        let t_next = (k as f64 * opts.dt).min(opts.max_time);
        let mut events: Vec<&mut dyn EventFn<Pair<N>>> = watches
            .iter_mut()
            .map(|w| w as &mut dyn EventFn<Pair<N>>)
            .collect();
        let mut approach = Approach::new(m, sol.min_range, sol.min_range_time);
        let mut on_step = |s: &mut StepView<'_, Pair<N>, Flyer<'_, '_, M, N>>| approach.on_step(s);
        let result = ode::integrate(
            &mut flyer,
            t,
            y,
            t_next,
            &ode_opts,
            &mut events,
            &mut on_step,
        );
        drop(events);
        (sol.min_range, sol.min_range_time) = (approach.min_range, approach.min_time);
        if let Some(h) = approach.next_h {
            ode_opts.h_init = Some(h);
        }
        match result {
            Ok(out) => {
                t = out.t;
                y = out.y;
                if let StopReason::Event { index } = out.stop {
                    sol.end_time = t;
                    sol.final_state = y;
                    if index == 0 {
                        sol.outcome = Outcome::Captured;
                        sol.capture_time = Some(t);
                        sol.min_range = big_r;
                        sol.min_range_time = t;
                    } else {
                        sol.outcome = Outcome::Stopped;
                        if let Watch::Domain { who, which, .. } = &watches[index] {
                            let what = ["max_speed", "min_speed", "max_abs_gamma"][*which];
                            sol.stop_detail = Some(format!("{who} left limits.{what}"));
                        }
                    }
                    return sol;
                }
            }
            Err(e) => {
                sol.outcome = Outcome::Stopped;
                sol.stop_detail = Some(format!("integrator: {e}"));
                sol.end_time = t;
                sol.final_state = y;
                return sol;
            }
        }
        if escaped(m, &y, big_r, opts.max_time - t) {
            sol.outcome = Outcome::Escaped;
            break;
        }
    }
    sol.end_time = t;
    sol.final_state = y;
    sol
}

/// The escape rule of the module docs.
fn escaped<M: Model<N>, const N: usize>(m: &M, y: &Pair<N>, big_r: f64, time_left: f64) -> bool {
    let (r, v) = relative(m, y);
    if dot(&r, &v) <= 0.0 {
        return false;
    }
    let d = m.max_force(Player::Pursuer, &y[0]) - m.max_force(Player::Evader, &y[1]);
    match time_to_go(r, v, big_r, d).value {
        None => true,
        Some(tau) => tau > time_left,
    }
}
