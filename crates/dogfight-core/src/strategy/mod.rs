//! Feedback laws behind one trait (Ch. VII, Appendix B, and baselines).
//!
//! A strategy sees only what a pilot would see: the time, its own state, the opponent's state,
//! and the parameters of the game (the model, with both aircraft's constants, and the
//! capture radius). It returns a control and, where it has them, diagnostics such as the
//! vectogram time-to-go and every real root of the quartic (6-95).
//!
//! This module holds the trait and its values, and the closed-form laws as its submodules.
//! The laws built on a solver live above it, beside their solver: the open-loop replay of a
//! backward path ([`crate::solve::open_loop`]), optimal feedback by re-solving
//! ([`crate::solve::optimal`]) and the game of kind's escape law ([`crate::kind::escape`]).
//! [`crate::registry`] builds them all by name.

pub mod app_b;
pub mod pseudo;
pub mod pure_pursuit;
pub mod vectogram;

use crate::geom::sub;
use crate::model::{Kinematics, Model};
use crate::quartic::Roots;
use crate::Player;

/// What a strategy is told at an update.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a, M, const N: usize> {
    /// Time since the start of the engagement, s.
    pub t: f64,
    /// Whose decision this is.
    pub me: Player,
    /// Own state.
    pub own: &'a [f64; N],
    /// The opponent's state.
    pub opponent: &'a [f64; N],
    /// The model, with both aircraft's constants.
    pub model: &'a M,
    /// Capture radius R, ft.
    pub capture_radius: f64,
    /// The pursuer's and the evader's [`Model::kinematics`] at these states, when the caller
    /// has them already (the stepper computes them for its closest-approach test at the end
    /// of every interval), or `None`: [`Observation::relative`] then computes them. Same
    /// values either way.
    pub kinematics: Option<[Kinematics; 2]>,
}

impl<M: Model<N>, const N: usize> Observation<'_, M, N> {
    /// The pursuer's and the evader's states, in that order.
    pub fn states(&self) -> (&[f64; N], &[f64; N]) {
        match self.me {
            Player::Pursuer => (self.own, self.opponent),
            Player::Evader => (self.opponent, self.own),
        }
    }

    /// Relative position r = r_E - r_P and velocity v = v_E - v_P (Eqs 6-73, 6-74).
    pub fn relative(&self) -> ([f64; 3], [f64; 3]) {
        match &self.kinematics {
            Some([p, e]) => (sub(&e.pos, &p.pos), sub(&e.vel, &p.vel)),
            None => {
                let (p, e) = self.states();
                crate::model::relative(self.model, p, e)
            }
        }
    }
}

/// Diagnostics of a decision (for the engagement CSV).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Diagnostics {
    /// The time-to-go the law used, s (vectogram-based laws).
    pub time_to_go: Option<f64>,
    /// Every real root of the quartic (6-95) at this update (vectogram-based laws).
    pub roots: Option<Roots>,
    /// Set when the law had no valid time-to-go and used its documented fallback.
    pub fallback: bool,
}

/// A control and its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision<C> {
    /// The control to hold until the next update.
    pub control: C,
    /// What the law computed on the way.
    pub diagnostics: Diagnostics,
}

impl<C> Decision<C> {
    /// A decision without diagnostics.
    pub fn plain(control: C) -> Self {
        Decision {
            control,
            diagnostics: Diagnostics::default(),
        }
    }
}

/// A feedback law for model `M`.
pub trait Strategy<M: Model<N>, const N: usize>: Send {
    /// The law's name (its key in [`crate::registry::STRATEGIES`]).
    fn name(&self) -> &'static str;

    /// The control at an update.
    fn decide(&mut self, obs: &Observation<'_, M, N>) -> Decision<M::Control>;

    /// Whether the law is a function of time only, to be evaluated continuously rather than
    /// held between updates (open-loop replay).
    fn is_open_loop(&self) -> bool {
        false
    }
}
