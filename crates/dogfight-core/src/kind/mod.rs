//! The game of kind of the spherical vectogram model (Ch. VI; the thesis's Ch. VIII
//! recommendation 2): who wins, capture or escape, from each start, and the root structure of
//! the time-to-go quartic (6-95) that decides it. The derivation is in `docs/GAME_OF_KIND.md`;
//! the results used here are:
//!
//! # Reduction (rotational symmetry)
//!
//! The quartic (6-95) depends on the relative state only through r.r, r.v and v.v, which are
//! invariant under rotations of the full state. Three invariants carry them: the range
//! rho = |r|, the radial speed v_r = r^.v (negative when closing) and the transverse speed
//! v_t = |v - v_r r^| >= 0, with r.r = rho^2, r.v = rho v_r, v.v = v_r^2 + v_t^2. With the
//! parameters R and D = F_P - F_E nothing else enters ([`Reduced`], [`reduce`]).
//!
//! # The capture region
//!
//! Let g(tau) = R + D tau^2 / 2 - |r + v tau| (Eq. 6-93 rearranged: g = 0 at a root of the
//! quartic with R + D tau^2 / 2 > 0). Along any play, with z = r + v tau and tau = T - t for a
//! fixed T, dz/dt = tau (F_E m - F_P l), so
//!
//! * the pursuer's l = z^ makes R + D tau^2/2 - |z| non-decreasing whatever the evader does:
//!   if g(T) >= 0 for some T > 0 the pursuer captures by T, and the thesis's closed-loop law
//!   (6-96..6-98, tau the smallest valid root) captures within the smallest valid root;
//! * the evader's m = z^ at tau_m = argmax_{tau >= 0} g makes G = max_{tau >= 0} g
//!   non-increasing (Danskin), whatever the pursuer does: if G < 0 the range never falls
//!   below R + |G| ([`escape_direction`], [`capture_margin`]; the law is
//!   [`crate::kind::escape::EscapeLaw`]).
//!
//! So a start outside the sphere is in the capture region iff the quartic has a **valid
//! positive root** (tau > 0 with R + D tau^2/2 > 0), and the Value (time to capture) is the
//! smallest one. By sign of D:
//!
//! * D > 0: g -> +inf, so every start is captured; 1 or 3 valid positive roots. With 3, the
//!   first is the entry into the moving sphere (the Value), the second an exit, the third a
//!   re-entry. Where the first two merge (a double root) they vanish and the Value **jumps**
//!   to the former third root (the jump surface, [`Tangency::Jump`]); where the last two
//!   merge nothing happens to the Value ([`Tangency::Fold`]).
//! * D = 0: the quadratic; 0 or 2 valid positive roots; capture iff the straight drift
//!   r + v tau passes within R. Barrier: the drift line tangent to the sphere.
//! * D < 0: q(0) < 0 and q(sqrt(2R/|D|)) <= 0, so valid roots come in pairs: 0 or 2. The
//!   **barrier** (the boundary of the capture region) is where the pair is double.
//!
//! The double-root surfaces have a closed form in (rho, tau) ([`barrier`]), so the barrier is
//! computed exactly, not read off a grid. [`play`] verifies all this by play (exact
//! integration of held controls), and [`level_set`] by an independent grid computation.

pub mod barrier;
pub mod escape;
pub mod level_set;
pub mod path;
pub mod play;
pub mod verify;

use crate::error::{finite, positive, Error};
use crate::geom::{axpy, dot, norm};
use crate::quartic::{real_roots, Quartic, Roots};

pub use barrier::{double_root_state, DoubleRoot};
pub use escape::{capture_margin, escape_direction, most_dangerous_time, EscapeLaw};

/// The parameters of the reduced game: R and D = F_P - F_E.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindParams {
    /// Capture radius R, ft (> 0).
    pub capture_radius: f64,
    /// D = F_P - F_E, ft/s^2 (either sign).
    pub d: f64,
}

impl KindParams {
    /// From R and D (R > 0 and D finite).
    pub fn new(capture_radius: f64, d: f64) -> Result<Self, Error> {
        positive("capture_radius", capture_radius)?;
        finite("d", d)?;
        Ok(KindParams { capture_radius, d })
    }

    /// From R and the force magnitudes F_P, F_E (each finite and > 0), D = F_P - F_E.
    pub fn from_forces(capture_radius: f64, fp: f64, fe: f64) -> Result<Self, Error> {
        positive("fp", fp)?;
        positive("fe", fe)?;
        Self::new(capture_radius, fp - fe)
    }

    /// sqrt(2R/|D|): for D < 0 the time at which R + D tau^2/2 = 0 (roots beyond it are
    /// spurious); infinity for D >= 0.
    pub fn valid_horizon(&self) -> f64 {
        if self.d < 0.0 {
            (2.0 * self.capture_radius / -self.d).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// R + D tau^2 / 2, the radius of the moving sphere of Eq. (6-93).
    #[inline]
    pub fn radius_at(&self, tau: f64) -> f64 {
        self.capture_radius + 0.5 * self.d * tau * tau
    }
}

/// The relative state reduced by rotational symmetry: range, radial and transverse speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// rho = |r_E - r_P|, ft.
    pub rho: f64,
    /// v_r = r^ . v, ft/s (negative: closing).
    pub v_r: f64,
    /// v_t = |v - v_r r^| >= 0, ft/s.
    pub v_t: f64,
}

/// The invariants of the relative state r = r_E - r_P, v = v_E - v_P (Eqs 6-73, 6-74). At
/// r = 0 the radial direction is undefined: v_r = 0 and v_t = |v| are returned.
///
/// ```
/// use dogfight_core::kind::reduce;
/// // 3-4-5 triangles: r along x, v with -300 ft/s along r and 400 ft/s across it.
/// let s = reduce([6000.0, 0.0, 0.0], [-300.0, 400.0, 0.0]);
/// assert_eq!((s.rho, s.v_r), (6000.0, -300.0));
/// assert!((s.v_t - 400.0).abs() < 1e-12);
/// // r.v = rho v_r and v.v = v_r^2 + v_t^2 are what the quartic (6-95) sees:
/// assert!((s.v_r.powi(2) + s.v_t.powi(2) - 500.0f64.powi(2)).abs() < 1e-8);
/// ```
pub fn reduce(r: [f64; 3], v: [f64; 3]) -> Reduced {
    let rr = dot(&r, &r);
    let rho = rr.sqrt();
    if rho == 0.0 {
        return Reduced {
            rho,
            v_r: 0.0,
            v_t: norm(&v),
        };
    }
    let v_r = dot(&r, &v) / rho;
    // v - v_r r^ computed directly (not sqrt(v.v - v_r^2), which cancels for v along r).
    let k = v_r / rho;
    let w = axpy(&v, -k, &r);
    Reduced {
        rho,
        v_r,
        v_t: norm(&w),
    }
}

impl Reduced {
    /// A reduced state.
    pub fn new(rho: f64, v_r: f64, v_t: f64) -> Self {
        Reduced { rho, v_r, v_t }
    }

    /// The coefficients of (6-95) from the invariants: `[R^2 - rho^2, -2 rho v_r,
    /// D R - v_r^2 - v_t^2, 0, D^2/4]` (ascending; [`crate::quartic::vectogram_quartic`] of
    /// any full state with these invariants).
    #[inline]
    pub fn quartic(&self, p: &KindParams) -> Quartic {
        let big_r = p.capture_radius;
        [
            big_r * big_r - self.rho * self.rho,
            -2.0 * self.rho * self.v_r,
            p.d * big_r - (self.v_r * self.v_r + self.v_t * self.v_t),
            0.0,
            0.25 * p.d * p.d,
        ]
    }

    /// A full relative state with these invariants in the canonical frame:
    /// r = (rho, 0, 0), v = (v_r, v_t, 0).
    pub fn canonical(&self) -> ([f64; 3], [f64; 3]) {
        ([self.rho, 0.0, 0.0], [self.v_r, self.v_t, 0.0])
    }

    /// Checks that the state is finite with rho >= 0 and v_t >= 0 (field names `rho`, `v_r`,
    /// `v_t`).
    pub fn validate(&self) -> Result<(), Error> {
        crate::error::non_negative("rho", self.rho)?;
        finite("v_r", self.v_r)?;
        crate::error::non_negative("v_t", self.v_t)?;
        Ok(())
    }
}

/// Which side of the game of kind a start is on, by the number of valid positive roots of
/// (6-95) (roots tau > 0 with R + D tau^2/2 > 0, counted with multiplicity).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// rho <= R: captured at tau = 0.
    Inside,
    /// No valid positive root: the evader escapes (D <= 0 only); the Value is infinite.
    Escape,
    /// One valid positive root (D > 0): the Value; capture is on the first pass.
    One,
    /// Two (D <= 0): entry and exit of the moving sphere; the Value is the entry.
    Two,
    /// Three (D > 0): entry, exit, re-entry; the Value is the entry, and it jumps to the
    /// re-entry where entry and exit merge ([`Tangency::Jump`]).
    Three,
    /// The quartic has no answer (non-finite input, or the zero polynomial).
    Undefined,
}

impl Class {
    /// snake_case name (CSV).
    pub fn name(self) -> &'static str {
        match self {
            Class::Inside => "inside",
            Class::Escape => "escape",
            Class::One => "one",
            Class::Two => "two",
            Class::Three => "three",
            Class::Undefined => "undefined",
        }
    }

    /// A small integer code (CSV and pictures): inside 0, escape 1, one 2, two 3, three 4,
    /// undefined 5.
    pub fn code(self) -> u8 {
        match self {
            Class::Inside => 0,
            Class::Escape => 1,
            Class::One => 2,
            Class::Two => 3,
            Class::Three => 4,
            Class::Undefined => 5,
        }
    }

    /// Whether optimal play ends in capture.
    pub fn captured(self) -> bool {
        matches!(self, Class::Inside | Class::One | Class::Two | Class::Three)
    }
}

/// A double (or triple) valid root: the start sits on a surface where the root count changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Tangency {
    /// D <= 0: the valid pair is double: the barrier, boundary of the capture region.
    Barrier,
    /// D > 0: the first two valid roots merge (tau_1 = tau_2 < tau_3): the Value jumps.
    Jump,
    /// D > 0: the last two merge (tau_1 < tau_2 = tau_3): the count changes, the Value does
    /// not.
    Fold,
    /// D > 0: a triple root (the cusp where the jump and fold surfaces meet).
    Cusp,
}

impl Tangency {
    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Tangency::Barrier => "barrier",
            Tangency::Jump => "jump",
            Tangency::Fold => "fold",
            Tangency::Cusp => "cusp",
        }
    }
}

/// The classification of one start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Classification {
    /// The side.
    pub class: Class,
    /// Valid positive roots, with multiplicity (0..=3).
    pub valid_positive: u8,
    /// The Value: the smallest valid positive root (0 inside, `None` on escape).
    pub value: Option<f64>,
    /// Set when a valid positive root is multiple (by the quartic solver's multiplicity
    /// rule, [`crate::quartic`]): the start is on a barrier, jump or fold surface.
    pub tangency: Option<Tangency>,
    /// Every real root of (6-95), ascending, with multiplicity.
    pub roots: Roots,
}

/// Classifies a reduced start (Eq. 6-95 with the validity condition R + D tau^2/2 > 0).
/// Never panics; non-finite input gives [`Class::Undefined`].
#[inline]
pub fn classify(p: &KindParams, s: &Reduced) -> Classification {
    let c = s.quartic(p);
    let roots = real_roots(c);
    let mut valid = [0.0f64; 4];
    let mut n = 0usize;
    for &tau in roots.as_slice() {
        if tau > 0.0 && p.radius_at(tau) > 0.0 {
            valid[n] = tau;
            n += 1;
        }
    }
    if !(c[0].is_finite() && c[1].is_finite() && c[2].is_finite() && c[4].is_finite()) {
        return Classification {
            class: Class::Undefined,
            valid_positive: 0,
            value: None,
            tangency: None,
            roots,
        };
    }
    let inside = s.rho <= p.capture_radius;
    let class = if inside {
        Class::Inside
    } else {
        match n {
            0 => Class::Escape,
            1 => Class::One,
            2 => Class::Two,
            _ => Class::Three,
        }
    };
    let tangency = if inside || n < 2 {
        None
    } else if n == 2 {
        (valid[0] == valid[1]).then_some(if p.d > 0.0 {
            // D > 0 with two valid roots counted: only at a rounding-level coincidence;
            // treat as the jump (the first pair merging).
            Tangency::Jump
        } else {
            Tangency::Barrier
        })
    } else if valid[0] == valid[1] && valid[1] == valid[2] {
        Some(Tangency::Cusp)
    } else if valid[0] == valid[1] {
        Some(Tangency::Jump)
    } else if valid[1] == valid[2] {
        Some(Tangency::Fold)
    } else {
        None
    };
    Classification {
        class,
        valid_positive: n as u8,
        value: if inside {
            Some(0.0)
        } else {
            (n > 0).then_some(valid[0])
        },
        tangency,
        roots,
    }
}

/// The class only (the same computation as [`classify`]).
#[inline]
pub fn classify_class(p: &KindParams, s: &Reduced) -> Class {
    classify(p, s).class
}

/// One axis of a grid: `n` values from `min` to `max` inclusive (n = 1: `min` only, with
/// `max == min`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (>= 1).
    pub n: usize,
}

impl Axis {
    /// A checked axis: finite ends, n >= 1, max > min (max == min when n == 1). `field` names
    /// the axis in errors.
    pub fn new(field: &str, min: f64, max: f64, n: usize) -> Result<Self, Error> {
        finite(&format!("{field}.min"), min)?;
        finite(&format!("{field}.max"), max)?;
        if n == 0 {
            return Err(Error::field(field, "the grid is empty (n = 0)"));
        }
        if n == 1 && max != min {
            return Err(Error::field(
                field,
                format!("one point needs min = max, got {min}:{max}"),
            ));
        }
        if n > 1 && max <= min {
            return Err(Error::field(
                field,
                format!("inverted or empty range {min}:{max} (max must exceed min)"),
            ));
        }
        Ok(Axis { min, max, n })
    }

    /// Parses `MIN:MAX:N` (or a single value `X`, one point).
    pub fn parse(field: &str, spec: &str) -> Result<Self, Error> {
        let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
        let num = |s: &str, what: &str| -> Result<f64, Error> {
            s.parse::<f64>().map_err(|_| {
                Error::field(
                    field,
                    format!("{what} '{s}' is not a number (expected MIN:MAX:N)"),
                )
            })
        };
        match parts.as_slice() {
            [x] => {
                let x = num(x, "value")?;
                Axis::new(field, x, x, 1)
            }
            [a, b, n] => {
                let n: usize = n.parse().map_err(|_| {
                    Error::field(
                        field,
                        format!("count '{n}' is not a non-negative integer (expected MIN:MAX:N)"),
                    )
                })?;
                Axis::new(field, num(a, "min")?, num(b, "max")?, n)
            }
            _ => Err(Error::field(
                field,
                format!("'{spec}' is not MIN:MAX:N or a single value"),
            )),
        }
    }

    /// The i-th value.
    #[inline]
    pub fn at(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * (i as f64 / (self.n - 1) as f64)
        }
    }

    /// Every value.
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.n).map(|i| self.at(i))
    }
}
