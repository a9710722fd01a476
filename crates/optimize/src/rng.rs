//! The seeded generator: SplitMix64 (Steele, Lea & Flood 2014), a small fully specified
//! generator, so that a seed gives the same search on every platform, version and thread count.
//!
//! Each generation draws from its own stream, [`Rng::stream`]`(seed, generation, purpose)`:
//! the offspring of generation g depend only on the seed, g and the parent population, never
//! on a generator state carried across generations. A checkpoint therefore needs only the
//! population.

/// SplitMix64.
#[derive(Debug, Clone)]
pub struct Rng(u64);

/// The counter increment (the golden ratio in 64 bits).
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// Generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The independent stream of (`seed`, `generation`, `purpose`): the seed mixed with the
    /// other two through the SplitMix64 finaliser.
    pub fn stream(seed: u64, generation: u64, purpose: u64) -> Self {
        let a = mix(seed ^ GAMMA);
        let b = mix(a ^ generation.wrapping_mul(GAMMA).wrapping_add(1));
        Self(mix(b ^ purpose
            .wrapping_mul(0xD1B5_4A32_D192_ED03)
            .wrapping_add(2)))
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GAMMA);
        mix(self.0)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in 0..n (n ≥ 1; multiply-shift, bias below 2⁻⁶⁴·n).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// A uniformly random permutation of 0..n (Fisher–Yates).
    pub fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = self.below(i + 1);
            p.swap(i, j);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let a: Vec<u64> = (0..4).map(|_| Rng::stream(1, 2, 0).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let mut seen = std::collections::BTreeSet::new();
        for s in 0..4 {
            for g in 0..4 {
                for p in 0..3 {
                    assert!(seen.insert(Rng::stream(s, g, p).next_u64()));
                }
            }
        }
    }

    #[test]
    fn uniform_draws_have_the_uniform_mean() {
        let mut r = Rng::new(3);
        let n = 20_000;
        let mean = (0..n).map(|_| r.next_f64()).sum::<f64>() / n as f64;
        // sd of the mean of U(0,1): 1/sqrt(12 n) = 0.002; 5 sd
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
        let hits = (0..n).filter(|_| r.below(4) == 3).count() as f64 / n as f64;
        assert!((hits - 0.25).abs() < 0.02, "{hits}");
        let mut p = r.permutation(50);
        p.sort();
        assert_eq!(p, (0..50).collect::<Vec<_>>());
    }
}
