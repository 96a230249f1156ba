//! An independent check of the capture region: a time-to-reach level-set computation on a
//! grid in the reduced coordinates (the Hamilton-Jacobi-Isaacs approach), with no use of the
//! quartic (6-95).
//!
//! In (rho, v_r, v_t) the relative motion (1) of `docs/GAME_OF_KIND.md` is
//!
//! rho' = v_r,   v_r' = v_t^2/rho + a_r,   v_t' = -v_r v_t/rho + a_t,
//!
//! with (a_r, a_t) the in-plane components of a = F_E m - F_P l (the out-of-plane component
//! turns the transverse direction and changes v_t only at second order). Since
//! min_l max_m p.(F_E m - F_P l) = -D |p| for balls, the Isaacs Hamiltonian is that of one
//! player with an acceleration ball of radius |D|: the evader's (maximising) for D < 0, the
//! pursuer's (minimising) for D > 0, none for D = 0.
//!
//! Discrete-time reachability (the "min with target" form): with phi_0 = rho - R (captured:
//! phi <= 0),
//!
//! phi_{k+1}(x) = min(phi_0(x), ext_u phi_k(x + f(x, u) dt)),
//!
//! ext = max over u for D < 0 (the evader keeps out), min for D > 0, u over `directions`
//! directions of magnitude |D| (and u = 0 for D = 0); phi between nodes by trilinear
//! interpolation, the step by the midpoint rule with u held. After K steps phi_K <= 0 is the
//! set captured within K dt. Beyond the grid: rho above its top is taken as not captured
//! (phi = rho - R), speeds are clamped to the grid (the border cells are less accurate).

use super::{KindParams, Reduced};

/// A grid level-set computation.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelSet {
    /// (rho, v_r, v_t) axes: min, max, n each.
    pub axes: [(f64, f64, usize); 3],
    /// phi at each node, index (i_rho, i_vr, i_vt) -> (i_rho * n_vr + i_vr) * n_vt + i_vt.
    pub phi: Vec<f64>,
    /// Time step, s.
    pub dt: f64,
    /// Steps made (the horizon is steps * dt).
    pub steps: usize,
}

impl LevelSet {
    /// The node value at indices.
    #[inline]
    pub fn at(&self, i: usize, j: usize, k: usize) -> f64 {
        let [_, (_, _, nv), (_, _, nt)] = self.axes;
        self.phi[(i * nv + j) * nt + k]
    }

    /// The coordinate of node `i` on axis `a`.
    #[inline]
    pub fn coord(&self, a: usize, i: usize) -> f64 {
        let (lo, hi, n) = self.axes[a];
        lo + (hi - lo) * i as f64 / (n - 1) as f64
    }

    /// phi at a reduced state (trilinear; outside the grid as the module docs say).
    pub fn value(&self, s: &Reduced) -> f64 {
        interp(&self.axes, &self.phi, s.rho, s.v_r, s.v_t.abs())
    }
}

#[inline]
fn interp(axes: &[(f64, f64, usize); 3], phi: &[f64], rho: f64, vr: f64, vt: f64) -> f64 {
    let [(r0, r1, nr), (v0, v1, nv), (t0, t1, nt)] = *axes;
    if rho >= r1 {
        return rho - r0; // beyond the top: not captured
    }
    let pos = |x: f64, lo: f64, hi: f64, n: usize| -> (usize, f64) {
        let u = ((x - lo) / (hi - lo) * (n - 1) as f64).clamp(0.0, (n - 1) as f64);
        let i = (u.floor() as usize).min(n - 2);
        (i, u - i as f64)
    };
    let (i, fi) = pos(rho, r0, r1, nr);
    let (j, fj) = pos(vr, v0, v1, nv);
    let (k, fk) = pos(vt, t0, t1, nt);
    let idx = |a: usize, b: usize, c: usize| (a * nv + b) * nt + c;
    let l = |a: usize, b: usize| phi[idx(a, b, k)] * (1.0 - fk) + phi[idx(a, b, k + 1)] * fk;
    let m = |a: usize| l(a, j) * (1.0 - fj) + l(a, j + 1) * fj;
    m(i) * (1.0 - fi) + m(i + 1) * fi
}

/// Runs the reachability iteration for `horizon` seconds (steps of `dt`) on the grid
/// `axes` = [(rho_min, rho_max, n), (v_r_min, v_r_max, n), (v_t_min, v_t_max, n)] (every
/// n >= 2), with `directions` control directions. rho_min must lie a few cells below R, so
/// that the target rho <= R has an interior on the grid and the zero level of phi is
/// interpolated, not smeared. Deterministic.
pub fn reach(
    p: &KindParams,
    axes: [(f64, f64, usize); 3],
    dt: f64,
    horizon: f64,
    directions: usize,
) -> LevelSet {
    let big_r = p.capture_radius;
    let [(_, _, nr), (_, _, nv), (_, _, nt)] = axes;
    let n = nr * nv * nt;
    let coord = |a: usize, i: usize| {
        let (lo, hi, m) = axes[a];
        lo + (hi - lo) * i as f64 / (m - 1) as f64
    };
    let mut phi0 = vec![0.0; n];
    for i in 0..nr {
        for j in 0..nv {
            for k in 0..nt {
                phi0[(i * nv + j) * nt + k] = coord(0, i) - big_r;
            }
        }
    }
    let us: Vec<(f64, f64)> = if p.d == 0.0 {
        vec![(0.0, 0.0)]
    } else {
        let a = p.d.abs();
        (0..directions.max(1))
            .map(|q| {
                let th = core::f64::consts::TAU * q as f64 / directions.max(1) as f64;
                (a * th.cos(), a * th.sin())
            })
            .collect()
    };
    let maximise = p.d < 0.0;
    let steps = (horizon / dt).round().max(0.0) as usize;
    let mut phi = phi0.clone();
    let mut next = phi0.clone();
    let f = |rho: f64, vr: f64, vt: f64, u: (f64, f64)| -> (f64, f64, f64) {
        (vr, vt * vt / rho + u.0, -vr * vt / rho + u.1)
    };
    for _ in 0..steps {
        for i in 0..nr {
            let rho = coord(0, i);
            for j in 0..nv {
                let vr = coord(1, j);
                for k in 0..nt {
                    let vt = coord(2, k);
                    let id = (i * nv + j) * nt + k;
                    let mut best = if maximise {
                        f64::NEG_INFINITY
                    } else {
                        f64::INFINITY
                    };
                    for &u in &us {
                        // midpoint rule, u held
                        let (a0, b0, c0) = f(rho, vr, vt, u);
                        let h = 0.5 * dt;
                        let (rm, vm, tm) = (rho + h * a0, vr + h * b0, (vt + h * c0).abs());
                        let (a1, b1, c1) = f(rm.max(1.0), vm, tm, u);
                        let (r2, v2, t2) = (rho + dt * a1, vr + dt * b1, (vt + dt * c1).abs());
                        let val = interp(&axes, &phi, r2, v2, t2);
                        best = if maximise {
                            best.max(val)
                        } else {
                            best.min(val)
                        };
                    }
                    next[id] = phi0[id].min(best);
                }
            }
        }
        std::mem::swap(&mut phi, &mut next);
    }
    LevelSet {
        axes,
        phi,
        dt,
        steps,
    }
}

/// How the level set agrees with the algebra on its own nodes (v_t > 0, rho > R): nodes where
/// "captured within the horizon" (phi <= 0) equals "the Value is at most the horizon", and
/// for each (rho, v_r) column with a barrier / jump surface inside the v_t range, the
/// distance between the level set's v_t threshold (linear between nodes) and the closed-form
/// surface's v_t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agreement {
    /// Nodes compared.
    pub nodes: usize,
    /// Nodes that agree.
    pub agree: usize,
    /// Columns compared.
    pub columns: usize,
    /// Median |v_t(level set) - v_t(surface)|, ft/s.
    pub median_surface_error: f64,
    /// Largest such, ft/s.
    pub max_surface_error: f64,
    /// The v_t grid spacing, ft/s.
    pub vt_spacing: f64,
}

/// Compares a D <= 0 level set with [`super::classify`] and
/// [`super::barrier::first_root_surface`]. Columns whose Value on the surface exceeds the
/// horizon are skipped.
pub fn agreement(p: &KindParams, ls: &LevelSet) -> Agreement {
    let [(_, _, nr), (_, _, nv), (_, _, nt)] = ls.axes;
    let horizon = ls.steps as f64 * ls.dt;
    let (mut nodes, mut agree) = (0, 0);
    let mut errs = Vec::new();
    for i in 1..nr - 1 {
        let rho = ls.coord(0, i);
        if rho <= p.capture_radius {
            continue;
        }
        for j in 1..nv - 1 {
            let vr = ls.coord(1, j);
            for k in 1..nt - 1 {
                let vt = ls.coord(2, k);
                let c = super::classify(p, &Reduced::new(rho, vr, vt));
                let alg = c.value.is_some_and(|v| v <= horizon);
                let num = ls.at(i, j, k) <= 0.0;
                nodes += 1;
                agree += (alg == num) as usize;
            }
            if let Some(s) = super::barrier::first_root_surface(p, rho, vr) {
                let (t0, t1, _) = ls.axes[2];
                if s.state.v_t <= t0 || s.state.v_t >= t1 || s.tau > horizon {
                    continue;
                }
                // the level set's threshold in v_t: first sign change from <= 0 to > 0
                let mut thr = None;
                for k in 0..nt - 1 {
                    let (a, b) = (ls.at(i, j, k), ls.at(i, j, k + 1));
                    if a <= 0.0 && b > 0.0 {
                        let (va, vb) = (ls.coord(2, k), ls.coord(2, k + 1));
                        thr = Some(va + (vb - va) * (-a) / (b - a));
                        break;
                    }
                }
                if let Some(t) = thr {
                    errs.push((t - s.state.v_t).abs());
                }
            }
        }
    }
    errs.sort_by(f64::total_cmp);
    let (t0, t1, n) = ls.axes[2];
    Agreement {
        nodes,
        agree,
        columns: errs.len(),
        median_surface_error: errs.get(errs.len() / 2).copied().unwrap_or(f64::NAN),
        max_surface_error: errs.last().copied().unwrap_or(f64::NAN),
        vt_spacing: (t1 - t0) / (n - 1) as f64,
    }
}
