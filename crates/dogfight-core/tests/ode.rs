//! Integration tests of the DOP853 integrator and the event machinery.

use dogfight_core::ode::{
    integrate, locate_root, Crossing, Dop853, EventFn, OdeError, OdeSystem, Options, Outcome,
    Stats, StepStatus, StepView, StopReason,
};
use std::f64::consts::PI;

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

// ------------------------------------------------------------------------------------
// Convergence order (fixed step)
// ------------------------------------------------------------------------------------

fn observed_order_cosexp(t0: f64, t_end: f64, n: usize) -> f64 {
    let exact = |t: f64| (t.sin() - t0.sin()).exp();
    let err = |n: usize| {
        let h = (t_end - t0).abs() / n as f64;
        let s = run_to_end(&mut cosexp, t0, [1.0], t_end, &fixed(h)).unwrap();
        assert_eq!(s.t(), t_end);
        assert_eq!(
            s.stats().n_accepted,
            n,
            "fixed step must take exactly n steps"
        );
        (s.y()[0] - exact(t_end)).abs()
    };
    let (e1, e2) = (err(n), err(2 * n));
    assert!(
        e2 > 1e-14,
        "errors {e1:e} {e2:e} too close to rounding for the test"
    );
    (e1 / e2).log2()
}

#[test]
fn convergence_order_forward() {
    let p = observed_order_cosexp(0.0, 2.0, 8);
    assert!((7.5..=8.6).contains(&p), "observed order {p}");
}

#[test]
fn convergence_order_backward() {
    let p = observed_order_cosexp(2.0, 0.0, 8);
    assert!((7.5..=8.6).contains(&p), "observed order {p}");
}

#[test]
fn convergence_order_oscillator_both_directions() {
    for &(t0, t_end) in &[(0.0, 2.0), (0.0, -2.0), (2.0, 0.0)] {
        let err = |n: usize| {
            let h = 2.0 / n as f64;
            let s = run_to_end(&mut osc, t0, osc_exact(t0), t_end, &fixed(h)).unwrap();
            max_abs_diff(s.y(), &osc_exact(t_end))
        };
        let (e1, e2) = (err(4), err(8));
        assert!(e2 > 1e-14, "{e1:e} {e2:e}");
        let p = (e1 / e2).log2();
        assert!(
            (7.5..=8.6).contains(&p),
            "{t0}->{t_end}: observed order {p}"
        );
    }
}

// ------------------------------------------------------------------------------------
// Dense output
// ------------------------------------------------------------------------------------

/// Max interpolation error over the first step of size h (from t0, either direction).
fn dense_error(t0: f64, h: f64) -> f64 {
    let exact = |t: f64| (t.sin() - t0.sin()).exp();
    let mut sys = cosexp;
    let mut s = Dop853::new(&mut sys, t0, [1.0], t0 + h, &fixed(h.abs())).unwrap();
    assert_eq!(s.step(&mut sys).unwrap(), StepStatus::Finished);
    s.prepare_dense(&mut sys);
    let mut e: f64 = 0.0;
    for i in 0..=64 {
        let t = t0 + h * i as f64 / 64.0;
        e = e.max((s.interpolate(t)[0] - exact(t)).abs());
    }
    e
}

#[test]
fn dense_output_order() {
    for &dir in &[1.0, -1.0] {
        let (e1, e2) = (dense_error(0.3, dir * 0.4), dense_error(0.3, dir * 0.2));
        let p = (e1 / e2).log2();
        // Local error of the 7th-order interpolant is O(h^8).
        assert!(
            (7.3..=8.7).contains(&p),
            "dir {dir}: dense order {p} ({e1:e}, {e2:e})"
        );
    }
}

#[test]
fn dense_output_exact_at_end_points_and_midpoint_accurate() {
    let mut sys = osc;
    let mut s = Dop853::new(&mut sys, 0.0, osc_exact(0.0), -3.0, &tol(1e-12, 1e-14)).unwrap();
    let mut n = 0;
    loop {
        let st = s.step(&mut sys).unwrap();
        s.prepare_dense(&mut sys);
        assert_eq!(s.interpolate(s.t()), *s.y());
        assert_eq!(s.interpolate(s.t_prev()), *s.y_prev());
        let tm = 0.5 * (s.t() + s.t_prev());
        let e = max_abs_diff(&s.interpolate(tm), &osc_exact(tm));
        assert!(e < 1e-11, "midpoint error {e:e}");
        n += 1;
        if st == StepStatus::Finished {
            break;
        }
    }
    assert!(n > 3);
    assert_eq!(s.t(), -3.0);
}

#[test]
fn prepare_dense_counts_three_rhs_once_per_step() {
    let mut sys = osc;
    let mut s = Dop853::new(&mut sys, 0.0, osc_exact(0.0), 5.0, &Options::default()).unwrap();
    // Before any step: degenerate, no preparation needed, no work.
    assert!(s.dense_ready());
    let n0 = s.stats().n_rhs;
    s.prepare_dense(&mut sys);
    assert_eq!(s.stats().n_rhs, n0);
    assert_eq!(s.interpolate(0.0), osc_exact(0.0));
    s.step(&mut sys).unwrap();
    assert!(!s.dense_ready());
    let n1 = s.stats().n_rhs;
    s.prepare_dense(&mut sys);
    s.prepare_dense(&mut sys);
    assert_eq!(s.stats().n_rhs, n1 + 3);
    assert!(s.dense_ready());
}

#[test]
#[should_panic(expected = "prepare_dense")]
fn interpolate_without_prepare_panics() {
    let mut sys = osc;
    let mut s = Dop853::new(&mut sys, 0.0, osc_exact(0.0), 5.0, &Options::default()).unwrap();
    s.step(&mut sys).unwrap();
    let _ = s.interpolate(0.5 * s.t());
}

// ------------------------------------------------------------------------------------
// Adaptive: tolerance proportionality and work counting
// ------------------------------------------------------------------------------------

const MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)]
const ARENSTORF_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
#[allow(clippy::excessive_precision)]
const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];

fn arenstorf(_t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
    let mu2 = 1.0 - MU;
    let d1 = ((y[0] + MU).powi(2) + y[1] * y[1]).powf(1.5);
    let d2 = ((y[0] - mu2).powi(2) + y[1] * y[1]).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = y[0] + 2.0 * y[3] - mu2 * (y[0] + MU) / d1 - MU * (y[0] - mu2) / d2;
    dy[3] = y[1] - 2.0 * y[2] - mu2 * y[1] / d1 - MU * y[1] / d2;
}

/// Kepler problem, eccentricity e, period 2 pi.
fn kepler(_t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
    let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = -y[0] / r3;
    dy[3] = -y[1] / r3;
}

fn kepler_y0(e: f64) -> [f64; 4] {
    [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()]
}

/// max/min of the ratios error/rtol: tolerance proportionality means a small spread.
fn spread(ratios: &[f64]) -> f64 {
    let lo = ratios.iter().cloned().fold(f64::MAX, f64::min);
    let hi = ratios.iter().cloned().fold(0.0, f64::max);
    hi / lo
}

#[test]
fn tolerance_proportionality_kepler() {
    let y0 = kepler_y0(0.5);
    for &(t0, t_end) in &[(0.0, 2.0 * PI), (0.0, -2.0 * PI)] {
        let mut ratios = Vec::new();
        for &rtol in &[1e-6, 1e-8, 1e-10, 1e-12] {
            let s = run_to_end(&mut kepler, t0, y0, t_end, &tol(rtol, rtol)).unwrap();
            let err = max_abs_diff(s.y(), &y0);
            assert!(
                (1e-1..=1e3).contains(&(err / rtol)),
                "rtol {rtol:e} ({t0}->{t_end}): error {err:e}"
            );
            ratios.push(err / rtol);
        }
        assert!(spread(&ratios) < 1e2, "error/rtol: {ratios:?}");
    }
}

#[test]
fn tolerance_proportionality_arenstorf_and_rhs_count() {
    let mut prev_nrhs = 0;
    let mut ratios = Vec::new();
    for &rtol in &[1e-6, 1e-8, 1e-10, 1e-12] {
        let mut calls = 0usize;
        let mut sys = |t: f64, y: &[f64; 4], dy: &mut [f64; 4]| {
            calls += 1;
            arenstorf(t, y, dy)
        };
        let s = run_to_end(&mut sys, 0.0, ARENSTORF_Y0, ARENSTORF_T, &tol(rtol, rtol)).unwrap();
        let st = s.stats();
        let err = max_abs_diff(s.y(), &ARENSTORF_Y0);
        // The orbit amplifies local errors by ~1e3-1e4 over one period (local errors are
        // below tolerance, see the Arenstorf local-error test).
        assert!(
            err < 3e4 * rtol && err > rtol,
            "rtol {rtol:e}: error {err:e}"
        );
        ratios.push(err / rtol);
        assert_eq!(calls, st.n_rhs, "n_rhs must count every evaluation");
        // new: f0 + heuristic; accepted 12 each; rejected 11 each.
        assert_eq!(st.n_rhs, 2 + 12 * st.n_accepted + 11 * st.n_rejected);
        assert!(st.n_rhs > prev_nrhs, "tighter tolerance must cost more");
        prev_nrhs = st.n_rhs;
    }
    assert!(spread(&ratios) < 1e2, "error/rtol: {ratios:?}");
}

#[test]
fn arenstorf_local_errors_below_tolerance() {
    // Re-integrate every accepted step with 64 fixed sub-steps; the local error measured
    // in the controller's norm must stay below 1.
    let rtol = 1e-9;
    let mut s = Dop853::new(
        &mut arenstorf,
        0.0,
        ARENSTORF_Y0,
        ARENSTORF_T,
        &tol(rtol, rtol),
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    loop {
        let st = s.step(&mut arenstorf).unwrap();
        let h = (s.t() - s.t_prev()).abs();
        let r = run_to_end(
            &mut arenstorf,
            s.t_prev(),
            *s.y_prev(),
            s.t(),
            &fixed(h / 64.0),
        )
        .unwrap();
        let mut acc = 0.0;
        for i in 0..4 {
            let sk = rtol + rtol * s.y()[i].abs().max(s.y_prev()[i].abs());
            acc += ((s.y()[i] - r.y()[i]) / sk).powi(2);
        }
        worst = worst.max((acc / 4.0).sqrt());
        if st == StepStatus::Finished {
            break;
        }
    }
    assert!(
        worst < 1.0 && worst > 1e-3,
        "worst local error / tol = {worst}"
    );
}

#[test]
fn step_after_rejection_does_not_grow() {
    // Whenever a call to step() needed rejected attempts, the proposal for the next step
    // must not exceed the step just taken (dop853's rule after a rejection).
    let mut sys = arenstorf;
    let opts = tol(1e-10, 1e-10);
    let mut s = Dop853::new(&mut sys, 0.0, ARENSTORF_Y0, ARENSTORF_T, &opts).unwrap();
    let mut seen = 0;
    loop {
        let rej = s.stats().n_rejected;
        let st = s.step(&mut sys).unwrap();
        if s.stats().n_rejected > rej {
            seen += 1;
            let taken = (s.t() - s.t_prev()).abs();
            // `taken` is t - t_prev, rounded: allow a few ulps of t.
            let slack = 4.0 * f64::EPSILON * s.t().abs();
            assert!(
                s.h_next().abs() <= taken + slack,
                "{} > {taken}",
                s.h_next()
            );
        }
        if st == StepStatus::Finished {
            break;
        }
    }
    assert!(seen > 10, "{seen}");
}

#[test]
fn arenstorf_reference_cost() {
    // One period at tol 1e-10 takes ~2800 evaluations (176 accepted, 61 rejected steps);
    // guard against gross regressions of the controller.
    let s = run_to_end(
        &mut arenstorf,
        0.0,
        ARENSTORF_Y0,
        ARENSTORF_T,
        &tol(1e-10, 1e-10),
    )
    .unwrap();
    let st = s.stats();
    assert!(st.n_rhs < 3500, "{st:?}");
    assert!(st.n_rejected < st.n_accepted / 2, "{st:?}");
}

#[test]
fn forward_and_backward_are_mirror_images() {
    // y' = -y forwards from 0 to 3 vs. z' = z backwards from 0 to -3 (z(t) = y(-t)).
    let mut f = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0];
    let mut g = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0];
    let a = run_to_end(&mut f, 0.0, [1.0], 3.0, &Options::default()).unwrap();
    let b = run_to_end(&mut g, 0.0, [1.0], -3.0, &Options::default()).unwrap();
    assert_eq!(a.stats(), b.stats());
    assert_eq!(a.y(), b.y());
    assert_eq!(b.direction(), -1.0);
    assert!(b.h_next() < 0.0);
    assert!(((a.y()[0]) - (-3.0f64).exp()).abs() < 1e-12);
}

#[test]
fn step_semantics() {
    let mut sys = osc;
    // t_end == t0: finished immediately, no work beyond f(t0).
    let mut s = Dop853::new(&mut sys, 1.0, osc_exact(1.0), 1.0, &Options::default()).unwrap();
    assert_eq!(s.step(&mut sys).unwrap(), StepStatus::Finished);
    assert_eq!(s.stats().n_rhs, 1);
    assert_eq!(s.dy(), &[1.0f64.cos(), -1.0f64.sin()]);

    let mut s = Dop853::new(&mut sys, 0.0, osc_exact(0.0), 1.0, &Options::default()).unwrap();
    let mut last_t = 0.0;
    loop {
        let st = s.step(&mut sys).unwrap();
        assert!(s.t() > last_t && s.t() <= 1.0);
        assert_eq!(s.t_prev(), last_t);
        // FSAL derivative is f(t, y).
        let mut d = [0.0; 2];
        osc(s.t(), s.y(), &mut d);
        assert_eq!(&d, s.dy());
        last_t = s.t();
        if st == StepStatus::Finished {
            break;
        }
    }
    assert_eq!(s.t(), 1.0);
    let stats = s.stats();
    assert_eq!(s.step(&mut sys).unwrap(), StepStatus::Finished);
    assert_eq!(s.stats(), stats, "no work after Finished");

    // Extend the interval.
    s.set_t_end(2.0).unwrap();
    assert_eq!(s.step(&mut sys).unwrap(), StepStatus::Stepped);
    assert!(matches!(
        s.set_t_end(0.5),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        s.set_t_end(f64::NAN),
        Err(OdeError::InvalidInterval { .. })
    ));
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {}
    assert_eq!(s.t(), 2.0);
    assert!(max_abs_diff(s.y(), &osc_exact(2.0)) < 1e-9);
}

#[test]
fn h_max_and_h_init_are_respected() {
    let opts = Options {
        h_max: 0.1,
        h_init: Some(0.01),
        ..Options::default()
    };
    let mut sys = osc;
    let mut s = Dop853::new(&mut sys, 0.0, osc_exact(0.0), -2.0, &opts).unwrap();
    assert_eq!(s.h_next(), -0.01);
    s.step(&mut sys).unwrap();
    assert_eq!(s.t(), -0.01);
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {
        assert!((s.t() - s.t_prev()).abs() <= 0.1 * (1.0 + 1e-12));
    }
    assert!(s.stats().n_accepted >= 20);
    // The heuristic (no h_init) costs one extra evaluation.
    let s = Dop853::new(&mut sys, 0.0, osc_exact(0.0), 2.0, &Options::default()).unwrap();
    assert_eq!(s.stats().n_rhs, 2);
    assert!(s.h_next() > 0.0 && s.h_next() < 2.0);
}

#[test]
fn nested_state_type() {
    // [[f64; 2]; 2]: two independent oscillators, one with doubled frequency.
    let mut sys = |_t: f64, y: &[[f64; 2]; 2], dy: &mut [[f64; 2]; 2]| {
        dy[0] = [y[0][1], -y[0][0]];
        dy[1] = [2.0 * y[1][1], -2.0 * y[1][0]];
    };
    let mut s = Dop853::new(&mut sys, 0.0, [[0.0, 1.0]; 2], 3.0, &tol(1e-12, 1e-14)).unwrap();
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {}
    let y = s.y();
    assert!(max_abs_diff(&y[0], &osc_exact(3.0)) < 1e-11);
    assert!(max_abs_diff(&y[1], &osc_exact(6.0)) < 1e-11);
}

// ------------------------------------------------------------------------------------
// Events
// ------------------------------------------------------------------------------------

struct SinEvent {
    crossing: Crossing,
    terminal: bool,
    calls: usize,
}

impl SinEvent {
    fn new(crossing: Crossing) -> Self {
        Self {
            crossing,
            terminal: true,
            calls: 0,
        }
    }
}

impl EventFn<[f64; 2]> for SinEvent {
    fn value(&mut self, _t: f64, y: &[f64; 2]) -> f64 {
        self.calls += 1;
        y[0]
    }
    fn crossing(&self) -> Crossing {
        self.crossing
    }
    fn terminal(&self) -> bool {
        self.terminal
    }
}

fn ev_opts() -> Options {
    tol(1e-12, 1e-14)
}

fn run_events(t0: f64, t_end: f64, events: &mut [&mut dyn EventFn<[f64; 2]>]) -> Outcome<[f64; 2]> {
    integrate(
        &mut osc,
        t0,
        osc_exact(t0),
        t_end,
        &ev_opts(),
        events,
        &mut |_| {},
    )
    .unwrap()
}

fn assert_event_at(out: &Outcome<[f64; 2]>, index: usize, t: f64) {
    assert_eq!(out.stop, StopReason::Event { index }, "{out:?}");
    assert!(
        (out.t - t).abs() < 1e-12,
        "root {} vs {t}: {:e}",
        out.t,
        out.t - t
    );
    assert!(max_abs_diff(&out.y, &osc_exact(out.t)) < 1e-12, "{out:?}");
}

#[test]
fn events_forward_successive_roots() {
    // Restart integrate at each located root: roots must be k*pi, none twice.
    let mut t = 0.5;
    let mut y = osc_exact(t);
    for k in 1..=4 {
        let mut ev = SinEvent::new(Crossing::Either);
        let out = integrate(
            &mut osc,
            t,
            y,
            20.0,
            &ev_opts(),
            &mut [&mut ev],
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(out.stop, StopReason::Event { index: 0 });
        assert!((out.t - k as f64 * PI).abs() < 1e-12, "k={k}: {}", out.t);
        // The returned point lies on the far side of the crossing.
        let s_new = if k % 2 == 1 { -1.0 } else { 1.0 };
        assert!(out.y[0] * s_new >= 0.0, "k={k}: {:?}", out.y);
        t = out.t;
        y = out.y;
    }
}

#[test]
fn events_backward_successive_roots() {
    let mut t = 10.0;
    let mut y = osc_exact(t);
    for k in (1..=3).rev() {
        let mut ev = SinEvent::new(Crossing::Either);
        let out = integrate(&mut osc, t, y, 0.5, &ev_opts(), &mut [&mut ev], &mut |_| {}).unwrap();
        assert_event_at(&out, 0, k as f64 * PI);
        t = out.t;
        y = out.y;
    }
    // No more roots before 0.5.
    let mut ev = SinEvent::new(Crossing::Either);
    let out = integrate(&mut osc, t, y, 0.5, &ev_opts(), &mut [&mut ev], &mut |_| {}).unwrap();
    assert_eq!(out.stop, StopReason::Reached);
    assert_eq!(out.t, 0.5);
    assert!(max_abs_diff(&out.y, &osc_exact(0.5)) < 1e-12);
}

#[test]
fn event_direction_filter_forward() {
    // sin t from 0.5: falls through zero at pi, rises at 2 pi.
    let mut ev = SinEvent::new(Crossing::Rising);
    assert_event_at(&run_events(0.5, 20.0, &mut [&mut ev]), 0, 2.0 * PI);
    let mut ev = SinEvent::new(Crossing::Falling);
    assert_event_at(&run_events(0.5, 20.0, &mut [&mut ev]), 0, PI);
    let mut ev = SinEvent::new(Crossing::Falling);
    assert_event_at(&run_events(4.0, 20.0, &mut [&mut ev]), 0, 3.0 * PI);
}

#[test]
fn event_direction_filter_backward() {
    // Directions are w.r.t. increasing t: from 10 down, the first roots are 3pi
    // (sin falling in t), 2pi (rising), pi (falling).
    let mut ev = SinEvent::new(Crossing::Falling);
    assert_event_at(&run_events(10.0, 0.0, &mut [&mut ev]), 0, 3.0 * PI);
    let mut ev = SinEvent::new(Crossing::Rising);
    assert_event_at(&run_events(10.0, 0.0, &mut [&mut ev]), 0, 2.0 * PI);
    let mut ev = SinEvent::new(Crossing::Either);
    assert_event_at(&run_events(10.0, 0.0, &mut [&mut ev]), 0, 3.0 * PI);
    let mut ev = SinEvent::new(Crossing::Rising);
    assert_event_at(&run_events(6.0, -10.0, &mut [&mut ev]), 0, 0.0);
    let mut ev = SinEvent::new(Crossing::Falling);
    assert_event_at(&run_events(6.0, -10.0, &mut [&mut ev]), 0, PI);
}

#[test]
fn event_zero_at_t0_does_not_fire() {
    // y(0) = (0, 1): g = y0 is exactly 0 at t0.
    let mut ev = SinEvent::new(Crossing::Either);
    assert_event_at(&run_events(0.0, 10.0, &mut [&mut ev]), 0, PI);
    let mut ev = SinEvent::new(Crossing::Either);
    assert_event_at(&run_events(0.0, -10.0, &mut [&mut ev]), 0, -PI);
    // Also with a closure event (exactly zero: t - t0).
    let mut g = |t: f64, _y: &[f64; 2]| t - 1.0;
    let out = integrate(
        &mut osc,
        1.0,
        osc_exact(1.0),
        3.0,
        &ev_opts(),
        &mut [&mut g],
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.stop, StopReason::Reached);
    assert_eq!(out.t, 3.0);
}

#[test]
fn earliest_terminal_event_wins_and_non_terminal_are_ignored() {
    // Event 0: sin t, non-terminal (zero at pi). Event 1: t - 2.5. Event 2: cos t (zero
    // at pi/2 going forwards from 0.5, at 5pi/2 going backwards from 10).
    let mut non_term = SinEvent {
        crossing: Crossing::Either,
        terminal: false,
        calls: 0,
    };
    let mut late = |t: f64, _y: &[f64; 2]| t - 2.5;
    let mut early = |_t: f64, y: &[f64; 2]| y[1]; // cos t: zero at pi/2
    let out = run_events(0.5, 10.0, &mut [&mut non_term, &mut late, &mut early]);
    assert_event_at(&out, 2, PI / 2.0);
    assert!(non_term.calls > 0);
    // Backwards from 10: t = 2.5 vs cos t = 0 at 5pi/2 = 7.85 (reached first).
    let mut non_term = SinEvent {
        crossing: Crossing::Either,
        terminal: false,
        calls: 0,
    };
    let mut late = |t: f64, _y: &[f64; 2]| t - 2.5;
    let mut early = |_t: f64, y: &[f64; 2]| y[1];
    let out = run_events(10.0, 0.0, &mut [&mut non_term, &mut late, &mut early]);
    assert_event_at(&out, 2, 2.5 * PI);
    // Non-terminal sin events (3 roots in the way) never stop the integration.
    let mut non_term = SinEvent {
        crossing: Crossing::Either,
        terminal: false,
        calls: 0,
    };
    let out = run_events(10.0, 0.0, &mut [&mut non_term]);
    assert_eq!(out.stop, StopReason::Reached);
}

#[test]
fn terminal_event_state_matches_analytic_and_on_step_called() {
    // Projectile-like: stop when cos t falls to 0.3 (t = acos 0.3).
    let mut ev = |_t: f64, y: &[f64; 2]| y[1] - 0.3;
    let mut n_steps = 0usize;
    let mut last_t = 0.0;
    let out = integrate(
        &mut osc,
        0.0,
        osc_exact(0.0),
        5.0,
        &ev_opts(),
        &mut [&mut ev],
        &mut |s: &mut StepView<'_, [f64; 2], _>| {
            n_steps += 1;
            last_t = s.t();
        },
    )
    .unwrap();
    let t_star = 0.3f64.acos();
    assert_event_at(&out, 0, t_star);
    assert_eq!(n_steps, out.stats.n_accepted);
    // The view of the last step ends at the event.
    assert_eq!(last_t, out.t);
    // The dense output preparation (3 rhs) of the event step is included in the stats.
    assert_eq!(
        out.stats.n_rhs,
        2 + 12 * out.stats.n_accepted + 11 * out.stats.n_rejected + 3
    );
}

#[test]
fn event_landing_exactly_on_step_end() {
    // Fixed steps of 0.25 from 0: g = t - 1 is exactly zero at a step end. It must be
    // reported at t = 1 exactly (one step later), with the exact stored state.
    let mut g = |t: f64, _y: &[f64; 2]| t - 1.0;
    let out = integrate(
        &mut osc,
        0.0,
        osc_exact(0.0),
        3.0,
        &fixed(0.25),
        &mut [&mut g],
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.stop, StopReason::Event { index: 0 });
    assert_eq!(out.t, 1.0);
    // A touch (g = -(t-1)^2 <= 0) is not a crossing.
    let mut touch = |t: f64, _y: &[f64; 2]| -(t - 1.0) * (t - 1.0);
    let out = integrate(
        &mut osc,
        0.0,
        osc_exact(0.0),
        3.0,
        &fixed(0.25),
        &mut [&mut touch],
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.stop, StopReason::Reached);
}

#[test]
fn locate_root_directly() {
    let mut sys = osc;
    let mut s = Dop853::new(&mut sys, 3.0, osc_exact(3.0), 3.5, &fixed(0.5)).unwrap();
    s.step(&mut sys).unwrap();
    s.prepare_dense(&mut sys);
    let g = |_t: f64, y: &[f64; 2]| y[0];
    let (ga, gb) = (s.y_prev()[0], s.y()[0]);
    let (t, y) = locate_root(&s, g, s.t_prev(), ga, s.t(), gb);
    // One big step: the root is the root of the interpolant, which is ~1e-8 accurate.
    assert!((t - PI).abs() < 1e-6);
    assert!(y[0] <= 0.0, "on the t_b side");
    // Converged to the interpolant's root to 4 eps |t|.
    let (t2, _) = locate_root(&s, g, s.t(), gb, s.t_prev(), ga);
    assert!((t - t2).abs() <= 8.0 * f64::EPSILON * PI, "{t} {t2}");
    assert!(s.interpolate(t)[0].abs() < 1e-14);
    // Exact zero at an end point.
    let (t3, _) = locate_root(&s, g, s.t_prev(), 0.0, s.t(), gb);
    assert_eq!(t3, s.t_prev());
}

#[test]
fn bouncing_ball_events_and_restart() {
    // y = (height, velocity), y'' = -g. Exact (polynomial) solution, exact bounces.
    let grav = 9.81;
    let e = 0.8;
    let mut sys = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
        dy[0] = y[1];
        dy[1] = -grav;
    };
    let mut ground = Ground;
    struct Ground;
    impl EventFn<[f64; 2]> for Ground {
        fn value(&mut self, _t: f64, y: &[f64; 2]) -> f64 {
            y[0]
        }
        fn crossing(&self) -> Crossing {
            Crossing::Falling
        }
    }
    let mut t = 0.0;
    let mut y = [1.0, 0.0];
    let mut t_exact = (2.0 / grav).sqrt();
    let mut v_impact = grav * t_exact;
    for _ in 0..5 {
        let out = integrate(
            &mut sys,
            t,
            y,
            100.0,
            &Options::default(),
            &mut [&mut ground],
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(out.stop, StopReason::Event { index: 0 });
        assert!((out.t - t_exact).abs() < 1e-12, "{} vs {t_exact}", out.t);
        assert!((out.y[1] + v_impact).abs() < 1e-11);
        t = out.t;
        y = [0.0, -e * out.y[1]];
        v_impact *= e;
        t_exact += 2.0 * v_impact / grav;
    }
}

// ------------------------------------------------------------------------------------
// Restart after a discontinuity
// ------------------------------------------------------------------------------------

struct Switched {
    second: bool,
}

impl OdeSystem<[f64; 1]> for Switched {
    fn rhs(&mut self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
        dy[0] = if self.second { -2.0 * y[0] } else { t.cos() };
    }
}

#[test]
fn restart_after_discontinuity() {
    // y' = cos t on [0, 1] (y = sin t), then y' = -2y: y = sin 1 * exp(-2 (t - 1)).
    let opts = tol(1e-13, 1e-15);
    let mut sys = Switched { second: false };
    let mut s = Dop853::new(&mut sys, 0.0, [0.0], 1.0, &opts).unwrap();
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {}
    assert_eq!(s.t(), 1.0);
    assert!((s.y()[0] - 1.0f64.sin()).abs() < 1e-13);
    let stats: Stats = s.stats();
    let h = s.h_next();
    sys.second = true;
    s.set_t_end(3.0).unwrap();
    let y1 = *s.y();
    s.restart(&mut sys, 1.0, y1).unwrap();
    assert_eq!(
        s.stats().n_rhs,
        stats.n_rhs + 1,
        "restart costs one evaluation"
    );
    assert_eq!(s.stats().n_accepted, stats.n_accepted);
    assert_eq!(s.h_next(), h, "restart keeps the step size");
    assert_eq!(s.dy()[0], -2.0 * y1[0], "restart re-evaluates f");
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {}
    let exact = 1.0f64.sin() * (-4.0f64).exp();
    assert!((s.y()[0] - exact).abs() < 1e-12, "{:e}", s.y()[0] - exact);
    // Restart invalid points.
    assert!(matches!(
        s.restart(&mut sys, 4.0, [0.0]),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        s.restart(&mut sys, 2.0, [f64::NAN]),
        Err(OdeError::NonFinite { .. })
    ));
}

#[test]
fn restart_backward_with_state_jump() {
    // Backward in time: oscillator from 0 down to -1, jump state to (0, 2), continue to
    // -3: then y = 2 (sin(t+1), cos(t+1)).
    let opts = tol(1e-13, 1e-15);
    let mut s = run_to_end(&mut osc, 0.0, osc_exact(0.0), -1.0, &opts).unwrap();
    assert!(max_abs_diff(s.y(), &osc_exact(-1.0)) < 1e-13);
    s.set_t_end(-3.0).unwrap();
    s.restart(&mut osc, -1.0, [0.0, 2.0]).unwrap();
    assert_eq!(s.interpolate(-1.0), [0.0, 2.0]);
    let mut sys = osc;
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {}
    let ex = osc_exact(-2.0);
    assert!(max_abs_diff(s.y(), &[2.0 * ex[0], 2.0 * ex[1]]) < 1e-12);
}

// ------------------------------------------------------------------------------------
// Errors
// ------------------------------------------------------------------------------------

#[test]
fn invalid_options_name_the_field() {
    let d = Options::default();
    let cases: Vec<(&str, Options)> = vec![
        ("rtol", Options { rtol: 0.0, ..d }),
        (
            "rtol",
            Options {
                rtol: f64::NAN,
                ..d
            },
        ),
        (
            "rtol",
            Options {
                rtol: f64::INFINITY,
                ..d
            },
        ),
        ("atol", Options { atol: -1.0, ..d }),
        (
            "atol",
            Options {
                atol: f64::INFINITY,
                ..d
            },
        ),
        (
            "h_init",
            Options {
                h_init: Some(0.0),
                ..d
            },
        ),
        (
            "h_init",
            Options {
                h_init: Some(f64::NAN),
                ..d
            },
        ),
        ("h_max", Options { h_max: 0.0, ..d }),
        (
            "h_max",
            Options {
                h_max: f64::NAN,
                ..d
            },
        ),
        ("max_steps", Options { max_steps: 0, ..d }),
        ("safety", Options { safety: 0.0, ..d }),
        ("safety", Options { safety: 1.5, ..d }),
        ("fac_min", Options { fac_min: 0.0, ..d }),
        ("fac_min", Options { fac_min: 2.0, ..d }),
        ("fac_max", Options { fac_max: 0.5, ..d }),
        (
            "fac_max",
            Options {
                fac_max: f64::INFINITY,
                ..d
            },
        ),
        (
            "fixed_step",
            Options {
                fixed_step: Some(-0.1),
                ..d
            },
        ),
    ];
    assert!(d.validate().is_ok());
    for (field, o) in cases {
        match o.validate() {
            Err(OdeError::InvalidOption { field: f, reason }) => {
                assert_eq!(f, field, "{o:?}");
                assert!(!reason.is_empty());
            }
            other => panic!("{field}: expected InvalidOption, got {other:?}"),
        }
        let r = Dop853::new(&mut osc, 0.0, [0.0, 1.0], 1.0, &o);
        assert!(matches!(r, Err(OdeError::InvalidOption { field: f, .. }) if f == field));
    }
    let msg = Options { atol: -1.0, ..d }
        .validate()
        .unwrap_err()
        .to_string();
    assert!(msg.contains("atol"), "{msg}");
}

#[test]
fn invalid_interval_and_non_finite_start() {
    let d = Options::default();
    assert!(matches!(
        Dop853::new(&mut osc, f64::NAN, [0.0, 1.0], 1.0, &d),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        Dop853::new(&mut osc, 0.0, [0.0, 1.0], f64::INFINITY, &d),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        Dop853::new(&mut osc, 0.0, [f64::NAN, 1.0], 1.0, &d),
        Err(OdeError::NonFinite { t }) if t == 0.0
    ));
    let mut bad = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = f64::NAN;
    assert!(matches!(
        Dop853::new(&mut bad, 0.0, [1.0], 1.0, &d),
        Err(OdeError::NonFinite { .. })
    ));
}

#[test]
fn blow_up_gives_error_not_hang() {
    // y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1.
    for opts in [Options::default(), tol(1e-6, 1e-6)] {
        let mut calls = 0usize;
        let mut sys = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            calls += 1;
            dy[0] = y[0] * y[0];
        };
        let r = run_to_end(&mut sys, 0.0, [1.0], 2.0, &opts);
        match r {
            Err(OdeError::StepSizeTooSmall { t, .. }) => assert!((t - 1.0).abs() < 1e-6, "{t}"),
            Err(e) => panic!("unexpected error kind {e:?}"),
            Ok(s) => panic!("blow-up integrated to {} with y = {:?}", s.t(), s.y()),
        }
        assert!(calls < 100_000, "{calls} evaluations");
    }
    // Backward blow-up: y' = -y^2 from 0 to -2, y = 1/(1+t), singular at t = -1.
    let mut sys = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0] * y[0];
    let r = run_to_end(&mut sys, 0.0, [1.0], -2.0, &Options::default());
    assert!(matches!(r, Err(OdeError::StepSizeTooSmall { t, .. }) if (t + 1.0).abs() < 1e-6));
}

#[test]
fn non_finite_rhs_mid_way() {
    // f becomes NaN for t > 1 (adaptive: rejected, shrinks, then StepSizeTooSmall).
    let mut sys = |t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
        dy[0] = if t > 1.0 { f64::NAN } else { -y[0] };
    };
    let r = run_to_end(&mut sys, 0.0, [1.0], 2.0, &Options::default());
    assert!(matches!(r, Err(OdeError::StepSizeTooSmall { .. })), "{r:?}");
    // Fixed step: immediately NonFinite.
    let r = run_to_end(&mut sys, 0.0, [1.0], 2.0, &fixed(0.3));
    assert!(
        matches!(r, Err(OdeError::NonFinite { t }) if t > 1.0),
        "{r:?}"
    );
}

#[test]
fn too_many_steps() {
    let opts = Options {
        max_steps: 10,
        ..Options::default()
    };
    let r = run_to_end(&mut osc, 0.0, [0.0, 1.0], 1000.0, &opts);
    match r {
        Err(OdeError::TooManySteps { steps, t }) => {
            assert_eq!(steps, 10);
            assert!(t > 0.0 && t < 1000.0);
        }
        other => panic!("{other:?}"),
    }
}
