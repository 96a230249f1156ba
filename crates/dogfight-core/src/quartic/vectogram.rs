//! The time-to-go quartic of the spherical vectogram model, Eq. (6-95): its smallest
//! positive root (the time-to-go of the law as printed, Eqs 6-96..6-98) and its smallest
//! root under the validity rule R + D tau^2 / 2 > 0 (which the thesis does not state).

use super::{try_real_roots, PolyError, Quartic, Roots};
use crate::geom::dot;

/// Coefficients (ascending) of the time-to-go quartic of the spherical vectogram model,
/// Eq. (6-95):
///
/// (D^2/4) tau^4 + (D R - v.v) tau^2 - 2 (r.v) tau + (R^2 - r.r) = 0,
///
/// i.e. `[R^2 - r.r, -2 r.v, D R - v.v, 0, D^2/4]`, with r = r_E - r_P, v = v_E - v_P,
/// R = `capture_radius`, D = `d` = F_P - F_E and tau = t_f - t.
///
/// ERRATA: the thesis prints the last two terms as "- 2 (t_f - t) r-dot x + (R^2 - r-dot^2)";
/// they read -2 (t_f - t)(r . v) + (R^2 - r . r). (The quartic is Eq. 6-93,
/// |r + v tau| = R + D tau^2 / 2, squared: r.r + 2 (r.v) tau + (v.v) tau^2 =
/// R^2 + D R tau^2 + D^2 tau^4 / 4.)
pub fn vectogram_quartic(r: [f64; 3], v: [f64; 3], capture_radius: f64, d: f64) -> Quartic {
    let big_r = capture_radius;
    [
        big_r * big_r - dot(&r, &r),
        -2.0 * dot(&r, &v),
        d * big_r - dot(&v, &v),
        0.0,
        0.25 * d * d,
    ]
}

/// The roots of the vectogram quartic and the law's time-to-go. See [`time_to_go`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeToGo {
    /// The quartic's coefficients, ascending ([`vectogram_quartic`]).
    pub coefficients: Quartic,
    /// Every real root tau, ascending, with multiplicity (including negative and spurious ones).
    pub roots: Roots,
    /// Number of roots tau > 0 (with multiplicity), whether or not R + D tau^2/2 > 0.
    pub positive: usize,
    /// Number of roots tau > 0 with R + D tau^2/2 > 0 (the physically meaningful ones).
    pub valid_positive: usize,
    /// The smallest root tau > 0 with R + D tau^2/2 > 0; `None` when there is none.
    pub value: Option<f64>,
    /// The smallest root tau > 0, valid or not: the time-to-go of Eqs (6-96)..(6-98) as
    /// printed, which take "the smallest positive root" and state no validity rule; `None`
    /// when there is no positive root.
    pub smallest_positive: Option<f64>,
    /// r.r < R^2: the evader is already strictly inside the capture sphere.
    pub inside: bool,
    /// Set when there is no answer: non-finite input or coefficient (overflow), or the zero
    /// polynomial (r.r = R^2, r.v = 0, v = 0, D = 0: every tau satisfies (6-93)).
    pub error: Option<PolyError>,
}

impl TimeToGo {
    fn failed(coefficients: Quartic, error: PolyError) -> Self {
        TimeToGo {
            coefficients,
            roots: Roots::EMPTY,
            positive: 0,
            valid_positive: 0,
            value: None,
            smallest_positive: None,
            inside: false,
            error: Some(error),
        }
    }
}

/// The time-to-go tau = t_f - t of the closed-loop law of the spherical vectogram model: the
/// smallest positive real root of the quartic (6-95) ([`vectogram_quartic`]) for which
/// R + D tau^2 / 2 > 0.
///
/// r = r_E - r_P (ft), v = v_E - v_P (ft/s), R = `capture_radius` (ft), D = `d` = F_P - F_E
/// (ft/s^2, either sign).
///
/// # What the roots mean
///
/// Write q(tau) for the quartic. q(tau) = (R + D tau^2/2)^2 - |r + v tau|^2, so a root is a time
/// at which the drifting relative position r + v tau lies on a sphere of radius
/// |R + D tau^2/2|: R plus the distance D tau^2/2 that the force difference buys when both
/// players push along the final line of sight (Eqs 6-90..6-93). Squaring lets in roots with
/// R + D tau^2/2 < 0 (possible only for D < 0, for tau > sqrt(2R/|D|)); they are spurious
/// and are excluded from `valid_positive` and `value` (but kept in `roots`).
///
/// * Outside the sphere (r.r > R^2) q(0) < 0.
///   - D > 0: q -> +inf, so there are 1 or 3 positive roots (with multiplicity), all valid.
///     With 3, the first is the entry into the capture sphere, the second an exit, the third
///     the re-entry; `value` is the first. Where the first two merge (a double root, tangency)
///     and vanish, `value` jumps to the former third root: the discontinuity of the law.
///   - D < 0: q(sqrt(2R/|D|)) <= 0 as well, so the valid positive roots come in pairs
///     (0 or 2): entry and exit, the evader's force advantage winning in the end. `value` is
///     the entry; at the tangency it disappears (`None`).
///   - D = 0: the quadratic -v.v tau^2 - 2 r.v tau + R^2 - r.r: 0 or 2 positive roots (closest
///     approach inside or outside the sphere, r.v < 0 needed).
///   - D tiny: the leading coefficient D^2/4 is tiny and two roots are huge,
///     tau ~ +-2 |v| / |D|; the positive one is reported (and, for D > 0, is `value` when the
///     D = 0 quadratic has no positive root: the slightly faster pursuer catches up eventually).
/// * Inside (r.r < R^2, `inside`) q(0) > 0: tau = 0 is already a capture and the positive roots
///   are the times at which the relative position would leave (or re-enter) the moving sphere;
///   `value` still follows the rule above (the first such time), and the caller decides what
///   to do (tau = 0 is the natural answer for a capture test).
/// * On the sphere (r.r = R^2 exactly) tau = 0 is a root (reported in `roots`, not counted as
///   positive).
///
/// # Invalid input
///
/// Non-finite input (or coefficients that overflow, |r| or |v| above ~1e154) gives no roots,
/// `value` `None` and `error` `Some(PolyError::NonFinite)`; the zero polynomial gives
/// `error` `Some(PolyError::Zero)`. No input panics. The capture radius is used as given
/// (a negative R has no physical meaning).
///
/// ```
/// use dogfight_core::quartic::time_to_go;
/// // Equal forces (D = 0): the drift r + v tau is straight. Head on from 13 000 ft,
/// // closing at 800 ft/s: |r + v tau| = R at tau = (13 000 - 5 000) / 800 = 10 s.
/// let t = time_to_go([13_000.0, 0.0, 0.0], [-800.0, 0.0, 0.0], 5000.0, 0.0);
/// assert!((t.value.unwrap() - 10.0).abs() < 1e-12);
/// // Passing at 3 000 ft abeam: |r + v tau|^2 = R^2 where (x0 - 800 tau)^2 = 5000^2 - 3000^2.
/// let t = time_to_go([13_000.0, 3000.0, 0.0], [-800.0, 0.0, 0.0], 5000.0, 0.0);
/// assert!((t.value.unwrap() - (13_000.0 - 4000.0) / 800.0).abs() < 1e-12);
/// assert_eq!(t.valid_positive, 2); // entry and exit of the sphere
/// ```
pub fn time_to_go(r: [f64; 3], v: [f64; 3], capture_radius: f64, d: f64) -> TimeToGo {
    let c = vectogram_quartic(r, v, capture_radius, d);
    let roots = match try_real_roots(c) {
        Ok(roots) => roots,
        Err(e) => return TimeToGo::failed(c, e),
    };
    let mut positive = 0;
    let mut valid_positive = 0;
    let mut value = None;
    let mut smallest_positive = None;
    for &tau in roots.as_slice() {
        if tau > 0.0 {
            positive += 1;
            if smallest_positive.is_none() {
                smallest_positive = Some(tau);
            }
            if capture_radius + 0.5 * d * tau * tau > 0.0 {
                valid_positive += 1;
                if value.is_none() {
                    value = Some(tau);
                }
            }
        }
    }
    TimeToGo {
        coefficients: c,
        roots,
        positive,
        valid_positive,
        value,
        smallest_positive,
        inside: c[0] > 0.0,
        error: None,
    }
}
