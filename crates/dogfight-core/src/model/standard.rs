//! The standard model (Ch. III, Eqs 3-14..3-19; Ch. IV): point mass with constant thrust,
//! parabolic drag polar and flat-earth gravity. State per aircraft
//! `[x, y, z, V, gamma, chi]`; controls C_L (signed, |C_L| <= C_Lmax) and bank mu in
//! [-pi/2, pi/2].

use super::{check_flight, lift_from_direction, Flight, Kinematics, Lift, Model};
use crate::geom::velocity;
use crate::params::{Aircraft, GameParams};
use crate::Player;

/// sin and cos of the model's angles by the `libm` crate (FreeBSD msun in pure Rust): the
/// same bits on every platform (the system libm's can differ between C libraries) and, in
/// the backward sweep benchmark, ~10% faster per trajectory than glibc's `sincos`, which is
/// a third of the right-hand side's instructions (BENCHMARKS.md).
#[inline]
fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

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
    #[inline]
    fn lift_vector(
        &self,
        who: Player,
        v: f64,
        cos_gamma: f64,
        l: &[f64; 6],
        branch: Option<bool>,
    ) -> Option<(f64, [f64; 2])> {
        let ac = self.ac(who);
        let (lv, a, b) = (l[3], l[4], l[5] / cos_gamma);
        let rho = (a * a + b * b).sqrt();
        if rho == 0.0 && lv == 0.0 {
            return None;
        }
        let sign = who.sign();
        let interior = || rho / (2.0 * lv.abs() * ac.k_i * v);
        // H is convex (pursuer) / concave (evader) in |w| when sign * lambda_V < 0.
        let c = match branch {
            None if sign * lv < 0.0 => interior().min(ac.cl_max),
            None | Some(true) => ac.cl_max,
            Some(false) => interior(),
        };
        if rho == 0.0 {
            // Direction immaterial: H does not depend on it.
            return Some((c, [1.0, 0.0]));
        }
        Some((c, [-sign * a / rho, -sign * b / rho]))
    }

    #[inline]
    fn lift(&self, who: Player, x: &[f64; 6], l: &[f64; 6], branch: Option<bool>) -> Option<Lift> {
        self.lift_vector(who, x[3], libm::cos(x[4]), l, branch)
            .map(|(c, d)| lift_from_direction(c, d))
    }
}

impl Model<6> for Standard {
    type Control = Lift;
    const NAME: &'static str = "standard";
    const STATE_NAMES: [&'static str; 6] = ["x", "y", "z", "v", "gamma", "chi"];

    /// Eqs (3-14)..(3-19).
    #[inline]
    fn dynamics(&self, who: Player, x: &[f64; 6], u: &Lift) -> [f64; 6] {
        let a = self.ac(who);
        let (v, gamma, chi) = (x[3], x[4], x[5]);
        let (sg, cg) = sin_cos(gamma);
        let (sc, cc) = sin_cos(chi);
        let (sm, cm) = sin_cos(u.mu);
        let lift = a.k_d * v * u.cl;
        [
            v * cg * cc,
            v * cg * sc,
            v * sg,
            a.k_t - a.k_d * (a.k_0 + a.k_i * u.cl * u.cl) * v * v - self.g * sg,
            lift * cm - self.g * cg / v,
            lift * sm / cg,
        ]
    }

    /// Eqs (4-45)..(4-50) (with the misprints of (4-48) corrected: the g cos gamma / V^2 and
    /// C_L cos mu terms carry lambda_gamma). Derived afresh from H_P = lambda . f.
    #[inline]
    fn costate_rate(&self, who: Player, x: &[f64; 6], l: &[f64; 6], u: &Lift) -> [f64; 6] {
        let a = self.ac(who);
        let g = self.g;
        let (v, gamma, chi) = (x[3], x[4], x[5]);
        let (sg, cg) = sin_cos(gamma);
        let (sc, cc) = sin_cos(chi);
        let (sm, cm) = sin_cos(u.mu);
        let (lx, ly, lz, lv, lg, lc) = (l[0], l[1], l[2], l[3], l[4], l[5]);
        let cd = a.k_0 + a.k_i * u.cl * u.cl;
        let lam_v = -(lx * cg * cc + ly * cg * sc + lz * sg - 2.0 * lv * a.k_d * cd * v
            + lg * (a.k_d * u.cl * cm + g * cg / (v * v))
            + lc * a.k_d * u.cl * sm / cg);
        let lam_gamma = lx * v * sg * cc + ly * v * sg * sc - lz * v * cg + lv * g * cg
            - lg * g * sg / v
            - lc * a.k_d * v * u.cl * sm * sg / (cg * cg);
        let lam_chi = lx * v * cg * sc - ly * v * cg * cc;
        [0.0, 0.0, 0.0, lam_v, lam_gamma, lam_chi]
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
        self.lift(who, x, l, None)
    }

    #[inline]
    fn optimal_control_on_branch(
        &self,
        who: Player,
        x: &[f64; 6],
        l: &[f64; 6],
        saturated: bool,
    ) -> Option<Lift> {
        self.lift(who, x, l, Some(saturated))
    }

    /// Fused Eqs (3-14)..(3-19), (4-45)..(4-50) and the optimal lift: the trigonometric
    /// functions of gamma and chi are taken once and the lift enters through
    /// w = C_L (cos mu, sin mu), without forming mu.
    #[inline]
    fn minimax_rates(
        &self,
        who: Player,
        x: &[f64; 6],
        l: &[f64; 6],
        branch: Option<bool>,
    ) -> ([f64; 6], [f64; 6]) {
        let (lx, ly, lz, lv, lg, lc) = (l[0], l[1], l[2], l[3], l[4], l[5]);
        if lv == 0.0 && lg == 0.0 && lc == 0.0 {
            // t_f: the limit of the controls (rare; the general path).
            let u = self.optimal_control_limit(who, x, l).unwrap_or_default();
            return (self.dynamics(who, x, &u), self.costate_rate(who, x, l, &u));
        }
        let ac = self.ac(who);
        let g = self.g;
        let (v, gamma, chi) = (x[3], x[4], x[5]);
        let (sg, cg) = sin_cos(gamma);
        let (sc, cc) = sin_cos(chi);
        let (c, d) = self
            .lift_vector(who, v, cg, l, branch)
            .unwrap_or((0.0, [1.0, 0.0]));
        // w = C_L (cos mu, sin mu).
        let (wc, ws) = (c * d[0], c * d[1]);
        let cl2 = c * c;
        let cd = ac.k_0 + ac.k_i * cl2;
        let (vcg, vsg) = (v * cg, v * sg);
        let f = [
            vcg * cc,
            vcg * sc,
            vsg,
            ac.k_t - ac.k_d * cd * v * v - g * sg,
            ac.k_d * v * wc - g * cg / v,
            ac.k_d * v * ws / cg,
        ];
        let lam_v = -(lx * cg * cc + ly * cg * sc + lz * sg - 2.0 * lv * ac.k_d * cd * v
            + lg * (ac.k_d * wc + g * cg / (v * v))
            + lc * ac.k_d * ws / cg);
        let lam_gamma = lx * vsg * cc + ly * vsg * sc - lz * vcg + lv * g * cg
            - lg * g * sg / v
            - lc * ac.k_d * v * ws * sg / (cg * cg);
        let lam_chi = lx * vcg * sc - ly * vcg * cc;
        (f, [0.0, 0.0, 0.0, lam_v, lam_gamma, lam_chi])
    }

    fn max_force(&self, who: Player, x: &[f64; 6]) -> f64 {
        let a = self.ac(who);
        a.k_d * x[3] * x[3] * a.cl_max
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
