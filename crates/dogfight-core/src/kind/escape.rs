//! The evader's side of the game of kind: the capture margin G = max g and the escape law.
//!
//! g(tau) = R + D tau^2/2 - |r + v tau| (tau >= 0). The start is in the capture region iff
//! G = sup_{tau >= 0} g >= 0 (module docs of [`super`]; g >= 0 needs R + D tau^2/2 >= 0, so
//! the sign of G is that of the valid roots' existence). The sup is over every tau >= 0, not
//! only where R + D tau^2/2 >= 0: Danskin's argument for the escape law needs the max over a
//! range without a binding right end. For D > 0, G = +inf. For D <= 0 the sup is a max,
//! attained at tau = 0, at the kink of |z| (v_t = 0 only), or at a stationary point,
//! D tau |z| = z.v, which squared is the quartic
//!
//! D^2 |v|^2 tau^4 + 2 D^2 rho v_r tau^3 + (D^2 rho^2 - |v|^4) tau^2 - 2 rho v_r |v|^2 tau
//! - rho^2 v_r^2 = 0
//!
//! (|z|^2 = rho^2 + 2 rho v_r tau + |v|^2 tau^2, z.v = rho v_r + |v|^2 tau). Every real root in
//! range is a candidate (squaring admits points with the wrong sign of z.v, whose g is merely
//! not the max); g is evaluated at each and the largest kept.

use super::{KindParams, Reduced};
use crate::geom::{axpy, cross, dot, norm, unit};
use crate::model::{Direction, Vectogram};
use crate::quartic::{real_roots, time_to_go};
use crate::strategy::{Decision, Diagnostics, Observation, Strategy};

/// g(tau) for a reduced state (canonical frame).
#[inline]
pub fn g(p: &KindParams, s: &Reduced, tau: f64) -> f64 {
    let a = s.rho + s.v_r * tau;
    let b = s.v_t * tau;
    p.radius_at(tau) - a.hypot(b)
}

/// The time tau_m >= 0 at which g is largest, and G = g(tau_m), for D <= 0 (module docs);
/// for D > 0, (infinity, infinity). In the capture region G >= 0 and tau_m is the time of
/// deepest penetration of the moving sphere; outside it G < 0 and tau_m is the time of the
/// drift's closest approach to the shrinking sphere.
pub fn most_dangerous_time(p: &KindParams, s: &Reduced) -> (f64, f64) {
    let d = p.d;
    if d > 0.0 {
        return (f64::INFINITY, f64::INFINITY);
    }
    let vv = s.v_r * s.v_r + s.v_t * s.v_t;
    let mut best = (0.0, g(p, s, 0.0));
    let mut consider = |tau: f64| {
        if tau > 0.0 && tau.is_finite() {
            let v = g(p, s, tau);
            if v > best.1 {
                best = (tau, v);
            }
        }
    };
    if d == 0.0 {
        if vv > 0.0 {
            consider(-s.rho * s.v_r / vv);
        }
    } else {
        let (rho, vr) = (s.rho, s.v_r);
        let d2 = d * d;
        let c = [
            -rho * rho * vr * vr,
            -2.0 * rho * vr * vv,
            d2 * rho * rho - vv * vv,
            2.0 * d2 * rho * vr,
            d2 * vv,
        ];
        for &tau in real_roots(c).as_slice() {
            consider(tau);
        }
        // The kink of |z| where the drift passes through the pursuer (v_t = 0, closing).
        if s.v_t == 0.0 && vr < 0.0 {
            consider(-rho / vr);
        }
    }
    best
}

/// G = max_{tau >= 0} g(tau), ft: the capture margin. Positive: inside the capture region (the
/// drift enters the moving sphere by that much); negative: the evader escapes and, pushing
/// along [`escape_direction`] ([`crate::kind::escape::EscapeLaw`]), keeps the range above
/// R + |G| whatever the pursuer does. +inf for D > 0.
pub fn capture_margin(p: &KindParams, s: &Reduced) -> f64 {
    most_dangerous_time(p, s).1
}

/// The escape direction (for the evader; symmetric, so it serves the pursuer too): z^ =
/// (r + v tau)^ for the relative state r, v with R and D, with tau the smallest valid root of
/// (6-95) where there is one (the thesis's law, Eqs 6-96..6-98), and otherwise tau = tau_m,
/// the argmax of g ([`most_dangerous_time`]). With m = z^(tau_m), dG/dt <= 0 against any
/// pursuer (Danskin: dG/dt = -tau_m (z^.a + D) with a = F_E m - F_P l, and
/// z^.a >= F_E - F_P = -D), so from G < 0 the range stays above R + |G|. Where the drift passes
/// exactly through the pursuer (z = 0) the direction is perpendicular to the line of sight.
pub fn escape_direction(r: &[f64; 3], v: &[f64; 3], capture_radius: f64, d: f64) -> [f64; 3] {
    let ttg = time_to_go(*r, *v, capture_radius, d);
    let tau = match ttg.value {
        Some(t) => t,
        None => {
            let p = KindParams { capture_radius, d };
            let (t, _) = most_dangerous_time(&p, &super::reduce(*r, *v));
            if t.is_finite() {
                t
            } else {
                0.0
            }
        }
    };
    let z = axpy(r, tau, v);
    let scale = (dot(r, r) + dot(v, v) * tau * tau).sqrt();
    let nz = norm(&z);
    if nz > 1e-12 * scale && nz.is_finite() {
        [z[0] / nz, z[1] / nz, z[2] / nz]
    } else {
        perpendicular(r)
    }
}

/// A unit vector perpendicular to a (any, for a = 0): a x e_k with e_k the axis least aligned
/// with a.
pub fn perpendicular(a: &[f64; 3]) -> [f64; 3] {
    let k = if a[0].abs() <= a[1].abs() && a[0].abs() <= a[2].abs() {
        [1.0, 0.0, 0.0]
    } else if a[1].abs() <= a[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    unit(&cross(a, &k)).unwrap_or([1.0, 0.0, 0.0])
}

// The law that flies it (`escape` in the registry). It lives beside its mathematics: the
// strategy layer sits below the game of kind, whose plays use the strategies.
/// The documented escape strategy (for the evader; symmetric, so it can fly the pursuer
/// too): push along z^ = (r + v tau)^, with tau the smallest valid root of (6-95) where there
/// is one (the thesis's law, Eqs 6-96..6-98), and otherwise tau = tau_m, the argmax of g
/// ([`crate::kind::most_dangerous_time`]). From a capture margin G < 0
/// ([`crate::kind::capture_margin`]) the range stays above R + |G| against any pursuer
/// ([`escape_direction`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct EscapeLaw;

impl EscapeLaw {
    /// The direction for the relative state r, v with R and D ([`escape_direction`]).
    pub fn direction(r: &[f64; 3], v: &[f64; 3], capture_radius: f64, d: f64) -> [f64; 3] {
        escape_direction(r, v, capture_radius, d)
    }
}

impl Strategy<Vectogram, 6> for EscapeLaw {
    fn name(&self) -> &'static str {
        "escape"
    }

    fn decide(&mut self, obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        let (r, v) = obs.relative();
        let d = obs.model.force[0] - obs.model.force[1];
        let ttg = time_to_go(r, v, obs.capture_radius, d);
        Decision {
            control: Direction(escape_direction(&r, &v, obs.capture_radius, d)),
            diagnostics: Diagnostics {
                time_to_go: ttg.value,
                roots: Some(ttg.roots),
                fallback: ttg.value.is_none(),
            },
        }
    }
}
