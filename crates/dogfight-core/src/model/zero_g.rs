//! The zero-gravity fixed-velocity model (Ch. III, Eqs 3-20..3-24; Ch. V). State per aircraft
//! `[x, y, z, gamma, chi]`, the speed V of each aircraft fixed; controls C_L and mu. H is
//! linear in C_L, so the lift is bang-bang on its switching function (Eqs 5-22..5-25) with a
//! possible singular arc C_L = 0 (Eq. 5-50).

use super::{check_flight, lift_from_direction, Flight, HeldLift, Kinematics, Lift, Model};
use crate::geom::velocity;
use crate::params::Aircraft;
use crate::player::Player;

/// The zero-g fixed-velocity model: both aircraft's constants and their fixed speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroG {
    /// Constants of the pursuer and the evader (k_D and C_Lmax are used).
    pub aircraft: [Aircraft; 2],
    /// The fixed speeds V_P and V_E in ft/s (S1 and S5 in the thesis's runs).
    pub speed: [f64; 2],
}

impl ZeroG {
    /// The model with fixed speeds `[V_P, V_E]`.
    pub fn new(aircraft: [Aircraft; 2], speed: [f64; 2]) -> Self {
        ZeroG { aircraft, speed }
    }

    /// The switching function S_P or S_E of Eqs (5-22), (5-23) for the given bank angle.
    pub fn switching_function(&self, x: &[f64; 5], lam: &[f64; 5], mu: f64) -> f64 {
        lam[3] * mu.cos() + lam[4] * mu.sin() / x[3].cos()
    }
}

impl Model<5> for ZeroG {
    type Control = Lift;
    const NAME: &'static str = "zero-g";
    const STATE_NAMES: [&'static str; 5] = ["x", "y", "z", "gamma", "chi"];

    /// Eqs (3-20)..(3-24) (Eq. 5-6 without the stray "L_p").
    #[inline]
    fn dynamics(&self, who: Player, x: &[f64; 5], u: &Lift) -> [f64; 5] {
        self.dynamics_held(who, x, &self.hold(u))
    }

    type Held = HeldLift;

    #[inline]
    fn hold(&self, u: &Lift) -> HeldLift {
        let (sin_mu, cos_mu) = u.mu.sin_cos();
        HeldLift {
            cl: u.cl,
            sin_mu,
            cos_mu,
        }
    }

    #[inline]
    fn dynamics_held(&self, who: Player, x: &[f64; 5], u: &HeldLift) -> [f64; 5] {
        let a = &self.aircraft[who.index()];
        let v = self.speed[who.index()];
        let (sg, cg) = x[3].sin_cos();
        let (sc, cc) = x[4].sin_cos();
        let (sm, cm) = (u.sin_mu, u.cos_mu);
        let lift = a.k_d * v * u.cl;
        [v * cg * cc, v * cg * sc, v * sg, lift * cm, lift * sm / cg]
    }

    /// Eqs (5-26)..(5-35), corrected: the position costates are constant.
    #[inline]
    fn costate_rate(&self, who: Player, x: &[f64; 5], l: &[f64; 5], u: &Lift) -> [f64; 5] {
        let a = &self.aircraft[who.index()];
        let v = self.speed[who.index()];
        let (sg, cg) = x[3].sin_cos();
        let (sc, cc) = x[4].sin_cos();
        let sm = u.mu.sin();
        let lam_gamma = l[0] * v * sg * cc + l[1] * v * sg * sc
            - l[2] * v * cg
            - l[4] * a.k_d * v * u.cl * sm * sg / (cg * cg);
        let lam_chi = l[0] * v * cg * sc - l[1] * v * cg * cc;
        [0.0, 0.0, 0.0, lam_gamma, lam_chi]
    }

    /// Eqs (5-18)..(5-25): the lift vector w = C_L (cos mu, sin mu) enters H linearly as
    /// k_D V (lambda_gamma, lambda_chi / cos gamma) . w, so |w| = C_Lmax pointing along
    /// -(a, b) (pursuer) or +(a, b) (evader). Where (a, b) = 0 the control is on the singular
    /// arc C_L = 0 (Eq. 5-50), mu immaterial. At t_f the switching function vanishes and the
    /// trait's [`Model::optimal_control_limit`] takes the sign from its rate (Eqs 5-76..5-79);
    /// where that rate vanishes too (an exact tail chase) the path is a singular arc.
    #[inline]
    fn optimal_control(&self, who: Player, x: &[f64; 5], l: &[f64; 5]) -> Option<Lift> {
        let cl_max = self.aircraft[who.index()].cl_max;
        let (a, b) = (l[3], l[4] / x[3].cos());
        let rho = a.hypot(b);
        if rho == 0.0 {
            return Some(Lift { cl: 0.0, mu: 0.0 });
        }
        let sign = who.sign();
        Some(lift_from_direction(
            cl_max,
            [-sign * a / rho, -sign * b / rho],
        ))
    }

    /// [`crate::Aircraft::max_lift_force`] at the model's fixed speed.
    fn max_force(&self, who: Player, _x: &[f64; 5]) -> f64 {
        self.aircraft[who.index()].max_lift_force(self.speed[who.index()])
    }

    fn kinematics(&self, who: Player, x: &[f64; 5]) -> Kinematics {
        Kinematics {
            pos: [x[0], x[1], x[2]],
            vel: velocity(self.speed[who.index()], x[3], x[4]),
        }
    }

    fn flight(&self, who: Player, x: &[f64; 5]) -> Flight {
        Flight {
            pos: [x[0], x[1], x[2]],
            speed: self.speed[who.index()],
            gamma: x[3],
            chi: x[4],
        }
    }

    fn state(&self, who: Player, f: &Flight, prefix: &str) -> Result<[f64; 5], crate::Error> {
        check_flight(f, prefix, true)?;
        let v = self.speed[who.index()];
        if (f.speed - v).abs() > 1e-9 * v {
            return Err(crate::Error::field(
                format!("{prefix}.speed"),
                format!(
                    "the zero-g model flies at the fixed speed {v} ft/s, got {}",
                    f.speed
                ),
            ));
        }
        Ok([f.pos[0], f.pos[1], f.pos[2], f.gamma, f.chi])
    }
}

impl ZeroG {
    /// The model for a terminal state: the fixed speeds are the terminal speeds (S1, S5 in
    /// the thesis's runs, which are then problem parameters, Ch. V).
    pub fn from_terminal(params: &crate::GameParams, terminal: &crate::TerminalState) -> Self {
        ZeroG::new(
            [params.pursuer, params.evader],
            [terminal.pursuer.speed, terminal.evader.speed],
        )
    }
}
