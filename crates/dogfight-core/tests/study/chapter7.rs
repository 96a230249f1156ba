//! study::chapter7: Chapter VII reproduced, asserted on the value.

use std::sync::OnceLock;

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::geom::{axpy, unit};
use dogfight_core::model::{lift_along, Control, Lift, Standard};
use dogfight_core::quartic::time_to_go;
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, EngageSolution};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::strategy::{Decision, Observation, Strategy};
use dogfight_core::study::chapter7::{self, Chapter7, CLMAXES, DTS, FORWARD_DT};
use dogfight_core::GameParams;
use dogfight_core::Player;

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
    // Run 2 under the validity rule: no valid root at the start, a jump to one in the first
    // second. As printed: the spurious root at the start, then the collapse (the thesis:
    // 48.04 -> 6.83 s near 0.6 s).
    let fv = ch.runs[1].pseudo_valid();
    assert_eq!(fv.time_to_go_start, None);
    let j = fv.jumps.first().expect("Run 2 jumps");
    assert!(
        j.tau_before.is_none() && j.tau_after.is_some() && j.t_after < 1.0,
        "{j:?}"
    );
    let f2 = ch.runs[1].pseudo();
    let root = f2.time_to_go_start.unwrap();
    assert!(
        f2.roots_start.contains(&root),
        "{root} in {:?}",
        f2.roots_start
    );
    let j = f2.jumps.first().expect("Run 2 jumps as printed");
    eprintln!("Run 2 printed jumps {:?}", f2.jumps);
    let (before, after) = (j.tau_before.unwrap(), j.tau_after.unwrap());
    assert!(before > 40.0 && after < 10.0 && j.t_after < 1.5, "{j:?}");
    // Each jump is between consecutive updates.
    for run in &ch.runs {
        for f in run.forward.iter().chain(&run.forward_valid) {
            for j in &f.jumps {
                assert!((j.t_after - j.t_before - FORWARD_DT).abs() < 1e-9, "{j:?}");
            }
        }
    }
}

/// Today's `pseudo` before the switch, written out again here as it was: the smallest root
/// with R + D tau^2/2 > 0, l = (r + v tau)/|r + v tau|, the line of sight where there is
/// none; F = k_D V^2 C_Lmax and C_L = C_Lmax |l x V^| (Eqs 7-1..7-9).
struct TodaysPseudo;

impl Strategy<Standard, 6> for TodaysPseudo {
    fn name(&self) -> &'static str {
        "today's pseudo"
    }

    fn decide(&mut self, obs: &Observation<'_, Standard, 6>) -> Decision<Lift> {
        let (xp, xe) = obs.states();
        let (r, v) = obs.relative();
        let [ap, ae] = &obs.model.aircraft;
        let d = ap.k_d * xp[3] * xp[3] * ap.cl_max - ae.k_d * xe[3] * xe[3] * ae.cl_max;
        let ttg = time_to_go(r, v, obs.capture_radius, d);
        let l = ttg
            .value
            .and_then(|tau| unit(&axpy(&r, tau, &v)))
            .or_else(|| unit(&r))
            .unwrap();
        let a = &obs.model.aircraft[obs.me.index()];
        let (u, normal) = lift_along(obs.own[4], obs.own[5], &l, 1.0);
        Decision::plain(Lift {
            cl: u.cl * a.cl_max * normal,
            mu: u.mu,
        })
    }
}

fn fly(
    start: [[f64; 6]; 2],
    p: &mut dyn Strategy<Standard, 6>,
    e: &mut dyn Strategy<Standard, 6>,
) -> EngageSolution<6> {
    let params = GameParams::default();
    let ep = EngageProblem::from_states(
        Standard::new(&params),
        start,
        params.capture_radius,
        EngageOptions {
            dt: FORWARD_DT,
            ..Default::default()
        },
    )
    .unwrap();
    simulate(&ep, p, e)
}

#[test]
fn pseudo_valid_from_run_2_captures_when_todays_pseudo_did() {
    let ch = study();
    let start = ch.paths[1].start;
    let today = fly(start, &mut TodaysPseudo, &mut TodaysPseudo);
    let valid = &ch.paths[1].forward_valid[0];
    eprintln!(
        "Run 2: today's pseudo {:?}, pseudo-valid {:?}, pseudo as printed {:?}",
        today.capture_time,
        valid.capture_time,
        ch.paths[1].pseudo().capture_time
    );
    assert!(today.capture_time.is_some());
    assert_eq!(valid.capture_time, today.capture_time);
    assert_eq!(valid.min_range_time, today.min_range_time);
    // and the switch matters there: the printed law plays differently
    assert_ne!(ch.paths[1].pseudo().capture_time, today.capture_time);
}

#[test]
fn run_2_as_printed_starts_on_the_smallest_positive_root() {
    let ch = study();
    let sol = ch.paths[1].pseudo();
    let params = GameParams::default();
    let m = Standard::new(&params);
    let law = Pseudo::new(Variant::Pseudo);
    // Every update: the law used the smallest positive root of (6-95), whatever its validity.
    for u in &sol.updates {
        for (who, dg) in Player::BOTH.iter().zip(&u.diagnostics) {
            let roots = dg.roots.unwrap();
            let first = roots.as_slice().iter().copied().find(|&t| t > 0.0);
            assert_eq!(dg.time_to_go, first, "{who} at {}", u.t);
        }
    }
    // At the start: the evader's time-to-go is the smallest positive root, about 50 s with
    // C_Lmax = 0.75, and spurious (R + D tau^2/2 < 0: the evader is the faster).
    let first = &sol.updates[0];
    let (xp, xe) = (&first.state[0], &first.state[1]);
    let [fp, fe] = law.forces(&m, xp, xe);
    let tau = first.diagnostics[1].time_to_go.unwrap();
    let den = params.capture_radius + 0.5 * (fp - fe) * tau * tau;
    let f = ch.runs[1].pseudo();
    eprintln!(
        "Run 2 start: tau {tau}, R + D tau^2/2 = {den}, D = {}, evader C_L {}",
        fp - fe,
        f.evader_cl_start
    );
    assert!((45.0..55.0).contains(&tau), "{tau}");
    assert!(den < 0.0, "{den}");
    assert_eq!(f.evader_time_to_go_start, Some(tau));
    assert_eq!(f.denominator_start, Some(den));
    // The evader's first control is the printed law's at the start state.
    let x = [*xp, *xe];
    let obs = Observation {
        t: 0.0,
        me: Player::Evader,
        own: &x[1],
        opponent: &x[0],
        model: &m,
        capture_radius: params.capture_radius,
        kinematics: None,
    };
    let want = { law }.decide(&obs).control;
    assert_eq!(first.controls[1], Control::from(want));
}

#[test]
fn root_changes_chain_from_the_start_to_the_last_update() {
    let ch = study();
    for run in &ch.runs {
        for f in run.forward.iter().chain(&run.forward_valid) {
            let positive = |roots: &[f64]| roots.iter().filter(|&&x| x > 0.0).count();
            let mut n = positive(&f.roots_start);
            let mut t = 0.0;
            for c in &f.root_changes {
                assert_eq!(c.before, n, "run {} {}: {c:?}", run.run, f.law);
                assert!(c.after != c.before && c.t > t);
                (n, t) = (c.after, c.t);
            }
            assert_eq!(n, positive(&f.roots_last), "run {} {}", run.run, f.law);
            assert!(f.t_last >= t);
        }
    }
    // Run 3 (D > 0 throughout): 1 or 3 positive roots
    let f3 = ch.runs[2].pseudo();
    assert!(
        f3.root_changes.iter().all(|c| [1, 3].contains(&c.after)),
        "{:?}",
        f3.root_changes
    );
}

#[test]
fn runs_1_3_and_4_are_the_same_under_either_rule() {
    let ch = study();
    for k in [0usize, 2, 3] {
        let run = &ch.runs[k];
        let p = &ch.paths[k];
        for (i, (a, b)) in p.forward.iter().zip(&p.forward_valid).enumerate() {
            let same = a == b;
            eprintln!("run {} {}: same {same}", k + 1, run.forward[i].law);
            assert_eq!(run.identical_to_valid[i], same);
        }
        // the pseudo law itself plays identically: every root it used was valid
        assert!(run.identical_to_valid[0], "run {}", k + 1);
        assert!(run.pseudo().time_to_go_start.is_some());
    }
    assert!(!ch.runs[1].identical_to_valid[0]);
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
