//! The kind job: who wins the vectogram game (Ch. VI) on a line of starts, by the valid roots
//! of the time-to-go quartic (6-95): range 20 000 ft, closing at 500 ft/s, with a growing
//! transverse speed, for a slower and a faster pursuer.
//!
//!     cargo run --release -p dogfight-core --example kind

use dogfight_core::prelude::*;

fn main() -> Result<(), Error> {
    let r = GameParams::default().capture_radius;
    for d in [-5.0, 5.0] {
        let p = KindParams::new(r, d)?;
        println!("D = F_P - F_E = {d} ft/s^2");
        for k in 0..=6 {
            let v_t = 200.0 * k as f64;
            let c = classify(&p, &Reduced::new(20_000.0, -500.0, v_t));
            println!(
                "  v_t {v_t:6.0} ft/s: {:<7} valid roots {}  Value {}",
                c.class.name(),
                c.valid_positive,
                c.value.map_or("-".to_string(), |t| format!("{t:.3} s")),
            );
        }
    }
    Ok(())
}
