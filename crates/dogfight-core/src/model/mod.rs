//! The three point-mass models of the thesis (Ch. III), behind one trait.
//!
//! The players' dynamics are uncoupled, so a model describes ONE aircraft: its state
//! `[f64; N]`, its dynamics, its part H_P or H_E of the Hamiltonian (Appendix A), the costate
//! equations of that part, and the player's optimal control (the pursuer minimises H, the
//! evader maximises it). The full Hamiltonian is H = 1 + H_P + H_E (Eqs 4-19, 5-17, 6-19).
//!
//! Every model's state starts with the position x, y, z (ft), so the position costates, which
//! are constant in all three models, sit in components 0..3.

pub mod kind;
pub mod standard;
pub mod vectogram;
pub mod zero_g;

pub use kind::{AnyModel, ModelKind, SpeedsFrom};
pub use standard::Standard;
pub use vectogram::Vectogram;
pub use zero_g::ZeroG;

use crate::ad::Real;
// Flight conditions live in crate::flight (below the game and the models), re-exported
// here.
pub use crate::flight::{Flight, Kinematics};
use crate::geom::{dot, flight_frame, sub};
use crate::player::Player;

/// A player's control, in a form common to all models (for output and strategies).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Lift coefficient C_L (signed, |C_L| <= C_Lmax) and bank angle mu in [-pi/2, pi/2].
    Lift {
        /// Lift coefficient.
        cl: f64,
        /// Bank angle in rad.
        mu: f64,
    },
    /// Direction cosines (l1, l2, l3) of the vectogram force (Eqs 6-14, 6-15).
    Direction([f64; 3]),
}

/// Lift coefficient and bank angle (standard and zero-g models).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lift {
    /// C_L, signed.
    pub cl: f64,
    /// mu in [-pi/2, pi/2].
    pub mu: f64,
}

/// A lift held over an interval, as the dynamics use it: C_L and the bank angle's sine and
/// cosine, computed once ([`Model::hold`]) instead of at every evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeldLift {
    /// C_L, signed.
    pub cl: f64,
    /// sin mu.
    pub sin_mu: f64,
    /// cos mu.
    pub cos_mu: f64,
}

impl From<Lift> for Control {
    fn from(u: Lift) -> Control {
        Control::Lift { cl: u.cl, mu: u.mu }
    }
}

/// Unit force direction (vectogram model).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Direction(pub [f64; 3]);

impl From<Direction> for Control {
    fn from(u: Direction) -> Control {
        Control::Direction(u.0)
    }
}

/// One aircraft model of the thesis. `N` is the dimension of one player's state.
pub trait Model<const N: usize>: Clone + Send + Sync {
    /// The control of one player.
    type Control: Copy + core::fmt::Debug + Default + Into<Control> + Send + Sync;

    /// Short name as used on the command line.
    const NAME: &'static str;
    /// Names of the state components, in order.
    const STATE_NAMES: [&'static str; N];

    /// State rate f(x, u) of `who` (the state equations of the model).
    fn dynamics(&self, who: Player, x: &[f64; N], u: &Self::Control) -> [f64; N];

    /// A control in the form the dynamics use while it is held over an interval (what does
    /// not depend on the state, computed once: the bank angle's sine and cosine).
    type Held: Copy + Send + Sync;

    /// `u` prepared for [`Model::dynamics_held`].
    fn hold(&self, u: &Self::Control) -> Self::Held;

    /// [`Model::dynamics`] under a held control: the same values, bit for bit.
    fn dynamics_held(&self, who: Player, x: &[f64; N], u: &Self::Held) -> [f64; N];

    /// The player's part of the Hamiltonian, H_P = lambda_P . f_P or H_E = lambda_E . f_E
    /// (Appendix A, Eq. A-5). H = 1 + H_P + H_E.
    fn hamiltonian(&self, who: Player, x: &[f64; N], lam: &[f64; N], u: &Self::Control) -> f64 {
        let f = self.dynamics(who, x, u);
        f.iter().zip(lam).map(|(a, b)| a * b).sum()
    }

    /// Costate rate d(lambda)/dt = -dH/dx at fixed control (Eq. 2-8).
    fn costate_rate(
        &self,
        who: Player,
        x: &[f64; N],
        lam: &[f64; N],
        u: &Self::Control,
    ) -> [f64; N];

    /// The control that minimises (pursuer) or maximises (evader) H given the costates, or
    /// `None` where the costates that multiply the controls give no information (0/0).
    fn optimal_control(&self, who: Player, x: &[f64; N], lam: &[f64; N]) -> Option<Self::Control>;

    /// Position and velocity of the aircraft.
    fn kinematics(&self, who: Player, x: &[f64; N]) -> Kinematics;

    /// The flight condition (position, V, gamma, chi) of the aircraft.
    fn flight(&self, who: Player, x: &[f64; N]) -> Flight {
        Flight::from_kinematics(&self.kinematics(who, x))
    }

    /// The magnitude F of the specific maneuvering force the vectogram-based laws attribute to
    /// the aircraft in state `x`: its maximum specific lift k_D V^2 C_Lmax
    /// ([`crate::Aircraft::max_lift_force`], Eqs 6-99, 7-6), or the vectogram model's own F.
    fn max_force(&self, who: Player, x: &[f64; N]) -> f64;

    /// Whether the model is singular in vertical flight (|gamma| = 90 deg: Eqs 3-19, 3-24
    /// divide by cos gamma) and at zero speed (Eq. 3-18 divides by V).
    const SINGULAR_AT_VERTICAL_AND_REST: bool = true;

    /// The state of a flight condition. Errors name the field (`{prefix}.speed`, ...) when
    /// the condition is outside the model's domain (non-finite, V <= 0, |gamma| >= 90 deg, or
    /// a speed that differs from a fixed-speed model's).
    fn state(&self, who: Player, flight: &Flight, prefix: &str) -> Result<[f64; N], crate::Error>;

    /// A function of the player's state and costates that changes sign where the optimal
    /// control law switches branch with a kink (the standard model's C_L reaching C_Lmax), or
    /// `None` for models without such a switch. Solvers stop and restart the integrator there
    /// so that no step straddles the kink.
    fn control_switch(&self, _who: Player, _x: &[f64; N], _lam: &[f64; N]) -> Option<f64> {
        None
    }

    /// The optimal control with the branch of the law fixed: `saturated` true takes the
    /// saturated branch, false the interior one, each continued analytically past the switch
    /// (so that an integrator step sees a smooth right-hand side); the solver detects the
    /// switch with [`Model::control_switch`] and changes branch there. Models without a
    /// switch ignore `saturated`.
    fn optimal_control_on_branch(
        &self,
        who: Player,
        x: &[f64; N],
        lam: &[f64; N],
        _saturated: bool,
    ) -> Option<Self::Control> {
        self.optimal_control(who, x, lam)
    }

    /// The right-hand side of one player's part of the minimax system: the state rate and
    /// the costate rate under the optimal control, with the branch fixed where `branch` is
    /// `Some` (see [`Model::optimal_control_on_branch`]) and the 0/0 at t_f resolved by the
    /// limit. The default composes the methods above; models may fuse them for speed (tested
    /// to agree).
    #[inline]
    fn minimax_rates(
        &self,
        who: Player,
        x: &[f64; N],
        lam: &[f64; N],
        branch: Option<bool>,
    ) -> ([f64; N], [f64; N]) {
        let at_tf = lam[self.control_costates()].iter().all(|&l| l == 0.0);
        let u = match branch {
            Some(sat) if !at_tf => self.optimal_control_on_branch(who, x, lam, sat),
            _ => self.optimal_control_limit(who, x, lam),
        }
        .unwrap_or_default();
        (
            self.dynamics(who, x, &u),
            self.costate_rate(who, x, lam, &u),
        )
    }

    /// Indices of the costates that multiply the controls (V, gamma, chi or the velocity
    /// costates). They vanish at t_f (Eqs 4-61..4-63, 5-40..5-41, 6-50..6-52).
    fn control_costates(&self) -> core::ops::Range<usize> {
        3..N
    }

    /// The optimal control, with the 0/0 at t_f resolved by its limit: where the control
    /// costates all vanish, they are replaced by their first-order behaviour in backward time,
    /// lambda(t_f - s) ~ -s dlambda/dt(t_f) (L'Hospital, Eqs 4-98..4-101, 5-76..5-79).
    /// The control is homogeneous of degree zero in those costates, so the factor s drops.
    /// Returns `None` when even the limit is 0/0 (a singular terminal state).
    fn optimal_control_limit(
        &self,
        who: Player,
        x: &[f64; N],
        lam: &[f64; N],
    ) -> Option<Self::Control> {
        let range = self.control_costates();
        if lam[range.clone()].iter().any(|&l| l != 0.0) {
            return self.optimal_control(who, x, lam);
        }
        // With the control costates zero, their rates do not depend on the control.
        let rate = self.costate_rate(who, x, lam, &Self::Control::default());
        let mut eff = *lam;
        for i in range {
            eff[i] = -rate[i];
        }
        self.optimal_control(who, x, &eff)
    }
}

/// Turns a unit lift direction `d` = (component in the vertical plane, component to the
/// side) and a magnitude `c >= 0` into a signed C_L and a bank angle mu in [-pi/2, pi/2]
/// (the thesis's convention, Eqs 4-17, 4-18: inverted lift is negative C_L).
#[inline]
pub(crate) fn lift_from_direction(c: f64, d: [f64; 2]) -> Lift {
    let (cl, mu) = lift_from_direction_of(c, d);
    Lift { cl, mu }
}

/// [`lift_from_direction`] over any [`Real`] scalar, as (C_L, mu).
#[inline]
pub(crate) fn lift_from_direction_of<R: Real>(c: R, d: [R; 2]) -> (R, R) {
    if d[0].re() >= 0.0 {
        (c, d[1].atan2(d[0]))
    } else {
        (-c, (-d[1]).atan2(-d[0]))
    }
}

/// Checks a flight condition for the models that use V, gamma and chi.
pub(crate) fn check_flight(
    flight: &Flight,
    prefix: &str,
    need_speed: bool,
) -> Result<(), crate::Error> {
    use crate::error::{finite, positive};
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        let field = format!("{prefix}.{axis}");
        finite(&field, flight.pos[i])?;
        if flight.pos[i].abs() > crate::geom::MAX_POSITION {
            return Err(crate::Error::field(
                field,
                format!(
                    "|{axis}| must be at most {} ft (ranges and their squares must stay finite), \
                     got {} ft",
                    crate::error::num(crate::geom::MAX_POSITION),
                    crate::error::num(flight.pos[i])
                ),
            ));
        }
    }
    if need_speed {
        positive(&format!("{prefix}.speed"), flight.speed)?;
    } else {
        finite(&format!("{prefix}.speed"), flight.speed)?;
    }
    finite(&format!("{prefix}.gamma"), flight.gamma)?;
    finite(&format!("{prefix}.chi"), flight.chi)?;
    if flight.gamma.abs() >= core::f64::consts::FRAC_PI_2 {
        return Err(crate::Error::field(
            format!("{prefix}.gamma"),
            format!(
                "|gamma| must be below 90 degrees (vertical flight is singular: chi is undefined \
                 and Eq. 3-19 divides by cos gamma), got {} deg",
                flight.gamma.to_degrees()
            ),
        ));
    }
    Ok(())
}

/// The lift that points along the part of `dir` normal to the velocity, with |C_L| = `c`
/// (C_L signed and mu in [-pi/2, pi/2] by the thesis's convention). Also returns the
/// length of that normal part (|dir x V^| for a unit `dir`). Where it vanishes the bank is
/// immaterial and mu = 0 is returned.
#[inline]
pub fn lift_along(gamma: f64, chi: f64, dir: &[f64; 3], c: f64) -> (Lift, f64) {
    let [_, up, side] = flight_frame(gamma, chi);
    let a = dot(dir, &up);
    let b = dot(dir, &side);
    let n = a.hypot(b);
    if n == 0.0 {
        return (Lift { cl: c, mu: 0.0 }, 0.0);
    }
    (lift_from_direction(c, [a / n, b / n]), n)
}

/// Models whose controls are a lift coefficient and a bank angle (standard, zero-g).
pub trait LiftModel<const N: usize>: Model<N, Control = Lift> {
    /// The constants of `who`'s aircraft.
    fn aircraft(&self, who: Player) -> &crate::Aircraft;

    /// C_Lmax of `who`.
    fn cl_max(&self, who: Player) -> f64 {
        self.aircraft(who).cl_max
    }
}

impl LiftModel<6> for Standard {
    fn aircraft(&self, who: Player) -> &crate::Aircraft {
        &self.aircraft[who.index()]
    }
}

impl LiftModel<5> for ZeroG {
    fn aircraft(&self, who: Player) -> &crate::Aircraft {
        &self.aircraft[who.index()]
    }
}

/// The evader's position relative to the pursuer's, r_E - r_P: every model's state starts
/// with the position (x, y, z), so no kinematics (and no trigonometry) is needed. The same
/// values as the first part of [`relative`].
#[inline]
pub fn relative_position<const N: usize>(xp: &[f64; N], xe: &[f64; N]) -> [f64; 3] {
    sub(&[xe[0], xe[1], xe[2]], &[xp[0], xp[1], xp[2]])
}

/// Relative position r = r_E - r_P and velocity v = v_E - v_P (Eqs 6-73, 6-74) of the
/// pursuer's state `xp` and the evader's `xe`.
#[inline]
pub fn relative<M: Model<N>, const N: usize>(
    model: &M,
    xp: &[f64; N],
    xe: &[f64; N],
) -> ([f64; 3], [f64; 3]) {
    let p = model.kinematics(Player::Pursuer, xp);
    let e = model.kinematics(Player::Evader, xe);
    (sub(&e.pos, &p.pos), sub(&e.vel, &p.vel))
}
