//! One thesis Run 1 pseudo-vs-pseudo engagement at dt = 0.01 (Ch. VII), from the state
//! reached by 10 s of backward integration (the setup is not timed).
//!
//!     cargo bench -p dogfight-core --bench engage

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::Standard;
use dogfight_core::solve::backward::{self, BackwardProblem};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::{GameParams, TerminalParams};

fn bench(c: &mut Criterion) {
    let p = GameParams::default();
    let model = Standard::new(&p);
    let mut g = c.benchmark_group("engage");
    for run in [1usize, 4] {
        let t = TerminalParams::new(THESIS_RUNS[run - 1]).terminal_state(p.capture_radius);
        let bp = BackwardProblem::new(model.clone(), t, 5000.0, 10.0, Default::default()).unwrap();
        let sol = backward::solve(&bp);
        let ep = EngageProblem::from_states(
            model.clone(),
            [sol.start.y[0], sol.start.y[2]],
            5000.0,
            EngageOptions::default(),
        )
        .unwrap();
        g.bench_function(format!("pseudo_vs_pseudo/run{run}/dt0.01"), |b| {
            b.iter(|| {
                let mut lp = Pseudo::new(Variant::Pseudo);
                let mut le = Pseudo::new(Variant::Pseudo);
                black_box(simulate(black_box(&ep), &mut lp, &mut le))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
