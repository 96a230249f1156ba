//! The closed-loop optimal law of the spherical vectogram model (Eqs 6-95..6-98).

use super::{Decision, Diagnostics, Observation, Strategy};
use crate::geom::unit;
use crate::model::{Direction, Vectogram};
use crate::quartic::{time_to_go, TimeToGo};

/// The direction cosines l = m of both players from the relative state (Eqs 6-96..6-98):
/// l = (r + v tau) / (R + D tau^2 / 2), with tau the smallest positive root of (6-95) for which
/// R + D tau^2 / 2 > 0 and D = F_P - F_E. Returns `None` for the direction when there is no
/// valid root. The result is normalised (at a root it is a unit vector by Eq. 6-93).
pub fn vectogram_direction(
    r: &[f64; 3],
    v: &[f64; 3],
    capture_radius: f64,
    d: f64,
) -> (Option<[f64; 3]>, TimeToGo) {
    let ttg = time_to_go(*r, *v, capture_radius, d);
    let dir = ttg.value.and_then(|tau| {
        let q = [r[0] + v[0] * tau, r[1] + v[1] * tau, r[2] + v[2] * tau];
        unit(&q)
    });
    (dir, ttg)
}

/// The direction the vectogram-based laws use, with the documented fallback: where (6-95)
/// has no valid root, the line of sight r / |r| (the limit of l as tau -> 0, Eqs 6-79..6-81),
/// and the diagnostics.
pub fn vectogram_direction_or_los(
    r: &[f64; 3],
    v: &[f64; 3],
    capture_radius: f64,
    d: f64,
) -> ([f64; 3], Diagnostics) {
    direction_or_los(r, v, capture_radius, d, true)
}

/// As [`vectogram_direction_or_los`]; with `require_valid` false the smallest positive root
/// is used even where R + D tau^2 / 2 <= 0 (the validity condition ignored, for comparison
/// with the thesis, which does not state it).
pub fn direction_or_los(
    r: &[f64; 3],
    v: &[f64; 3],
    capture_radius: f64,
    d: f64,
    require_valid: bool,
) -> ([f64; 3], Diagnostics) {
    let (mut dir, ttg) = vectogram_direction(r, v, capture_radius, d);
    let mut tau = ttg.value;
    if !require_valid && tau.is_none() {
        tau = ttg.roots.iter().copied().find(|&x| x > 0.0);
        dir = tau.and_then(|t| unit(&[r[0] + v[0] * t, r[1] + v[1] * t, r[2] + v[2] * t]));
    }
    let diagnostics = Diagnostics {
        time_to_go: tau,
        roots: Some(ttg.roots),
        fallback: dir.is_none(),
    };
    let dir = dir.or_else(|| unit(r)).unwrap_or([1.0, 0.0, 0.0]);
    (dir, diagnostics)
}

/// The vectogram law for the vectogram model (`vectogram` in [`crate::registry`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct VectogramLaw;

impl Strategy<Vectogram, 6> for VectogramLaw {
    fn name(&self) -> &'static str {
        "vectogram"
    }

    fn decide(&mut self, obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        let (r, v) = obs.relative();
        let d = obs.model.force[0] - obs.model.force[1];
        let (dir, diagnostics) = vectogram_direction_or_los(&r, &v, obs.capture_radius, d);
        Decision {
            control: Direction(dir),
            diagnostics,
        }
    }
}
