//! Game-of-kind classifications (`kind::classify`: the quartic (6-95) from the reduced state
//! (rho, v_r, v_t), its real roots, the validity condition, the class and the Value) on a
//! fixed pseudo-random batch of 4096 starts: rho log-uniform in 5e3..1e5 ft, v_r uniform in
//! -3000..3000 ft/s, v_t uniform in 0..3000 ft/s, for D = F_P - F_E of each sign (R = 5000 ft;
//! D = 34.5 ft/s^2 is Runs 1-3, -18.15 ft/s^2 is F_P/F_E = 0.9). One iteration classifies the
//! whole batch; criterion reports classifications per second as throughput.
//!
//!     cargo bench -p dogfight-core --bench kind

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use dogfight_core::kind::{capture_margin, classify, KindParams, Reduced};
use dogfight_core::rng::{uniform, unit_interval, Salt};

const BATCH: usize = 4096;

/// Start i of the batch: stream i of the benchmark seed ([`dogfight_core::rng`]).
fn batch() -> Vec<Reduced> {
    (0..BATCH as u64)
        .map(|i| {
            let g = &mut Salt::TEST.stream(0x6a3e_0f19_7100, i);
            Reduced::new(
                5000.0 * 20f64.powf(unit_interval(g)),
                uniform(g, -3000.0, 3000.0),
                uniform(g, 0.0, 3000.0),
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let states = batch();
    let mut group = c.benchmark_group("kind");
    group.throughput(Throughput::Elements(BATCH as u64));
    for (name, d) in [
        ("classify_d_pos", 34.5),
        ("classify_d_zero", 0.0),
        ("classify_d_neg", -18.15),
    ] {
        let p = KindParams::new(5000.0, d).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0u32;
                for s in &states {
                    let k = classify(black_box(&p), black_box(s));
                    acc = acc.wrapping_add(k.class.code() as u32 + k.valid_positive as u32);
                }
                acc
            })
        });
    }
    let p = KindParams::new(5000.0, -18.15).unwrap();
    group.bench_function("capture_margin_d_neg", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for s in &states {
                acc += capture_margin(black_box(&p), black_box(s)).max(-1e9);
            }
            acc
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
