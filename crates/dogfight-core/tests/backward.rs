//! Backward minimax paths: invariants along the thesis's Runs 1-4, the vectogram closed form,
//! the capture-sphere pitfall, and the game's symmetries.

mod common;

use common::rel;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Model, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::{
    solve, BackwardOptions, BackwardProblem, BackwardSolution, Record, Stop,
};
use dogfight_core::{Error, Flight, GameParams, Player, TerminalParams, TerminalState};

fn run_terminal(i: usize) -> TerminalState {
    TerminalParams::new(THESIS_RUNS[i]).terminal_state(5000.0)
}

fn solve_model<const N: usize, M: Model<N>>(
    model: M,
    terminal: TerminalState,
    duration: f64,
    options: BackwardOptions,
) -> (BackwardProblem<M, N>, BackwardSolution<N>) {
    let p = BackwardProblem::new(model, terminal, 5000.0, duration, options).expect("valid");
    let s = solve(&p);
    (p, s)
}

fn check_invariants<const N: usize>(name: &str, run: usize, sol: &BackwardSolution<N>) {
    let inv = sol.invariants;
    assert!(
        inv.hamiltonian_max_abs <= 1e-8,
        "{name} run {run}: max |H| = {:e}",
        inv.hamiltonian_max_abs
    );
    assert!(
        inv.pursuer_hamiltonian_drift <= 1e-8 && inv.evader_hamiltonian_drift <= 1e-8,
        "{name} run {run}: H_P drift {:e}, H_E drift {:e}",
        inv.pursuer_hamiltonian_drift,
        inv.evader_hamiltonian_drift
    );
    // Also pointwise along every recorded sample, not only the tracker's summary.
    for s in &sol.samples {
        assert!(
            s.hamiltonian().abs() <= 1e-8,
            "{name} run {run}: H = {:e} at t = {}",
            s.hamiltonian(),
            s.t
        );
    }
}

#[test]
fn standard_runs_keep_hamiltonian_invariants() {
    let p = GameParams::default();
    for run in 0..4 {
        let (_, sol) = solve_model(
            Standard::new(&p),
            run_terminal(run),
            10.0,
            Default::default(),
        );
        assert_eq!(sol.stop, Stop::Completed, "run {}", run + 1);
        assert!((sol.duration - 10.0).abs() < 1e-12);
        check_invariants("standard", run + 1, &sol);
        // The Hamiltonian parts are not trivially constant: H_P(t_f) = -(r.v_P)/(r.v) etc.
        assert!(sol.terminal.h_p.abs() > 1.0);
    }
}

#[test]
fn zero_g_runs_keep_hamiltonian_invariants() {
    let p = GameParams::default();
    for run in 0..4 {
        let t = run_terminal(run);
        let (_, sol) = solve_model(ZeroG::from_terminal(&p, &t), t, 10.0, Default::default());
        assert_eq!(sol.stop, Stop::Completed, "run {}", run + 1);
        check_invariants("zero-g", run + 1, &sol);
    }
}

#[test]
fn vectogram_runs_keep_invariants_and_closed_form() {
    let p = GameParams::default();
    for run in 0..4 {
        let t = run_terminal(run);
        let model = Vectogram::from_terminal(&p, &t);
        let opts = BackwardOptions {
            through_capture_sphere: true,
            ..Default::default()
        };
        let (_, sol) = solve_model(model.clone(), t, 10.0, opts);
        assert_eq!(sol.stop, Stop::Completed);
        check_invariants("vectogram", run + 1, &sol);
        // Eqs (6-79)..(6-87): constant controls l = m = r(t_f)/R, quadratic positions.
        let r = t.relative_position();
        let l = [r[0] / 5000.0, r[1] / 5000.0, r[2] / 5000.0];
        for s in &sol.samples {
            let dt = s.t; // t - t_f
            for who in Player::BOTH {
                let f = model.force[who.index()];
                let k0 = t.flight(who).kinematics();
                let x = s.state(who);
                for i in 0..3 {
                    let v = k0.vel[i] + f * l[i] * dt;
                    let pos = k0.pos[i] + k0.vel[i] * dt + 0.5 * f * l[i] * dt * dt;
                    assert!(rel(x[3 + i], v, 1e3) < 1e-9, "run {} {who} v{i}", run + 1);
                    assert!(rel(x[i], pos, 5e3) < 1e-9, "run {} {who} x{i}", run + 1);
                }
            }
        }
    }
}

/// Range of the vectogram closed form at backward time s (Eqs 6-90..6-93).
fn vectogram_range(t: &TerminalState, d: f64, s: f64) -> f64 {
    let r = t.relative_position();
    let v = t.relative_velocity();
    let a = 1.0 - d * s * s / (2.0 * 5000.0);
    let q: Vec<f64> = (0..3).map(|i| r[i] * a - v[i] * s).collect();
    q.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Run 1 of the vectogram model re-enters the capture sphere after about 5.8 s of backward
/// time (the faster pursuer's F is larger): the path beyond is no solution and is reported.
#[test]
fn vectogram_run1_reports_reentry_into_capture_sphere() {
    let p = GameParams::default();
    let t = run_terminal(0);
    let model = Vectogram::from_terminal(&p, &t);
    let d = model.force[0] - model.force[1];
    // The analytic time: the root of |r(s)| = R after s = 0, by bisection on the closed form.
    let (mut lo, mut hi) = (1.0, 9.0);
    assert!(vectogram_range(&t, d, lo) > 5000.0 && vectogram_range(&t, d, hi) < 5000.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if vectogram_range(&t, d, mid) > 5000.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let (_, sol) = solve_model(model.clone(), t, 10.0, Default::default());
    assert_eq!(sol.stop, Stop::EnteredCaptureSphere);
    assert!(
        (sol.duration - lo).abs() < 1e-8,
        "{} vs {}",
        sol.duration,
        lo
    );
    // With the check off the path goes on, and the entry time is still reported.
    let opts = BackwardOptions {
        through_capture_sphere: true,
        ..Default::default()
    };
    let (_, sol) = solve_model(model, t, 10.0, opts);
    assert_eq!(sol.stop, Stop::Completed);
    let entered = sol.entered_capture_sphere.expect("entry reported");
    assert!((-entered - lo).abs() < 1e-8);
}

fn flight_close(a: &Flight, b: &Flight, tol: f64) -> bool {
    let scale = 1e4;
    (0..3).all(|i| (a.pos[i] - b.pos[i]).abs() <= tol * scale)
        && (a.speed - b.speed).abs() <= tol * 1e3
        && (a.gamma - b.gamma).abs() <= tol
        && angle_diff(a.chi, b.chi) <= tol
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

fn mirror_y(f: &Flight) -> Flight {
    Flight {
        pos: [f.pos[0], -f.pos[1], f.pos[2]],
        chi: -f.chi,
        ..*f
    }
}

fn symmetry_checks<const N: usize, M: Model<N>>(make: impl Fn(&TerminalState) -> M) {
    let opts = BackwardOptions {
        record: Record::Every(0.5),
        through_capture_sphere: true,
        ..Default::default()
    };
    for run in [1usize, 2, 3] {
        let s = THESIS_RUNS[run];
        let t = TerminalParams::new(s).terminal_state(5000.0);
        let (p, base) = solve_model(make(&t), t, 8.0, opts);
        // Mirror: negating S4 and S7 mirrors the path in y.
        let mut sm = s;
        sm[3] = -sm[3];
        sm[6] = -sm[6];
        let tm = TerminalParams::new(sm).terminal_state(5000.0);
        let (pm, mirrored) = solve_model(make(&tm), tm, 8.0, opts);
        assert_eq!(base.samples.len(), mirrored.samples.len());
        for (a, b) in base.samples.iter().zip(&mirrored.samples) {
            for who in Player::BOTH {
                let fa = p.model().flight(who, a.state(who));
                let fb = pm.model().flight(who, b.state(who));
                assert!(
                    flight_close(&mirror_y(&fa), &fb, 1e-9),
                    "{} run {} mirror at t={}: {fa:?} vs {fb:?}",
                    M::NAME,
                    run + 1,
                    a.t
                );
            }
        }
        // Rotation about the vertical and translation: the same path, moved.
        let (angle, shift) = (2.1, [12_345.0, -6_789.0, 3_000.0]);
        let tr = t.rotated_translated(angle, shift);
        let (pr, moved) = solve_model(make(&tr), tr, 8.0, opts);
        assert_eq!(base.samples.len(), moved.samples.len());
        for (a, b) in base.samples.iter().zip(&moved.samples) {
            for who in Player::BOTH {
                let fa = p.model().flight(who, a.state(who));
                let fb = pr.model().flight(who, b.state(who));
                let pos = dogfight_core::geom::rotate_z(&fa.pos, angle);
                let expect = Flight {
                    pos: [pos[0] + shift[0], pos[1] + shift[1], pos[2] + shift[2]],
                    chi: fa.chi + angle,
                    ..fa
                };
                assert!(
                    flight_close(&expect, &fb, 1e-7),
                    "{} run {} rotation at t={}: {expect:?} vs {fb:?}",
                    M::NAME,
                    run + 1,
                    a.t
                );
            }
        }
    }
}

#[test]
fn standard_symmetries() {
    let p = GameParams::default();
    symmetry_checks(|_| Standard::new(&p));
}

#[test]
fn zero_g_symmetries() {
    let p = GameParams::default();
    symmetry_checks(|t| ZeroG::from_terminal(&p, t));
}

#[test]
fn vectogram_symmetries() {
    let p = GameParams::default();
    symmetry_checks(|t| Vectogram::from_terminal(&p, t));
}

#[test]
fn bad_problems_are_rejected_with_named_fields() {
    let p = GameParams::default();
    let m = Standard::new(&p);
    let ok = run_terminal(0);
    let err = |t: TerminalState, d: f64| {
        BackwardProblem::new(m.clone(), t, 5000.0, d, Default::default()).unwrap_err()
    };
    // Non-closing: evader faster straight ahead.
    let mut s = THESIS_RUNS[0];
    s[4] = 1300.0;
    assert!(matches!(
        err(TerminalParams::new(s).terminal_state(5000.0), 10.0),
        Error::NotClosing { .. }
    ));
    // Off the sphere.
    let mut off = ok;
    off.evader.pos[0] += 1.0;
    assert!(err(off, 10.0).to_string().starts_with("terminal:"));
    // Bad durations.
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(err(ok, d).to_string().starts_with("duration:"));
    }
    // Vertical flight and non-positive speed.
    let mut v = ok;
    v.evader.gamma = std::f64::consts::FRAC_PI_2;
    assert!(err(v, 10.0).to_string().starts_with("evader.gamma:"));
    let mut v = ok;
    v.pursuer.speed = 0.0;
    assert!(err(v, 10.0).to_string().starts_with("pursuer.speed:"));
    // Terminal parameters.
    let mut s = THESIS_RUNS[0];
    s[1] = f64::NAN;
    assert!(TerminalParams::new(s)
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("terminal.s2:"));
}

#[test]
fn exact_tail_chase_is_singular_for_the_standard_model_limit() {
    // S2 = S3 = S4 = S6 = S7 = 0: the first-order limit leaves the bank angle 0/0 but the
    // lift magnitude 0 (Ch. IV end): the controls are defined (C_L = 0) and the path is the
    // tail chase pulled down by gravity; zero-g stays on the singular arc C_L = 0 (Eq. 5-50).
    let p = GameParams::default();
    let t = TerminalParams::new([1200.0, 0.0, 0.0, 0.0, 1100.0, 0.0, 0.0]).terminal_state(5000.0);
    let (_, sol) = solve_model(ZeroG::from_terminal(&p, &t), t, 5.0, Default::default());
    for s in &sol.samples {
        for c in s.controls {
            assert_eq!(c, dogfight_core::Control::Lift { cl: 0.0, mu: 0.0 });
        }
    }
    // Straight flight: positions linear in time.
    let last = sol.start;
    assert!((last.state(Player::Pursuer)[0] + 1200.0 * 5.0).abs() < 1e-6);
}

/// The standard model's lift saturates with a kink; the solver locates each switch and
/// restarts there with the branch of the law fixed in between, so no step straddles it.
/// The switch points are on the path, and the path agrees with a much tighter integration.
#[test]
fn lift_saturation_switches_are_located_and_accurate() {
    let p = GameParams::default();
    let t = run_terminal(0);
    let m = Standard::new(&p);
    let (_, sol) = solve_model(m.clone(), t, 10.0, Default::default());
    for who in Player::BOTH {
        let g: Vec<f64> = sol
            .samples
            .iter()
            .map(|s| m.control_switch(who, s.state(who), s.costate(who)).unwrap())
            .collect();
        // Interior near t_f, saturated at the start (Ch. IV: "the coefficients of lift remained
        // at their maxima ... unless a tail-chase situation was being approached").
        assert!(g[5] < 0.0 && *g.last().unwrap() > 0.0, "{who}");
        let scale = g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let closest = g.iter().fold(f64::INFINITY, |a, b| a.min(b.abs()));
        assert!(
            closest <= 1e-9 * scale,
            "{who}: no sample on the switch ({closest:e})"
        );
    }
    let mut tight = BackwardOptions::default();
    tight.ode.rtol = 1e-13;
    tight.ode.atol = 1e-15;
    let (_, reference) = solve_model(m.clone(), t, 10.0, tight);
    for who in Player::BOTH {
        let a = m.flight(who, sol.start.state(who));
        let b = m.flight(who, reference.start.state(who));
        for i in 0..3 {
            assert!(
                (a.pos[i] - b.pos[i]).abs() < 1e-5,
                "{who} pos {i}: {} vs {}",
                a.pos[i],
                b.pos[i]
            );
        }
    }
    assert!(
        sol.stats.n_rejected < sol.stats.n_accepted,
        "{:?}",
        sol.stats
    );
}
