//! An engagement of the standard model seen in the reduced coordinates of the game of kind:
//! each control update's relative state reduced to (rho, v_r, v_t) ([`super::reduce`],
//! Eqs 6-73, 6-74) and classified with the *local* D = k_D (V_P^2 - V_E^2) C_Lmax of the
//! pseudo-optimal law (Eq. 7-6), so that the jumps of the law's time-to-go can be read as
//! crossings of the barrier (D <= 0) or of the jump surface (D > 0) of [`super::barrier`].
//!
//! The time-to-go jump criterion ([`is_jump`]) lives here once; Chapter VII's table of jumps
//! (`crate::study::chapter7`) and the reduced paths use it alike.
//!
//! ```
//! use dogfight_core::kind::path::is_jump;
//! // the time-to-go falls by the 0.01 s that passed: no jump
//! assert!(!is_jump((0.0, Some(7.0)), (0.01, Some(6.99))));
//! // 48.04 s -> 6.83 s (Run 2 in the thesis): a jump
//! assert!(is_jump((0.6, Some(48.04)), (0.61, Some(6.83))));
//! // from "no valid root" to a root
//! assert!(is_jump((0.72, None), (0.73, Some(7.0))));
//! ```

use serde::Serialize;

use super::barrier::first_root_surface;
use super::{classify, reduce, KindParams, Reduced};
use crate::model::{relative, Standard};
use crate::solve::engage::EngageSolution;

/// A change of the time-to-go beyond the elapsed time by more than this is a jump, s.
pub const JUMP_THRESHOLD: f64 = 2.0;

/// Whether the time-to-go jumps between two consecutive updates `(t, time-to-go)`: it
/// changes by more than [`JUMP_THRESHOLD`] beyond the elapsed time it should decrease by,
/// or goes from a valid root to none or back.
pub fn is_jump(a: (f64, Option<f64>), b: (f64, Option<f64>)) -> bool {
    match (a.1, b.1) {
        (Some(x), Some(y)) => (y - (x - (b.0 - a.0))).abs() > JUMP_THRESHOLD,
        (None, None) => false,
        _ => true,
    }
}

/// The indices `i` (>= 1) where the series of `(t, time-to-go)` jumps between `i - 1` and
/// `i` ([`is_jump`]).
pub fn jumps(series: &[(f64, Option<f64>)]) -> Vec<usize> {
    (1..series.len())
        .filter(|&i| is_jump(series[i - 1], series[i]))
        .collect()
}

/// One update of an engagement in reduced coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    /// Time since the start, s.
    pub t: f64,
    /// rho = |r_E - r_P|, ft.
    pub rho: f64,
    /// v_r, ft/s (negative: closing).
    pub v_r: f64,
    /// v_t, ft/s.
    pub v_t: f64,
    /// The local D = k_D (V_P^2 - V_E^2) C_Lmax, ft/s^2 (Eq. 7-6).
    pub d: f64,
    /// The classification's Value (smallest valid root), s.
    pub value: Option<f64>,
    /// Valid positive roots.
    pub valid: u8,
    /// [V_P, V_E], ft/s.
    pub speeds: [f64; 2],
}

impl PathPoint {
    /// (rho, v_r, v_t).
    pub fn state(&self) -> Reduced {
        Reduced::new(self.rho, self.v_r, self.v_t)
    }

    /// R and the local D.
    pub fn params(&self, capture_radius: f64) -> KindParams {
        KindParams {
            capture_radius,
            d: self.d,
        }
    }

    /// v_t of the surface where the smallest valid root is double (barrier or jump
    /// surface, [`first_root_surface`]) at this point's rho, v_r and D, minus the point's
    /// v_t: positive below the surface (D > 0: three valid roots, the Value the first;
    /// D <= 0: captured). `None` where there is no surface at this (rho, v_r).
    pub fn surface_gap(&self, capture_radius: f64) -> Option<f64> {
        first_root_surface(&self.params(capture_radius), self.rho, self.v_r)
            .map(|s| s.state.v_t - self.v_t)
    }
}

/// An engagement in reduced coordinates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReducedPath {
    /// Every update.
    pub points: Vec<PathPoint>,
    /// Updates where the Value jumped ([`is_jump`]): (index before, index after).
    pub jumps: Vec<(usize, usize)>,
    /// How the engagement ended (`Outcome::name`).
    pub outcome: &'static str,
    /// Capture time, if any, s.
    pub capture_time: Option<f64>,
}

/// Reduces every update of an engagement of `model` (Eqs 6-73, 6-74) and classifies it with
/// the local D of Eq. 7-6.
pub fn reduce_engagement(
    model: &Standard,
    capture_radius: f64,
    sol: &EngageSolution<6>,
) -> ReducedPath {
    let [ap, ae] = &model.aircraft;
    let points: Vec<PathPoint> = sol
        .updates
        .iter()
        .map(|u| {
            let (rv, vv) = relative(model, &u.state[0], &u.state[1]);
            let (vp, ve) = (u.state[0][3], u.state[1][3]);
            let d = ap.k_d * vp * vp * ap.cl_max - ae.k_d * ve * ve * ae.cl_max;
            let s = reduce(rv, vv);
            let c = classify(&KindParams { capture_radius, d }, &s);
            PathPoint {
                t: u.t,
                rho: s.rho,
                v_r: s.v_r,
                v_t: s.v_t,
                d,
                value: c.value,
                valid: c.valid_positive,
                speeds: [vp, ve],
            }
        })
        .collect();
    let series: Vec<(f64, Option<f64>)> = points.iter().map(|p| (p.t, p.value)).collect();
    ReducedPath {
        jumps: jumps(&series).into_iter().map(|i| (i - 1, i)).collect(),
        points,
        outcome: sol.outcome.name(),
        capture_time: sol.capture_time,
    }
}

/// A positive root of (6-95) at a point, and whether it is valid (R + D tau^2/2 > 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PositiveRoot {
    /// The root, s.
    pub tau: f64,
    /// R + D tau^2 / 2 > 0.
    pub valid: bool,
}

/// The root structure at one point of a path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RootsAt {
    /// Every positive real root, ascending.
    pub positive: Vec<PositiveRoot>,
    /// The class (`Class::name`).
    pub class: &'static str,
}

/// The positive roots of (6-95) and the class at `point`.
pub fn roots_at(point: &PathPoint, capture_radius: f64) -> RootsAt {
    let p = point.params(capture_radius);
    let c = classify(&p, &point.state());
    RootsAt {
        positive: c
            .roots
            .as_slice()
            .iter()
            .filter(|x| **x > 0.0)
            .map(|&tau| PositiveRoot {
                tau,
                valid: p.radius_at(tau) > 0.0,
            })
            .collect(),
        class: c.class.name(),
    }
}

/// A jump of the Value along a path, with the surface it crossed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// The update before the jump.
    pub before: PathPoint,
    /// The update after it.
    pub after: PathPoint,
    /// The surface at the crossing's range and radial speed (D of the update after):
    /// the double root, s, and its v_t, ft/s.
    pub surface_tau: Option<f64>,
    /// v_t of that surface, ft/s.
    pub surface_v_t: Option<f64>,
    /// D > 0 (a jump surface) or D <= 0 (the barrier).
    pub jump_surface: bool,
}

impl ReducedPath {
    /// Each jump with the surface crossed ([`first_root_surface`] at the rho, v_r and D of
    /// the update after the jump).
    pub fn crossings(&self, capture_radius: f64) -> Vec<Crossing> {
        self.jumps
            .iter()
            .map(|&(i, j)| {
                let (a, b) = (self.points[i], self.points[j]);
                let s = first_root_surface(&b.params(capture_radius), b.rho, b.v_r);
                Crossing {
                    before: a,
                    after: b,
                    surface_tau: s.map(|s| s.tau),
                    surface_v_t: s.map(|s| s.state.v_t),
                    jump_surface: b.d > 0.0,
                }
            })
            .collect()
    }

    /// (t, [`PathPoint::surface_gap`]) at every update (NaN where there is no surface).
    pub fn surface_gaps(&self, capture_radius: f64) -> Vec<(f64, f64)> {
        self.points
            .iter()
            .map(|q| (q.t, q.surface_gap(capture_radius).unwrap_or(f64::NAN)))
            .collect()
    }
}
