//! Integration tests of the DOP853 integrator and the event machinery. One module per part
//! of `src/ode/`: the stepper (`dop853`), events (`events`), options and errors (`options`).

use dogfight_core::ode::{
    integrate, locate_root, Crossing, Dop853, EventFn, OdeError, OdeSystem, Options, Outcome,
    Stats, StepStatus, StepView, StopReason,
};
use std::f64::consts::PI;

mod dop853;
mod events;
mod options;

// ------------------------------------------------------------------------------------
// Helpers
// ------------------------------------------------------------------------------------

/// y' = y cos t, exact y = y(t0) exp(sin t - sin t0).
fn cosexp(t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
    dy[0] = y[0] * t.cos();
}

/// Harmonic oscillator with solution (sin t, cos t).
fn osc(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

fn osc_exact(t: f64) -> [f64; 2] {
    [t.sin(), t.cos()]
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn run_to_end<const N: usize, F: OdeSystem<[f64; N]>>(
    sys: &mut F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    opts: &Options,
) -> Result<Dop853<[f64; N]>, OdeError> {
    let mut s = Dop853::new(sys, t0, y0, t_end, opts)?;
    while s.step(sys)? == StepStatus::Stepped {}
    Ok(s)
}

fn fixed(h: f64) -> Options {
    Options {
        fixed_step: Some(h),
        ..Options::default()
    }
}

fn tol(rtol: f64, atol: f64) -> Options {
    Options {
        rtol,
        atol,
        ..Options::default()
    }
}
