//! The double-root surfaces of (6-95) in closed form: the barrier (D <= 0), the jump and fold
//! surfaces (D > 0).
//!
//! A double root tau of q(tau) = s(tau)^2 - |z|^2, s = R + D tau^2/2, z = r + v tau, has
//! q = 0 and q' = 2 (s s' - z.v) = 0, i.e. (Eq. 6-93 and its derivative)
//!
//! |z| = s,   z.v = s D tau.
//!
//! In the canonical frame r = (rho, 0, 0), v = (v_r, v_t, 0): z = (a, b) with a = rho + v_r tau,
//! b = v_t tau. Then a^2 + b^2 = s^2 and, times tau, a (a - rho) + b^2 = s D tau^2, so
//! s^2 - a rho = s D tau^2 and
//!
//! a = s (R - D tau^2/2) / rho = (R^2 - D^2 tau^4/4) / rho,   b^2 = s^2 - a^2,
//!
//! v_r = (a - rho)/tau = -(rho^2 - R^2)/(rho tau) - D^2 tau^3/(4 rho),   v_t = b / tau.
//!
//! So for each range rho > R and double-root time tau there is exactly one state (v_t >= 0),
//! provided s > 0 and |a| <= s. Deflating the double root, q = (tau - tau_d)^2 (c4 tau^2 +
//! 2 c4 tau_d tau + c0/tau_d^2) (c3 = 0), so the other positive root is
//! tau_o = -tau_d + sqrt(tau_d^2 - c0/(c4 tau_d^2)) (D != 0). For D > 0, tau_o > tau_d (a jump)
//! iff tau_d < tau_c = (4 (rho^2 - R^2) / (3 D^2))^(1/4), the triple root; dv_r/dtau = 0 exactly
//! there, so v_r is increasing along the jump branch and decreasing along the fold branch. For
//! D < 0 the whole surface is the barrier and tau_max <= tau_c, so v_r(tau) is increasing on it.

use super::{KindParams, Reduced, Tangency};

/// A state on a double-root surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoubleRoot {
    /// The double root tau_d, s.
    pub tau: f64,
    /// The state.
    pub state: Reduced,
    /// The other positive root of the quartic (D != 0): the re-entry for a jump, the first
    /// entry for a fold, the spurious root beyond sqrt(2R/|D|) for the barrier with D < 0.
    pub other: Option<f64>,
    /// Which surface.
    pub tangency: Tangency,
}

/// The largest tau_d of the double-root surface at range rho (> R): sqrt(2 (R + rho)/D) for
/// D > 0 (where v_t = 0), sqrt(2 min(R, rho - R)/|D|) for D < 0, infinity for D = 0. `None`
/// for rho <= R or non-finite rho.
pub fn tau_max(p: &KindParams, rho: f64) -> Option<f64> {
    let big_r = p.capture_radius;
    if !(rho > big_r && rho.is_finite()) {
        return None;
    }
    let d = p.d;
    Some(if d > 0.0 {
        (2.0 * (big_r + rho) / d).sqrt()
    } else if d < 0.0 {
        (2.0 * big_r.min(rho - big_r) / -d).sqrt()
    } else {
        f64::INFINITY
    })
}

/// The cusp tau_c = (4 (rho^2 - R^2) / (3 D^2))^(1/4) (D > 0; the triple root, where the jump
/// surface meets the fold surface), when it is below [`tau_max`].
pub fn cusp_tau(p: &KindParams, rho: f64) -> Option<f64> {
    let big_r = p.capture_radius;
    if p.d <= 0.0 {
        return None;
    }
    let tmax = tau_max(p, rho)?;
    let tc = (4.0 * (rho - big_r) * (rho + big_r) / (3.0 * p.d * p.d)).powf(0.25);
    (tc <= tmax).then_some(tc)
}

/// v_r on the double-root surface at (rho, tau): -(rho^2 - R^2)/(rho tau) - D^2 tau^3/(4 rho).
#[inline]
fn v_r_at(p: &KindParams, rho: f64, tau: f64) -> f64 {
    let big_r = p.capture_radius;
    -(rho - big_r) * (rho + big_r) / (rho * tau) - p.d * p.d * tau * tau * tau / (4.0 * rho)
}

/// The state with range `rho` whose quartic (6-95) has a double root at `tau` (module docs),
/// with the surface it lies on. `None` where there is none: rho <= R, tau <= 0, tau beyond
/// [`tau_max`], or R + D tau^2/2 <= 0.
pub fn double_root_state(p: &KindParams, rho: f64, tau: f64) -> Option<DoubleRoot> {
    let big_r = p.capture_radius;
    let d = p.d;
    let tmax = tau_max(p, rho)?;
    if !(tau > 0.0 && tau <= tmax) {
        return None;
    }
    let u = 0.5 * d * tau * tau;
    let s = big_r + u;
    if s <= 0.0 {
        return None;
    }
    let a = (big_r - u) * s / rho;
    // b^2 = (s - a)(s + a), clamped at 0 at the end of the range (rounding).
    let b2 = ((s - a) * (s + a)).max(0.0);
    let state = Reduced {
        rho,
        v_r: v_r_at(p, rho, tau),
        v_t: b2.sqrt() / tau,
    };
    let (other, tangency) = if d == 0.0 {
        (None, Tangency::Barrier)
    } else {
        let c0 = (big_r - rho) * (big_r + rho);
        let c4 = 0.25 * d * d;
        let other = -tau + (tau * tau - c0 / (c4 * tau * tau)).sqrt();
        let t = if d < 0.0 {
            Tangency::Barrier
        } else if other > tau {
            Tangency::Jump
        } else if other < tau {
            Tangency::Fold
        } else {
            Tangency::Cusp
        };
        (Some(other), t)
    };
    Some(DoubleRoot {
        tau,
        state,
        other,
        tangency,
    })
}

/// The double-root curve at range `rho` in the (v_r, v_t) plane, sampled in tau_d from where
/// |v| = `v_max` (tau = sqrt(rho^2 - R^2)/v_max, the curve's far end) to [`tau_max`] (where
/// v_t = 0; for D = 0, to where |v| = v_max/1000), `n` points geometrically spaced plus a
/// refinement towards tau_max and, for D > 0, the cusp. Ascending in tau. Empty for
/// rho <= R.
pub fn double_root_curve(p: &KindParams, rho: f64, v_max: f64, n: usize) -> Vec<DoubleRoot> {
    let big_r = p.capture_radius;
    let Some(tmax) = tau_max(p, rho) else {
        return Vec::new();
    };
    if !(v_max > 0.0 && v_max.is_finite()) || n < 2 {
        return Vec::new();
    }
    let t_lo = ((rho - big_r) * (rho + big_r)).sqrt() / v_max;
    let t_hi = if tmax.is_finite() {
        tmax
    } else {
        1000.0 * t_lo
    };
    if t_lo >= t_hi {
        return Vec::new();
    }
    let mut taus: Vec<f64> = (0..n)
        .map(|i| t_lo * (t_hi / t_lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    if tmax.is_finite() {
        for k in 1..=24 {
            taus.push(t_hi * (1.0 - 0.5f64.powi(k)));
        }
    }
    if let Some(tc) = cusp_tau(p, rho) {
        taus.push(tc);
    }
    taus.retain(|&t| t >= t_lo && t <= t_hi);
    taus.sort_by(f64::total_cmp);
    taus.dedup();
    taus.into_iter()
        .filter_map(|t| double_root_state(p, rho, t))
        .collect()
}

/// The surface where the Value is decided at range `rho` and radial speed `v_r`: the v_t at
/// which the smallest valid root is double: the barrier for D <= 0 (starts with smaller v_t
/// are captured, larger escape), the jump surface for D > 0 (smaller v_t: three roots, the
/// Value the first; larger: one root, the Value the former third). Returns the double root
/// with that state, found by bisection in tau_d on the increasing v_r(tau_d) of the branch
/// (to rounding), or by the closed form for D = 0. `None` where the branch does not reach
/// this v_r (D <= 0: v_r above the branch's end on v_t = 0, so every v_t escapes; D > 0: above
/// the cusp's v_r or below the fold's end).
pub fn first_root_surface(p: &KindParams, rho: f64, v_r: f64) -> Option<DoubleRoot> {
    let big_r = p.capture_radius;
    let tmax = tau_max(p, rho)?;
    if !v_r.is_finite() || v_r >= 0.0 {
        return None;
    }
    if p.d == 0.0 {
        let tau = -(rho - big_r) * (rho + big_r) / (rho * v_r);
        return double_root_state(p, rho, tau).map(|mut dr| {
            dr.state.v_r = v_r;
            dr
        });
    }
    // The branch's end: tau_max (D < 0), or the cusp (D > 0; the whole range if there is no
    // cusp below tau_max).
    let t_end = cusp_tau(p, rho).unwrap_or(tmax);
    let t_end = if p.d < 0.0 && p.radius_at(t_end) <= 0.0 {
        // rho > 2R with D < 0: the range ends where R + D tau^2/2 = 0 (excluded).
        t_end * (1.0 - f64::EPSILON)
    } else {
        t_end
    };
    if v_r > v_r_at(p, rho, t_end) {
        return None;
    }
    // v_r(tau) -> -inf as tau -> 0: bracket below.
    let mut lo = t_end;
    while v_r_at(p, rho, lo) > v_r {
        lo *= 0.5;
        if lo < 1e-300 {
            return None;
        }
    }
    let mut hi = t_end;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if v_r_at(p, rho, mid) > v_r {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let tau = if (v_r_at(p, rho, lo) - v_r).abs() <= (v_r_at(p, rho, hi) - v_r).abs() {
        lo
    } else {
        hi
    };
    double_root_state(p, rho, tau)
}
