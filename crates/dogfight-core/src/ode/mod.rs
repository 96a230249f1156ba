//! Adaptive explicit Runge-Kutta integration (DOP853) with dense output and event location,
//! working in both time directions. Generic over a fixed-size state type so that the step loop
//! never allocates.
//!
//! * [`Dop853`] (`dop853/`): the stepper, its tableau and its dense output;
//! * [`integrate`] with [`EventFn`]s (`events.rs`): event location and a driver;
//! * [`Options`], [`OdeError`], [`Stats`] (`options.rs`): shared by both.

mod dop853;
mod events;
mod options;

pub use dop853::{Dop853, StepStatus};
pub use events::{
    integrate, integrate_counted, locate_root, Crossing, EventFn, Outcome, StepView, StopReason,
};
pub use options::{OdeError, Options, Stats};

/// A fixed-size state vector: flat `[f64; N]` or nested `[[f64; N]; M]` (viewed flat).
pub trait OdeState: Copy + core::fmt::Debug + PartialEq + Send + Sync + 'static {
    /// Number of scalar components.
    const LEN: usize;
    /// The zero vector.
    fn zeros() -> Self;
    /// Flat view.
    fn as_slice(&self) -> &[f64];
    /// Flat mutable view.
    fn as_mut_slice(&mut self) -> &mut [f64];
}

impl<const N: usize> OdeState for [f64; N] {
    const LEN: usize = N;
    #[inline]
    fn zeros() -> Self {
        [0.0; N]
    }
    #[inline]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
}

impl<const N: usize, const M: usize> OdeState for [[f64; N]; M] {
    const LEN: usize = N * M;
    #[inline]
    fn zeros() -> Self {
        [[0.0; N]; M]
    }
    #[inline]
    fn as_slice(&self) -> &[f64] {
        self.as_flattened()
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self.as_flattened_mut()
    }
}

/// A first-order system `dy/dt = f(t, y)`.
pub trait OdeSystem<S: OdeState> {
    /// Writes `f(t, y)` into `dy`.
    fn rhs(&mut self, t: f64, y: &S, dy: &mut S);
}

impl<S: OdeState, F: FnMut(f64, &S, &mut S)> OdeSystem<S> for F {
    #[inline]
    fn rhs(&mut self, t: f64, y: &S, dy: &mut S) {
        self(t, y, dy)
    }
}
