//! Sweep throughput: 10 s standard-model backward trajectories at rtol 1e-10 from random
//! terminal parameters on the usable part of the default ranges (`dogfight sweep backward
//! --random N`), each reduced to its summary row, on 1 and 2 threads. Criterion reports
//! time per batch of 512 trajectories and its throughput in trajectories per second.
//!
//!     cargo bench -p dogfight-core --bench sweep

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use dogfight_core::model::Standard;
use dogfight_core::solve::backward::BackwardOptions;
use dogfight_core::sweep::{backward_summary, Design, Draw, TerminalRanges};
use dogfight_core::GameParams;
use rayon::prelude::*;

const BATCH: u64 = 512;

fn bench(c: &mut Criterion) {
    let p = GameParams::default();
    let r = p.capture_radius;
    let model = Standard::new(&p);
    let mut opts = BackwardOptions::default();
    opts.ode.rtol = 1e-10;
    opts.ode.atol = 1e-12;
    let ranges = TerminalRanges::default();
    let design = Design::Random { n: BATCH, seed: 1 };
    // The draws are part of a sweep's work but cheap; drawn once here so that the figure is
    // the integration's.
    let draws: Vec<Draw> = (0..BATCH).map(|i| design.draw(&ranges, i, r)).collect();
    let one = |d: &Draw| backward_summary(|_| model.clone(), *d, r, 10.0, &opts);
    let mut g = c.benchmark_group("sweep_backward_10s");
    g.throughput(Throughput::Elements(BATCH));
    g.sample_size(20);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("standard/{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    black_box(draws.par_iter().map(one).map(|s| s.duration).sum::<f64>())
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
