//! The standard model (Ch. III, Eqs 3-14..3-19; Ch. IV): point mass with constant thrust,
//! parabolic drag polar and flat-earth gravity. State per aircraft
//! `[x, y, z, V, gamma, chi]`; controls C_L (signed, |C_L| <= C_Lmax) and bank mu in
//! [-pi/2, pi/2].

//!
//! The right-hand side is written once over the scalar [`Real`]: f64 for the backward and
//! forward solvers, dual numbers for the variational equations of the shooting method
//! ([`Standard::minimax_rates_of`]). sin and cos of the model's angles are the `libm`
//! crate's (FreeBSD msun in pure Rust): the same bits on every platform (the system libm's
//! can differ between C libraries) and, in the backward sweep benchmark, ~10% faster per
//! trajectory than glibc's `sincos`, which is a third of the right-hand side's
//! instructions (BENCHMARKS.md).

use super::{check_flight, lift_from_direction_of, Flight, HeldLift, Kinematics, Lift, Model};
use crate::ad::Real;
use crate::geom::velocity;
use crate::params::{Aircraft, GameParams};
use crate::player::Player;

/// The standard model with both aircraft's constants and g.
#[derive(Debug, Clone, PartialEq)]
pub struct Standard {
    /// Acceleration of gravity, ft/s^2.
    pub g: f64,
    /// Constants of the pursuer and the evader.
    pub aircraft: [Aircraft; 2],
}

impl Standard {
    /// The model for the given game parameters.
    pub fn new(params: &GameParams) -> Self {
        Standard {
            g: params.g,
            aircraft: [params.pursuer, params.evader],
        }
    }

    #[inline]
    fn ac(&self, who: Player) -> &Aircraft {
        &self.aircraft[who.index()]
    }

    /// The optimal lift as magnitude |C_L| and unit direction of w = C_L (cos mu, sin mu)
    /// (see [`Model::optimal_control`]), or `None` for 0/0. `branch` Some(saturated) fixes
    /// the branch (interior: the stationary |C_L| unclipped; saturated: C_Lmax).
    // Always inlined: over duals, a call would pass the arrays through memory (measured
    // with callgrind: +3 % instructions of a shooting solve).
    #[inline(always)]
    fn lift_vector<R: Real>(
        &self,
        who: Player,
        v: R,
        cos_gamma: R,
        l: &[R; 6],
        branch: Option<bool>,
    ) -> Option<(R, [R; 2])> {
        let ac = self.ac(who);
        let (lv, a, b) = (l[3], l[4], l[5] / cos_gamma);
        let rho = (a * a + b * b).sqrt();
        if rho.re() == 0.0 && lv.re() == 0.0 {
            return None;
        }
        let sign = who.sign();
        let interior = || rho / (lv.abs() * 2.0 * ac.k_i * v);
        // H is convex (pursuer) / concave (evader) in |w| when sign * lambda_V < 0.
        let c = match branch {
            None if sign * lv.re() < 0.0 => interior().min(R::cst(ac.cl_max)),
            None | Some(true) => R::cst(ac.cl_max),
            Some(false) => interior(),
        };
        if rho.re() == 0.0 {
            // Direction immaterial: H does not depend on it.
            return Some((c, [R::cst(1.0), R::cst(0.0)]));
        }
        Some((c, [a * -sign / rho, b * -sign / rho]))
    }

    /// The optimal (C_L, mu) at (x, lambda) with `branch` (see [`Standard::lift_vector`]).
    #[inline]
    fn lift_of<R: Real>(
        &self,
        who: Player,
        x: &[R; 6],
        l: &[R; 6],
        branch: Option<bool>,
    ) -> Option<(R, R)> {
        self.lift_vector(who, x[3], x[4].cos(), l, branch)
            .map(|(c, d)| lift_from_direction_of(c, d))
    }

    /// Eqs (3-14)..(3-19) at the lift (C_L, mu).
    #[inline]
    fn dynamics_of<R: Real>(&self, who: Player, x: &[R; 6], (cl, mu): (R, R)) -> [R; 6] {
        self.dynamics_trig(who, x, cl, mu.sin_cos())
    }

    /// [`Standard::dynamics_of`] with the bank angle's (sine, cosine) given.
    #[inline]
    fn dynamics_trig<R: Real>(&self, who: Player, x: &[R; 6], cl: R, (sm, cm): (R, R)) -> [R; 6] {
        let a = self.ac(who);
        let (v, gamma, chi) = (x[3], x[4], x[5]);
        let (sg, cg) = gamma.sin_cos();
        let (sc, cc) = chi.sin_cos();
        let lift = v * a.k_d * cl;
        [
            v * cg * cc,
            v * cg * sc,
            v * sg,
            R::cst(a.k_t) - (cl * a.k_i * cl + a.k_0) * a.k_d * v * v - sg * self.g,
            lift * cm - cg * self.g / v,
            lift * sm / cg,
        ]
    }

    /// Eqs (4-45)..(4-50) at the lift (C_L, mu) (with the misprints of (4-48) corrected:
    /// the g cos gamma / V^2 and C_L cos mu terms carry lambda_gamma). Derived afresh from
    /// H_P = lambda . f.
    #[inline]
    fn costate_rate_of<R: Real>(
        &self,
        who: Player,
        x: &[R; 6],
        l: &[R; 6],
        (cl, mu): (R, R),
    ) -> [R; 6] {
        let a = self.ac(who);
        let g = self.g;
        let (v, gamma, chi) = (x[3], x[4], x[5]);
        let (sg, cg) = gamma.sin_cos();
        let (sc, cc) = chi.sin_cos();
        let (sm, cm) = mu.sin_cos();
        let (lx, ly, lz, lv, lg, lc) = (l[0], l[1], l[2], l[3], l[4], l[5]);
        let cd = cl * a.k_i * cl + a.k_0;
        let lam_v = -(lx * cg * cc + ly * cg * sc + lz * sg - lv * 2.0 * a.k_d * cd * v
            + lg * (cl * a.k_d * cm + cg * g / (v * v))
            + lc * a.k_d * cl * sm / cg);
        let lam_gamma = lx * v * sg * cc + ly * v * sg * sc - lz * v * cg + lv * g * cg
            - lg * g * sg / v
            - lc * a.k_d * v * cl * sm * sg / (cg * cg);
        let lam_chi = lx * v * cg * sc - ly * v * cg * cc;
        let z = R::cst(0.0);
        [z, z, z, lam_v, lam_gamma, lam_chi]
    }

    /// The optimal lift with the 0/0 at t_f resolved by its limit (as
    /// [`Model::optimal_control_limit`], Eqs 4-98..4-101).
    #[inline]
    fn control_limit_of<R: Real>(&self, who: Player, x: &[R; 6], l: &[R; 6]) -> Option<(R, R)> {
        if l[3..].iter().any(|v| v.re() != 0.0) {
            return self.lift_of(who, x, l, None);
        }
        let z = R::cst(0.0);
        let rate = self.costate_rate_of(who, x, l, (z, z));
        let mut eff = *l;
        for i in 3..6 {
            eff[i] = -rate[i];
        }
        self.lift_of(who, x, &eff, None)
    }

    /// One player's `(dx/dt, dlambda/dt)` under the optimal lift (see
    /// [`Model::minimax_rates`]), over any [`Real`]: f64 values, or dual numbers whose
    /// derivative parts are the exact Jacobian of the right-hand side applied to their seeds
    /// (the variational equations of [`crate::solve::shoot`]).
    ///
    /// Fused Eqs (3-14)..(3-19), (4-45)..(4-50) and the optimal lift: the trigonometric
    /// functions of gamma and chi are taken once and the lift enters through
    /// w = C_L (cos mu, sin mu) (Eqs 4-24..4-41), without forming mu; at t_f (the control
    /// costates zero) the controls are their limit, Eqs 4-98..4-101.
    #[inline(always)]
    pub fn minimax_rates_of<R: Real>(
        &self,
        who: Player,
        x: &[R; 6],
        l: &[R; 6],
        branch: Option<bool>,
    ) -> ([R; 6], [R; 6]) {
        let (lx, ly, lz, lv, lg, lc) = (l[0], l[1], l[2], l[3], l[4], l[5]);
        let z = R::cst(0.0);
        if lv.re() == 0.0 && lg.re() == 0.0 && lc.re() == 0.0 {
            // t_f: the limit of the controls (rare; the general path).
            let u = self.control_limit_of(who, x, l).unwrap_or((z, z));
            return (
                self.dynamics_of(who, x, u),
                self.costate_rate_of(who, x, l, u),
            );
        }
        let ac = self.ac(who);
        let g = self.g;
        let (v, gamma, chi) = (x[3], x[4], x[5]);
        let (sg, cg) = gamma.sin_cos();
        let (sc, cc) = chi.sin_cos();
        let (c, d) = self
            .lift_vector(who, v, cg, l, branch)
            .unwrap_or((z, [R::cst(1.0), z]));
        // w = C_L (cos mu, sin mu).
        let (wc, ws) = (c * d[0], c * d[1]);
        let cl2 = c * c;
        let cd = cl2 * ac.k_i + ac.k_0;
        let (vcg, vsg) = (v * cg, v * sg);
        let f = [
            vcg * cc,
            vcg * sc,
            vsg,
            R::cst(ac.k_t) - cd * ac.k_d * v * v - sg * g,
            v * ac.k_d * wc - cg * g / v,
            v * ac.k_d * ws / cg,
        ];
        let lam_v = -(lx * cg * cc + ly * cg * sc + lz * sg - lv * 2.0 * ac.k_d * cd * v
            + lg * (wc * ac.k_d + cg * g / (v * v))
            + lc * ac.k_d * ws / cg);
        let lam_gamma = lx * vsg * cc + ly * vsg * sc - lz * vcg + lv * g * cg
            - lg * g * sg / v
            - lc * ac.k_d * v * ws * sg / (cg * cg);
        let lam_chi = lx * vcg * sc - ly * vcg * cc;
        (f, [z, z, z, lam_v, lam_gamma, lam_chi])
    }
}

impl Model<6> for Standard {
    type Control = Lift;
    const NAME: &'static str = "standard";
    const STATE_NAMES: [&'static str; 6] = ["x", "y", "z", "v", "gamma", "chi"];

    /// Eqs (3-14)..(3-19).
    #[inline]
    fn dynamics(&self, who: Player, x: &[f64; 6], u: &Lift) -> [f64; 6] {
        self.dynamics_of(who, x, (u.cl, u.mu))
    }

    type Held = HeldLift;

    #[inline]
    fn hold(&self, u: &Lift) -> HeldLift {
        // The sine and cosine of the dynamics (the `Real` of f64: libm's).
        let (sin_mu, cos_mu) = Real::sin_cos(u.mu);
        HeldLift {
            cl: u.cl,
            sin_mu,
            cos_mu,
        }
    }

    #[inline]
    fn dynamics_held(&self, who: Player, x: &[f64; 6], u: &HeldLift) -> [f64; 6] {
        self.dynamics_trig(who, x, u.cl, (u.sin_mu, u.cos_mu))
    }

    /// Eqs (4-45)..(4-50) (with the misprints of (4-48) corrected: the g cos gamma / V^2 and
    /// C_L cos mu terms carry lambda_gamma). Derived afresh from H_P = lambda . f.
    #[inline]
    fn costate_rate(&self, who: Player, x: &[f64; 6], l: &[f64; 6], u: &Lift) -> [f64; 6] {
        self.costate_rate_of(who, x, l, (u.cl, u.mu))
    }

    /// Eqs (4-24)..(4-31) and (4-36)..(4-41), in the equivalent form: the lift vector
    /// w = C_L (cos mu, sin mu) ranges over the disk |w| <= C_Lmax, and the control part of
    /// H_P is -lambda_V k_D k_I V^2 |w|^2 + k_D V (lambda_gamma, lambda_chi / cos gamma) . w.
    /// Its direction is -(a, b)/|(a, b)| for the pursuer and +(a, b)/|(a, b)| for the evader;
    /// its magnitude is the interior stationary point |(a, b)| / (2 |lambda_V| k_I V) when H
    /// is convex (pursuer, lambda_V < 0) or concave (evader, lambda_V > 0) in |w|, clipped to
    /// C_Lmax, and C_Lmax otherwise.
    #[inline]
    fn optimal_control(&self, who: Player, x: &[f64; 6], l: &[f64; 6]) -> Option<Lift> {
        self.lift_of(who, x, l, None)
            .map(|(cl, mu)| Lift { cl, mu })
    }

    #[inline]
    fn optimal_control_on_branch(
        &self,
        who: Player,
        x: &[f64; 6],
        l: &[f64; 6],
        saturated: bool,
    ) -> Option<Lift> {
        self.lift_of(who, x, l, Some(saturated))
            .map(|(cl, mu)| Lift { cl, mu })
    }

    /// [`Standard::minimax_rates_of`] over f64.
    #[inline]
    fn minimax_rates(
        &self,
        who: Player,
        x: &[f64; 6],
        l: &[f64; 6],
        branch: Option<bool>,
    ) -> ([f64; 6], [f64; 6]) {
        self.minimax_rates_of(who, x, l, branch)
    }

    /// [`Aircraft::max_lift_force`] at the aircraft's speed.
    fn max_force(&self, who: Player, x: &[f64; 6]) -> f64 {
        self.ac(who).max_lift_force(x[3])
    }

    /// rho - 2 max(-s lambda_V, 0) k_I V C_Lmax, with rho = |(lambda_gamma, lambda_chi /
    /// cos gamma)| and s the player's sign: negative where the interior C_L of Eq. (4-24) is
    /// below C_Lmax, positive where the lift is saturated. Continuous (no division), zero at
    /// t_f.
    #[inline]
    fn control_switch(&self, who: Player, x: &[f64; 6], l: &[f64; 6]) -> Option<f64> {
        let ac = self.ac(who);
        let rho = l[4].hypot(l[5] / libm::cos(x[4]));
        let convex = (-who.sign() * l[3]).max(0.0);
        Some(rho - 2.0 * convex * ac.k_i * x[3] * ac.cl_max)
    }

    fn kinematics(&self, _who: Player, x: &[f64; 6]) -> Kinematics {
        Kinematics {
            pos: [x[0], x[1], x[2]],
            vel: velocity(x[3], x[4], x[5]),
        }
    }

    fn flight(&self, _who: Player, x: &[f64; 6]) -> Flight {
        Flight {
            pos: [x[0], x[1], x[2]],
            speed: x[3],
            gamma: x[4],
            chi: x[5],
        }
    }

    fn state(&self, _who: Player, f: &Flight, prefix: &str) -> Result<[f64; 6], crate::Error> {
        check_flight(f, prefix, true)?;
        Ok([f.pos[0], f.pos[1], f.pos[2], f.speed, f.gamma, f.chi])
    }
}
