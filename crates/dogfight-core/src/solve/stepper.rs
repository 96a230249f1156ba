//! A steppable engagement: both aircraft advanced one control interval at a time with
//! controls given from outside and held over the interval (the thesis's "short time
//! interval" of Ch. VII), for callers that choose the controls themselves, such as a
//! reinforcement-learning environment.
//!
//! The shape follows diffsol's problem -> solver -> state split: an [`EngageProblem`]
//! (model, initial states, R, options) is turned into a [`Stepper`], which owns the state
//! (time, both states, least range, how it ended) and advances it with [`Stepper::step`].
//! Inside an interval the motion is integrated by DOP853 ([`crate::ode::integrate`]) exactly
//! as [`crate::solve::engage::simulate`] integrates it: the same events (capture
//! |r_E - r_P| = R, Eq. 2-13, and the domain limits), located inside the interval by the
//! integrator's event location, the same least-range tracking (the zero of dr/dt inside a
//! step), the same update grid t_k = min(k dt, max_time) and the same first step (the step
//! size the controller proposed at the end of the previous interval). Stepping with the
//! controls a pair of feedback laws chooses at each update therefore reproduces `simulate`
//! bit for bit until `simulate` would declare an escape (the stepper has no escape rule: a
//! caller that wants one decides it itself).

use crate::geom::{dot, sub};
use crate::model::{Kinematics, Model};
use crate::ode::{self, EventFn, OdeSystem, Stats, StepView, StopReason};
use crate::solve::engage::{EngageProblem, Outcome};
use crate::solve::limits::{capture_margin, domain_margins, Limits, LIMIT_FIELDS};
use crate::strategy::{Decision, Observation, Strategy};
use crate::Player;

type Pair<const N: usize> = [[f64; N]; 2];

/// How a stepped engagement ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// The range reached R (Eq. 2-13); the time is [`Stepper::capture_time`].
    Captured,
    /// `max_time` was reached without capture.
    Timeout,
    /// `player`'s state left the domain limit `limit` (`max_speed`, `min_speed` or
    /// `max_abs_gamma`, see [`Limits`]).
    LeftDomain {
        /// Whose state.
        player: Player,
        /// Which limit.
        limit: &'static str,
    },
    /// The integrator failed (step size underflow, too many steps, non-finite values).
    IntegratorFailure {
        /// The integrator's message.
        message: String,
    },
}

impl End {
    /// The engagement outcome of the same name as [`crate::solve::engage::simulate`] gives.
    pub fn outcome(&self) -> Outcome {
        match self {
            End::Captured => Outcome::Captured,
            End::Timeout => Outcome::Timeout,
            End::LeftDomain { .. } | End::IntegratorFailure { .. } => Outcome::Stopped,
        }
    }

    /// `simulate`'s `stop_detail` for the same ending (None unless stopped).
    pub fn detail(&self) -> Option<String> {
        match self {
            End::LeftDomain { player, limit } => Some(format!("{player} left limits.{limit}")),
            End::IntegratorFailure { message } => Some(format!("integrator: {message}")),
            _ => None,
        }
    }
}

/// Both aircraft under held controls.
struct Held<'a, M: Model<N>, const N: usize> {
    model: &'a M,
    controls: [M::Held; 2],
}

impl<M: Model<N>, const N: usize> OdeSystem<Pair<N>> for Held<'_, M, N> {
    #[inline]
    fn rhs(&mut self, _t: f64, y: &Pair<N>, dy: &mut Pair<N>) {
        for who in Player::BOTH {
            let i = who.index();
            dy[i] = self.model.dynamics_held(who, &y[i], &self.controls[i]);
        }
    }
}

/// One event of an interval: index 0 the capture sphere, then the three domain margins of
/// each player ([`Watch::all`]). Each event computes its own value: the capture margin from
/// the positions alone (no trigonometry) and a domain margin from [`Model::flight`], so
/// computing one value costs less than checking whether a point was seen before.
pub(crate) enum Watch<'a, M> {
    /// (|r|^2 - R^2) / R^2 ([`capture_margin`]; every model's state starts with the
    /// position).
    Capture { r2: f64 },
    /// [`domain_margins`] of `who`, margin `which`.
    Domain {
        model: &'a M,
        who: Player,
        which: usize,
        limits: Limits,
    },
}

impl<'a, M> Watch<'a, M> {
    /// The seven events of an engagement with R^2 = `r2` and `limits`, in the order of
    /// [`StopReason::Event`]'s index: capture, then the pursuer's and the evader's margins
    /// ([`LIMIT_FIELDS`]).
    pub(crate) fn all(model: &'a M, r2: f64, limits: Limits) -> [Watch<'a, M>; 7] {
        core::array::from_fn(|k| match k {
            0 => Watch::Capture { r2 },
            _ => Watch::Domain {
                model,
                who: Player::BOTH[(k - 1) / 3],
                which: (k - 1) % 3,
                limits,
            },
        })
    }
}

impl<M: Model<N>, const N: usize> EventFn<Pair<N>> for Watch<'_, M> {
    #[inline]
    fn value(&mut self, _t: f64, y: &Pair<N>) -> f64 {
        match self {
            Watch::Capture { r2 } => capture_margin(&y[0], &y[1], *r2),
            Watch::Domain {
                model,
                who,
                which,
                limits,
            } => domain_margins(*model, *who, &y[who.index()], limits)[*which],
        }
    }
}

/// An engagement advanced one control interval at a time (module docs).
#[derive(Debug, Clone)]
pub struct Stepper<M, const N: usize> {
    problem: EngageProblem<M, N>,
    ode: ode::Options,
    t: f64,
    y: Pair<N>,
    updates: u64,
    n_updates: u64,
    min_range: f64,
    min_range_time: f64,
    capture_time: Option<f64>,
    started_inside: bool,
    end: Option<End>,
    /// Both aircraft's kinematics at `y` (computed once per state: the closest-approach
    /// test, the laws' observations and the callers all use them).
    kinematics: [Kinematics; 2],
    /// The integrator's work so far.
    work: Stats,
}

impl<M: Model<N>, const N: usize> Stepper<M, N> {
    /// The stepper at t = 0 of `problem` (validated by its constructor). A start inside or on
    /// the capture sphere ends at once, captured at t = 0, as in `simulate`.
    pub fn new(problem: EngageProblem<M, N>) -> Self {
        let y = *problem.initial();
        let opts = *problem.options();
        let kinematics = kinematics_of(problem.model(), &y);
        let r0 = range(&y);
        let inside = r0 <= problem.capture_radius();
        Stepper {
            ode: opts.ode,
            t: 0.0,
            y,
            updates: 0,
            n_updates: (opts.max_time / opts.dt).ceil() as u64,
            min_range: r0,
            min_range_time: 0.0,
            capture_time: inside.then_some(0.0),
            started_inside: inside,
            end: inside.then_some(End::Captured),
            kinematics,
            work: Stats::default(),
            problem,
        }
    }

    /// The problem being stepped.
    pub fn problem(&self) -> &EngageProblem<M, N> {
        &self.problem
    }

    /// Time since the start, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// `[x_P, x_E]` now.
    pub fn states(&self) -> &Pair<N> {
        &self.y
    }

    /// The pursuer's and the evader's [`Model::kinematics`] now (kept with the state: no
    /// trigonometry on a call).
    pub fn kinematics(&self) -> &[Kinematics; 2] {
        &self.kinematics
    }

    /// The integrator's work so far, summed over the intervals that completed (right-hand
    /// side evaluations, accepted and rejected steps).
    pub fn work(&self) -> Stats {
        self.work
    }

    /// Control intervals stepped so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// |r_E - r_P| now, ft.
    pub fn range(&self) -> f64 {
        range(&self.y)
    }

    /// Least range so far and when (located between updates by the zero of dr/dt).
    pub fn min_range(&self) -> (f64, f64) {
        (self.min_range, self.min_range_time)
    }

    /// When the range reached R, if it did.
    pub fn capture_time(&self) -> Option<f64> {
        self.capture_time
    }

    /// The start was inside (or on) the capture sphere.
    pub fn started_inside(&self) -> bool {
        self.started_inside
    }

    /// How it ended, or `None` while it runs.
    pub fn end(&self) -> Option<&End> {
        self.end.as_ref()
    }

    /// What `me` observes now (for a [`Strategy`]).
    pub fn observation(&self, me: Player) -> Observation<'_, M, N> {
        let i = me.index();
        Observation {
            t: self.t,
            me,
            own: &self.y[i],
            opponent: &self.y[1 - i],
            model: self.problem.model(),
            capture_radius: self.problem.capture_radius(),
            kinematics: Some(self.kinematics),
        }
    }

    /// `law`'s decision for `me` now.
    pub fn decide(&self, law: &mut dyn Strategy<M, N>, me: Player) -> Decision<M::Control> {
        law.decide(&self.observation(me))
    }

    /// Advances one control interval, to t_k = min(k dt, max_time), with `controls`
    /// (pursuer, evader) held, stopping inside the interval at capture or when a state
    /// leaves the domain. Returns how the engagement ended, or `None` while it runs. Once
    /// ended, further calls change nothing.
    pub fn step(&mut self, controls: [M::Control; 2]) -> Option<&End> {
        if self.end.is_some() {
            return self.end.as_ref();
        }
        let model = self.problem.model();
        let opts = self.problem.options();
        let big_r = self.problem.capture_radius();
        self.updates += 1;
        let t_next = (self.updates as f64 * opts.dt).min(opts.max_time);
        let mut watches = Watch::all(model, big_r * big_r, opts.limits);
        let mut events: [&mut dyn EventFn<Pair<N>>; 7] = {
            let [a, b, c, d, e, f, g] = &mut watches;
            [a, b, c, d, e, f, g]
        };
        let mut approach = Approach::new(model, self.min_range, self.min_range_time);
        // r . v at the interval's start: the end of the last interval's last step.
        approach.last_rv = Some((self.t, range_rate_numerator(&self.kinematics)));
        let mut on_step = |s: &mut StepView<'_, Pair<N>, Held<'_, M, N>>| approach.on_step(s);
        let mut sys = Held {
            model,
            controls: controls.map(|u| model.hold(&u)),
        };
        let result = ode::integrate(
            &mut sys,
            self.t,
            self.y,
            t_next,
            &self.ode,
            &mut events,
            &mut on_step,
        );
        (self.min_range, self.min_range_time) = (approach.min_range, approach.min_time);
        if let Some(h) = approach.next_h {
            self.ode.h_init = Some(h);
        }
        match result {
            Ok(out) => {
                self.work.n_rhs += out.stats.n_rhs;
                self.work.n_accepted += out.stats.n_accepted;
                self.work.n_rejected += out.stats.n_rejected;
                self.t = out.t;
                self.y = out.y;
                // The last step handed to the tracker ends at `out` (integrate's contract:
                // at t_next, or at the located event it stops at).
                self.kinematics = match approach.last_kinematics {
                    Some((t, k)) if t == out.t => k,
                    _ => kinematics_of(model, &out.y),
                };
                match out.stop {
                    StopReason::Event { index: 0 } => {
                        self.capture_time = Some(out.t);
                        (self.min_range, self.min_range_time) = (big_r, out.t);
                        self.end = Some(End::Captured);
                    }
                    StopReason::Event { index } => {
                        self.end = Some(End::LeftDomain {
                            player: Player::BOTH[(index - 1) / 3],
                            limit: LIMIT_FIELDS[(index - 1) % 3],
                        });
                    }
                    StopReason::Reached if self.updates >= self.n_updates => {
                        self.end = Some(End::Timeout);
                    }
                    StopReason::Reached => {}
                }
            }
            Err(e) => {
                self.end = Some(End::IntegratorFailure {
                    message: e.to_string(),
                });
            }
        }
        self.end.as_ref()
    }
}

/// The range |r_E - r_P| of a pair (positions first in every model's state).
pub(crate) fn range<const N: usize>(y: &Pair<N>) -> f64 {
    let r = crate::model::relative_position(&y[0], &y[1]);
    dot(&r, &r).sqrt()
}

/// The closest approach over the accepted steps of the integration of an interval: the least
/// range at the steps' ends and, where r . v turns from negative to non-negative inside a
/// step, at its located zero; and the integrator's proposal for the step after the last one,
/// for the next interval's first step.
pub(crate) struct Approach<'a, M> {
    model: &'a M,
    /// The least range so far, ft.
    pub(crate) min_range: f64,
    /// When it was reached, s.
    pub(crate) min_time: f64,
    /// The step-size controller's proposal after the last accepted step, s: the next
    /// interval's first step. Not the last step's length, which is mostly the short remainder
    /// that lands on the update time: carried over, it made every 0.1 s interval take two
    /// steps (a short one, then the remainder) where the controller proposed ~0.4 s, twice
    /// the work of the one step that passes the same error test (0.1 s intervals of
    /// the vector environment's benchmark engagement: 2.02 -> 1.01 steps per interval).
    pub(crate) next_h: Option<f64>,
    /// r . v at the end of the last step, the start of the next (computed once per point).
    pub(crate) last_rv: Option<(f64, f64)>,
    /// The time of the end of the last step and both aircraft's kinematics there (the
    /// pursuer's, the evader's), from which its r . v came.
    pub(crate) last_kinematics: Option<(f64, [Kinematics; 2])>,
}

/// Both aircraft's [`Model::kinematics`] in the pair `y`.
#[inline]
fn kinematics_of<M: Model<N>, const N: usize>(model: &M, y: &Pair<N>) -> [Kinematics; 2] {
    Player::BOTH.map(|who| model.kinematics(who, &y[who.index()]))
}

/// r . v of the relative position and velocity (Eqs 6-73, 6-74) of both aircraft's
/// kinematics `k`: the same values as [`crate::model::relative`] of their states.
#[inline]
fn range_rate_numerator(k: &[Kinematics; 2]) -> f64 {
    dot(&sub(&k[1].pos, &k[0].pos), &sub(&k[1].vel, &k[0].vel))
}

impl<'a, M> Approach<'a, M> {
    /// Tracking from the least range `min_range` reached at `min_time`.
    pub(crate) fn new(model: &'a M, min_range: f64, min_time: f64) -> Self {
        Approach {
            model,
            min_range,
            min_time,
            next_h: None,
            last_rv: None,
            last_kinematics: None,
        }
    }

    /// One accepted step.
    pub(crate) fn on_step<const N: usize, F>(&mut self, s: &mut StepView<'_, Pair<N>, F>)
    where
        M: Model<N>,
        F: OdeSystem<Pair<N>>,
    {
        let model = self.model;
        let rv = |_t: f64, y: &Pair<N>| range_rate_numerator(&kinematics_of(model, y));
        let ga = match self.last_rv {
            Some((t, g)) if t == s.t_prev() => g,
            _ => rv(s.t_prev(), s.y_prev()),
        };
        let kb = kinematics_of(model, s.y());
        let gb = range_rate_numerator(&kb);
        self.last_rv = Some((s.t(), gb));
        self.last_kinematics = Some((s.t(), kb));
        if ga < 0.0 && gb >= 0.0 {
            let (tr, yr) = s.locate_root(rv, s.t_prev(), ga, s.t(), gb);
            let rr = range(&yr);
            if rr < self.min_range {
                (self.min_range, self.min_time) = (rr, tr);
            }
        }
        let rb = range(s.y());
        if rb < self.min_range {
            (self.min_range, self.min_time) = (rb, s.t());
        }
        self.next_h = Some(s.solver().h_next().abs());
    }
}
