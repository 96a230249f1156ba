//! The boundary-value solver of the standard model (solve/shoot): the dual-number
//! right-hand side (the same generic code as the f64 one) against the f64 values and finite
//! differences, the exact sensitivities
//! against finite differences of the shooting map, recovery of Runs 1-4 from their 10 s
//! starts, classified failures, and rotation/translation invariance.

mod common;

use common::Rng;
use dogfight_core::ad::Dual;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::geom::wrap_angle as wrap;
use dogfight_core::model::{Model, Standard};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use dogfight_core::solve::shoot::{
    saddle_index, Budget, Extremal, Method, ShootOptions, Shooter, SolveError, Termination,
};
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
        // One code path (Standard::minimax_rates_of): the dual values are the f64 ones,
        // bit for bit.
        let (xd, ld) = seeded(99, 0.0);
        let (fd, gd) = m.minimax_rates_of(who, &xd, &ld, branch);
        for j in 0..6 {
            assert_eq!(fd[j].re.to_bits(), f[j].to_bits(), "case {case} f[{j}]");
            assert_eq!(gd[j].re.to_bits(), g[j].to_bits(), "case {case} g[{j}]");
        }
        if case % 10 == 0 || !smooth {
            continue; // the limit is not differentiable in the control costates themselves
        }
        // Derivatives along each of the 12 directions against central differences.
        for (dir, zd) in z.iter().enumerate().skip(3) {
            let h = 1e-5 * zd.abs().max(if dir >= 6 { 1e-4 } else { 1.0 });
            let (xa, la) = seeded(dir, h);
            let (xb, lb) = seeded(dir, -h);
            let (fa, ga) = m.minimax_rates_of(who, &xa, &la, branch);
            let (fb, gb) = m.minimax_rates_of(who, &xb, &lb, branch);
            let (xc, lc) = seeded(dir, 0.0);
            let (fc, gc) = m.minimax_rates_of(who, &xc, &lc, branch);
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

fn same(a: &Extremal, b: &Extremal) -> bool {
    close_to(&a.terminal.to_array(), &b.terminal.to_array(), 1e-6)
        && (a.duration - b.duration).abs() <= 1e-6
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
            // extremal through the same start (T ~ 10.012 s), a different, exact one;
            // solve_all lists the thesis extremal too, reached by branch switching at the
            // fold from the fold-free one (and it is recovered from a start near it).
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
            let warm = shooter.solve_from(&start, &near).unwrap();
            assert!(close_to(&warm.terminal.to_array(), s, 1e-6));
            let all = shooter.solve_all(&start).unwrap();
            assert!(all.len() >= 2, "{} extremals", all.len());
            assert!(
                all.iter().any(|e| same(e, &cold)),
                "the fold-free one is listed"
            );
            let thesis: Vec<_> = all
                .iter()
                .filter(|e| {
                    close_to(&e.terminal.to_array(), s, 1e-6) && (e.duration - 10.0).abs() <= 1e-6
                })
                .collect();
            assert_eq!(
                thesis.len(),
                1,
                "the thesis extremal is listed once: {all:?}"
            );
            assert_eq!(thesis[0].folds, Some(1));
            assert_eq!(thesis[0].method, Method::Branch);
            assert_eq!(saddle_index(&all).map(|k| same(&all[k], &cold)), Some(true));
            thesis[0].clone()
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
fn rotated_and_translated_starts_give_the_same_extremal() {
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    let s = THESIS_RUNS[3];
    let start = start_of(s, 6.0);
    let base = shooter.solve(&start).unwrap();
    let (ang, shift) = (2.1_f64, [1.0e4, -3.0e3, 2.5e3]);
    let moved = start.map(|x| {
        let p = dogfight_core::geom::rotate_z(&[x[0], x[1], x[2]], ang);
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
    // A tight budget is honoured with a classified answer that says why each stage
    // stopped.
    let mut quick = shooter.clone();
    quick.options_mut().budget = Budget {
        max_iterations: 3,
        max_evaluations: 1000,
    };
    let start = start_of(THESIS_RUNS[1], 10.0);
    // (Run 2's start has no vectogram time-to-go, so the failure is classified as
    // no_capture.)
    let err = quick.solve(&start).unwrap_err();
    assert!(
        ["no_convergence", "no_capture"].contains(&err.reason()),
        "{err}"
    );
    let search = err.search().expect("a search record");
    assert!(!search.stages.is_empty() && !search.deadline);
    assert!(search.iterations >= 3, "{search:?}");
    assert!(
        search.stages.iter().any(|s| s.termination.bounded()),
        "{search:?}"
    );
    let mut few = shooter.clone();
    few.options_mut().budget = Budget {
        max_iterations: 120,
        max_evaluations: 5,
    };
    let err = few.solve(&start).unwrap_err();
    let search = err.search().expect("a search record");
    assert!(
        search
            .stages
            .iter()
            .any(|s| s.termination == Termination::MaxEvaluations),
        "{search:?}"
    );
    // A deadline that has passed ends the solve as such, with what was found.
    let mut late = shooter.clone();
    late.options_mut().deadline = Some(std::time::Duration::ZERO);
    match late.solve_all(&start) {
        Err(SolveError::Deadline { search, found, .. }) => {
            assert!(search.deadline && found.is_empty(), "{search:?}");
        }
        other => panic!("{other:?}"),
    }
    // A generous deadline changes nothing.
    let mut roomy = shooter.clone();
    roomy.options_mut().deadline = Some(std::time::Duration::from_secs(3600));
    assert_eq!(roomy.solve_all(&start), shooter.solve_all(&start));
    assert!(t0.elapsed().as_secs_f64() < 60.0);
}

#[test]
fn optimal_vs_optimal_captures_at_the_solved_time() {
    use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, Outcome};
    use dogfight_core::solve::optimal::Optimal;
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

/// The pursuer's start after `duration` s of backward flight from the reply family's
/// terminal state (solve/shoot/jacobi.rs) at parameters `a` = (V, gamma, chi, theta, phi,
/// delta), built independently: the opponent's terminal flight extrapolated to first order
/// in delta from its rates at capture, the terminal costates from the game's own
/// transversality (BackwardProblem), the player's half of the backward solve.
fn reply_start(s: &[f64; 7], duration: f64, who: Player, a: &[f64; 6]) -> [f64; 6] {
    use dogfight_core::model::Flight;
    let m = model();
    let nominal = TerminalParams::new(*s).terminal_state(5000.0);
    let bp = BackwardProblem::new(
        m.clone(),
        nominal,
        5000.0,
        duration,
        BackwardOptions::default(),
    )
    .unwrap();
    let y = *bp.terminal_augmented();
    let other = match who {
        Player::Pursuer => Player::Evader,
        Player::Evader => Player::Pursuer,
    };
    let opp = other.index();
    let (xo, lo) = (y[2 * opp], y[2 * opp + 1]);
    let u = m.optimal_control_limit(other, &xo, &lo).unwrap();
    let rate = m.dynamics(other, &xo, &u);
    let d = a[5];
    let opp_flight = Flight {
        pos: [
            xo[0] + d * rate[0],
            xo[1] + d * rate[1],
            xo[2] + d * rate[2],
        ],
        speed: xo[3] + d * rate[3],
        gamma: xo[4] + d * rate[4],
        chi: xo[5] + d * rate[5],
    };
    let l = [a[3].cos() * a[4].cos(), a[3].cos() * a[4].sin(), a[3].sin()];
    let sign = if who == Player::Pursuer { -1.0 } else { 1.0 };
    let own = Flight {
        pos: core::array::from_fn(|k| opp_flight.pos[k] + sign * 5000.0 * l[k]),
        speed: a[0],
        gamma: a[1],
        chi: a[2],
    };
    let ts = match who {
        Player::Pursuer => dogfight_core::game::TerminalState {
            pursuer: own,
            evader: opp_flight,
        },
        Player::Evader => dogfight_core::game::TerminalState {
            pursuer: opp_flight,
            evader: own,
        },
    };
    let o = BackwardOptions {
        record: Record::Ends,
        ode: dogfight_core::ode::Options {
            rtol: 1e-12,
            atol: 1e-12,
            ..Default::default()
        },
        ..Default::default()
    };
    let p = BackwardProblem::new(m, ts, 5000.0, duration + d, o).unwrap();
    let sol = backward::solve(&p);
    assert_eq!(sol.stop, Stop::Completed);
    sol.start.y[2 * who.index()]
}

#[test]
fn reply_fields_match_finite_differences() {
    // Each player's field Jacobian (the conjugate-point test of jacobi.rs) against central
    // differences of an independent construction of the same family.
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    for s in [THESIS_RUNS[0], THESIS_RUNS[2]] {
        let t = 6.0;
        let x: [f64; 8] = core::array::from_fn(|k| if k < 7 { s[k] } else { t });
        let jac = shooter.reply_jacobian(&x).unwrap();
        for who in Player::BOTH {
            let i = who.index();
            let a0 = match who {
                Player::Pursuer => [s[0], s[1], 0.0, s[2], s[3], 0.0],
                Player::Evader => [s[4], s[5], s[6], s[2], s[3], 0.0],
            };
            let steps = [1e-3, 1e-6, 1e-6, 1e-6, 1e-6, 1e-5];
            for k in 0..6 {
                let (mut ap, mut am) = (a0, a0);
                ap[k] += steps[k];
                am[k] -= steps[k];
                let (xp, xm) = (reply_start(&s, t, who, &ap), reply_start(&s, t, who, &am));
                for r in 0..6 {
                    let fd = (xp[r] - xm[r]) / (2.0 * steps[k]);
                    let col: Vec<f64> = (0..6).map(|q| jac[i][q][k].abs()).collect();
                    let scale = col.iter().fold(1e-9f64, |a, b| a.max(*b));
                    assert!(
                        (fd - jac[i][r][k]).abs() <= 1e-7 * scale,
                        "{who:?} d x{r} / d a{k}: fd {fd} exact {} (column scale {scale})",
                        jac[i][r][k]
                    );
                }
            }
        }
    }
}

/// One player's open-loop reply with its bank angle perturbed by sum_k c_k sin(k pi t / T).
struct BankPerturbed {
    inner: dogfight_core::solve::open_loop::OpenLoop<Standard, 6>,
    c: Vec<f64>,
    duration: f64,
}

impl dogfight_core::strategy::Strategy<Standard, 6> for BankPerturbed {
    fn name(&self) -> &'static str {
        "bank-perturbed"
    }
    fn decide(
        &mut self,
        obs: &dogfight_core::strategy::Observation<'_, Standard, 6>,
    ) -> dogfight_core::strategy::Decision<dogfight_core::model::Lift> {
        let mut d = self.inner.decide(obs);
        let s = (obs.t / self.duration).clamp(0.0, 1.0);
        for (k, c) in self.c.iter().enumerate() {
            d.control.mu += c * (std::f64::consts::PI * (k + 1) as f64 * s).sin();
        }
        d
    }
    fn is_open_loop(&self) -> bool {
        true
    }
}

/// Capture time when `who` flies its open-loop control with the bank perturbation `c`
/// against the opponent's unperturbed open-loop control, both from the extremal (S, T).
fn perturbed_capture(s: &[f64; 7], duration: f64, who: Player, c: &[f64]) -> f64 {
    use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
    use dogfight_core::solve::open_loop::OpenLoop;
    use dogfight_core::strategy::Strategy;
    let tight = dogfight_core::ode::Options {
        rtol: 1e-11,
        atol: 1e-11,
        ..Default::default()
    };
    let o = BackwardOptions {
        record: Record::Every(0.01),
        ode: tight,
        ..Default::default()
    };
    let t = TerminalParams::new(*s).terminal_state(5000.0);
    let sol = backward::solve(&BackwardProblem::new(model(), t, 5000.0, duration, o).unwrap());
    let ep = EngageProblem::from_states(
        model(),
        [sol.start.y[0], sol.start.y[2]],
        5000.0,
        EngageOptions {
            max_time: duration + 5.0,
            ode: tight,
            ..Default::default()
        },
    )
    .unwrap();
    let mut plain = OpenLoop::new(model(), &sol);
    let mut bent = BankPerturbed {
        inner: OpenLoop::new(model(), &sol),
        c: c.to_vec(),
        duration,
    };
    let (p, e): (
        &mut dyn Strategy<Standard, 6>,
        &mut dyn Strategy<Standard, 6>,
    ) = match who {
        Player::Pursuer => (&mut bent, &mut plain),
        Player::Evader => (&mut plain, &mut bent),
    };
    engage::simulate(&ep, p, e)
        .capture_time
        .unwrap_or(f64::INFINITY)
}

/// Gradient and Hessian of the capture time in the coefficients of `who`'s bank
/// perturbation (central differences, step 0.002 rad; the capture time is strongly curved, so larger
/// steps misjudge the pursuer's curvature).
#[allow(clippy::needless_range_loop)]
fn capture_time_hessian(s: &[f64; 7], t: f64, who: Player, n: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let eps = 0.002;
    let j0 = perturbed_capture(s, t, who, &vec![0.0; n]);
    let at = |i: usize, a: f64, j: usize, b: f64| {
        let mut c = vec![0.0; n];
        c[i] += a;
        c[j] += b;
        perturbed_capture(s, t, who, &c)
    };
    let mut h = vec![vec![0.0; n]; n];
    let mut g = vec![0.0; n];
    for i in 0..n {
        let (jp, jm) = (at(i, eps, i, 0.0), at(i, -eps, i, 0.0));
        g[i] = (jp - jm) / (2.0 * eps);
        h[i][i] = (jp - 2.0 * j0 + jm) / (eps * eps);
        for j in 0..i {
            h[i][j] = (at(i, eps, j, eps) - at(i, eps, j, -eps) - at(i, -eps, j, eps)
                + at(i, -eps, j, -eps))
                / (4.0 * eps * eps);
            h[j][i] = h[i][j];
        }
    }
    (g, h)
}

/// Whether the symmetric matrix is positive definite (Cholesky).
fn positive_definite(a: &[Vec<f64>]) -> bool {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s <= 0.0 {
                    return false;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    true
}

#[test]
fn conjugate_points_are_confirmed_by_perturbed_replies() {
    // Jacobi's test (jacobi.rs) against brute force: with the opponent's open-loop play
    // fixed, vary a player's bank angle by four smooth perturbations and look at the capture
    // time's curvature. Run 1's evader has a conjugate point about 7.5 s before capture:
    // on the 6 s extremal its reply is a strict local maximum of the capture time (Hessian
    // negative definite), on the 10 s one some perturbation delays capture (positive
    // curvature). The pursuer has none: its reply stays a local minimum at 10 s.
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    let s = THESIS_RUNS[0];
    let n = 4;
    for (t, who, conjugate) in [
        (6.0, Player::Evader, false),
        (10.0, Player::Evader, true),
        (10.0, Player::Pursuer, false),
    ] {
        let x: [f64; 8] = core::array::from_fn(|k| if k < 7 { s[k] } else { t });
        let conj = shooter.conjugate_points(&x).unwrap();
        let count = match who {
            Player::Pursuer => conj.pursuer,
            Player::Evader => conj.evader,
        };
        assert_eq!(count > 0, conjugate, "T {t} {who:?}: {conj:?}");
        let (g, h) = capture_time_hessian(&s, t, who, n);
        eprintln!("T {t} {who:?}: {conj:?}; gradient {g:?}; Hessian {h:?}");
        // First-order optimality of the unperturbed reply (the bank angle is unconstrained).
        let hmax = h.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(
            g.iter().all(|v| v.abs() <= 1e-3 * hmax.max(1.0)),
            "gradient {g:?}"
        );
        // The evader maximises, the pursuer minimises.
        let sign = if who == Player::Evader { -1.0 } else { 1.0 };
        let hs: Vec<Vec<f64>> = h
            .iter()
            .map(|r| r.iter().map(|v| sign * v).collect())
            .collect();
        assert_eq!(
            positive_definite(&hs),
            !conjugate,
            "T {t} {who:?}: Hessian {h:?}"
        );
    }
}
