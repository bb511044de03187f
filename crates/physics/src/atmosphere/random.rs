//! A small seeded random-number generator for reproducible turbulence: xoshiro256++ (Blackman
//! & Vigna) seeded through splitmix64, normal deviates by the Box–Muller transform. The whole
//! state is four words and a spare deviate, serializable, so a series resumes bit for bit on any
//! platform; no global state.

use serde::{Deserialize, Serialize};

/// The generator's state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Random {
    s: [u64; 4],
    /// The second deviate of the last Box–Muller pair, not yet used.
    spare: Option<f64>,
}

impl Random {
    /// The generator for `seed` (every seed, zero too, gives a valid, distinct state).
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut next = || {
            // splitmix64
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
            spare: None,
        }
    }

    /// The next 64 random bits (xoshiro256++).
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform on (0, 1]: the top 53 bits, never 0 (the logarithm below needs it).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal deviate.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let phase = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * phase.sin());
        r * phase.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first ten outputs of xoshiro256++ from the state {1, 2, 3, 4}, as its authors'
    /// reference implementation gives them (`data/xoshiro256pp_state_1_2_3_4.csv`, provenance
    /// in `data/README.md`).
    #[test]
    fn xoshiro_matches_its_reference_sequence() {
        let reference: Vec<u64> = include_str!("../../data/xoshiro256pp_state_1_2_3_4.csv")
            .lines()
            .skip(1)
            .map(|l| l.trim().parse().expect("a 64-bit output"))
            .collect();
        assert_eq!(reference.len(), 10);
        let mut r = Random {
            s: [1, 2, 3, 4],
            spare: None,
        };
        let ours: Vec<u64> = (0..reference.len()).map(|_| r.next_u64()).collect();
        assert_eq!(ours, reference);
    }

    /// Normal deviates: mean 0 and variance 1 within 4 standard errors over 10⁶ draws, and the
    /// fraction beyond 2σ that of the normal law (0.0455) within 4 of its standard errors.
    #[test]
    fn normal_deviates_have_the_normal_law() {
        let mut r = Random::new(7);
        let n = 1_000_000;
        let (mut sum, mut sq, mut tail) = (0.0, 0.0, 0);
        for _ in 0..n {
            let z = r.normal();
            sum += z;
            sq += z * z;
            tail += (z.abs() > 2.0) as usize;
        }
        let nf = n as f64;
        let mean = sum / nf;
        let var = sq / nf - mean * mean;
        let p = tail as f64 / nf;
        assert!(mean.abs() < 4.0 / nf.sqrt(), "{mean}");
        assert!((var - 1.0).abs() < 4.0 * (2.0 / nf).sqrt(), "{var}");
        let p0 = 0.0455;
        assert!((p - p0).abs() < 4.0 * (p0 * (1.0 - p0) / nf).sqrt(), "{p}");
    }

    #[test]
    fn same_seed_same_series_other_seed_other_series() {
        let draw = |seed| {
            let mut r = Random::new(seed);
            (0..5).map(|_| r.normal()).collect::<Vec<_>>()
        };
        assert_eq!(draw(42), draw(42));
        assert_ne!(draw(42), draw(43));
    }
}
