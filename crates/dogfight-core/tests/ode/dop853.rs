//! The stepper: convergence order, dense output, adaptive step control and work counts.

use super::*;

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
