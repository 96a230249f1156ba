//! Tests of the quartic root finder and the vectogram time-to-go (src/quartic/), one module per
//! concern: the companion-matrix reference, real roots of general polynomials, and the
//! vectogram quartic.
//!
//! Tolerances (relative to the root unless stated):
//! * simple, well-separated roots: 1e-12;
//! * roots of a polynomial with rounded coefficients: additionally 16 eps kappa, with
//!   kappa = S(x) / |x p'(x)| the root's relative condition number (S = sum |c_i| |x|^i);
//! * double roots: exact (1e-15) for exact coefficients, else the width of the band where
//!   |p| <= 64 eps S, sqrt(2 * 64 eps S / |p''|) (~ sqrt(eps));
//! * triple roots: cbrt(6 * 64 eps S / |p'''|) (~ eps^(1/3)); quadruple: the 4th-root analogue.
//!
//! The independent reference is the eigenvalues of the balanced companion matrix by the
//! Francis double-shift QR iteration (EISPACK hqr / balanc, transcribed below).

// (the reference is a 1-based transcription; index loops keep it recognisable)
#![allow(clippy::needless_range_loop)]

use dogfight_core::geom::{axpy, dot, norm};
use dogfight_core::quartic::{
    real_roots, time_to_go, try_real_roots, vectogram_quartic, PolyError, Roots,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

#[path = "../common/mod.rs"]
mod common;

mod companion;
mod roots;
mod vectogram;

const EPS: f64 = f64::EPSILON;

/// The shared configuration ([`common::proptest_config`]) without a bound on rejected
/// draws (several generators here filter heavily, e.g. for well-separated roots).
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        max_global_rejects: u32::MAX,
        max_local_rejects: u32::MAX,
        ..common::proptest_config(cases)
    }
}

// ------------------------------------------------------------------------------------
// Helpers (independent of the module under test)
// ------------------------------------------------------------------------------------

fn p(c: &[f64; 5], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

fn dp(c: &[f64; 5], x: f64) -> f64 {
    (1..5).rev().fold(0.0, |acc, i| acc * x + i as f64 * c[i])
}

fn d2p(c: &[f64; 5], x: f64) -> f64 {
    (2..5)
        .rev()
        .fold(0.0, |acc, i| acc * x + (i * (i - 1)) as f64 * c[i])
}

fn d3p(c: &[f64; 5], x: f64) -> f64 {
    6.0 * c[3] + 24.0 * c[4] * x
}

fn scale(c: &[f64; 5], x: f64) -> f64 {
    c.iter()
        .rev()
        .fold(0.0, |acc, &ci| acc * x.abs() + ci.abs())
}

/// Relative condition number of a simple root.
fn kappa(c: &[f64; 5], x: f64) -> f64 {
    scale(c, x) / (x.abs() * dp(c, x).abs())
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

// Double-double construction of a * prod (x - r_i) * prod (x^2 + b_j x + c_j), each final
// coefficient correctly rounded (to within ~1 ulp).
#[derive(Clone, Copy)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn dd_add(x: Dd, y: Dd) -> Dd {
    let s = two_sum(x.0, y.0);
    let t = s.1 + x.1 + y.1;
    let h = s.0 + t;
    Dd(h, t - (h - s.0))
}

fn dd_mul_f(x: Dd, b: f64) -> Dd {
    let ph = x.0 * b;
    let pl = x.0.mul_add(b, -ph) + x.1 * b;
    let h = ph + pl;
    Dd(h, pl - (h - ph))
}

struct Builder {
    c: [Dd; 5],
    deg: usize,
}

impl Builder {
    fn new(a: f64) -> Self {
        let mut c = [Dd(0.0, 0.0); 5];
        c[0] = Dd(a, 0.0);
        Builder { c, deg: 0 }
    }
    /// times (x - r)
    fn root(mut self, r: f64) -> Self {
        let old = self.c;
        for i in 0..=self.deg + 1 {
            let shifted = if i > 0 { old[i - 1] } else { Dd(0.0, 0.0) };
            let times = if i <= self.deg {
                dd_mul_f(old[i], -r)
            } else {
                Dd(0.0, 0.0)
            };
            self.c[i] = dd_add(shifted, times);
        }
        self.deg += 1;
        self
    }
    /// times (x^2 + b x + c)
    fn quad(mut self, b: f64, c: f64) -> Self {
        let old = self.c;
        for i in 0..=self.deg + 2 {
            let mut acc = Dd(0.0, 0.0);
            if i >= 2 {
                acc = dd_add(acc, old[i - 2]);
            }
            if i >= 1 && i - 1 <= self.deg {
                acc = dd_add(acc, dd_mul_f(old[i - 1], b));
            }
            if i <= self.deg {
                acc = dd_add(acc, dd_mul_f(old[i], c));
            }
            self.c[i] = acc;
        }
        self.deg += 2;
        self
    }
    fn build(self) -> [f64; 5] {
        let mut out = [0.0; 5];
        for i in 0..5 {
            out[i] = self.c[i].0 + self.c[i].1;
        }
        out
    }
}

fn from_roots(a: f64, rs: &[f64]) -> [f64; 5] {
    rs.iter().fold(Builder::new(a), |b, &r| b.root(r)).build()
}

fn roots_of(c: [f64; 5]) -> Vec<f64> {
    real_roots(c).as_slice().to_vec()
}

fn assert_sorted(r: &Roots) {
    for w in r.as_slice().windows(2) {
        assert!(w[0] <= w[1], "not sorted: {r:?}");
    }
}

/// The residual bound every reported root must meet.
fn assert_residuals(c: &[f64; 5], r: &Roots, k: f64) {
    for &x in r.as_slice() {
        assert!(x.is_finite(), "non-finite root {x} of {c:?}");
        let res = p(c, x).abs();
        let bound = k * EPS * scale(c, x);
        assert!(
            res <= bound,
            "residual |p({x:e})| = {res:e} > {bound:e} for {c:?} (roots {r:?})"
        );
    }
}
