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
//! Fallback: where the quartic has no valid root the direction is the line of sight
//! r / |r| (see [`super::vectogram::vectogram_direction_or_los`]), flagged in the
//! diagnostics.

use super::vectogram::direction_or_los;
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
    /// Use only roots with R + D tau^2 / 2 > 0 (default). `false` takes the smallest positive
    /// root whatever its validity, for comparison with the thesis.
    pub require_valid: bool,
}

impl Pseudo {
    /// The law's name in [`crate::registry`].
    pub fn variant_name(&self) -> &'static str {
        match self.variant {
            Variant::Pseudo => "pseudo",
            Variant::Bang => "pseudo-bang",
            Variant::Energy => "pseudo-energy",
        }
    }

    /// The law `variant` with the default threshold 1e-6.
    pub fn new(variant: Variant) -> Self {
        Pseudo {
            variant,
            bang_threshold: 1e-6,
            require_valid: true,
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
        let [ap, ae] = &model.aircraft;
        let (vp, ve) = (xp[3], xe[3]);
        let (fp, fe) = match self.variant {
            Variant::Pseudo | Variant::Bang => {
                (ap.k_d * vp * vp * ap.cl_max, ae.k_d * ve * ve * ae.cl_max)
            }
            Variant::Energy => {
                let dz = xe[2] - xp[2];
                (
                    (ap.k_d * ap.cl_max * (vp * vp - model.g * dz)).max(0.0),
                    (ae.k_d * ae.cl_max * (ve * ve + model.g * dz)).max(0.0),
                )
            }
        };
        let (l, diagnostics) =
            direction_or_los(&r, &v, obs.capture_radius, fp - fe, self.require_valid);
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
