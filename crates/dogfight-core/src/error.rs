//! Errors of the numerical core. Every variant names what is wrong and why, so that the
//! command line can print it as one line.

use crate::ode::OdeError;
use crate::player::Player;

/// Why a problem could not be set up or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A number or setting is out of its admissible range.
    #[error("{field}: {reason}")]
    InvalidField {
        /// Dotted path of the offending field, e.g. `pursuer.cl_max` or `terminal.s2`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The terminal state is not on the usable part of the capture sphere (Eqs 4-94..4-97):
    /// the pursuer is not closing on the evader.
    #[error(
        "terminal: not on the usable part of the capture sphere: range rate {range_rate} ft/s \
         is not negative (the pursuer must be closing at capture, Eq. 4-94)"
    )]
    NotClosing {
        /// dr/dt at t_f in ft/s (>= 0 here).
        range_rate: f64,
    },
    /// The controls at t_f are still 0/0 after the first-order limit (Eqs 4-98..4-101): the
    /// game terminates on a singular arc (e.g. an exact tail chase, S2 = S3 = S4 = S6 = S7 = 0).
    #[error(
        "terminal: the {player} controls are singular at t_f (the first-order limit of Eqs \
         4-98..4-101 is 0/0, e.g. an exact tail chase); perturb the terminal parameters"
    )]
    SingularTerminal {
        /// Whose controls are undefined.
        player: Player,
    },
    /// A strategy that cannot be built from its name alone: it replays a backward solution
    /// (`open-loop`; build [`crate::solve::open_loop::OpenLoop`] from the solution).
    #[error("{field}: strategy '{strategy}' replays a backward solution and is built from one, not by name")]
    NeedsPath {
        /// The setting that named the strategy, e.g. `pursuer`.
        field: String,
        /// The strategy's name.
        strategy: &'static str,
    },
    /// The integrator failed.
    #[error("integrator: {0}")]
    Ode(#[from] OdeError),
}

impl Error {
    /// Shorthand for [`Error::InvalidField`].
    pub fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidField {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The same error with its field named as a front end's user knows it (`dt` -> `--dt`
    /// on the command line); other errors unchanged.
    pub fn with_field_name(self, name: impl Fn(&str) -> String) -> Self {
        match self {
            Error::InvalidField { field, reason } => Error::InvalidField {
                field: name(&field),
                reason,
            },
            other => other,
        }
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::field(
            field,
            format!("must be a finite number, got {}", num(value)),
        ))
    }
}

/// Checks that `value` is finite and > 0.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, Error> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::field(
            field,
            format!("must be positive, got {}", num(value)),
        ))
    }
}

/// Checks that `value` is finite and >= 0.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<f64, Error> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::field(
            field,
            format!("must not be negative, got {}", num(value)),
        ))
    }
}

/// A number as messages print it: the shortest form that reads back to it, in exponent form
/// when it is very large or very small (1e308, not a 309-digit integer).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && x != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// Checks that the finite `value` is at most `hi`; `what` gives the units and why the bound.
pub(crate) fn at_most(field: &str, value: f64, hi: f64, what: &str) -> Result<f64, Error> {
    finite(field, value)?;
    if value <= hi {
        Ok(value)
    } else {
        Err(Error::field(
            field,
            format!("must be at most {} {what}, got {}", num(hi), num(value)),
        ))
    }
}
