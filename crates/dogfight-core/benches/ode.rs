//! DOP853 benchmarks.
//!
//! * `arenstorf_period_rtol1e-10`: one period of the Arenstorf orbit, rtol = atol = 1e-10
//!   (n_rhs = 2785: 176 accepted, 61 rejected steps; printed at start-up).
//! * `lin24_{forward,backward}`: a 24-dimensional linear system (12 weakly coupled,
//!   weakly damped oscillators) over 10 time units at the default tolerances
//!   (rtol 1e-10, atol 1e-12); n_rhs printed at start-up.
//! * `lin24_rhs`: one evaluation of that right-hand side alone, to separate the
//!   integrator's own per-stage overhead from the cost of `f`.
//! * `lin24_integrate_event`: `integrate` with a terminal event located near the end.

use criterion::{criterion_group, criterion_main, Criterion};
use dogfight_core::ode::{integrate, Dop853, Options, StepStatus};
use std::hint::black_box;

const MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)]
const ARENSTORF_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
#[allow(clippy::excessive_precision)]
const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];

fn arenstorf(_t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
    let mu2 = 1.0 - MU;
    let r1 = (y[0] + MU).powi(2) + y[1] * y[1];
    let r2 = (y[0] - mu2).powi(2) + y[1] * y[1];
    let d1 = r1 * r1.sqrt();
    let d2 = r2 * r2.sqrt();
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = y[0] + 2.0 * y[3] - mu2 * (y[0] + MU) / d1 - MU * (y[0] - mu2) / d2;
    dy[3] = y[1] - 2.0 * y[2] - mu2 * y[1] / d1 - MU * y[1] / d2;
}

/// y' = A y, A = block-diagonal rotations with frequencies 1..2.1, damping 0.01 and a
/// nearest-neighbour coupling 0.05 between the oscillators.
fn lin24(_t: f64, y: &[f64; 24], dy: &mut [f64; 24]) {
    for i in 0..12 {
        let w = 1.0 + 0.1 * i as f64;
        let (p, q) = (y[2 * i], y[2 * i + 1]);
        let left = if i > 0 { y[2 * i - 2] } else { 0.0 };
        let right = if i < 11 { y[2 * i + 2] } else { 0.0 };
        dy[2 * i] = w * q - 0.01 * p;
        dy[2 * i + 1] = -w * p - 0.01 * q + 0.05 * (left + right - 2.0 * p);
    }
}

fn lin24_y0() -> [f64; 24] {
    let mut y = [0.0; 24];
    for i in 0..12 {
        y[2 * i] = (i as f64 * 0.3).cos();
        y[2 * i + 1] = (i as f64 * 0.7).sin();
    }
    y
}

fn solve<const N: usize>(
    f: fn(f64, &[f64; N], &mut [f64; N]),
    t0: f64,
    y0: [f64; N],
    t1: f64,
    opts: &Options,
) -> Dop853<[f64; N]> {
    let mut sys = f;
    let mut s = Dop853::new(&mut sys, t0, y0, t1, opts).unwrap();
    while s.step(&mut sys).unwrap() == StepStatus::Stepped {}
    s
}

fn benches(c: &mut Criterion) {
    let tol10 = Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Options::default()
    };
    let dflt = Options::default();
    let a = solve(arenstorf, 0.0, ARENSTORF_Y0, ARENSTORF_T, &tol10);
    eprintln!("arenstorf rtol 1e-10: {:?}", a.stats());
    let f = solve(lin24, 0.0, lin24_y0(), 10.0, &dflt);
    eprintln!("lin24 forward:  {:?}", f.stats());
    let b = solve(lin24, 0.0, lin24_y0(), -10.0, &dflt);
    eprintln!("lin24 backward: {:?}", b.stats());

    c.bench_function("arenstorf_period_rtol1e-10", |bch| {
        bch.iter(|| {
            solve(arenstorf, 0.0, black_box(ARENSTORF_Y0), ARENSTORF_T, &tol10)
                .y()
                .to_owned()
        })
    });
    c.bench_function("lin24_forward", |bch| {
        bch.iter(|| *solve(lin24, 0.0, black_box(lin24_y0()), 10.0, &dflt).y())
    });
    c.bench_function("lin24_backward", |bch| {
        bch.iter(|| *solve(lin24, 0.0, black_box(lin24_y0()), -10.0, &dflt).y())
    });
    c.bench_function("lin24_rhs", |bch| {
        let y = lin24_y0();
        let mut dy = [0.0; 24];
        bch.iter(|| {
            lin24(0.0, black_box(&y), &mut dy);
            black_box(dy[3])
        })
    });
    c.bench_function("lin24_integrate_event", |bch| {
        bch.iter(|| {
            let mut sys = lin24;
            let mut ev = |t: f64, _y: &[f64; 24]| t - 9.5;
            integrate(
                &mut sys,
                0.0,
                black_box(lin24_y0()),
                10.0,
                &dflt,
                &mut [&mut ev],
                &mut |_| {},
            )
            .unwrap()
            .t
        })
    });
}

criterion_group!(ode, benches);
criterion_main!(ode);
