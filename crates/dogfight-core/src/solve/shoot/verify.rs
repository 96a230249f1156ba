//! Verification of an extremal (an independent backward solve and a forward replay of the
//! open-loop controls) and the fold count of the field of extremals along it.

use serde::Serialize;

use crate::linalg::det;
use crate::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use crate::solve::engage::{self, EngageOptions, EngageProblem};
use crate::solve::open_loop::OpenLoop;

use super::problem::{invariants, wrap, Var, NX};
use super::{Extremal, Shooter, SolveError};

/// How a solution was checked (the acceptance rule: forward flight with the
/// open-loop controls reaches the sphere at T; H = 0, H_P and H_E constant, Appendix A).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verification {
    /// When the forward replay of both open-loop controls from the start captured.
    pub capture_time: Option<f64>,
    /// |capture_time - T|, s (infinite without capture).
    pub capture_time_error: f64,
    /// max |H| along the path (Eq. 4-57).
    pub hamiltonian_max_abs: f64,
    /// max relative drift of H_P and of H_E.
    pub hamiltonian_drift: f64,
    /// Largest difference (scaled) between the start of the independent backward solve
    /// ([`crate::solve::backward`]) and the shooting path's start.
    pub start_mismatch: f64,
    /// All of: captured within [`Verification::CAPTURE_TOL`] s of T, |H| and the drifts at
    /// most [`Verification::INVARIANT_TOL`], start mismatch at most 1e-6.
    pub passed: bool,
}

impl Verification {
    /// Tolerance on the capture time of the forward replay, s.
    pub const CAPTURE_TOL: f64 = 1e-3;
    /// Tolerance on |H| and the drifts of H_P, H_E.
    pub const INVARIANT_TOL: f64 = 1e-6;
}

impl Shooter {
    /// Counts folds and verifies a converged extremal, as the options say.
    pub(crate) fn finish(&self, mut e: Extremal) -> Result<Extremal, SolveError> {
        if self.options.folds {
            e.folds = self.count_folds(&e.unknowns());
            e.conjugate = self.conjugate_points(&e.unknowns());
        }
        if self.options.verify {
            let v = self.verify(&e);
            e.verification = Some(v);
            if !v.passed {
                return Err(SolveError::VerificationFailed { verification: v });
            }
        }
        Ok(e)
    }

    /// Sign changes of det d(invariants)/d(S, t) along the path of `x` (t from 0 to T).
    pub fn count_folds(&self, x: &[f64; NX]) -> Option<usize> {
        let p = self.det_profile(x)?;
        Some(sign_changes(p.iter().map(|(_, d)| *d)))
    }

    /// det d(residual)/d(S, t) at every accepted step of the path of `x`, as (t, det): the
    /// profile whose sign changes [`Shooter::count_folds`] counts.
    pub fn det_profile(&self, x: &[f64; NX]) -> Option<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cb = |t: f64, y: &Var, branch: &[Option<bool>; 2]| {
            let (_, dq) = self.bvp().invariants_jacobian(y, branch);
            out.push((t, det(&self.bvp().scaled_jacobian(&dq))));
        };
        self.bvp().eval(x, true, Some(&mut cb)).ok()?;
        Some(out)
    }

    /// Checks an extremal: an independent backward solve ([`crate::solve::backward`])
    /// reproduces its start and keeps the invariants (H = 0, H_P and H_E constant), and the
    /// forward replay of both players' open-loop controls from that start (engage.rs)
    /// captures at T.
    pub fn verify(&self, e: &Extremal) -> Verification {
        let fail = Verification {
            capture_time: None,
            capture_time_error: f64::INFINITY,
            hamiltonian_max_abs: f64::INFINITY,
            hamiltonian_drift: f64::INFINITY,
            start_mismatch: f64::INFINITY,
            passed: false,
        };
        let ts = e.terminal.terminal_state(self.capture_radius);
        let opts = BackwardOptions {
            ode: self.options.ode,
            limits: self.options.limits,
            record: Record::Every(0.01),
            through_capture_sphere: false,
        };
        let Ok(bp) = BackwardProblem::new(
            self.model.clone(),
            ts,
            self.capture_radius,
            e.duration,
            opts,
        ) else {
            return fail;
        };
        let sol = backward::solve(&bp);
        if sol.stop != Stop::Completed {
            return fail;
        }
        let q_ind = invariants(&sol.start.y[0], &sol.start.y[2]);
        let q_own = invariants(&e.start[0], &e.start[2]);
        let mut mismatch = 0.0f64;
        for k in 0..NX {
            let d = if k == 7 {
                wrap(q_ind[k] - q_own[k])
            } else {
                (q_ind[k] - q_own[k]) / self.bvp().scale(k)
            };
            mismatch = mismatch.max(d.abs());
        }
        let inv = sol.invariants;
        let drift = inv
            .pursuer_hamiltonian_drift
            .max(inv.evader_hamiltonian_drift);
        let eopts = EngageOptions {
            max_time: e.duration + 1.0,
            limits: self.options.limits,
            ..EngageOptions::default()
        };
        let capture_time = EngageProblem::from_states(
            self.model.clone(),
            [sol.start.y[0], sol.start.y[2]],
            self.capture_radius,
            eopts,
        )
        .ok()
        .and_then(|ep| {
            let mut lp = OpenLoop::new(self.model.clone(), &sol);
            let mut le = OpenLoop::new(self.model.clone(), &sol);
            engage::simulate(&ep, &mut lp, &mut le).capture_time
        });
        let err = capture_time.map_or(f64::INFINITY, |t| (t - e.duration).abs());
        Verification {
            capture_time,
            capture_time_error: err,
            hamiltonian_max_abs: inv.hamiltonian_max_abs,
            hamiltonian_drift: drift,
            start_mismatch: mismatch,
            passed: err <= Verification::CAPTURE_TOL
                && inv.hamiltonian_max_abs <= Verification::INVARIANT_TOL
                && drift <= Verification::INVARIANT_TOL
                && mismatch <= 1e-6,
        }
    }
}

/// Sign changes along a sequence of determinants, zeros and non-finite values skipped.
pub(crate) fn sign_changes(d: impl Iterator<Item = f64>) -> usize {
    let signs: Vec<bool> = d
        .filter(|d| *d != 0.0 && d.is_finite())
        .map(|d| d > 0.0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}
