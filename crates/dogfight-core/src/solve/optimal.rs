//! `optimal`: receding-horizon minimax guidance for the standard model (Ch. VIII's
//! recommendation: open-loop solutions recomputed fast enough are equivalent to closed
//! loop). At every update the open-loop minimax trajectory from the current state is
//! re-solved ([`crate::solve::shoot`]) and its initial controls applied.
//!
//! Warm start: the previous extremal shifted by the time elapsed (same S1..S7, T shortened
//! by dt) is nearly exact when both players play it, so the update first takes chord steps
//! with the previous Jacobian (f64 backward paths only, no sensitivities); only when they
//! do not reach the residual [`crate::solve::shoot::ShootOptions::accept`] in
//! [`Optimal::CHORD_STEPS`] steps does it fall back to Newton from the shifted guess and then
//! to the cold solve. Where every attempt fails the update uses the Ch. VII pseudo-optimal
//! law under the validity rule (`pseudo-valid`) and flags the decision as a fallback. By
//! default the following updates still make their warm attempts from the last extremal,
//! and the cold solve is allowed again only once no update has failed for
//! [`Optimal::COLD_RETRY`] s. Under [`Optimal::with_retry`] ([`ColdRetry`]) the law flies the
//! fallback without solving until a retry time that backs off after each failed try, and
//! its later cold solves run within a smaller budget: the cost of an engagement spent where
//! no extremal is found is bounded.
//!
//! [`Optimal::with_guess`] starts the first update from a known extremal (an envelope's)
//! instead of the cold solve.

use crate::model::{Lift, Standard};
use crate::solve::shoot::{shifted, Extremal, ShootOptions, Shooter, NX};
use crate::strategy::pseudo::{Pseudo, Variant};
use crate::strategy::{Decision, Diagnostics, Observation, Strategy};

/// Counters of an [`Optimal`] law's updates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OptimalStats {
    /// Updates solved by chord steps.
    pub chord: usize,
    /// Updates solved by Newton or the cold solve.
    pub newton: usize,
    /// Updates that fell back to the pseudo-optimal law (`pseudo-valid`: under the validity
    /// rule, so that the fallback never steers by a root that is not a capture).
    pub fallback: usize,
    /// Fallback updates at which a solve was tried and failed (the others flew the fallback
    /// without trying, under [`ColdRetry`] or while the cold solve waits).
    pub failed_tries: usize,
}

/// A bounded retry policy of an [`Optimal`] law after a failed update
/// ([`Optimal::with_retry`]).
///
/// Where no extremal exists from the state (an opponent off the optimal path can take the
/// game to where no capture is found within the solver's horizon), every update's attempt
/// fails, and a failed Newton from the last extremal costs tens of backward paths with
/// sensitivities, and near a fold of the field every update's Newton fails and its cold
/// solve is the costliest thing the law does: a long engagement spent there costs seconds.
/// Under this policy every cold solve after the law's first update is made with `options`
/// (a smaller budget), and after a failed update the law flies its fallback without
/// solving until `interval` s later; then it tries once (chord steps and Newton from the
/// last extremal, then the cold solve); each failed try multiplies the interval by
/// `growth`, and a successful update resets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColdRetry {
    /// Seconds from a failed update to the next try (positive).
    pub interval: f64,
    /// Factor on the interval after each try that fails too (at least 1).
    pub growth: f64,
    /// The options of the cold solves after the law's first update (`None`: the law's
    /// own). The first update always uses its own.
    pub options: Option<ShootOptions>,
}

impl Default for ColdRetry {
    /// Tries after [`Optimal::COLD_RETRY`] s, 1, 2, 4 ... s after that, with the law's own
    /// options.
    fn default() -> Self {
        ColdRetry {
            interval: Optimal::COLD_RETRY,
            growth: 2.0,
            options: None,
        }
    }
}

/// The `optimal` law.
#[derive(Debug, Clone)]
pub struct Optimal {
    shooter: Option<Shooter>,
    retry_shooter: Option<Shooter>,
    options: ShootOptions,
    retry: Option<ColdRetry>,
    /// The unknowns of the first update's Newton start, where given.
    guess: Option<[f64; NX]>,
    last: Option<(f64, Extremal)>,
    retry_cold_at: f64,
    /// Under [`ColdRetry`]: the current interval, s.
    retry_interval: f64,
    pseudo: Pseudo,
    /// What the updates did.
    pub stats: OptimalStats,
}

impl Default for Optimal {
    fn default() -> Self {
        Self::new()
    }
}

impl Optimal {
    /// Chord steps per update before Newton is tried.
    pub const CHORD_STEPS: usize = 3;
    /// Below this time-to-go (s) the previous extremal's controls are replayed instead of
    /// re-solving (the terminal controls are their limit, Eqs 4-98..4-101).
    pub const MIN_TIME_TO_GO: f64 = 1e-3;
    /// After a failed update, the cold solve is retried only this much later (s) by default
    /// ([`ColdRetry`]); until then only warm attempts from the last extremal are made.
    pub const COLD_RETRY: f64 = 0.5;

    /// The law with solver options for guidance: no verification or fold count; the
    /// default iteration and evaluation bounds per solve and no wall-clock deadline, so
    /// that an engagement is the same on any machine under any load.
    pub fn new() -> Self {
        Optimal::with_options(ShootOptions {
            verify: false,
            folds: false,
            deadline: None,
            ..ShootOptions::default()
        })
    }

    /// The law with the given solver options.
    pub fn with_options(options: ShootOptions) -> Self {
        Optimal {
            shooter: None,
            retry_shooter: None,
            options,
            retry: None,
            guess: None,
            last: None,
            retry_cold_at: f64::NEG_INFINITY,
            retry_interval: Optimal::COLD_RETRY,
            pseudo: Pseudo::valid(Variant::Pseudo),
            stats: OptimalStats::default(),
        }
    }

    /// The law under the bounded retry policy `retry` (an interval that is not positive
    /// and finite is taken as [`Optimal::COLD_RETRY`], a growth below 1 as 1). Without it,
    /// a failed update allows warm attempts at every update and a cold solve only once no
    /// update has failed for [`Optimal::COLD_RETRY`] s.
    pub fn with_retry(mut self, retry: ColdRetry) -> Self {
        let interval = if retry.interval.is_finite() && retry.interval > 0.0 {
            retry.interval
        } else {
            Optimal::COLD_RETRY
        };
        let growth = if retry.growth.is_finite() && retry.growth >= 1.0 {
            retry.growth
        } else {
            1.0
        };
        self.retry = Some(ColdRetry {
            interval,
            growth,
            ..retry
        });
        self.retry_interval = interval;
        self
    }

    /// The law whose first update starts Newton from `unknowns` (S1..S7, T of an extremal
    /// through the first state, e.g. an envelope's), falling back to the cold solve, instead
    /// of solving cold: it then follows that extremal where several exist.
    pub fn with_guess(mut self, unknowns: [f64; NX]) -> Self {
        self.guess = Some(unknowns);
        self
    }

    /// The extremal of the last successful update and its time.
    pub fn last(&self) -> Option<&(f64, Extremal)> {
        self.last.as_ref()
    }
}

impl Strategy<Standard, 6> for Optimal {
    fn name(&self) -> &'static str {
        "optimal"
    }

    fn decide(&mut self, obs: &Observation<'_, Standard, 6>) -> Decision<Lift> {
        if self.shooter.is_none() {
            self.shooter = Shooter::new(obs.model.clone(), obs.capture_radius, self.options).ok();
            let retry = self.retry.and_then(|r| r.options);
            self.retry_shooter =
                retry.and_then(|o| Shooter::new(obs.model.clone(), obs.capture_radius, o).ok());
        }
        let (xp, xe) = obs.states();
        let states = [*xp, *xe];
        let i = obs.me.index();
        let due = obs.t >= self.retry_cold_at;
        // Under the retry policy nothing is tried before the retry time, and every cold
        // solve after the first update is made with the retry options.
        let bounded = self.retry.is_some();
        let retrying = bounded && self.retry_cold_at > f64::NEG_INFINITY;
        let cold_sh = match (&self.retry_shooter, retrying || self.last.is_some()) {
            (Some(r), true) => Some(r),
            _ => self.shooter.as_ref(),
        };
        let mut tried = true;
        let result = match (&self.shooter, &self.last) {
            (None, _) => None,
            _ if bounded && !due => {
                tried = false;
                None
            }
            (Some(sh), Some((t0, e))) => {
                let guess = shifted(e, obs.t - t0);
                if guess[7] < Self::MIN_TIME_TO_GO {
                    let u = e.controls[i];
                    return Decision {
                        control: u,
                        diagnostics: Diagnostics {
                            time_to_go: Some(guess[7].max(0.0)),
                            ..Diagnostics::default()
                        },
                    };
                }
                // (The chord steps use only the tolerances, the same in both shooters.)
                let sh = if due { cold_sh.unwrap_or(sh) } else { sh };
                sh.update(&states, &guess, &e.jacobian, Self::CHORD_STEPS, due)
                    .ok()
            }
            (Some(sh), None) if due => match self.guess.take() {
                Some(g) => sh.solve_from(&states, &g).ok(),
                None => cold_sh.and_then(|c| c.solve(&states).ok()),
            },
            (Some(_), None) => {
                tried = false;
                None
            }
        };
        if result.is_none() && tried {
            self.stats.failed_tries += 1;
        }
        match (&result, self.retry) {
            (None, None) => self.retry_cold_at = obs.t + Self::COLD_RETRY,
            (None, Some(r)) if due => {
                if retrying {
                    self.retry_interval *= r.growth;
                }
                self.retry_cold_at = obs.t + self.retry_interval;
            }
            (Some(_), Some(r)) => {
                self.retry_interval = r.interval;
                self.retry_cold_at = f64::NEG_INFINITY;
            }
            _ => {}
        }
        match result {
            Some(e) => {
                if e.method == crate::solve::shoot::Method::Chord {
                    self.stats.chord += 1;
                } else {
                    self.stats.newton += 1;
                }
                let d = Decision {
                    control: e.controls[i],
                    diagnostics: Diagnostics {
                        time_to_go: Some(e.duration),
                        ..Diagnostics::default()
                    },
                };
                self.last = Some((obs.t, e));
                d
            }
            None => {
                self.stats.fallback += 1;
                let mut d = self.pseudo.decide(obs);
                d.diagnostics.fallback = true;
                d
            }
        }
    }
}
