//! Figures from memory (src/trajectory.rs) and from the CSV files (`dogfight plot`) are the
//! same: the trajectory built from a solution equals the one read back from its CSV, and so
//! do the figures.

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Model, Standard, ZeroG};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::{GameParams, TerminalParams};
use dogfight_io::output::{write_backward_csv, write_engage_csv};
use dogfight_io::plot::{read_trajectory_csv, render_svg, PlotOptions, Space, Trajectory, Who};
use dogfight_io::trajectory::{from_backward, from_engage};

fn read_back(bytes: &[u8]) -> Trajectory {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    std::fs::write(&path, bytes).unwrap();
    read_trajectory_csv(&path).unwrap()
}

fn same(a: &Trajectory, b: &Trajectory) {
    assert_eq!(a.kind(), b.kind());
    assert_eq!(a.t(), b.t());
    for who in Who::BOTH {
        assert_eq!(a.positions(who), b.positions(who));
        assert_eq!(a.velocities(who), b.velocities(who));
    }
    for space in [Space::Real, Space::Relative] {
        let opts = PlotOptions {
            space,
            labels: vec![("model".into(), "standard".into())],
            ..Default::default()
        };
        assert_eq!(render_svg(a, &opts), render_svg(b, &opts));
    }
}

#[test]
fn backward_paths_from_memory_are_their_csv() {
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[2]).terminal_state(r);
    let std_model = Standard::new(&params);
    let sol = backward::solve(
        &BackwardProblem::new(std_model.clone(), t, r, 10.0, BackwardOptions::default()).unwrap(),
    );
    let mut csv = Vec::new();
    write_backward_csv(&mut csv, &std_model, &sol).unwrap();
    let mem = from_backward(&std_model, &sol).unwrap();
    same(&mem, &read_back(&csv));
    assert_eq!(mem.model(), Some(Standard::NAME));
    // increasing time, ending at capture
    assert_eq!(*mem.t().last().unwrap(), 0.0);
    let zg = ZeroG::from_terminal(&params, &t);
    let sol = backward::solve(
        &BackwardProblem::new(zg.clone(), t, r, 10.0, BackwardOptions::default()).unwrap(),
    );
    let mut csv = Vec::new();
    write_backward_csv(&mut csv, &zg, &sol).unwrap();
    let mem = from_backward(&zg, &sol).unwrap();
    same(&mem, &read_back(&csv));
    assert_eq!(read_back(&csv).model(), mem.model());
}

#[test]
fn engagements_from_memory_are_their_csv() {
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[1]).terminal_state(r);
    let model = Standard::new(&params);
    let back = backward::solve(
        &BackwardProblem::new(model.clone(), t, r, 10.0, BackwardOptions::default()).unwrap(),
    );
    let ep = EngageProblem::from_states(
        model.clone(),
        [back.start.y[0], back.start.y[2]],
        r,
        EngageOptions::default(),
    )
    .unwrap();
    let law = Pseudo::new(Variant::Pseudo);
    let sol = simulate(&ep, &mut law.clone(), &mut law.clone());
    let mut csv = Vec::new();
    write_engage_csv(&mut csv, &model, &sol).unwrap();
    same(&from_engage(&model, &sol).unwrap(), &read_back(&csv));
}
