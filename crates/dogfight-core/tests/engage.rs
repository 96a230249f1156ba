//! Forward engagements: open-loop replay of backward paths, the vectogram law's optimality,
//! outcomes, and bad input.

mod common;

use common::Rng;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::geom::{norm, sub};
use dogfight_core::model::{Direction, Model, Standard, Vectogram, ZeroG};
use dogfight_core::quartic::time_to_go;
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use dogfight_core::solve::engage::{
    simulate, EngageOptions, EngageProblem, EngageSolution, Outcome,
};
use dogfight_core::solve::open_loop::OpenLoop;
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::strategy::pure_pursuit::PurePursuitForce;
use dogfight_core::strategy::vectogram::VectogramLaw;
use dogfight_core::strategy::{Decision, Observation, Strategy};
use dogfight_core::{Flight, GameParams, Player, TerminalParams, TerminalState};

fn replay_check<const N: usize, M: Model<N>>(model: M, t: TerminalState, label: &str) {
    let opts = BackwardOptions {
        record: Record::Every(0.01),
        through_capture_sphere: true,
        ..Default::default()
    };
    let p = BackwardProblem::new(model.clone(), t, 5000.0, 10.0, opts).unwrap();
    let sol = backward::solve(&p);
    assert_eq!(sol.stop, Stop::Completed, "{label}");
    let start = [sol.start.y[0], sol.start.y[2]];
    let eopts = EngageOptions {
        max_time: 12.0,
        ..Default::default()
    };
    let ep = EngageProblem::from_states(model.clone(), start, 5000.0, eopts).unwrap();
    let mut lp = OpenLoop::new(model.clone(), &sol);
    let mut le = OpenLoop::new(model.clone(), &sol);
    let run = simulate(&ep, &mut lp, &mut le);
    assert_eq!(run.outcome, Outcome::Captured, "{label}");
    // Where the backward path passed inside the sphere the replay is captured earlier: here
    // (vectogram Run 1) the 10 s start itself lies inside the sphere, so at t = 0.
    let start_range = {
        let a = model.kinematics(Player::Pursuer, &start[0]).pos;
        let b = model.kinematics(Player::Evader, &start[1]).pos;
        norm(&sub(&a, &b))
    };
    let expected = match sol.entered_capture_sphere {
        None => 10.0,
        Some(_) if start_range <= 5000.0 => {
            assert!(run.started_inside, "{label}");
            0.0
        }
        Some(te) => panic!("{label}: path dips inside at {te}; not expected in the thesis runs"),
    };
    let tc = run.capture_time.unwrap();
    assert!(
        (tc - expected).abs() < 1e-3,
        "{label}: capture at {tc}, expected {expected}"
    );
    if sol.entered_capture_sphere.is_none() {
        for who in Player::BOTH {
            let a = model.kinematics(who, &run.final_state[who.index()]).pos;
            let b = model.kinematics(who, &sol.terminal.y[2 * who.index()]).pos;
            let d = norm(&sub(&a, &b));
            assert!(d < 1.0, "{label} {who}: terminal position off by {d} ft");
        }
    }
}

#[test]
fn open_loop_replay_recovers_capture_and_terminal_state() {
    let p = GameParams::default();
    for (i, s) in THESIS_RUNS.iter().enumerate() {
        let t = TerminalParams::new(*s).terminal_state(5000.0);
        replay_check(Standard::new(&p), t, &format!("standard run {}", i + 1));
        replay_check(
            ZeroG::from_terminal(&p, &t),
            t,
            &format!("zero-g run {}", i + 1),
        );
        replay_check(
            Vectogram::from_terminal(&p, &t),
            t,
            &format!("vectogram run {}", i + 1),
        );
    }
}

/// A constant force direction: a deviation for the optimality checks.
struct Constant(Direction);

impl Strategy<Vectogram, 6> for Constant {
    fn name(&self) -> &'static str {
        "constant"
    }
    fn decide(&mut self, _obs: &Observation<'_, Vectogram, 6>) -> Decision<Direction> {
        Decision::plain(self.0)
    }
}

/// Random starts from which the vectogram game has a regular optimal path: backward from a
/// random closing terminal state for 2-8 s, keeping paths that stay outside the sphere.
fn vectogram_starts(n: usize, seed: u64) -> Vec<(Vectogram, [[f64; 6]; 2])> {
    let mut rng = Rng::new(seed);
    let p = GameParams::default();
    let mut out = Vec::new();
    while out.len() < n {
        let s = [
            rng.uniform(700.0, 1400.0),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.6, 0.6),
            rng.uniform(-1.0, 1.0),
            rng.uniform(500.0, 1200.0),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-1.5, 1.5),
        ];
        let tp = TerminalParams::new(s);
        if tp.closing_speed() < 50.0 {
            continue;
        }
        let t = tp.terminal_state(5000.0);
        let m = Vectogram::from_terminal(&p, &t);
        let Ok(bp) = BackwardProblem::new(
            m.clone(),
            t,
            5000.0,
            rng.uniform(2.0, 8.0),
            Default::default(),
        ) else {
            continue;
        };
        let sol = backward::solve(&bp);
        if sol.stop != Stop::Completed {
            continue;
        }
        out.push((m, [sol.start.y[0], sol.start.y[2]]));
    }
    out
}

#[test]
fn vectogram_law_captures_at_the_quartic_time_to_go() {
    for (m, x0) in vectogram_starts(40, 11) {
        let r: Vec<f64> = (0..3).map(|i| x0[1][i] - x0[0][i]).collect();
        let v: Vec<f64> = (0..3).map(|i| x0[1][3 + i] - x0[0][3 + i]).collect();
        let tau = time_to_go(
            [r[0], r[1], r[2]],
            [v[0], v[1], v[2]],
            5000.0,
            m.force[0] - m.force[1],
        )
        .value
        .expect("a valid root");
        let ep = EngageProblem::from_states(m, x0, 5000.0, EngageOptions::default()).unwrap();
        let run = simulate(&ep, &mut VectogramLaw, &mut VectogramLaw);
        assert_eq!(run.outcome, Outcome::Captured);
        let tc = run.capture_time.unwrap();
        assert!(
            (tc - tau).abs() <= 1e-6 * tau,
            "capture {tc} vs time-to-go {tau}"
        );
    }
}

/// Whether the evader's time-to-go changed by more than 0.5 s between consecutive updates (or
/// appeared or vanished): the play crossed the law's discontinuity.
fn evader_time_to_go_jumped(run: &EngageSolution<6>) -> bool {
    run.updates.windows(2).any(|w| {
        match (
            w[0].diagnostics[1].time_to_go,
            w[1].diagnostics[1].time_to_go,
        ) {
            (Some(a), Some(b)) => (a - b).abs() > 0.5,
            (a, b) => a.is_some() != b.is_some(),
        }
    })
}

#[test]
fn deviating_from_the_vectogram_law_does_not_pay() {
    let mut rng = Rng::new(12);
    let opts = EngageOptions {
        dt: 0.001,
        max_time: 60.0,
        ..Default::default()
    };
    for (m, x0) in vectogram_starts(12, 13) {
        let ep = EngageProblem::from_states(m, x0, 5000.0, opts).unwrap();
        let value = simulate(&ep, &mut VectogramLaw, &mut VectogramLaw)
            .capture_time
            .unwrap();
        let tol = 1e-4 * value;
        // The pursuer deviates: capture no earlier.
        let mut deviations: Vec<Box<dyn Strategy<Vectogram, 6>>> = vec![Box::new(PurePursuitForce)];
        for _ in 0..3 {
            deviations.push(Box::new(Constant(Direction(rng.unit_vector()))));
        }
        for d in deviations.iter_mut() {
            let run = simulate(&ep, d.as_mut(), &mut VectogramLaw);
            if let Some(tc) = run.capture_time {
                // The closed-loop law is a saddle point only while the evader's time-to-go is
                // continuous: a deviating pursuer can drive the state across the jump surface
                // (the first two roots of 6-95 merge and vanish, kind::Tangency::Jump), where
                // the evader's law switches to the far root and can then be beaten. Every gain
                // must come with such a jump.
                assert!(
                    tc >= value - tol || evader_time_to_go_jumped(&run),
                    "pursuer {} gains without a jump of the evader's time-to-go: {tc} < {value}",
                    d.name()
                );
            }
        }
        // The evader deviates: capture no later.
        let mut deviations: Vec<Box<dyn Strategy<Vectogram, 6>>> = vec![Box::new(PurePursuitForce)];
        for _ in 0..3 {
            deviations.push(Box::new(Constant(Direction(rng.unit_vector()))));
        }
        for d in deviations.iter_mut() {
            let run = simulate(&ep, &mut VectogramLaw, d.as_mut());
            assert_eq!(
                run.outcome,
                Outcome::Captured,
                "evader {} escapes",
                d.name()
            );
            let tc = run.capture_time.unwrap();
            assert!(
                tc <= value + tol,
                "evader {} gains: {tc} > {value}",
                d.name()
            );
        }
    }
}

#[test]
fn start_inside_sphere_timeout_and_bad_options() {
    let p = GameParams::default();
    let m = Standard::new(&p);
    let f = |pos: [f64; 3], chi: f64| Flight {
        pos,
        speed: 1000.0,
        gamma: 0.0,
        chi,
    };
    // Inside the sphere at the start: captured at t = 0, flagged.
    let ep = EngageProblem::new(
        m.clone(),
        [f([0.0; 3], 0.0), f([3000.0, 0.0, 0.0], 0.0)],
        5000.0,
        EngageOptions::default(),
    )
    .unwrap();
    let pseudo = || Pseudo::new(Variant::Pseudo);
    let run = simulate(&ep, &mut pseudo(), &mut pseudo());
    assert_eq!(run.outcome, Outcome::Captured);
    assert_eq!(run.capture_time, Some(0.0));
    assert!(run.started_inside);
    // Far apart, flying apart: escaped (range opening, no capture within the time left).
    let ep = EngageProblem::new(
        m.clone(),
        [
            f([0.0; 3], std::f64::consts::PI),
            f([60_000.0, 0.0, 0.0], 0.0),
        ],
        5000.0,
        EngageOptions {
            max_time: 5.0,
            ..Default::default()
        },
    )
    .unwrap();
    let run = simulate(&ep, &mut pseudo(), &mut pseudo());
    assert_eq!(run.outcome, Outcome::Escaped);
    // Head-on but too short a budget and closing: timeout.
    let ep = EngageProblem::new(
        m.clone(),
        [
            f([0.0; 3], 0.0),
            f([60_000.0, 0.0, 0.0], std::f64::consts::PI),
        ],
        5000.0,
        EngageOptions {
            max_time: 2.0,
            ..Default::default()
        },
    )
    .unwrap();
    let run = simulate(&ep, &mut pseudo(), &mut pseudo());
    assert_eq!(run.outcome, Outcome::Timeout);
    assert!((run.end_time - 2.0).abs() < 1e-12);
    // Bad options name the field.
    for (dt, field) in [(0.0, "dt"), (f64::NAN, "dt"), (-0.1, "dt")] {
        let e = EngageProblem::new(
            m.clone(),
            [f([0.0; 3], 0.0), f([9000.0, 0.0, 0.0], 0.0)],
            5000.0,
            EngageOptions {
                dt,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().starts_with(field), "{e}");
    }
}
