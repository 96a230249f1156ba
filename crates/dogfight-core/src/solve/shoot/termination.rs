//! Why an algorithm stopped ([`Termination`]) and what bounds it ([`Budget`]): iterations
//! and evaluations only, so that the answer never depends on the machine; a wall-clock
//! deadline is an optional outer guard that, when it fires, is reported as
//! [`Termination::Deadline`] (argmin's `Executor::timeout` and `TerminationReason`).

use std::time::{Duration, Instant};

use serde::Serialize;

/// Why a trial point has no residual.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Infeasible {
    /// Not a regular terminal state (speed, angles, not closing, T not positive).
    Terminal,
    /// Controls 0/0 at t_f even in the limit (Eqs 4-98..4-101): a singular arc.
    Singular,
    /// The path entered the capture sphere before t_f, or left the domain limits.
    Path,
    /// Integrator failure, non-finite values, or more lift switches than
    /// [`crate::solve::segments::MAX_SWITCHES`].
    Integrator,
}

impl Infeasible {
    /// A short snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Infeasible::Terminal => "terminal",
            Infeasible::Singular => "singular",
            Infeasible::Path => "path",
            Infeasible::Integrator => "integrator",
        }
    }
}

impl core::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why one algorithm (Newton, a continuation, a pseudo-arclength curve) stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Termination {
    /// The residual reached the tolerance.
    Converged,
    /// The line search failed at a residual within the acceptance level
    /// ([`super::newton::NewtonOptions::accept`]): reported as converged.
    Accepted,
    /// The iteration bound (of the call or of the [`Budget`]) was reached.
    MaxIterations,
    /// The evaluation bound of the [`Budget`] was reached.
    MaxEvaluations,
    /// The optional wall-clock deadline fired.
    Deadline,
    /// The Jacobian (or the bordered system) is numerically singular.
    Singular,
    /// No step of the backtracking line search decreased the residual.
    LineSearchFailed,
    /// The starting point has no residual.
    Infeasible {
        /// Why.
        why: Infeasible,
    },
    /// The continuation step fell below its minimum.
    StepTooSmall,
    /// A pseudo-arclength curve reached its arclength or step bound without crossing.
    CurveEnded,
    /// No usable direction (branch switching at a singular Jacobian).
    NoDirection,
}

impl Termination {
    /// Whether a solution was found.
    pub fn converged(self) -> bool {
        matches!(self, Termination::Converged | Termination::Accepted)
    }

    /// Whether a bound (iterations, evaluations, deadline) ended the algorithm.
    pub fn bounded(self) -> bool {
        matches!(
            self,
            Termination::MaxIterations | Termination::MaxEvaluations | Termination::Deadline
        )
    }
}

/// Bounds on the work of a solve or of one of its stages: iterations (Newton and
/// corrector steps) and evaluations (backward path integrations). Nothing else shapes the
/// answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Budget {
    /// Newton and corrector iterations.
    pub max_iterations: usize,
    /// Residual evaluations (each a backward path integration, with or without
    /// sensitivities).
    pub max_evaluations: usize,
}

impl Budget {
    /// Twice the bounds (the exhaustive search of `solve_all`).
    pub fn doubled(self) -> Budget {
        Budget {
            max_iterations: 2 * self.max_iterations,
            max_evaluations: 2 * self.max_evaluations,
        }
    }

    /// The smaller of each bound.
    pub fn min(self, other: Budget) -> Budget {
        Budget {
            max_iterations: self.max_iterations.min(other.max_iterations),
            max_evaluations: self.max_evaluations.min(other.max_evaluations),
        }
    }
}

/// The work done against a [`Budget`], and the optional deadline: what the algorithms count
/// their iterations and evaluations in.
#[derive(Debug, Clone, Copy)]
pub struct Meter {
    /// Iterations spent.
    pub iterations: usize,
    /// Evaluations spent.
    pub evaluations: usize,
    limit: Budget,
    deadline: Option<Instant>,
    /// Whether [`Meter::exhausted`] found the deadline passed.
    fired: bool,
}

impl Meter {
    /// A fresh meter; the deadline, if any, counts from now.
    pub fn new(limit: Budget, deadline: Option<Duration>) -> Self {
        Meter {
            iterations: 0,
            evaluations: 0,
            limit,
            deadline: deadline.map(|d| Instant::now() + d),
            fired: false,
        }
    }

    /// A fresh allowance of `limit` under the same deadline.
    pub fn allowance(&self, limit: Budget) -> Self {
        Meter {
            iterations: 0,
            evaluations: 0,
            limit,
            deadline: self.deadline,
            fired: false,
        }
    }

    /// Which bound is reached, if any (iterations first, then evaluations, then the
    /// deadline, which is then recorded as fired).
    pub fn exhausted(&mut self) -> Option<Termination> {
        if self.iterations >= self.limit.max_iterations {
            Some(Termination::MaxIterations)
        } else if self.evaluations >= self.limit.max_evaluations {
            Some(Termination::MaxEvaluations)
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.fired = true;
            Some(Termination::Deadline)
        } else {
            None
        }
    }

    /// Whether the deadline ended some algorithm under this meter.
    pub fn deadline_fired(&self) -> bool {
        self.fired
    }
}

/// How an algorithm failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failed {
    /// Why the algorithm stopped.
    pub termination: Termination,
    /// The termination of the last inner Newton solve that failed (for a continuation;
    /// for Newton itself the same as `termination`): the classification of the failure.
    pub cause: Termination,
    /// The best residual seen (infinite when the start had none).
    pub residual: f64,
    /// Whether the starting point had a residual.
    pub feasible_start: bool,
}

impl Failed {
    /// A failure at the starting point.
    pub fn at_start(termination: Termination) -> Self {
        Failed {
            termination,
            cause: termination,
            residual: f64::INFINITY,
            feasible_start: false,
        }
    }

    /// A failure after the start was evaluated, with the best residual seen.
    pub fn new(termination: Termination, residual: f64) -> Self {
        Failed {
            termination,
            cause: termination,
            residual,
            feasible_start: true,
        }
    }

    /// The same failure reported as `termination` of an outer algorithm.
    pub fn within(self, termination: Termination) -> Self {
        Failed {
            termination,
            ..self
        }
    }
}
