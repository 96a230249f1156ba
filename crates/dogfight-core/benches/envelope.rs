//! The engagement envelope (issue 16) on a small slice: the better pursuer of
//! `examples/envelope_better_pursuer.toml` (k_T 20, C_Lmax 1.0; V_P 1000, V_E 900 ft/s, the
//! evader crossing at chi = 2.5 rad, 500 ft above), a 9 x 9 grid 6000..30000 ft ahead by
//! -12000..12000 ft across, max_time 20 s:
//!
//! - `value_field`: the Value field (seeds, warm waves, cold solves) alone;
//! - `cold_every_start`: the baseline the issue asks for, the envelope's cold solve
//!   (`Shooter::search` with its options, the saddle by `saddle_index`) from every start of
//!   the same grid, with no continuation.
//!
//!     cargo bench -p dogfight-core --bench envelope
//!
//! (Serial unless `--features parallel`; the CLI's timings of the examples are in the
//! report of issue 16.)

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dogfight_core::model::Standard;
use dogfight_core::params::Aircraft;
use dogfight_core::solve::shoot::{saddle_index, Shooter};
use dogfight_core::study::envelope::{
    Axis, EnvelopeOptions, EnvelopeProblem, EvaderStart, PursuerStart,
};
use dogfight_core::GameParams;

fn problem() -> EnvelopeProblem {
    let params = GameParams {
        pursuer: Aircraft {
            k_t: 20.0,
            cl_max: 1.0,
            ..Aircraft::default()
        },
        ..GameParams::default()
    };
    EnvelopeProblem::new(
        params,
        PursuerStart {
            v: 1000.0,
            gamma: 0.0,
        },
        EvaderStart {
            v: 900.0,
            gamma: 0.0,
            chi: 2.5,
            dz: 500.0,
        },
        Axis {
            min: 6000.0,
            max: 30000.0,
            n: 9,
        },
        Axis {
            min: -12000.0,
            max: 12000.0,
            n: 9,
        },
        20.0,
        EnvelopeOptions {
            laws: vec![],
            seed_stride: 4,
            verify_samples: 0,
            loss_samples: 0,
            ..EnvelopeOptions::default()
        },
    )
    .expect("valid")
}

fn bench(c: &mut Criterion) {
    let p = problem();
    let mut g = c.benchmark_group("envelope");
    g.sample_size(10);
    g.bench_function("value_field", |b| b.iter(|| black_box(p.value_field())));
    let cold = Shooter::new(
        Standard::new(p.params()),
        p.params().capture_radius,
        p.options().shoot,
    )
    .expect("valid");
    g.bench_function("cold_every_start", |b| {
        b.iter(|| {
            (0..p.cells())
                .filter(|&k| {
                    cold.search(&p.states(k), false)
                        .is_ok_and(|f| saddle_index(&f.extremals).is_some())
                })
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
