//! Seeded sampling of the `[random]` axes: uniform or Latin hypercube, from a self-contained
//! SplitMix64 generator, so a seed gives the same samples on every machine and with every version of
//! every dependency.

/// SplitMix64 (Steele, Lea, Flood 2014): 64-bit state, full period, passes BigCrush.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in 0..n (n > 0), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}

/// How the `[random]` points are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Independent uniform draws per sample and axis.
    Uniform,
    /// Latin hypercube: each axis's range cut into n equal strata, one sample per stratum, the strata
    /// paired across axes by independent random permutations.
    LatinHypercube,
}

impl Sampling {
    /// The spelling in the spec file.
    pub fn name(self) -> &'static str {
        match self {
            Sampling::Uniform => "uniform",
            Sampling::LatinHypercube => "latin_hypercube",
        }
    }
}

/// `n` points in the unit cube [0, 1)^dims, row by row (`out[i][a]` = sample i, axis a).
///
/// Uniform draws sample-major (sample 0 axis 0, sample 0 axis 1, ...). Latin hypercube draws axis by
/// axis: a Fisher–Yates permutation of the strata, then one offset per sample inside its stratum.
pub fn unit_samples(n: usize, dims: usize, seed: u64, sampling: Sampling) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut out = vec![vec![0.0; dims]; n];
    match sampling {
        Sampling::Uniform => {
            for row in &mut out {
                for u in row.iter_mut() {
                    *u = rng.next_f64();
                }
            }
        }
        Sampling::LatinHypercube => {
            for a in 0..dims {
                let mut strata: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    strata.swap(i, rng.below(i as u64 + 1) as usize);
                }
                for (row, stratum) in out.iter_mut().zip(strata) {
                    row[a] = (stratum as f64 + rng.next_f64()) / n as f64;
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercube_puts_one_sample_in_every_stratum_of_every_axis() {
        let n = 17;
        let s = unit_samples(n, 3, 42, Sampling::LatinHypercube);
        for a in 0..3 {
            let mut strata: Vec<usize> = s.iter().map(|r| (r[a] * n as f64).floor() as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "axis {a}");
        }
    }

    #[test]
    fn samples_are_seeded_and_in_the_unit_interval() {
        for sampling in [Sampling::Uniform, Sampling::LatinHypercube] {
            let a = unit_samples(50, 2, 7, sampling);
            assert_eq!(a, unit_samples(50, 2, 7, sampling));
            assert_ne!(a, unit_samples(50, 2, 8, sampling));
            assert!(a.iter().flatten().all(|u| (0.0..1.0).contains(u)));
        }
    }

    #[test]
    fn splitmix_matches_the_reference_sequence() {
        // First outputs of the reference C implementation for seed 1234567.
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
    }
}
