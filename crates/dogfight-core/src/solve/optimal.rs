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
//! law under the validity rule (`pseudo-valid`) and flags the decision as a fallback; the
//! cold solve is then retried only every [`Optimal::COLD_RETRY`] s (warm attempts from the
//! last extremal at every update).

use crate::model::{Lift, Standard};
use crate::solve::shoot::{shifted, Extremal, ShootOptions, Shooter};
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
}

/// The `optimal` law.
#[derive(Debug, Clone)]
pub struct Optimal {
    shooter: Option<Shooter>,
    options: ShootOptions,
    last: Option<(f64, Extremal)>,
    retry_cold_at: f64,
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
    /// After a failed update, the cold solve is retried only this much later (s); until then
    /// only warm attempts from the last extremal are made.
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
            options,
            last: None,
            retry_cold_at: f64::NEG_INFINITY,
            pseudo: Pseudo::valid(Variant::Pseudo),
            stats: OptimalStats::default(),
        }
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
        }
        let (xp, xe) = obs.states();
        let states = [*xp, *xe];
        let i = obs.me.index();
        let result = match (&self.shooter, &self.last) {
            (None, _) => None,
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
                let cold = obs.t >= self.retry_cold_at;
                sh.update(&states, &guess, &e.jacobian, Self::CHORD_STEPS, cold)
                    .ok()
            }
            (Some(sh), None) if obs.t >= self.retry_cold_at => sh.solve(&states).ok(),
            (Some(_), None) => None,
        };
        if result.is_none() {
            self.retry_cold_at = obs.t + Self::COLD_RETRY;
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
