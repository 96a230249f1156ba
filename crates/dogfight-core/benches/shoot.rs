//! The boundary-value solver of the standard model (issue 5), Run 4's 10 s start:
//!
//! - `cold`: `Shooter::solve` from the start alone (guesses by the pseudo-optimal flight
//!   and the vectogram quartic, Newton with exact sensitivities; verification and the fold
//!   count off, as in guidance);
//! - `cold_verified`: the same with verification and fold count (what `dogfight solve` does);
//! - `warm_in_play`: one guidance update of optimal-vs-optimal play: the state after one
//!   0.01 s update with both players' initial controls held, solved by chord steps from the
//!   previous extremal shifted by 0.01 s with its Jacobian;
//! - `warm_offset`: the state 9.99 s before capture on the same extremal, from the guess
//!   with T off by 1e-4 s (the case `bench/scipy_solve.py --warm` times);
//! - `shoot_run3/all`: `Shooter::solve_all` from Run 3's 10 s start (every stage, branch
//!   switching at the folds, each extremal verified with folds and conjugate points
//!   counted: finds the fold-free extremal and the thesis's one past its fold).
//!
//!     cargo bench -p dogfight-core --bench shoot

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::Standard;
use dogfight_core::solve::backward::{solve, BackwardOptions, BackwardProblem, Record};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::solve::optimal::Optimal;
use dogfight_core::solve::shoot::{shifted, ShootOptions, Shooter};
use dogfight_core::{GameParams, TerminalParams};

fn start(model: &Standard, run: usize, duration: f64) -> [[f64; 6]; 2] {
    let t = TerminalParams::new(THESIS_RUNS[run - 1]).terminal_state(5000.0);
    let o = BackwardOptions {
        record: Record::Ends,
        ..Default::default()
    };
    let sol = solve(&BackwardProblem::new(model.clone(), t, 5000.0, duration, o).unwrap());
    [sol.start.y[0], sol.start.y[2]]
}

fn bench(c: &mut Criterion) {
    let model = Standard::new(&GameParams::default());
    let quick = ShootOptions {
        verify: false,
        folds: false,
        ..ShootOptions::default()
    };
    let sh = Shooter::new(model.clone(), 5000.0, quick).unwrap();
    let full = Shooter::new(model.clone(), 5000.0, ShootOptions::default()).unwrap();
    let mut g = c.benchmark_group("shoot_run4");
    g.sample_size(20);
    let s4 = start(&model, 4, 10.0);
    g.bench_function("cold", |b| {
        b.iter(|| black_box(sh.solve(black_box(&s4)).unwrap()))
    });
    g.bench_function("cold_verified", |b| {
        b.iter(|| black_box(full.solve(black_box(&s4)).unwrap()))
    });
    let e = sh.solve(&s4).unwrap();
    // One update of optimal-vs-optimal play.
    let dt = 0.01;
    let opts = EngageOptions {
        dt,
        max_time: dt,
        ..EngageOptions::default()
    };
    let ep = EngageProblem::from_states(model.clone(), s4, 5000.0, opts).unwrap();
    let after = simulate(&ep, &mut Optimal::new(), &mut Optimal::new()).final_state;
    let guess = shifted(&e, dt);
    let r = sh.update(&after, &guess, &e.jacobian, 3, true).unwrap();
    eprintln!(
        "warm_in_play: {:?} after {} chord steps, residual {:.2e}",
        r.method, r.iterations, r.residual
    );
    g.sample_size(100);
    g.bench_function("warm_in_play", |b| {
        b.iter(|| {
            black_box(
                sh.update(black_box(&after), &guess, &e.jacobian, 3, true)
                    .unwrap(),
            )
        })
    });
    let on_path = start(&model, 4, 10.0 - dt);
    let mut off = guess;
    off[7] += 1e-4;
    let r = sh.update(&on_path, &off, &e.jacobian, 3, true).unwrap();
    eprintln!(
        "warm_offset: {:?} after {} chord steps, residual {:.2e}",
        r.method, r.iterations, r.residual
    );
    g.bench_function("warm_offset", |b| {
        b.iter(|| {
            black_box(
                sh.update(black_box(&on_path), &off, &e.jacobian, 3, true)
                    .unwrap(),
            )
        })
    });
    g.finish();
    let mut g = c.benchmark_group("shoot_run3");
    g.sample_size(10);
    let s3 = start(&model, 3, 10.0);
    let n = full.solve_all(&s3).unwrap().len();
    eprintln!("all: {n} extremals from Run 3's start");
    g.bench_function("all", |b| {
        b.iter(|| black_box(full.solve_all(black_box(&s3)).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
