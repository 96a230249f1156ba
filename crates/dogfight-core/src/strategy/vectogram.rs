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

/// The direction the vectogram law uses, with the documented fallback: where (6-95)
/// has no valid root, the line of sight r / |r| (the limit of l as tau -> 0, Eqs 6-79..6-81),
/// and the diagnostics. This is [`direction_or_los`] under [`Rule::Valid`].
pub fn vectogram_direction_or_los(
    r: &[f64; 3],
    v: &[f64; 3],
    capture_radius: f64,
    d: f64,
) -> ([f64; 3], Diagnostics) {
    direction_or_los(r, v, capture_radius, d, Rule::Valid)
}

/// Which root of (6-95) a vectogram-based law takes, and how it turns it into l = m.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rule {
    /// Eqs (6-96)..(6-98) as printed: tau is the smallest positive root of (6-95), whatever
    /// the sign of R + D tau^2/2, and l = m = (r + v tau) / (R + D tau^2/2) with that sign
    /// kept. Where R + D tau^2/2 < 0, l points away from r + v tau.
    #[default]
    Printed,
    /// The validity rule: roots with R + D tau^2/2 <= 0 are skipped, and l = m =
    /// (r + v tau) / (R + D tau^2/2) at the smallest remaining positive root (the
    /// denominator is then positive, so l is along r + v tau). Such a root is not a capture
    /// of the vectogram game: (6-95) is (6-93), |r + v tau| = R + D tau^2/2, squared, and a
    /// negative right-hand side is no distance. At it the relative position lies on the
    /// sphere of radius |R + D tau^2/2| only because squaring let in the mirror image
    /// -(R + D tau^2/2); optimal play from there does not end on the capture sphere. The
    /// thesis does not state the rule.
    Valid,
}

impl Rule {
    /// The time-to-go this rule takes from the roots.
    pub fn time_to_go(self, ttg: &TimeToGo) -> Option<f64> {
        match self {
            Rule::Printed => ttg.smallest_positive,
            Rule::Valid => ttg.value,
        }
    }
}

/// l = m = (r + v tau) / (R + D tau^2/2), Eqs (6-96)..(6-98), sign of the denominator kept.
/// At a root of (6-95) |r + v tau| = |R + D tau^2/2| (Eq. 6-93), so l is a unit vector; it is
/// computed as sign(R + D tau^2/2) (r + v tau) / |r + v tau|, the same direction with the
/// rounding of tau removed (and, for a positive denominator, bit for bit the direction of
/// [`vectogram_direction`]). `None` where the denominator or r + v tau vanishes (no
/// direction).
pub fn printed_direction(
    r: &[f64; 3],
    v: &[f64; 3],
    capture_radius: f64,
    d: f64,
    tau: f64,
) -> Option<[f64; 3]> {
    let den = capture_radius + 0.5 * d * tau * tau;
    if den == 0.0 || den.is_nan() {
        return None;
    }
    let q = unit(&[r[0] + v[0] * tau, r[1] + v[1] * tau, r[2] + v[2] * tau])?;
    Some(if den > 0.0 { q } else { [-q[0], -q[1], -q[2]] })
}

/// The direction l = m of Eqs (6-96)..(6-98) under `rule`, with the documented fallback:
/// where the rule finds no root (no positive root; under [`Rule::Valid`], no valid one), the
/// line of sight r / |r| (the limit of l as tau -> 0, Eqs 6-79..6-81), flagged in the
/// diagnostics. The diagnostics' time-to-go is the root the rule took.
pub fn direction_or_los(
    r: &[f64; 3],
    v: &[f64; 3],
    capture_radius: f64,
    d: f64,
    rule: Rule,
) -> ([f64; 3], Diagnostics) {
    let ttg = time_to_go(*r, *v, capture_radius, d);
    let tau = rule.time_to_go(&ttg);
    let dir = tau.and_then(|t| printed_direction(r, v, capture_radius, d, t));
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
