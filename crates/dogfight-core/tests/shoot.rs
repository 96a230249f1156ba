//! The boundary-value solver of the standard model (solve/shoot): the dual-number
//! right-hand side against the f64 path and finite differences, the exact sensitivities
//! against finite differences of the shooting map, recovery of Runs 1-4 from their 10 s
//! starts, classified failures, and rotation/translation invariance.

mod common;

use common::Rng;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Model, Standard};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use dogfight_core::solve::shoot::ad::standard_rates;
use dogfight_core::solve::shoot::dual::Dual;
use dogfight_core::solve::shoot::{wrap, ShootOptions, Shooter, SolveError, NX};
use dogfight_core::{GameParams, Player, TerminalParams};

fn model() -> Standard {
    Standard::new(&GameParams::default())
}

/// The start of the 10 s backward path of terminal parameters `s`.
fn start_of(s: [f64; 7], duration: f64) -> [[f64; 6]; 2] {
    let t = TerminalParams::new(s).terminal_state(5000.0);
    let o = BackwardOptions {
        record: Record::Ends,
        ..Default::default()
    };
    let p = BackwardProblem::new(model(), t, 5000.0, duration, o).unwrap();
    let sol = backward::solve(&p);
    assert_eq!(sol.stop, Stop::Completed);
    [sol.start.y[0], sol.start.y[2]]
}

#[test]
fn dual_rates_agree_with_the_f64_path_and_finite_differences() {
    let m = model();
    let mut rng = Rng::new(7);
    for case in 0..200 {
        let who = if case % 2 == 0 {
            Player::Pursuer
        } else {
            Player::Evader
        };
        let x = [
            rng.uniform(-1e4, 1e4),
            rng.uniform(-1e4, 1e4),
            rng.uniform(-1e4, 1e4),
            rng.uniform(300.0, 1500.0),
            rng.uniform(-1.2, 1.2),
            rng.uniform(-3.0, 3.0),
        ];
        let mut l = [0.0; 6];
        for v in &mut l {
            *v = rng.uniform(-1e-3, 1e-3);
        }
        if case % 10 == 0 {
            // t_f: the control costates vanish (limit of the controls).
            l[3] = 0.0;
            l[4] = 0.0;
            l[5] = 0.0;
        }
        let branch = match case % 3 {
            0 => None,
            1 => Some(true),
            _ => Some(false),
        };
        let (f, g) = m.minimax_rates(who, &x, &l, branch);
        // |C_L| from the speed rate (Eq. 3-17); skip the unphysical interior lifts far
        // beyond C_Lmax, where the finite differences lose their accuracy.
        let ac = &m.aircraft[who.index()];
        let cd = (ac.k_t - m.g * x[4].sin() - f[3]) / (ac.k_d * x[3] * x[3]);
        let cl = ((cd - ac.k_0) / ac.k_i).max(0.0).sqrt();
        let smooth = cl <= 2.0 * ac.cl_max;
        let z: Vec<f64> = x.iter().chain(&l).copied().collect();
        let seeded = |dir: usize, h: f64| -> ([Dual<1>; 6], [Dual<1>; 6]) {
            let mk = |j: usize| Dual {
                re: z[j] + if j == dir { h } else { 0.0 },
                eps: [if j == dir { 1.0 } else { 0.0 }],
            };
            (
                core::array::from_fn(mk),
                core::array::from_fn(|j| mk(j + 6)),
            )
        };
        let (xd, ld) = seeded(99, 0.0);
        let (fd, gd) = standard_rates(&m, who, &xd, &ld, branch);
        for j in 0..6 {
            let tol = 1e-13 * (1.0 + f[j].abs());
            assert!((fd[j].re - f[j]).abs() <= tol, "case {case} f[{j}]");
            let tol = 1e-13 * (1e-3 + g[j].abs());
            assert!((gd[j].re - g[j]).abs() <= tol, "case {case} g[{j}]");
        }
        if case % 10 == 0 || !smooth {
            continue; // the limit is not differentiable in the control costates themselves
        }
        // Derivatives along each of the 12 directions against central differences.
        for (dir, zd) in z.iter().enumerate().skip(3) {
            let h = 1e-5 * zd.abs().max(if dir >= 6 { 1e-4 } else { 1.0 });
            let (xa, la) = seeded(dir, h);
            let (xb, lb) = seeded(dir, -h);
            let (fa, ga) = standard_rates(&m, who, &xa, &la, branch);
            let (fb, gb) = standard_rates(&m, who, &xb, &lb, branch);
            let (xc, lc) = seeded(dir, 0.0);
            let (fc, gc) = standard_rates(&m, who, &xc, &lc, branch);
            for j in 0..6 {
                for (a, b, c) in [(fa[j], fb[j], fc[j]), (ga[j], gb[j], gc[j])] {
                    let fdiff = (a.re - b.re) / (2.0 * h);
                    let scale = fdiff.abs().max(c.eps[0].abs()).max(1e-9);
                    assert!(
                        (fdiff - c.eps[0]).abs()
                            <= 1e-5 * scale + 1e-14 * (a.re.abs() + b.re.abs() + 1e-3) / h,
                        "case {case} dir {dir} comp {j}: fd {fdiff} ad {}",
                        c.eps[0]
                    );
                }
            }
        }
    }
}

fn close_to(got: &[f64; 7], want: &[f64; 7], tol: f64) -> bool {
    (0..7).all(|k| {
        let d = if k == 3 || k == 6 {
            wrap(got[k] - want[k])
        } else {
            got[k] - want[k]
        };
        d.abs() <= tol
    })
}

#[test]
fn thesis_runs_are_recovered_from_their_10_s_starts() {
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    for (run, s) in THESIS_RUNS.iter().enumerate() {
        let start = start_of(*s, 10.0);
        let x: [f64; 8] = core::array::from_fn(|k| if k < 7 { s[k] } else { 10.0 });
        let folds = shooter.count_folds(&x).unwrap();
        let e = if run == 2 {
            // Run 3's 10 s extremal has passed a fold of the field of extremals (det of the
            // shooting Jacobian changes sign near 9.7 s): the cold solve finds the fold-free
            // extremal through the same start (T ~ 10.012 s), a different, exact one, and
            // the thesis extremal is recovered from a start near it.
            assert_eq!(folds, 1, "run 3 folds");
            let cold = shooter.solve(&start).unwrap();
            assert_eq!(cold.folds, Some(0));
            assert!(cold.residual <= 1e-8 && cold.verification.unwrap().passed);
            assert!(!close_to(&cold.terminal.to_array(), s, 1e-3));
            assert!((cold.duration - 10.0).abs() > 1e-3);
            let mut near = x;
            for v in near.iter_mut() {
                *v *= 1.0 + 1e-3;
            }
            shooter.solve_from(&start, &near).unwrap()
        } else {
            assert_eq!(folds, 0, "run {} folds", run + 1);
            shooter
                .solve(&start)
                .unwrap_or_else(|err| panic!("run {}: {err}", run + 1))
        };
        let got = e.terminal.to_array();
        for k in 0..7 {
            let d = if k == 3 || k == 6 {
                wrap(got[k] - s[k])
            } else {
                got[k] - s[k]
            };
            assert!(
                d.abs() <= 1e-6,
                "run {} S{}: {} vs {}",
                run + 1,
                k + 1,
                got[k],
                s[k]
            );
        }
        assert!(
            (e.duration - 10.0).abs() <= 1e-6,
            "run {} T {}",
            run + 1,
            e.duration
        );
        assert!(e.residual <= 1e-8);
        let v = e.verification.expect("verified");
        assert!(v.passed, "run {}: {v:?}", run + 1);
        eprintln!(
            "run {}: {} iterations, {:?}, residual {:.2e}, folds {:?}, capture error {:.2e}",
            run + 1,
            e.iterations,
            e.method,
            e.residual,
            e.folds,
            v.capture_time_error
        );
    }
}

#[test]
fn sensitivities_match_finite_differences_of_the_shooting_map() {
    let mut o = ShootOptions::default();
    o.ode.rtol = 1e-12;
    o.ode.atol = 1e-12;
    let shooter = Shooter::new(model(), 5000.0, o).unwrap();
    for (run, s) in THESIS_RUNS.iter().enumerate() {
        let start = start_of(*s, 10.0);
        let target = shooter.target(&start).unwrap();
        // A point off the solution, so that the residual is not zero.
        let x: [f64; NX] = core::array::from_fn(|k| if k < 7 { s[k] * 1.01 + 0.002 } else { 8.5 });
        let (_, jac) = shooter.evaluate(&target, &x, true).unwrap();
        let jac = jac.unwrap();
        for k in 0..NX {
            let h = 1e-5 * x[k].abs().max(0.1);
            let mut a = x;
            a[k] += h;
            let mut b = x;
            b[k] -= h;
            let fa = shooter.evaluate(&target, &a, false).unwrap().0;
            let fb = shooter.evaluate(&target, &b, false).unwrap().0;
            let col_scale = (0..NX).fold(0.0f64, |m, i| m.max(jac[i][k].abs()));
            for i in 0..NX {
                let fd = (fa[i] - fb[i]) / (2.0 * h);
                assert!(
                    (fd - jac[i][k]).abs() <= 1e-5 * col_scale,
                    "run {} d f{i} / d x{k}: fd {fd} exact {}",
                    run + 1,
                    jac[i][k]
                );
            }
        }
    }
}

#[test]
fn rotated_and_translated_starts_give_the_same_extremal() {
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    let s = THESIS_RUNS[3];
    let start = start_of(s, 6.0);
    let base = shooter.solve(&start).unwrap();
    let (ang, shift) = (2.1_f64, [1.0e4, -3.0e3, 2.5e3]);
    let moved = start.map(|x| {
        let p = dogfight_core::game::rotate_z(&[x[0], x[1], x[2]], ang);
        [
            p[0] + shift[0],
            p[1] + shift[1],
            p[2] + shift[2],
            x[3],
            x[4],
            x[5] + ang,
        ]
    });
    let e = shooter.solve(&moved).unwrap();
    assert!(close_to(
        &e.terminal.to_array(),
        &base.terminal.to_array(),
        1e-7
    ));
    assert!((e.duration - base.duration).abs() <= 1e-7);
    assert!((base.duration - 6.0).abs() <= 1e-6);
}

#[test]
fn impossible_starts_give_classified_answers_quickly() {
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    let t0 = std::time::Instant::now();
    // Inside the sphere.
    let inside = [
        [0.0, 0.0, 0.0, 900.0, 0.0, 0.0],
        [3000.0, 0.0, 0.0, 800.0, 0.0, 0.0],
    ];
    assert!(matches!(
        shooter.solve(&inside),
        Err(SolveError::StartInsideSphere { .. })
    ));
    // A fast evader far ahead, flying away: no capture.
    let away = [
        [0.0, 0.0, 0.0, 600.0, 0.0, 0.0],
        [30000.0, 0.0, 0.0, 1290.0, 0.0, 0.0],
    ];
    let err = shooter.solve(&away).unwrap_err();
    assert_eq!(err.reason(), "no_capture", "{err}");
    // Bad input: non-finite, vertical flight, negative speed.
    for bad in [f64::NAN, f64::INFINITY] {
        let mut x = away;
        x[1][2] = bad;
        assert_eq!(shooter.solve(&x).unwrap_err().reason(), "invalid_input");
    }
    let mut x = away;
    x[0][4] = 1.6;
    assert_eq!(shooter.solve(&x).unwrap_err().reason(), "invalid_input");
    x[0][4] = 0.0;
    x[0][3] = -5.0;
    assert_eq!(shooter.solve(&x).unwrap_err().reason(), "invalid_input");
    // A tight time bound is honoured with a classified answer.
    let mut quick = shooter.clone();
    quick.options_mut().max_time = std::time::Duration::from_millis(1);
    let start = start_of(THESIS_RUNS[1], 10.0);
    match quick.solve(&start) {
        Ok(e) => assert!(e.residual <= 1e-8),
        Err(e) => assert!(
            ["time_limit", "no_convergence", "no_capture"].contains(&e.reason()),
            "{e}"
        ),
    }
    assert!(t0.elapsed().as_secs_f64() < 20.0);
}

#[test]
fn optimal_vs_optimal_captures_at_the_solved_time() {
    use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, Outcome};
    use dogfight_core::strategy::optimal::Optimal;
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    for (run, s) in THESIS_RUNS.iter().enumerate() {
        let start = start_of(*s, 10.0);
        let e = shooter.solve(&start).unwrap();
        let opts = EngageOptions {
            dt: 0.01,
            max_time: e.duration + 2.0,
            ..EngageOptions::default()
        };
        let ep = EngageProblem::from_states(model(), start, 5000.0, opts).unwrap();
        let (mut p, mut q) = (Optimal::new(), Optimal::new());
        let t0 = std::time::Instant::now();
        let sol = simulate(&ep, &mut p, &mut q);
        let wall = t0.elapsed().as_secs_f64();
        assert_eq!(sol.outcome, Outcome::Captured, "run {}", run + 1);
        let tc = sol.capture_time.unwrap();
        eprintln!(
            "run {}: T {:.6} capture {:.6} ({:+.2e}); pursuer {:?}, evader {:?}; {:.3} s wall",
            run + 1,
            e.duration,
            tc,
            tc - e.duration,
            p.stats,
            q.stats,
            wall
        );
        assert!(
            (tc - e.duration).abs() <= 0.01,
            "run {}: {tc} vs {}",
            run + 1,
            e.duration
        );
        assert_eq!(p.stats.fallback + q.stats.fallback, 0, "run {}", run + 1);
    }
}

#[test]
fn random_starts_are_solved_with_the_right_duration() {
    use dogfight_core::solve::shoot::study::{draw, solve_case, StartRange};
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    let d = draw(&model(), 5000.0, &StartRange::default(), 60, 2026);
    assert_eq!(d.cases.len(), 60);
    let mut right = 0;
    let mut regular = 0;
    for (i, c) in d.cases.iter().enumerate() {
        let r = solve_case(&shooter, c);
        if r.drawn_folds == Some(0) {
            regular += 1;
            right += usize::from(r.right);
        }
        eprintln!(
            "case {i}: T {:.3} folds {:?} right {} {:.3} s {:?}",
            c.duration,
            r.drawn_folds,
            r.right,
            r.seconds,
            r.result
                .as_ref()
                .map(|e| (e.duration, e.iterations, e.method))
                .map_err(|e| e.reason())
        );
    }
    eprintln!(
        "rejected {}; right {right} of {regular} fold-free",
        d.rejected
    );
    assert!(
        right as f64 >= 0.95 * regular as f64,
        "{right} of {regular}"
    );
}
