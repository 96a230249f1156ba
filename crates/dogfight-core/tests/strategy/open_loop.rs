//! `open-loop`: the replay returns the backward path's controls at the path's times (forward
//! time t = t_f - duration + t), holds the terminal controls after t_f, and interpolates
//! between samples to the integrator's accuracy.

use super::standard;
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Control, Lift};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
use dogfight_core::solve::open_loop::OpenLoop;
use dogfight_core::strategy::{Observation, Strategy};
use dogfight_core::{Player, TerminalParams};

fn lift(c: Control) -> Lift {
    match c {
        Control::Lift { cl, mu } => Lift { cl, mu },
        Control::Direction(_) => panic!("a lift model"),
    }
}

#[test]
fn replay_returns_the_paths_controls_at_the_paths_times() {
    let m = standard();
    let t = TerminalParams::new(THESIS_RUNS[0]).terminal_state(super::R);
    let solve = |dt: f64| {
        let o = BackwardOptions {
            record: Record::Every(dt),
            ..Default::default()
        };
        backward::solve(&BackwardProblem::new(m.clone(), t, super::R, 10.0, o).unwrap())
    };
    let coarse = solve(0.01);
    let fine = solve(0.001);
    let mut replay = OpenLoop::new(m.clone(), &coarse);
    assert!(replay.is_open_loop());
    let x = [coarse.start.y[0], coarse.start.y[2]];
    let mut at = |t: f64, who: Player| {
        let i = who.index();
        let obs = Observation {
            t,
            me: who,
            own: &x[i],
            opponent: &x[1 - i],
            model: &m,
            capture_radius: super::R,
            kinematics: None,
        };
        replay.decide(&obs).control
    };
    let d = coarse.duration;
    // At the samples: the sample's controls.
    for s in &coarse.samples {
        for who in Player::BOTH {
            let want = lift(s.controls[who.index()]);
            let got = at(s.t + d, who);
            assert!(
                (got.cl - want.cl).abs() <= 1e-12 && (got.mu - want.mu).abs() <= 1e-12,
                "{who} at t - t_f = {}: {got:?} vs {want:?}",
                s.t
            );
        }
    }
    // Between them (the fine path's samples off the coarse grid): to the interpolation's
    // accuracy.
    let mut between = 0;
    for s in fine
        .samples
        .iter()
        .filter(|s| ((s.t * 100.0).round() - s.t * 100.0).abs() > 0.2)
    {
        for who in Player::BOTH {
            let want = lift(s.controls[who.index()]);
            let got = at(s.t + d, who);
            assert!(
                (got.cl - want.cl).abs() <= 1e-7 && (got.mu - want.mu).abs() <= 1e-7,
                "{who} at t - t_f = {}: {got:?} vs {want:?}",
                s.t
            );
        }
        between += 1;
    }
    assert!(between > 5000, "{between}");
    // After t_f: the terminal controls, held.
    for who in Player::BOTH {
        let want = lift(coarse.terminal.controls[who.index()]);
        assert_eq!(at(d + 3.0, who), want, "{who}");
    }
}
