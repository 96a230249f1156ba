//! The standard model's minimax right-hand side over dual numbers: the same formulas as the
//! fused f64 path [`Model::minimax_rates`](crate::model::Model::minimax_rates) (Eqs 3-14..3-19, 4-24..4-50, the optimal lift
//! as the vector w = C_L (cos mu, sin mu), and the limit of the controls at t_f,
//! Eqs 4-98..4-101), so that its derivative parts are the exact Jacobian of that right-hand
//! side applied to the seeds. Tested against the f64 path (values) and finite differences
//! (derivatives) in `tests/shoot.rs`; keep the two in step.

use crate::ad::Dual;
use crate::model::Standard;
use crate::Player;

/// One player's `(dx/dt, dlambda/dt)` at `(x, lambda)` over dual numbers, with the branch
/// of the lift law fixed where `branch` is `Some` (as [`Model::minimax_rates`](crate::model::Model::minimax_rates)).
#[inline]
pub fn standard_rates<const K: usize>(
    m: &Standard,
    who: Player,
    x: &[Dual<K>; 6],
    l: &[Dual<K>; 6],
    branch: Option<bool>,
) -> ([Dual<K>; 6], [Dual<K>; 6]) {
    let ac = &m.aircraft[who.index()];
    let g = m.g;
    let (lx, ly, lz, lv, lg, lc) = (l[0], l[1], l[2], l[3], l[4], l[5]);
    let (v, gamma, chi) = (x[3], x[4], x[5]);
    let (sg, cg) = gamma.sin_cos();
    let (sc, cc) = chi.sin_cos();
    let (vcg, vsg) = (v * cg, v * sg);
    let at_tf = lv.re == 0.0 && lg.re == 0.0 && lc.re == 0.0;
    // The costates that set the control: at t_f their first-order behaviour in backward
    // time, -dlambda/dt(t_f) (the control is homogeneous of degree zero in them), and the
    // law without a fixed branch, as Model::optimal_control_limit.
    let (ev, eg, ec, branch) = if at_tf {
        (
            lx * cg * cc + ly * cg * sc + lz * sg,
            -(lx * vsg * cc + ly * vsg * sc - lz * vcg),
            -(lx * vcg * sc - ly * vcg * cc),
            None,
        )
    } else {
        (lv, lg, lc, branch)
    };
    // The lift vector (Standard::lift_vector).
    let (a, b) = (eg, ec / cg);
    let rho = (a * a + b * b).sqrt();
    let sign = who.sign();
    let (wc, ws, c) = if rho.re == 0.0 && ev.re == 0.0 {
        (Dual::cst(0.0), Dual::cst(0.0), Dual::cst(0.0))
    } else {
        let cl_max = Dual::cst(ac.cl_max);
        let interior = || rho / (2.0 * ac.k_i * ev.abs() * v);
        let c = match branch {
            None if sign * ev.re < 0.0 => interior().min(cl_max),
            None | Some(true) => cl_max,
            Some(false) => interior(),
        };
        if rho.re == 0.0 {
            (c, Dual::cst(0.0), c)
        } else {
            (c * a * (-sign) / rho, c * b * (-sign) / rho, c)
        }
    };
    let cd = ac.k_0 + ac.k_i * (c * c);
    let f = [
        vcg * cc,
        vcg * sc,
        vsg,
        ac.k_t - ac.k_d * (cd * v * v) - g * sg,
        ac.k_d * (v * wc) - g * cg / v,
        ac.k_d * (v * ws) / cg,
    ];
    let lam_v = -(lx * cg * cc + ly * cg * sc + lz * sg - 2.0 * ac.k_d * (lv * cd * v)
        + lg * (ac.k_d * wc + g * cg / (v * v))
        + lc * ac.k_d * ws / cg);
    let lam_gamma = lx * vsg * cc + ly * vsg * sc - lz * vcg + g * (lv * cg)
        - g * (lg * sg / v)
        - ac.k_d * (lc * v * ws * sg / (cg * cg));
    let lam_chi = lx * vcg * sc - ly * vcg * cc;
    let z = Dual::cst(0.0);
    (f, [z, z, z, lam_v, lam_gamma, lam_chi])
}
