//! study::chapter7: Chapter VII reproduced, asserted on the value.

use std::sync::OnceLock;

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::Standard;
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::study::chapter7::{self, Chapter7, CLMAXES, DTS, FORWARD_DT};
use dogfight_core::GameParams;

/// One computation shared by the tests of this file.
fn study() -> &'static Chapter7 {
    static CH7: OnceLock<Chapter7> = OnceLock::new();
    CH7.get_or_init(|| chapter7::run(&GameParams::default()).unwrap())
}

#[test]
fn runs_1_and_4_agree_with_the_thesis() {
    let ch = study();
    // The thesis's Values with the pseudo law: 10.0 and 10.1 s.
    for (i, value) in [(0usize, 10.0), (3, 10.1)] {
        let tc = ch.runs[i].pseudo().capture_time.unwrap();
        assert!((tc - value).abs() < 0.1, "run {}: {tc}", i + 1);
        assert!(ch.runs[i].agrees());
    }
    assert_eq!(ch.matched(), vec![1, 4]);
    // Run 3: the thesis has no capture; the pseudo law captures here (reported as such).
    assert_eq!(ch.runs[2].thesis.value, None);
    assert!(!ch.runs[2].agrees());
}

#[test]
fn run_2_open_loop_evader_is_saturated_at_cl_max() {
    // The basis of the inferred C_Lmax = 0.75: the open-loop evader's C_L at the start of
    // Run 2 sits on its bound.
    let ch = study();
    let cl = ch.runs[1].open_loop_evader_cl_start;
    assert!((cl.abs() - 0.75).abs() < 1e-12, "{cl}");
}

#[test]
fn every_case_has_one_start_whatever_is_recorded() {
    // The figure's path (every step, through the sphere), the open-loop path (0.01 s grid)
    // and the optimal-play starts (ends only) are the same integration: the same start, bit
    // for bit.
    let params = GameParams::default();
    let ch = study();
    assert_eq!(ch.starts(), chapter7::starts(&params).unwrap());
    for p in &ch.paths {
        assert_eq!(p.start, [p.standard.start.y[0], p.standard.start.y[2]]);
    }
    // capture-region's engagement is the main pseudo flight.
    let f2 = chapter7::pseudo_flight(&params, 1).unwrap();
    assert_eq!(&f2, ch.paths[1].pseudo());
}

#[test]
fn sensitivity_columns_are_the_flights_they_name() {
    let ch = study();
    let params = GameParams::default();
    let s = &ch.sensitivity;
    assert_eq!(s.dt, DTS.to_vec());
    assert_eq!(s.cl_max, CLMAXES.to_vec());
    for (k, run) in ch.runs.iter().enumerate() {
        // the main flight's settings are the dt = 0.01 and C_Lmax = 0.75 columns
        let i = DTS.iter().position(|d| *d == FORWARD_DT).unwrap();
        assert_eq!(s.dt_capture_times[k][i], run.pseudo().capture_time);
        let j = CLMAXES
            .iter()
            .position(|c| *c == params.pursuer.cl_max)
            .unwrap();
        assert_eq!(s.cl_max_capture_times[k][j], run.pseudo().capture_time);
        // another column flown here independently
        let ep = EngageProblem::from_states(
            Standard::new(&params),
            ch.paths[k].start,
            params.capture_radius,
            EngageOptions {
                dt: DTS[3],
                ..Default::default()
            },
        )
        .unwrap();
        let law = Pseudo::new(Variant::Pseudo);
        let sol = simulate(&ep, &mut law.clone(), &mut law.clone());
        assert_eq!(s.dt_capture_times[k][3], sol.capture_time, "run {}", k + 1);
    }
}

#[test]
fn backward_paths_keep_their_invariants() {
    let ch = study();
    for (run, paths) in ch.runs.iter().zip(&ch.paths) {
        assert_eq!(run.terminal, THESIS_RUNS[run.run - 1]);
        assert_eq!(run.backward.len(), 3);
        for b in &run.backward {
            assert_eq!(b.stop, "completed", "run {} {}", run.run, b.model);
            assert!((b.duration - 10.0).abs() < 1e-12);
            // H = 0 along the minimax path, H_P and H_E constant (Appendix A)
            assert!(b.hamiltonian_max_abs < 1e-8, "{b:?}");
            assert!(b.pursuer_hamiltonian_drift < 1e-8 && b.evader_hamiltonian_drift < 1e-8);
        }
        // the figure's path ends at the start the flights use
        assert!(paths.standard.samples.len() > 10);
    }
}

#[test]
fn time_to_go_jumps_are_the_thesis_events() {
    let ch = study();
    // Run 2: the pursuer's time-to-go has no valid root at the start and jumps to one in
    // the first second (the thesis: 48.04 -> 6.83 s near 0.6 s).
    let f2 = ch.runs[1].pseudo();
    assert_eq!(f2.time_to_go_start, None);
    let j = f2.jumps.first().expect("Run 2 jumps");
    assert!(
        j.tau_before.is_none() && j.tau_after.is_some() && j.t_after < 1.0,
        "{j:?}"
    );
    // Without the validity condition the law takes the positive root at once.
    let nv = &ch.runs[1].forward_pseudo_without_validity_condition;
    let root = nv.time_to_go_start.unwrap();
    assert!(
        f2.roots_start.contains(&root),
        "{root} in {:?}",
        f2.roots_start
    );
    // Each jump is between consecutive updates.
    for run in &ch.runs {
        for f in &run.forward {
            for j in &f.jumps {
                assert!((j.t_after - j.t_before - FORWARD_DT).abs() < 1e-9, "{j:?}");
            }
        }
    }
}

#[test]
fn the_value_does_not_depend_on_the_thread_count() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| chapter7::run(&GameParams::default()).unwrap());
    assert_eq!(&one, study());
}
