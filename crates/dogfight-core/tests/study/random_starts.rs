//! study::random_starts: the boundary-value solver finds the extremals the starts were drawn
//! from, and the draws depend neither on the number of starts nor on threads.

use dogfight_core::model::Standard;
use dogfight_core::solve::shoot::{ShootOptions, Shooter};
use dogfight_core::study::random_starts::{self, draw, Config, StartDesign, SEED, STARTS};
use dogfight_core::GameParams;

fn model() -> Standard {
    Standard::new(&GameParams::default())
}

#[test]
fn draws_do_not_depend_on_threads_or_count() {
    let d = StartDesign::default();
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| draw(&model(), 5000.0, &d, 12, SEED));
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| draw(&model(), 5000.0, &d, 12, SEED));
    assert_eq!(serial, two);
    let fewer = draw(&model(), 5000.0, &d, 5, SEED);
    assert_eq!(fewer.cases[..], serial.cases[..5]);
    // every start is in the design and closes at capture fast enough
    for c in &serial.cases {
        for k in 0..7 {
            assert!(d.ranges.lo[k] <= c.terminal[k] && c.terminal[k] <= d.ranges.hi[k]);
        }
        assert!(c.params().closing_speed() >= d.min_closing);
        assert!(d.duration.0 <= c.duration && c.duration <= d.duration.1);
    }
}

#[test]
fn random_starts_are_solved_with_the_right_duration() {
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    // The report's draw (STARTS starts, SEED): the shares it reports are the ones asserted
    // here. No plays (they are the optimal-play part).
    let cfg = Config {
        plays: 0,
        ..Config::default()
    };
    let r = random_starts::run(&shooter, 5000.0, &cfg);
    assert_eq!(r.starts, STARTS);
    eprintln!(
        "rejected {}; right {} of {} fold-free; drawn extremal listed {} of {}; not listed \
         {:?}; failures {:?}",
        r.rejected, r.right_fold_free, r.fold_free, r.listed, r.starts, r.not_listed, r.failures
    );
    assert!(
        r.right_fold_free as f64 >= 0.95 * r.fold_free as f64,
        "{} of {}",
        r.right_fold_free,
        r.fold_free
    );
    // The drawn extremal (S and T within 1e-6), fold or no fold, is found. (The bound was
    // 95 % on the draws of the study's former SplitMix64 generator, where 294 of 300 were
    // found; on the ChaCha8 streams of `rng` five seeds (1971-1974, 7) give 283-288 of 300,
    // the misses almost all among the extremals past a fold.)
    assert!(
        r.listed as f64 >= 0.93 * r.starts as f64,
        "{} of {}",
        r.listed,
        r.starts
    );
    // the counts add up
    let failed: usize = r.failures.values().map(|[a, b]| a + b).sum();
    assert_eq!(failed, r.starts - r.right);
    let unlisted: usize = r.not_listed.values().sum();
    assert_eq!(unlisted, r.starts - r.listed);
}
