//! study::optimal_play: the extremals through the Runs 1-4 starts, where their fields fold
//! and where the evader's conjugate point lies (checked against the determinant profiles),
//! and the feedback plays.

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::Standard;
use dogfight_core::solve::shoot::{ShootOptions, Shooter};
use dogfight_core::study::chapter7;
use dogfight_core::study::optimal_play::{self, ThesisExtremal, LOCATE_TOL};
use dogfight_core::GameParams;

/// Where a profile of (time, value) changes sign: the bracket of the accepted steps.
fn sign_change(profile: &[(f64, f64)]) -> Option<(f64, f64)> {
    profile.windows(2).find_map(|w| {
        (w[0].1 != 0.0 && w[1].1 != 0.0 && w[0].1.signum() != w[1].1.signum()).then(|| {
            (
                w[0].0.abs().min(w[1].0.abs()),
                w[0].0.abs().max(w[1].0.abs()),
            )
        })
    })
}

#[test]
fn extremals_folds_and_conjugate_points_of_the_runs() {
    let params = GameParams::default();
    let r = params.capture_radius;
    let shooter = Shooter::new(Standard::new(&params), r, ShootOptions::default()).unwrap();
    let s = optimal_play::run(&shooter, r, &chapter7::starts(&params).unwrap());
    assert_eq!(s.runs.len(), 4);
    for run in &s.runs {
        let e = run.solve.extremal().expect("solved");
        // the answer is a verified fold-free extremal, the saddle point of the full search
        assert_eq!(e.folds, Some(0), "run {}", run.run);
        assert!(e.verification.unwrap().passed);
        let k = run.saddle.expect("a fold-free extremal");
        assert_eq!(run.extremals[k].extremal.folds, Some(0));
        // optimal vs optimal captures at T (the Value)
        let tc = run.times[0].unwrap();
        assert!(
            (tc - e.duration).abs() < 1e-3,
            "run {}: {tc} vs {}",
            run.run,
            e.duration
        );
        assert_eq!(run.fallbacks[0], 0);
        // the thesis extremal is the run's S1..S7 with T = 10 s
        if let Some(l) = run.thesis() {
            for (a, b) in l.extremal.terminal.iter().zip(THESIS_RUNS[run.run - 1]) {
                assert!((a - b).abs() < 1e-6);
            }
            assert!((l.extremal.duration - 10.0).abs() < 1e-6);
        }
    }
    for k in [0, 1, 3] {
        assert_eq!(
            s.runs[k].thesis_extremal,
            ThesisExtremal::Answer,
            "run {}",
            k + 1
        );
        // the pseudo law does not beat optimal pursuit here
        if let Some(loss) = s.runs[k].pursuer_loss() {
            assert!(loss > 0.0, "run {}: {loss}", k + 1);
        }
        assert!(s.runs[k].evader_loss().unwrap() > 0.0);
    }
    // Run 3: the thesis extremal lies past a fold; the cold solve returns the fold-free one
    let run3 = &s.runs[2];
    assert_eq!(run3.thesis_extremal, ThesisExtremal::Listed);
    let th = run3.thesis().unwrap();
    assert_eq!(th.extremal.folds, Some(1));
    let fold = th.first_fold_before_capture.unwrap();
    // the fold located by bisection lies in the step bracket of the determinant profile
    let profile = shooter.det_profile(&th.extremal.unknowns()).unwrap();
    let (lo, hi) = sign_change(&profile).expect("the determinant changes sign");
    assert!(
        lo - LOCATE_TOL <= fold && fold <= hi + LOCATE_TOL,
        "{fold} not in [{lo}, {hi}]"
    );
    assert!(fold < th.extremal.duration);
    // the evader's conjugate points, each inside the bracket of its reply determinant
    let (a, b, which) = s.evader_conjugate_range().unwrap();
    assert_eq!(which, vec![1, 2, 3]);
    assert!(a <= b);
    for run in &s.runs[..3] {
        let e = run.solve.extremal().unwrap();
        let t = run.evader_conjugate_before_capture.unwrap();
        let rp = shooter.reply_profile(&e.unknowns()).unwrap();
        let evader: Vec<(f64, f64)> = rp.iter().map(|(tau, d)| (*tau, d[1])).collect();
        let (lo, hi) = sign_change(&evader).unwrap();
        assert!(
            lo - LOCATE_TOL <= t && t <= hi + LOCATE_TOL,
            "run {}: {t}",
            run.run
        );
        assert_eq!(run.pursuer_conjugate_before_capture, None);
    }
    assert_eq!(s.runs[3].evader_conjugate_before_capture, None);
}
