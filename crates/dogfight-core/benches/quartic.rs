//! `time_to_go` (the vectogram quartic, Eq. 6-95, and its real roots) on a fixed pseudo-random
//! batch of 1024 engagements: |r| log-uniform in 1e3..1e5 ft, |v| uniform in 0..3000 ft/s,
//! directions uniform on the sphere, D uniform in -300..300 ft/s^2, R = 5000 ft. One
//! iteration solves the whole batch; the time per call is printed at start-up and follows
//! from criterion's time / 1024 (also reported as throughput).
//!
//!     cargo bench -p dogfight-core --bench quartic

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use dogfight_core::geom::scale;
use dogfight_core::quartic::{real_roots, time_to_go, vectogram_quartic};
use dogfight_core::rng::{uniform, unit_vector, Salt};
use std::time::Instant;

const BATCH: usize = 1024;
const BIG_R: f64 = 5000.0;

type Case = ([f64; 3], [f64; 3], f64);

/// Case i of the batch: stream i of the benchmark seed ([`dogfight_core::rng`]).
fn batch() -> Vec<Case> {
    (0..BATCH as u64)
        .map(|i| {
            let g = &mut Salt::TEST.stream(0x5eed_1971, i);
            let rr = 10f64.powf(uniform(g, 3.0, 5.0));
            let sv = uniform(g, 0.0, 3000.0);
            let (ur, uv) = (unit_vector(g), unit_vector(g));
            let d = uniform(g, -300.0, 300.0);
            (scale(rr, &ur), scale(sv, &uv), d)
        })
        .collect()
}

fn run(cases: &[Case]) -> f64 {
    let mut acc = 0.0;
    for &(r, v, d) in cases {
        let t = time_to_go(black_box(r), black_box(v), BIG_R, black_box(d));
        acc += t.value.unwrap_or(0.0) + t.roots.len() as f64;
    }
    acc
}

fn bench(c: &mut Criterion) {
    let cases = batch();
    // A quick stand-alone figure (criterion's own numbers follow).
    let mut counts = [0usize; 5];
    let mut valid = 0;
    for &(r, v, d) in &cases {
        let t = time_to_go(r, v, BIG_R, d);
        counts[t.roots.len()] += 1;
        valid += t.value.is_some() as usize;
    }
    let reps = 2000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        acc += run(&cases);
    }
    let ns = t0.elapsed().as_secs_f64() * 1e9 / (reps * BATCH) as f64;
    println!(
        "time_to_go: {ns:.1} ns per call ({:.2e} calls/s); batch: real-root counts {counts:?}, \
         {valid} with a valid time-to-go (checksum {acc:e})",
        1e9 / ns
    );

    let mut g = c.benchmark_group("quartic");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("time_to_go_x1024", |b| b.iter(|| black_box(run(&cases))));
    let coeffs: Vec<[f64; 5]> = cases
        .iter()
        .map(|&(r, v, d)| vectogram_quartic(r, v, BIG_R, d))
        .collect();
    g.bench_function("real_roots_x1024", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &q in &coeffs {
                let roots = real_roots(black_box(q));
                acc += roots.len() as f64;
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
