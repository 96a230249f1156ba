//! The steppable engagement (`solve::stepper`) against `simulate`, and the Value starts
//! (`episode`) against the shooter and the sweep's design.

use dogfight_core::episode::ValueStarts;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Lift, Model, Standard};
use dogfight_core::registry::standard_law;
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Stop};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, Outcome};
use dogfight_core::solve::shoot::{ShootOptions, Shooter};
use dogfight_core::solve::stepper::{End, Stepper};
use dogfight_core::strategy::Strategy;
use dogfight_core::sweep::{self, Design, Draw, TerminalRanges};
use dogfight_core::{GameParams, Player, TerminalParams};

/// The 10 s backward start of thesis Run `run` (0-based), standard model.
fn run_start(run: usize) -> [[f64; 6]; 2] {
    let t = TerminalParams::new(THESIS_RUNS[run]).terminal_state(5000.0);
    let m = Standard::new(&GameParams::default());
    let p = BackwardProblem::new(m, t, 5000.0, 10.0, BackwardOptions::default()).unwrap();
    let sol = backward::solve(&p);
    assert_eq!(sol.stop, Stop::Completed);
    [sol.start.y[0], sol.start.y[2]]
}

/// Steps `problem` with the controls `laws` choose at each update, as `simulate` does.
fn stepped(
    problem: &EngageProblem<Standard, 6>,
    laws: &mut [Box<dyn Strategy<Standard, 6>>; 2],
) -> Stepper<Standard, 6> {
    let mut s = Stepper::new(problem.clone());
    while s.end().is_none() {
        let [p, e] = laws;
        let u = [
            s.decide(p.as_mut(), Player::Pursuer).control,
            s.decide(e.as_mut(), Player::Evader).control,
        ];
        s.step(u);
    }
    s
}

#[test]
fn stepping_with_feedback_laws_reproduces_simulate_bit_for_bit() {
    let pairs = [
        ("pseudo", "pseudo", 0.01),
        ("pure-pursuit", "app-b", 0.1),
        ("app-b", "pseudo-energy", 0.05),
    ];
    let mut compared = 0;
    for run in 0..4 {
        let start = run_start(run);
        for (pn, en, dt) in pairs {
            let opts = EngageOptions {
                dt,
                max_time: 30.0,
                ..EngageOptions::default()
            };
            let m = Standard::new(&GameParams::default());
            let problem = EngageProblem::from_states(m, start, 5000.0, opts).unwrap();
            let sim = simulate(
                &problem,
                standard_law(pn, "pursuer").unwrap().as_mut(),
                standard_law(en, "evader").unwrap().as_mut(),
            );
            if sim.outcome == Outcome::Escaped {
                continue; // the stepper has no escape rule
            }
            let mut laws = [
                standard_law(pn, "pursuer").unwrap(),
                standard_law(en, "evader").unwrap(),
            ];
            let s = stepped(&problem, &mut laws);
            let label = format!("run {} {pn} vs {en} dt {dt}", run + 1);
            let end = s.end().unwrap();
            assert_eq!(end.outcome(), sim.outcome, "{label}");
            assert_eq!(end.detail(), sim.stop_detail, "{label}");
            assert_eq!(s.capture_time(), sim.capture_time, "{label}");
            assert_eq!(s.t().to_bits(), sim.end_time.to_bits(), "{label}");
            assert_eq!(s.states(), &sim.final_state, "{label}");
            assert_eq!(
                s.min_range(),
                (sim.min_range, sim.min_range_time),
                "{label}"
            );
            assert_eq!(s.updates() as usize, sim.updates.len(), "{label}");
            compared += 1;
        }
    }
    // Runs 1-4 pseudo vs pseudo at dt 0.01 are captured (thesis Ch. VII): at least those.
    assert!(compared >= 4, "only {compared} engagements compared");
}

#[test]
fn capture_is_located_inside_the_interval_and_stepping_stops() {
    // Run 1 replayed with the pseudo law at a coarse interval: capture falls between updates.
    let start = run_start(0);
    let opts = EngageOptions {
        dt: 0.25,
        max_time: 30.0,
        ..EngageOptions::default()
    };
    let m = Standard::new(&GameParams::default());
    let problem = EngageProblem::from_states(m, start, 5000.0, opts).unwrap();
    let mut laws = [
        standard_law("pseudo", "pursuer").unwrap(),
        standard_law("pseudo", "evader").unwrap(),
    ];
    let mut s = stepped(&problem, &mut laws);
    assert_eq!(s.end(), Some(&End::Captured));
    let tc = s.capture_time().unwrap();
    assert!(tc % 0.25 > 1e-6, "capture on the grid: {tc}");
    assert!(
        (s.range() - 5000.0).abs() < 1e-6 * 5000.0,
        "range {}",
        s.range()
    );
    let before = (s.t(), *s.states(), s.updates());
    s.step([Lift::default(); 2]);
    assert_eq!((s.t(), *s.states(), s.updates()), before);
}

#[test]
fn leaving_the_domain_is_reported_with_the_player_and_the_limit() {
    // An evader pulling full lift up from an 86 degree climb reaches vertical flight within a
    // second (d gamma/dt = k_D V C_L - g cos(gamma) / V > 0.14 rad/s, Eq. 3-18); the
    // pursuer flies straight and level far away.
    let m = Standard::new(&GameParams::default());
    let fl = |x: f64, v: f64, gamma: f64| dogfight_core::Flight {
        pos: [x, 0.0, 0.0],
        speed: v,
        gamma,
        chi: 0.0,
    };
    let opts = EngageOptions {
        dt: 0.1,
        max_time: 60.0,
        ..EngageOptions::default()
    };
    let problem = EngageProblem::new(
        m,
        [fl(0.0, 900.0, 0.0), fl(50_000.0, 1000.0, 1.5)],
        5000.0,
        opts,
    )
    .unwrap();
    let mut s = Stepper::new(problem);
    let up = Lift { cl: 0.75, mu: 0.0 };
    while s.end().is_none() {
        s.step([Lift::default(), up]);
    }
    match s.end().unwrap() {
        End::LeftDomain { player, limit } => {
            assert_eq!(*player, Player::Evader);
            assert_eq!(*limit, "max_abs_gamma");
        }
        other => panic!("expected a domain exit, got {other:?}"),
    }
    assert!(s.t() < 1.0, "{}", s.t());
}

#[test]
fn value_starts_are_solved_back_to_their_value_by_the_shooter() {
    let starts = ValueStarts::standard();
    let shooter = Shooter::new(
        Standard::new(&GameParams::default()),
        5000.0,
        ShootOptions::default(),
    )
    .unwrap();
    let (lo, hi) = ValueStarts::DEFAULT_DURATIONS;
    for index in 0..6 {
        let v = starts.draw(11, index).unwrap();
        assert!((lo..=hi).contains(&v.value), "{}", v.value);
        let e = shooter.solve(&v.states).unwrap();
        assert!(
            (e.duration - v.value).abs() < 1e-6,
            "episode {index}: shooter T = {}, drawn T = {}",
            e.duration,
            v.value
        );
        assert_eq!(e.folds, Some(0), "episode {index}");
        for (a, b) in e.terminal.to_array().iter().zip(v.terminal.to_array()) {
            assert!((a - b).abs() < 1e-5, "episode {index}: S {a} vs {b}");
        }
    }
}

#[test]
fn value_starts_depend_only_on_seed_and_index() {
    let starts = ValueStarts::standard();
    let forward: Vec<_> = (0..4).map(|i| starts.draw(3, i).unwrap()).collect();
    let backward: Vec<_> = (0..4).rev().map(|i| starts.draw(3, i).unwrap()).collect();
    for (i, a) in forward.iter().enumerate() {
        assert_eq!(a, &backward[3 - i]);
    }
    assert_ne!(forward[0], starts.draw(4, 0).unwrap());
}

#[test]
fn a_first_attempt_is_the_sweep_engage_start_of_the_same_row() {
    let starts = ValueStarts::standard();
    let (lo, hi) = ValueStarts::DEFAULT_DURATIONS;
    let p = GameParams::default();
    let mut checked = 0;
    for index in 0..10 {
        let v = starts.draw(5, index).unwrap();
        if v.attempts != 1 {
            continue;
        }
        let draw =
            Design::Random { n: 10, seed: 5 }.draw(&TerminalRanges::default(), index, 5000.0);
        assert_eq!(draw, Draw::Usable(v.terminal));
        let t = sweep::uniform_for_row(5, index, lo, hi);
        let b = sweep::backward_summary(
            |_| Standard::new(&p),
            draw,
            5000.0,
            t,
            &BackwardOptions::default(),
        );
        assert_eq!(b.duration, v.value);
        assert_eq!(b.start.unwrap(), v.flights);
        let m = Standard::new(&p);
        assert_eq!(m.flight(Player::Evader, &v.states[1]), v.flights[1]);
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} first-attempt starts");
}

#[test]
fn bad_duration_ranges_are_refused_naming_the_field() {
    let e = ValueStarts::new(GameParams::default(), TerminalRanges::default(), (3.0, 2.0))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("durations:"), "{e}");
    let e = ValueStarts::new(
        GameParams::default(),
        TerminalRanges::default(),
        (f64::NAN, 2.0),
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("durations.min:"), "{e}");
}

/// The engagement of the vector environment's benchmark (python/bench/bench.py `FIXED`).
const BENCH_START: [[f64; 6]; 2] = [
    [0.0, 0.0, 0.0, 1000.0, 0.0, 0.0],
    [40000.0, 3000.0, 0.0, 950.0, 0.0, 0.3],
];

/// An interval starts from the step the controller proposed at the end of the last one, so a
/// 0.1 s interval takes one step where the controller allows longer ones (carrying the last
/// step's length, mostly the short remainder that lands on the update time, took two), and
/// the motion stays as accurate: the same engagement at 1000 times tighter tolerances ends
/// within 1e-8 ft and ft/s. The kept kinematics are the model's at every update.
#[test]
fn an_interval_takes_one_step_where_the_controller_allows_and_stays_accurate() {
    let m = Standard::new(&GameParams::default());
    let fly = |rtol: f64| {
        let opts = EngageOptions {
            dt: 0.1,
            max_time: 30.0,
            ode: dogfight_core::ode::Options {
                rtol,
                atol: rtol * 1e-2,
                ..Default::default()
            },
            ..EngageOptions::default()
        };
        let problem = EngageProblem::from_states(m.clone(), BENCH_START, 1000.0, opts).unwrap();
        let mut laws = [
            standard_law("pseudo", "pursuer").unwrap(),
            standard_law("pseudo", "evader").unwrap(),
        ];
        let mut s = Stepper::new(problem);
        while s.end().is_none() {
            let want = Player::BOTH.map(|w| m.kinematics(w, &s.states()[w.index()]));
            assert_eq!(s.kinematics(), &want, "t = {}", s.t());
            let [p, e] = &mut laws;
            let u = [
                s.decide(p.as_mut(), Player::Pursuer).control,
                s.decide(e.as_mut(), Player::Evader).control,
            ];
            s.step(u);
        }
        s
    };
    let s = fly(1e-10);
    assert_eq!(s.end(), Some(&End::Timeout));
    let w = s.work();
    // The first interval climbs from Hairer's initial step (a few steps); then one each.
    assert!(
        w.n_accepted <= s.updates() as usize + 8,
        "{} steps for {} intervals",
        w.n_accepted,
        s.updates()
    );
    assert_eq!(w.n_rejected, 0);
    let fine = fly(1e-13);
    assert!(fine.work().n_accepted > w.n_accepted);
    for i in 0..2 {
        for k in 0..4 {
            let d = (s.states()[i][k] - fine.states()[i][k]).abs();
            assert!(d < 1e-8, "player {i} component {k}: {d:e}");
        }
    }
}
