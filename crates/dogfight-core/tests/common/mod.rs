//! Shared helpers for the integration tests: the seeded random inputs (the crate's one
//! policy, [`dogfight_core::rng`]), the property-test configuration, and comparisons.
#![allow(dead_code)]

use dogfight_core::rng::{self, Salt};
use proptest::test_runner::{Config as ProptestConfig, RngSeed};

/// Seeded test inputs: the ChaCha8 stream `index` of `seed`, salted for tests
/// ([`Salt::TEST`]), so every test sees the same numbers on every machine.
pub struct Rng(rng::Rng);

impl Rng {
    /// Stream 0 of `seed`.
    pub fn new(seed: u64) -> Self {
        Self::stream(seed, 0)
    }

    /// Stream `index` of `seed` (one per item: an item's inputs do not depend on the others).
    pub fn stream(seed: u64, index: u64) -> Self {
        Rng(Salt::TEST.stream(seed, index))
    }

    pub fn next_u64(&mut self) -> u64 {
        rng::RngCore::next_u64(&mut self.0)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        rng::uniform(&mut self.0, lo, hi)
    }

    /// A uniformly distributed unit vector.
    pub fn unit_vector(&mut self) -> [f64; 3] {
        rng::unit_vector(&mut self.0)
    }
}

/// The property tests' configuration: reproducible runs with a fixed seed unless
/// `PROPTEST_RNG_SEED` says otherwise (proptest's default is a new random seed each run, which
/// made CI results depend on luck); no failure-persistence files in the source tree;
/// `PROPTEST_CASES` overrides the count.
pub fn proptest_config(cases: u32) -> ProptestConfig {
    let env = ProptestConfig::default();
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(cases),
        rng_seed: match env.rng_seed {
            RngSeed::Random => RngSeed::Fixed(1971),
            seed => seed,
        },
        failure_persistence: None,
        ..env
    }
}

/// Relative difference with a floor on the scale.
pub fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}
