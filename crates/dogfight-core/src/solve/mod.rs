//! Solvers: each takes a problem and returns a plain solution with its diagnostics and a
//! reason for stopping.

pub mod backward;
pub mod engage;
pub mod limits;
pub mod open_loop;
pub mod optimal;
pub mod segments;
pub mod shoot;
pub mod stepper;

pub use limits::Limits;

/// A solution with the problem it solved, so that what was asked travels with the answer
/// (the model to read states as flight conditions, R, the options). Dereferences to the
/// solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved<P, S> {
    /// The problem.
    pub problem: P,
    /// Its solution.
    pub solution: S,
}

impl<P, S> Solved<P, S> {
    /// `solution` of `problem`.
    pub fn new(problem: P, solution: S) -> Self {
        Solved { problem, solution }
    }

    /// The solution alone.
    pub fn into_solution(self) -> S {
        self.solution
    }

    /// The problem and the solution.
    pub fn into_parts(self) -> (P, S) {
        (self.problem, self.solution)
    }
}

impl<P, S> core::ops::Deref for Solved<P, S> {
    type Target = S;
    fn deref(&self) -> &S {
        &self.solution
    }
}
