//! The sweep job: 200 seeded random terminal states on the usable part of the capture
//! sphere, each integrated 10 s backward (standard model), tallied by stop reason.
//!
//!     cargo run --release -p dogfight-core --example sweep

use std::collections::BTreeMap;

use dogfight_core::prelude::*;

fn main() {
    let params = GameParams::default();
    let (r, ranges) = (params.capture_radius, TerminalRanges::default());
    let design = Design::Random { n: 200, seed: 5 };
    let mut stops: BTreeMap<&str, usize> = BTreeMap::new();
    let mut worst_h: f64 = 0.0;
    for i in 0..design.len() {
        let row = backward_summary(
            |_| Standard::new(&params),
            design.draw(&ranges, i, r),
            r,
            10.0,
            &BackwardOptions::default(),
        );
        *stops.entry(row.stop).or_default() += 1;
        if let Some(inv) = row.invariants {
            worst_h = worst_h.max(inv.hamiltonian_max_abs);
        }
    }
    println!("{} rows, seed 5:", design.len());
    for (stop, n) in &stops {
        println!("  {stop:<24} {n}");
    }
    println!("  max |H| over every integrated row: {worst_h:.2e}");
}
