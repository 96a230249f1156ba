//! One 10 s backward minimax trajectory of each model at rtol 1e-10 (Runs 1 and 4 of the
//! thesis), keeping only the ends of the path, as a sweep would.
//!
//!     cargo bench -p dogfight-core --bench backward

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::{solve, BackwardOptions, BackwardProblem, Record};
use dogfight_core::{GameParams, TerminalParams};

fn options() -> BackwardOptions {
    let mut o = BackwardOptions {
        record: Record::Ends,
        through_capture_sphere: true,
        ..Default::default()
    };
    o.ode.rtol = 1e-10;
    o.ode.atol = 1e-12;
    o
}

fn bench(c: &mut Criterion) {
    let p = GameParams::default();
    let mut g = c.benchmark_group("backward_10s");
    for run in [1usize, 4] {
        let t = TerminalParams::new(THESIS_RUNS[run - 1]).terminal_state(p.capture_radius);
        let std = BackwardProblem::new(Standard::new(&p), t, 5000.0, 10.0, options()).unwrap();
        g.bench_function(format!("standard/run{run}"), |b| {
            b.iter(|| black_box(solve(black_box(&std))))
        });
        let zg =
            BackwardProblem::new(ZeroG::from_terminal(&p, &t), t, 5000.0, 10.0, options()).unwrap();
        g.bench_function(format!("zero_g/run{run}"), |b| {
            b.iter(|| black_box(solve(black_box(&zg))))
        });
        let vg = BackwardProblem::new(Vectogram::from_terminal(&p, &t), t, 5000.0, 10.0, options())
            .unwrap();
        g.bench_function(format!("vectogram/run{run}"), |b| {
            b.iter(|| black_box(solve(black_box(&vg))))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
