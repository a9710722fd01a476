//! The seeded generator of the random sweep modes.

/// SplitMix64 (Steele, Lea & Flood 2014): a small, fully specified generator, so that a seed
/// gives the same points on every platform and version.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

/// The counter increment (the golden ratio in 64 bits).
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

impl SplitMix64 {
    /// Generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// The generator of `seed` after `k` draws (the state is a counter: O(1)).
    pub fn skip(seed: u64, k: u64) -> Self {
        Self(seed.wrapping_add(k.wrapping_mul(GAMMA)))
    }
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GAMMA);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// A uniformly random permutation of 0..n (Fisher–Yates).
    pub fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = (self.next_u64() % (i as u64 + 1)) as usize;
            p.swap(i, j);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_is_a_permutation_and_uniform_in_unit_interval() {
        let mut r = SplitMix64::new(1);
        let mut p = r.permutation(100);
        p.sort();
        assert_eq!(p, (0..100).collect::<Vec<_>>());
        let xs: Vec<f64> = (0..10_000).map(|_| r.next_f64()).collect();
        assert!(xs.iter().all(|x| (0.0..1.0).contains(x)));
        // mean of U(0,1): 0.5 ± 5 sd (sd = 1/sqrt(12 n) = 0.0029)
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!((mean - 0.5).abs() < 0.015, "{mean}");
    }

    #[test]
    fn skip_jumps_to_the_kth_draw() {
        let mut seq = SplitMix64::new(7);
        for k in 0..50 {
            assert_eq!(SplitMix64::skip(7, k).next_u64(), seq.next_u64(), "{k}");
        }
    }
}
