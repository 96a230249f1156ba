//! The segment-and-restart integration of a backward minimax path, shared by the backward
//! solver ([`crate::solve::backward`]) and the shooting solver ([`crate::solve::shoot`]).
//!
//! The optimal control law has a kink where the standard model's lift saturates
//! ([`Model::control_switch`]). A step that straddles it loses the integrator's order, so
//! the path is integrated segment by segment: each player's branch of the law is held
//! fixed ([`Model::optimal_control_on_branch`]) and the switch functions are watched as
//! events; at a switch the segment ends, the branches are set afresh from the signs of
//! the switch functions there and the integrator restarts with the last step size.
//! The path also ends (a terminal event) where it leaves the domain limits
//! ([`domain_margins`]) or, unless told otherwise, enters the capture sphere before t_f
//! ([`capture_margin`]).
//!
//! # The switch cap
//!
//! One path may restart at most [`MAX_SWITCHES`] times. More switches than that on one
//! path is chattering of the law (a singular arc of the game, not a sequence of kinks), and
//! the caller chooses what happens then ([`AtCap`]): the backward solver integrates on
//! without watching the switch functions (a path is always returned), the shooting solver
//! rejects the trial point.

use crate::model::Model;
use crate::ode::{self, EventFn, OdeError, OdeState, OdeSystem, StepView, StopReason};
use crate::solve::backward::Augmented;
use crate::solve::limits::{capture_margin, domain_margins, Limits};
use crate::Player;

/// The largest number of restarts at lift-saturation switches on one path ([`AtCap`]).
pub const MAX_SWITCHES: usize = 500;

/// What happens at the [`MAX_SWITCHES`]-th switch of one path and after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtCap {
    /// Stop watching the switch functions and integrate the rest of the path with the
    /// branches held (the backward solver: a path is always returned).
    IgnoreSwitches,
    /// End the path at the next switch (the shooting solver:
    /// such a trial point has no residual).
    Reject,
}

/// A path state that carries both players' states and costates: the plain augmented state
/// `[x_P, lambda_P, x_E, lambda_E]` or a variational state that carries derivatives beside
/// them.
pub(crate) trait PathState<const N: usize>: OdeState {
    /// The state of player `i` (0 pursuer, 1 evader).
    fn state(&self, i: usize) -> &[f64; N];
    /// The costates of player `i`.
    fn costate(&self, i: usize) -> &[f64; N];
}

impl<const N: usize> PathState<N> for Augmented<N> {
    #[inline]
    fn state(&self, i: usize) -> &[f64; N] {
        &self[2 * i]
    }
    #[inline]
    fn costate(&self, i: usize) -> &[f64; N] {
        &self[2 * i + 1]
    }
}

/// A right-hand side whose lift-law branches ([`Model::optimal_control_on_branch`]) the
/// driver sets: per player `Some(true)` saturated, `Some(false)` interior, `None` the law
/// as it is.
pub(crate) trait Branched {
    /// The branches, `[pursuer, evader]`.
    fn branches(&mut self) -> &mut [Option<bool>; 2];
}

/// Each player's branch from the signs of the switch functions at `y`; `hint` decides
/// where a function is zero (or NaN).
pub(crate) fn branches_at<M: Model<N>, S: PathState<N>, const N: usize>(
    model: &M,
    y: &S,
    hint: [Option<bool>; 2],
) -> [Option<bool>; 2] {
    Player::BOTH.map(|who| {
        let i = who.index();
        model
            .control_switch(who, y.state(i), y.costate(i))
            .and_then(|g| {
                if g > 0.0 {
                    Some(true)
                } else if g < 0.0 {
                    Some(false)
                } else {
                    hint[i]
                }
            })
    })
}

/// The branches at t_f, where the switch functions vanish: from their first-order
/// behaviour, with the control costates replaced by -dlambda/dt(t_f) as in
/// [`Model::optimal_control_limit`] (Eqs 4-98..4-101).
pub(crate) fn terminal_branches<M: Model<N>, S: PathState<N>, const N: usize>(
    model: &M,
    y0: &S,
) -> [Option<bool>; 2] {
    let hint = Player::BOTH.map(|who| {
        let i = who.index();
        let (x, lam) = (y0.state(i), y0.costate(i));
        let u = model.optimal_control_limit(who, x, lam).unwrap_or_default();
        let rate = model.costate_rate(who, x, lam, &u);
        let mut eff = *lam;
        for k in model.control_costates() {
            eff[k] = -rate[k];
        }
        model.control_switch(who, x, &eff).map(|g| g > 0.0)
    });
    branches_at(model, y0, hint)
}

/// What [`integrate`] shows the caller of each accepted step: the step, and the branches
/// held on it.
pub(crate) type OnStep<'a, S, F> = dyn FnMut(&mut StepView<'_, S, F>, &[Option<bool>; 2]) + 'a;

/// How a path ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum End {
    /// The requested duration was integrated.
    Reached,
    /// Domain margin `which` of `who` ([`domain_margins`]: 0 max speed, 1 min speed,
    /// 2 flight-path angle) reached zero.
    Domain { who: Player, which: usize },
    /// The path entered the capture sphere before t_f.
    Capture,
    /// A switch beyond [`MAX_SWITCHES`] with [`AtCap::Reject`].
    TooManySwitches,
}

/// The end of a path.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Outcome<S> {
    /// The time where it ended (t - t_f <= 0).
    pub t: f64,
    /// The state there.
    pub y: S,
    /// Why.
    pub end: End,
    /// The branches at the end.
    pub branches: [Option<bool>; 2],
    /// Integrator counters, summed over the segments.
    pub stats: ode::Stats,
}

/// What ends a path, as in [`integrate`].
pub(crate) struct Watches<'a, M> {
    /// The model.
    pub model: &'a M,
    /// The domain limits.
    pub limits: Limits,
    /// R^2 and the capture margin at t_f (so that the event is exactly zero there), or
    /// `None` to integrate through the capture sphere.
    pub capture: Option<(f64, f64)>,
    /// The policy at the switch cap.
    pub at_cap: AtCap,
}

/// The events of one segment.
enum Watch<'a, M> {
    Domain {
        model: &'a M,
        who: Player,
        which: usize,
        limits: Limits,
    },
    /// (|r|^2 - R^2) / R^2, offset so that it is exactly zero at t_f.
    Capture { r2: f64, offset: f64 },
    /// The model's control switch (a kink in the control law).
    Switch { model: &'a M, who: Player },
}

/// A [`Watch`] on paths of `N`-dimensional player states.
struct Event<'a, M, const N: usize>(Watch<'a, M>);

impl<M: Model<N>, S: PathState<N>, const N: usize> EventFn<S> for Event<'_, M, N> {
    #[inline]
    fn value(&mut self, _t: f64, y: &S) -> f64 {
        match &mut self.0 {
            Watch::Domain {
                model,
                who,
                which,
                limits,
            } => domain_margins(*model, *who, y.state(who.index()), limits)[*which],
            Watch::Capture { r2, offset } => capture_margin(y.state(0), y.state(1), *r2) - *offset,
            Watch::Switch { model, who } => {
                let i = who.index();
                model
                    .control_switch(*who, y.state(i), y.costate(i))
                    .unwrap_or(1.0)
            }
        }
    }
}

/// Integrates a path backward from `y0` at t = 0 to t = -`duration`, segment by segment
/// (module docs), with `sys`'s branches set at t_f by [`terminal_branches`]. `on_step`
/// sees every accepted step (up to the event that ends it) with the branches held on it.
/// Errors are the integrator's, with the counters of the segments completed before.
pub(crate) fn integrate<M, S, F, const N: usize>(
    watches: &Watches<'_, M>,
    sys: &mut F,
    y0: S,
    duration: f64,
    ode_options: &ode::Options,
    on_step: &mut OnStep<'_, S, F>,
) -> Result<Outcome<S>, (OdeError, ode::Stats)>
where
    M: Model<N>,
    S: PathState<N>,
    F: OdeSystem<S> + Branched,
{
    let model = watches.model;
    *sys.branches() = terminal_branches(model, &y0);
    // The events: domain margins (3 per player), capture, switches (last, so that they
    // can be dropped at the cap).
    let mut list: Vec<Event<'_, M, N>> = Vec::with_capacity(9);
    for who in Player::BOTH {
        for which in 0..3 {
            list.push(Event(Watch::Domain {
                model,
                who,
                which,
                limits: watches.limits,
            }));
        }
    }
    if let Some((r2, offset)) = watches.capture {
        list.push(Event(Watch::Capture { r2, offset }));
    }
    let has_switch = Player::BOTH.iter().any(|&w| {
        model
            .control_switch(w, y0.state(w.index()), y0.costate(w.index()))
            .is_some()
    });
    if has_switch {
        for who in Player::BOTH {
            list.push(Event(Watch::Switch { model, who }));
        }
    }
    let n_switch = 2 * usize::from(has_switch);
    let (mut t0, mut y_seg, mut opts) = (0.0, y0, *ode_options);
    let mut total = ode::Stats::default();
    let mut switches = 0usize;
    let mut last_h = 0.0f64;
    loop {
        let n_watch = if switches < MAX_SWITCHES || watches.at_cap == AtCap::Reject {
            list.len()
        } else {
            list.len() - n_switch
        };
        let held = *sys.branches();
        let r = {
            let mut events: Vec<&mut dyn EventFn<S>> = list[..n_watch]
                .iter_mut()
                .map(|w| w as &mut dyn EventFn<S>)
                .collect();
            ode::integrate_counted(sys, t0, y_seg, -duration, &opts, &mut events, &mut |s| {
                last_h = (s.t() - s.t_prev()).abs();
                on_step(s, &held);
            })
        };
        let out = match r {
            Ok(out) => out,
            Err((e, spent)) => {
                // The failed segment's work counts too (Stats of the whole path).
                total.n_rhs += spent.n_rhs;
                total.n_accepted += spent.n_accepted;
                total.n_rejected += spent.n_rejected;
                return Err((e, total));
            }
        };
        total.n_rhs += out.stats.n_rhs;
        total.n_accepted += out.stats.n_accepted;
        total.n_rejected += out.stats.n_rejected;
        let end = match out.stop {
            StopReason::Reached => End::Reached,
            StopReason::Event { index } => match &list[index].0 {
                Watch::Domain { who, which, .. } => End::Domain {
                    who: *who,
                    which: *which,
                },
                Watch::Capture { .. } => End::Capture,
                Watch::Switch { who, .. } => {
                    switches += 1;
                    if switches > MAX_SWITCHES {
                        End::TooManySwitches
                    } else {
                        (t0, y_seg) = (out.t, out.y);
                        // The root is returned on the far side of the crossing, so the
                        // sign there tells the new branch; flip the one that switched if
                        // it is zero.
                        let mut hint = *sys.branches();
                        hint[who.index()] = hint[who.index()].map(|b| !b);
                        *sys.branches() = branches_at(model, &y_seg, hint);
                        if last_h > 0.0 {
                            opts.h_init = Some(last_h);
                        }
                        continue;
                    }
                }
            },
        };
        return Ok(Outcome {
            t: out.t,
            y: out.y,
            end,
            branches: *sys.branches(),
            stats: total,
        });
    }
}
