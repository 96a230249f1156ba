//! Feedback laws behind one trait (Ch. VII, Appendix B, and baselines).
//!
//! A strategy sees only what a pilot would see: the time, its own state, the opponent's state,
//! and the parameters of the game (the model, with both aircraft's constants, and the
//! capture radius). It returns a control and, where it has them, diagnostics such as the
//! vectogram time-to-go and every real root of the quartic (6-95).

pub mod app_b;
pub mod open_loop;
pub mod optimal;
pub mod pseudo;
pub mod pure_pursuit;
pub mod vectogram;

use crate::model::{Model, ModelKind};
use crate::quartic::Roots;
use crate::{Error, Player};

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
        let (p, e) = self.states();
        crate::model::relative(self.model, p, e)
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
    /// The name used on the command line.
    fn name(&self) -> &'static str;

    /// The control at an update.
    fn decide(&mut self, obs: &Observation<'_, M, N>) -> Decision<M::Control>;

    /// Whether the law is a function of time only, to be evaluated continuously rather than
    /// held between updates (open-loop replay).
    fn is_open_loop(&self) -> bool {
        false
    }
}

/// The strategies by name, with the models each fits.
pub const STRATEGIES: [(&str, &[ModelKind], &str); 9] = [
    (
        "vectogram",
        &[ModelKind::Vectogram],
        "closed-loop optimal law of the vectogram model (Eqs 6-95..6-98)",
    ),
    (
        "escape",
        &[ModelKind::Vectogram],
        "game-of-kind escape law: push along (r + v tau)^ at the smallest valid root of 6-95, else at the most dangerous time (kind::escape)",
    ),
    (
        "pseudo",
        &[ModelKind::Standard],
        "Ch. VII pseudo-optimal law: F = k_D V^2 C_Lmax, lift in the plane of F and V (Eqs 7-1..7-9)",
    ),
    (
        "pseudo-bang",
        &[ModelKind::Standard],
        "Ch. VII first variation: bank as pseudo, |C_L| = C_Lmax or 0 (zero-g model's bang-bang lift)",
    ),
    (
        "pseudo-energy",
        &[ModelKind::Standard],
        "Ch. VII second variation: F from total energy (Eqs 7-10, 7-11)",
    ),
    (
        "app-b",
        &[ModelKind::Standard],
        "Appendix B: instantaneous range acceleration min/max (Eqs B-13, B-14)",
    ),
    (
        "optimal",
        &[ModelKind::Standard],
        "receding-horizon minimax: the open-loop minimax trajectory re-solved at every update, its initial controls applied (issue 5)",
    ),
    (
        "pure-pursuit",
        &[ModelKind::Standard, ModelKind::ZeroG, ModelKind::Vectogram],
        "full lift (force) toward the line of sight: at the evader (pursuer), directly away (evader)",
    ),
    (
        "open-loop",
        &[ModelKind::Standard, ModelKind::ZeroG, ModelKind::Vectogram],
        "replay of a backward solution's control history",
    ),
];

/// Checks that `name` is a strategy that fits `model`.
pub fn check_fits(name: &str, model: ModelKind, field: &str) -> Result<(), Error> {
    match STRATEGIES.iter().find(|s| s.0 == name) {
        None => Err(Error::field(
            field,
            format!(
                "unknown strategy '{name}' (expected one of: {})",
                STRATEGIES.map(|s| s.0).join(", ")
            ),
        )),
        Some((_, models, _)) if !models.contains(&model) => Err(Error::field(
            field,
            format!(
                "strategy '{name}' does not fit the {model} model (it fits: {})",
                models
                    .iter()
                    .map(|m| m.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
        Some(_) => Ok(()),
    }
}

/// A feedback law of the standard model by name (`open-loop` needs a path: build
/// [`open_loop::OpenLoop`] directly). `field` names the setting in errors.
pub fn standard_law(
    name: &str,
    field: &str,
) -> Result<Box<dyn Strategy<crate::model::Standard, 6>>, Error> {
    use pseudo::{Pseudo, Variant};
    check_fits(name, ModelKind::Standard, field)?;
    Ok(match name {
        "pseudo" => Box::new(Pseudo::new(Variant::Pseudo)),
        "pseudo-bang" => Box::new(Pseudo::new(Variant::Bang)),
        "pseudo-energy" => Box::new(Pseudo::new(Variant::Energy)),
        "app-b" => Box::new(app_b::RangeAcceleration),
        "optimal" => Box::new(optimal::Optimal::new()),
        "pure-pursuit" => Box::new(pure_pursuit::PurePursuit),
        _ => return Err(open_loop_needs_path(field)),
    })
}

/// A feedback law of the zero-g model by name.
pub fn zero_g_law(
    name: &str,
    field: &str,
) -> Result<Box<dyn Strategy<crate::model::ZeroG, 5>>, Error> {
    check_fits(name, ModelKind::ZeroG, field)?;
    match name {
        "pure-pursuit" => Ok(Box::new(pure_pursuit::PurePursuit)),
        _ => Err(open_loop_needs_path(field)),
    }
}

/// A feedback law of the vectogram model by name.
pub fn vectogram_law(
    name: &str,
    field: &str,
) -> Result<Box<dyn Strategy<crate::model::Vectogram, 6>>, Error> {
    check_fits(name, ModelKind::Vectogram, field)?;
    match name {
        "vectogram" => Ok(Box::new(vectogram::VectogramLaw)),
        "escape" => Ok(Box::new(crate::kind::escape::EscapeLaw)),
        "pure-pursuit" => Ok(Box::new(pure_pursuit::PurePursuitForce)),
        _ => Err(open_loop_needs_path(field)),
    }
}

fn open_loop_needs_path(field: &str) -> Error {
    Error::field(
        field,
        "open-loop replays a backward solution: give --initial the JSON of `dogfight backward \
         --json` (its terminal parameters and duration are used)",
    )
}
