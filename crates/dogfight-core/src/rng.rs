//! The one seeded random-number policy of the workspace.
//!
//! Every random number comes from a ChaCha8 stream named by a seed and an index:
//! [`stream`]`(seed, i)` is the generator of item `i` (a sweep's row, a study's start, an
//! episode), so an item never depends on how many came before it, on threads, shards or
//! resumption. Independent uses of the same seed (terminal draws and random durations of one
//! sweep, say) are kept apart by a [`Salt`]. Uniform numbers are formed here from 53 random
//! bits, so results never depend on a distribution crate's version.
//!
//! ```
//! use dogfight_core::rng::{stream, uniform, Salt};
//! let a = uniform(&mut stream(7, 3), -1.0, 1.0);
//! let b = uniform(&mut stream(7, 3), -1.0, 1.0);
//! assert_eq!(a, b); // same seed and index: same number
//! assert!((-1.0..1.0).contains(&a));
//! let c = uniform(&mut Salt::DURATION.stream(7, 3), -1.0, 1.0);
//! assert_ne!(a, c); // another use of the same seed
//! ```

pub use rand_chacha::rand_core::RngCore;
use rand_chacha::rand_core::SeedableRng;
pub use rand_chacha::ChaCha8Rng as Rng;

/// The generator of item `index` of the random design seeded by `seed`.
pub fn stream(seed: u64, index: u64) -> Rng {
    let mut rng = Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

/// A constant that separates independent uses of one seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Salt(pub u64);

impl Salt {
    /// Random durations of a sweep (apart from its terminal draws).
    pub const DURATION: Salt = Salt(0x9e37_79b9_7f4a_7c15);
    /// Test and benchmark inputs.
    pub const TEST: Salt = Salt(0x5eed_0fd0_6f16_4700);

    /// The generator of item `index` for this use of `seed`.
    pub fn stream(self, seed: u64, index: u64) -> Rng {
        stream(seed ^ self.0, index)
    }
}

/// A uniform number in [0, 1) from 53 random bits.
#[inline]
pub fn unit_interval(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform number in [lo, hi) (lo when the interval is empty).
#[inline]
pub fn uniform(rng: &mut impl RngCore, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * unit_interval(rng)
}

/// A uniformly distributed unit vector in three dimensions (by the normalised Gaussian-free
/// method of Marsaglia 1972: a uniform point of the unit disk lifted to the sphere).
pub fn unit_vector(rng: &mut impl RngCore) -> [f64; 3] {
    loop {
        let a = uniform(rng, -1.0, 1.0);
        let b = uniform(rng, -1.0, 1.0);
        let s = a * a + b * b;
        if s < 1.0 && s > 0.0 {
            let k = 2.0 * (1.0 - s).sqrt();
            return [a * k, b * k, 1.0 - 2.0 * s];
        }
    }
}
