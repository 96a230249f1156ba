//! Event location and restarts.

use super::*;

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
