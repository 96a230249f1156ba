//! The region of state space in which the models are trusted, shared by the solvers.

use serde::Serialize;

use crate::error::{positive, Error};
use crate::geom::{dot, sub};
use crate::model::Model;
use crate::Player;

/// Bounds of the region in which a path is accepted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Speeds above this (ft/s) stop the integration: speeds run away in backward time
    /// (Ch. IV, "Examination of Open-Loop Solutions").
    pub max_speed: f64,
    /// Speeds below this (ft/s) stop it (standard model: Eq. 3-18 divides by V).
    pub min_speed: f64,
    /// |gamma| above this (rad) stops it: vertical flight is singular (Eq. 3-19).
    pub max_abs_gamma: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_speed: 3000.0,
            min_speed: 10.0,
            max_abs_gamma: 89.9_f64.to_radians(),
        }
    }
}

impl Limits {
    /// Checks the limits.
    pub fn validate(&self) -> Result<(), Error> {
        positive("limits.max_speed", self.max_speed)?;
        positive("limits.min_speed", self.min_speed)?;
        positive("limits.max_abs_gamma", self.max_abs_gamma)?;
        if self.min_speed >= self.max_speed {
            return Err(Error::field(
                "limits.min_speed",
                format!("must be below limits.max_speed = {}", self.max_speed),
            ));
        }
        crate::error::at_most("limits.max_speed", self.max_speed, MAX_SPEED, "ft/s")?;
        if self.max_abs_gamma >= core::f64::consts::FRAC_PI_2 {
            return Err(Error::field(
                "limits.max_abs_gamma",
                "must be below 90 degrees (vertical flight is singular)",
            ));
        }
        Ok(())
    }
}

/// The largest admissible [`Limits::max_speed`], ft/s (about Mach 90).
pub const MAX_SPEED: f64 = 1e5;

/// The ranges of integrator settings in which the solvers' results mean something:
/// `rtol` in [1e-14, 1e-2] (below, rounding dominates; above, the invariants are not kept),
/// `atol` in [0, 1e-2] (it is absolute, in ft, ft/s, rad and costate units), and at most
/// [`MAX_STEPS`] steps (each may be recorded).
pub fn check_tolerances(o: &crate::ode::Options) -> Result<(), Error> {
    use crate::error::num;
    if !(o.rtol.is_finite() && (1e-14..=1e-2).contains(&o.rtol)) {
        return Err(Error::field(
            "integrator.rtol",
            format!("must be in [1e-14, 1e-2], got {}", num(o.rtol)),
        ));
    }
    if !(o.atol.is_finite() && (0.0..=1e-2).contains(&o.atol)) {
        return Err(Error::field(
            "integrator.atol",
            format!("must be in [0, 1e-2], got {}", num(o.atol)),
        ));
    }
    if o.max_steps > MAX_STEPS {
        return Err(Error::field(
            "integrator.max_steps",
            format!(
                "must be at most {MAX_STEPS}, got {}; split a longer path (a sweep of shorter \
                 durations)",
                o.max_steps
            ),
        ));
    }
    Ok(())
}

/// The most integrator steps of one path (see [`check_tolerances`]).
pub const MAX_STEPS: usize = 1_000_000;

/// The most points a backward path records with `Record::Every` (`--sample-dt`).
pub const MAX_SAMPLES: f64 = 1e6;

pub(crate) const LIMIT_FIELDS: [&str; 3] = ["max_speed", "min_speed", "max_abs_gamma"];

/// Margins of the domain limits (positive inside): max speed, min speed, gamma.
pub fn domain_margins<M: Model<N>, const N: usize>(
    model: &M,
    who: Player,
    x: &[f64; N],
    limits: &Limits,
) -> [f64; 3] {
    let f = model.flight(who, x);
    if M::SINGULAR_AT_VERTICAL_AND_REST {
        [
            limits.max_speed - f.speed,
            f.speed - limits.min_speed,
            limits.max_abs_gamma - f.gamma.abs(),
        ]
    } else {
        [limits.max_speed - f.speed, f64::INFINITY, f64::INFINITY]
    }
}

/// (|r_E - r_P|^2 - R^2) / R^2 for the players' states `xp`, `xe` (positions first) and
/// `r2` = R^2: negative inside the capture sphere (Eq. 2-13).
#[inline]
pub fn capture_margin<const N: usize>(xp: &[f64; N], xe: &[f64; N], r2: f64) -> f64 {
    let d = sub(&[xe[0], xe[1], xe[2]], &[xp[0], xp[1], xp[2]]);
    dot(&d, &d) / r2 - 1.0
}
