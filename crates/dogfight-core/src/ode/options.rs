//! Options, errors and work counters of the integrators (not specific to DOP853).

/// Integrator options. Build with struct-update syntax from `Options::default()`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (>= 0).
    pub atol: f64,
    /// Magnitude of the first step; `None` = Hairer's initial-step heuristic.
    pub h_init: Option<f64>,
    /// Maximal step magnitude (> 0, may be infinite).
    pub h_max: f64,
    /// Maximal number of step attempts (accepted + rejected) over the solver's lifetime.
    pub max_steps: usize,
    /// Safety factor of the step-size controller, in `(0, 1]`.
    pub safety: f64,
    /// Lower bound of `h_new / h`, in `(0, 1]`.
    pub fac_min: f64,
    /// Upper bound of `h_new / h`, `>= 1`.
    pub fac_max: f64,
    /// `Some(h)`: no error control, constant step magnitude `h` (the last step is
    /// shortened to land on `t_end`); `rtol`, `atol`, `h_init`, `h_max` are then unused
    /// (but still validated). Meant for convergence tests.
    pub fixed_step: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            h_init: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            fac_min: 0.333,
            fac_max: 6.0,
            fixed_step: None,
        }
    }
}

impl Options {
    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<(), OdeError> {
        fn bad(field: &'static str, reason: String) -> Result<(), OdeError> {
            Err(OdeError::InvalidOption { field, reason })
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return bad("rtol", format!("must be finite and > 0, got {}", self.rtol));
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad(
                "atol",
                format!("must be finite and >= 0, got {}", self.atol),
            );
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad("h_init", format!("must be finite and > 0, got {h}"));
            }
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad(
                "h_max",
                format!("must be > 0 (may be inf), got {}", self.h_max),
            );
        }
        if self.max_steps == 0 {
            return bad("max_steps", "must be >= 1".to_string());
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety", format!("must be in (0, 1], got {}", self.safety));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return bad(
                "fac_min",
                format!("must be in (0, 1], got {}", self.fac_min),
            );
        }
        if !(self.fac_max.is_finite() && self.fac_max >= 1.0) {
            return bad(
                "fac_max",
                format!("must be finite and >= 1, got {}", self.fac_max),
            );
        }
        if let Some(h) = self.fixed_step {
            if !(h.is_finite() && h > 0.0) {
                return bad("fixed_step", format!("must be finite and > 0, got {h}"));
            }
        }
        Ok(())
    }
}

/// Errors of the integrator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// An option is out of range.
    #[error("invalid option `{field}`: {reason}")]
    InvalidOption {
        /// Name of the offending field of [`Options`].
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// Non-finite interval end points, or a new end point / restart point on the wrong
    /// side (against the direction of integration).
    #[error("invalid interval from t = {t0} to t_end = {t_end}: {reason}")]
    InvalidInterval {
        /// Start (current time for `set_t_end`, restart time for `restart`).
        t0: f64,
        /// Requested end.
        t_end: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The step size fell to `16 * eps * |t|` or below.
    #[error("step size too small at t = {t} (h = {h})")]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// Offending (signed) step size.
        h: f64,
    },
    /// `Options::max_steps` step attempts were made.
    #[error("too many steps ({steps}) at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Number of step attempts made.
        steps: usize,
    },
    /// A non-finite state or derivative.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Time at which it occurred.
        t: f64,
    },
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    /// Evaluations of the right-hand side (all of them, see [`Dop853`](super::Dop853)).
    pub n_rhs: usize,
    /// Accepted steps.
    pub n_accepted: usize,
    /// Rejected step attempts.
    pub n_rejected: usize,
}
