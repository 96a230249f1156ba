//! Chapter VII's pseudo-optimal law for the standard model and its two variations.
//!
//! At each update both players solve the vectogram quartic (6-95) with forces F_P, F_E, take
//! the direction l = m of Eqs (6-96)..(6-98), and turn it into a lift: the lift lies in the
//! plane of F and V (Eq. 7-1), pointing along the part of l normal to V, and its magnitude
//! follows from (F . V^)^2 + (specific lift)^2 = F^2 (Eq. 7-2, misprint corrected).
//!
//! - `pseudo`: F = k_D V^2 C_Lmax at the current speed (Eq. 7-6), so that
//!   C_L = C_Lmax sqrt(1 - (l . V^)^2) (Eqs 7-8, 7-9).
//! - `pseudo-bang`: bank as `pseudo`, |C_L| = C_Lmax ("set to +C_Lmax, 0, or -C_Lmax", the
//!   zero-g model's bang-bang lift, Eqs 5-24, 5-25), and C_L = 0 where l is parallel to V
//!   within `bang_threshold` (|l x V^| below it), the zero-g model's singular arc (Eq. 5-50).
//! - `pseudo-energy`: F_P = k_DP C_LPmax [V_P^2 - g (z_E - z_P)] and
//!   F_E = k_DE C_LEmax [V_E^2 + g (z_E - z_P)] (Eqs 7-10, 7-11), both clipped at 0; the
//!   specific lift F |l x V^| gives C_L = F |l x V^| / (k_D V^2), clipped to C_Lmax.
//!
//! Which root: the three laws take l = m = (r + v tau) / (R + D tau^2/2) exactly as Eqs
//! (6-96)..(6-98) print it, with tau the smallest positive root of (6-95) and the sign of the
//! denominator kept ([`Rule::Printed`]; where R + D tau^2/2 < 0, l points away from
//! r + v tau). `pseudo-valid`, `pseudo-bang-valid` and `pseudo-energy-valid` are the same
//! laws under the validity rule ([`Rule::Valid`]): roots with R + D tau^2/2 <= 0 are skipped,
//! because such a root is not a capture of the vectogram game (see [`Rule::Valid`]). The
//! thesis states no such rule; its account of Run 2 (a time-to-go of about 47 s at the
//! start, collapsing to about 7 s near 0.6 s) is the printed law's.
//!
//! Fallback: where the rule finds no root the direction is the line of sight r / |r| (see
//! [`super::vectogram::direction_or_los`]), flagged in the diagnostics.

use super::vectogram::direction_or_los;
pub use super::vectogram::Rule;
use super::{Decision, Observation, Strategy};
use crate::model::{lift_along, Lift, Standard};
use crate::Player;

/// Which of the three laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// `pseudo`, Eqs 7-1..7-9.
    Pseudo,
    /// `pseudo-bang`, the first variation.
    Bang,
    /// `pseudo-energy`, the second variation, Eqs 7-10, 7-11.
    Energy,
}

/// The pseudo-optimal law and its variations.
#[derive(Debug, Clone, Copy)]
pub struct Pseudo {
    /// Which law.
    pub variant: Variant,
    /// `pseudo-bang`: |l x V^| below this gives C_L = 0.
    pub bang_threshold: f64,
    /// Which root of (6-95) and which sign: as printed (default) or under the validity rule.
    pub rule: Rule,
}

impl Pseudo {
    /// The law's name in [`crate::registry`].
    pub fn variant_name(&self) -> &'static str {
        match (self.variant, self.rule) {
            (Variant::Pseudo, Rule::Printed) => "pseudo",
            (Variant::Bang, Rule::Printed) => "pseudo-bang",
            (Variant::Energy, Rule::Printed) => "pseudo-energy",
            (Variant::Pseudo, Rule::Valid) => "pseudo-valid",
            (Variant::Bang, Rule::Valid) => "pseudo-bang-valid",
            (Variant::Energy, Rule::Valid) => "pseudo-energy-valid",
        }
    }

    /// The law `variant` as printed, with the default threshold 1e-6.
    pub fn new(variant: Variant) -> Self {
        Self::with_rule(variant, Rule::Printed)
    }

    /// The law `variant` under the validity rule (`pseudo-valid`, ...).
    pub fn valid(variant: Variant) -> Self {
        Self::with_rule(variant, Rule::Valid)
    }

    /// F_P and F_E the law puts into (6-95): k_D V^2 C_Lmax at the current speeds (Eq. 7-6),
    /// or, for `pseudo-energy`, from total energy (Eqs 7-10, 7-11), clipped at 0.
    pub fn forces(&self, model: &Standard, xp: &[f64; 6], xe: &[f64; 6]) -> [f64; 2] {
        let [ap, ae] = &model.aircraft;
        let (vp, ve) = (xp[3], xe[3]);
        match self.variant {
            Variant::Pseudo | Variant::Bang => {
                [ap.k_d * vp * vp * ap.cl_max, ae.k_d * ve * ve * ae.cl_max]
            }
            Variant::Energy => {
                let dz = xe[2] - xp[2];
                [
                    (ap.k_d * ap.cl_max * (vp * vp - model.g * dz)).max(0.0),
                    (ae.k_d * ae.cl_max * (ve * ve + model.g * dz)).max(0.0),
                ]
            }
        }
    }

    /// The law `variant` under `rule`, with the default threshold 1e-6.
    pub fn with_rule(variant: Variant, rule: Rule) -> Self {
        Pseudo {
            variant,
            bang_threshold: 1e-6,
            rule,
        }
    }
}

impl Strategy<Standard, 6> for Pseudo {
    fn name(&self) -> &'static str {
        self.variant_name()
    }

    fn decide(&mut self, obs: &Observation<'_, Standard, 6>) -> Decision<Lift> {
        let model = obs.model;
        let (xp, xe) = obs.states();
        let (r, v) = obs.relative();
        let [fp, fe] = self.forces(model, xp, xe);
        let (l, diagnostics) = direction_or_los(&r, &v, obs.capture_radius, fp - fe, self.rule);
        let me = obs.me;
        let a = &model.aircraft[me.index()];
        let x = obs.own;
        let (unit_lift, normal) = lift_along(x[4], x[5], &l, 1.0);
        let c = match self.variant {
            Variant::Pseudo => a.cl_max * normal,
            Variant::Bang => {
                if normal < self.bang_threshold {
                    0.0
                } else {
                    a.cl_max
                }
            }
            Variant::Energy => {
                let f = if me == Player::Pursuer { fp } else { fe };
                (f * normal / (a.k_d * x[3] * x[3])).min(a.cl_max)
            }
        };
        Decision {
            control: Lift {
                cl: unit_lift.cl * c,
                mu: unit_lift.mu,
            },
            diagnostics,
        }
    }
}
