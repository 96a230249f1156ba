//! Checks of the closed-form game of kind against two independent methods.
//!
//! - [`verify`]: play ([`super::play::check`]) from starts displaced in v_t either side of
//!   the surface where the smallest valid root of (6-95) is double (the barrier for D <= 0,
//!   the jump surface for D > 0, [`super::barrier::first_root_surface`]): inside, the
//!   pursuer's vectogram law (6-96..6-98) must capture by the Value against every evader;
//!   outside, the escape law must keep clear of R against every pursuer.
//! - [`level_set_check`]: the time-to-reach level-set iteration ([`super::level_set`]) on a
//!   grid, compared node by node with the classification and column by column with the
//!   closed-form barrier.

use serde::Serialize;

use super::barrier::{first_root_surface, tau_max};
use super::level_set::{agreement, reach, Agreement, LevelSet};
use super::play::check;
use super::{Axis, KindParams, Reduced};

/// One play of a verification.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VerifyRow {
    /// The start's range, ft.
    pub rho: f64,
    /// Its radial speed, ft/s.
    pub v_r: f64,
    /// Its transverse speed, ft/s.
    pub v_t: f64,
    /// The double root of the surface point it was displaced from, s.
    pub tau_surface: f64,
    /// The v_t displacement, ft/s.
    pub dv_t: f64,
    /// Capture margin G of the start, ft.
    pub capture_margin: f64,
    /// The Value by the algebra (None: escape), s.
    pub value: Option<f64>,
    /// The pursuer's strategy.
    pub pursuer: &'static str,
    /// The evader's strategy.
    pub evader: &'static str,
    /// Capture time, if captured, s.
    pub capture_time: Option<f64>,
    /// Least range, ft.
    pub min_range: f64,
}

/// What a verification found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Every play.
    #[serde(skip)]
    pub rows: Vec<VerifyRow>,
    /// Starts checked.
    pub checks: usize,
    /// Starts whose every play came out as the algebra says.
    pub passed: usize,
    /// The smallest v_t offset at which every start passed, ft/s.
    pub min_offset_all_passed: Option<f64>,
    /// Least (min range - R) / |G| over all escapes (infinite when none).
    pub worst_escape_clearance_ratio: f64,
    /// Latest capture minus Value over all captures, s (-infinite when none).
    pub worst_capture_excess: f64,
}

/// Plays from `per_rho` surface points at each range of `rhos` (v_r spread over the grid's
/// least v_r up to the surface's end), each displaced by +-`offsets` in v_t, with controls
/// updated every `dt` s (module docs).
pub fn verify(
    forces: [f64; 2],
    p: &KindParams,
    rhos: &[f64],
    vr_axis: &Axis,
    per_rho: usize,
    offsets: &[f64],
    dt: f64,
) -> Verification {
    let r = p.capture_radius;
    let mut rows = Vec::new();
    let (mut checks, mut passed) = (0, 0);
    let mut ok_by_offset: Vec<(f64, bool)> = offsets.iter().map(|&o| (o, true)).collect();
    let mut worst_ratio = f64::INFINITY;
    let mut worst_excess = f64::NEG_INFINITY;
    for &rho in rhos {
        if tau_max(p, rho).is_none() || per_rho == 0 {
            continue;
        }
        // v_r values along the surface, between the grid's least v_r and the surface's end
        let lo = vr_axis.min.min(-1.0);
        let mut samples = Vec::new();
        for k in 0..per_rho {
            let vr = lo * (1.0 - (k as f64 + 0.5) / per_rho as f64 * 0.9);
            if let Some(s) = first_root_surface(p, rho, vr) {
                if s.state.v_t > 1.0 {
                    samples.push(s);
                }
            }
        }
        for s in samples {
            for (oi, &off) in offsets.iter().enumerate() {
                for sign in [-1.0, 1.0] {
                    let dv = sign * off;
                    let st = Reduced::new(rho, s.state.v_r, (s.state.v_t + dv).max(0.0));
                    let ch = check(forces, r, &st, s.tau, dv, dt);
                    let ok = ch.passed(1e-9);
                    checks += 1;
                    passed += ok as usize;
                    if !ok {
                        ok_by_offset[oi].1 = false;
                    }
                    let worst = ch.worst(r);
                    match ch.value {
                        Some(v) => worst_excess = worst_excess.max(worst - v),
                        None => {
                            if ch.margin < 0.0 {
                                worst_ratio = worst_ratio.min(worst / -ch.margin);
                            }
                        }
                    }
                    for (name, res) in &ch.plays {
                        let captured = ch.value.is_some();
                        rows.push(VerifyRow {
                            rho,
                            v_r: st.v_r,
                            v_t: st.v_t,
                            tau_surface: s.tau,
                            dv_t: dv,
                            capture_margin: ch.margin,
                            value: ch.value,
                            pursuer: if captured { "vectogram" } else { name },
                            evader: if captured { name } else { "escape" },
                            capture_time: res.capture_time,
                            min_range: res.min_range,
                        });
                    }
                }
            }
        }
    }
    let min_offset_all_passed = ok_by_offset
        .iter()
        .filter(|(_, ok)| *ok)
        .map(|(o, _)| *o)
        .fold(None, |m: Option<f64>, o| Some(m.map_or(o, |m| m.min(o))));
    Verification {
        rows,
        checks,
        passed,
        min_offset_all_passed,
        worst_escape_clearance_ratio: worst_ratio,
        worst_capture_excess: worst_excess,
    }
}

/// The time step of [`level_set_check`], s.
pub const LEVEL_SET_DT: f64 = 0.1;
/// The horizon of [`level_set_check`], s.
pub const LEVEL_SET_HORIZON: f64 = 20.0;
/// The control directions of [`level_set_check`].
pub const LEVEL_SET_DIRECTIONS: usize = 8;

/// The level-set check over the rho range up to `rho_max` and the given speed ranges with
/// `n` nodes per axis: (agreement, the level set). The rho axis starts three cells below R
/// (module docs of [`super::level_set`]); dt [`LEVEL_SET_DT`], horizon
/// [`LEVEL_SET_HORIZON`], [`LEVEL_SET_DIRECTIONS`] directions.
pub fn level_set_check(
    p: &KindParams,
    rho_max: f64,
    vr: (f64, f64),
    vt: (f64, f64),
    n: [usize; 3],
) -> (Agreement, LevelSet) {
    let r = p.capture_radius;
    let h = (rho_max - r) / (n[0] - 4) as f64;
    let axes = [
        (r - 3.0 * h, rho_max, n[0]),
        (vr.0, vr.1, n[1]),
        (vt.0, vt.1, n[2]),
    ];
    let ls = reach(
        p,
        axes,
        LEVEL_SET_DT,
        LEVEL_SET_HORIZON,
        LEVEL_SET_DIRECTIONS,
    );
    (agreement(p, &ls), ls)
}
