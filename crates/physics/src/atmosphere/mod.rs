//! The air the vehicle flies through ([`wind`]: mean wind, turbulence, discrete gust):
//! turbulence after the Dryden model ([`dryden`]), frozen in the air mass and sampled along the
//! track, from a seeded generator ([`random`]) so that a series is reproducible and its state
//! serializable. SI units; the turbulence axes are u along the horizontal track through the
//! air, v to its right, w down. The Atmosphere FMU wraps [`Atmosphere`].

pub mod dryden;
pub mod random;
pub mod wind;

pub use dryden::{Dryden, DrydenScales};
pub use random::Random;
pub use wind::{Atmosphere, AtmosphereConfig, Gust, Track, Turbulence};

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Scales short enough that a test run spans thousands of scale lengths.
    fn scales() -> DrydenScales {
        DrydenScales {
            sigma: [1.2, 0.8, 0.5],
            length: [20.0, 10.0, 5.0],
        }
    }

    /// The generated series' power spectral density against the Dryden forms: 2²¹ samples at
    /// 0.05 m (105 km, 5000-20000 scale lengths), Welch's estimate over 256 Hann-windowed
    /// segments of 8192 samples, averaged over bands of 8 bins, so each band's estimate has a
    /// standard error of 1/√2048 = 2.2 %: every band from L·Ω = 0.1 to 40 within 10 % (4.5
    /// standard errors) of the analytic spectrum averaged over the same bins.
    #[test]
    fn the_series_has_the_dryden_spectra() {
        let s = scales();
        let (ds, m, segments) = (0.05, 8192usize, 256usize);
        let mut random = Random::new(2026);
        let mut d = Dryden::new(&mut random);
        // Up to L·Ω = 40 for the shortest scale (Ω_k = 2πk / (m·Δs)).
        let bins: Vec<usize> = (4..=528).collect();
        let hann: Vec<f64> = (0..m)
            .map(|n| 0.5 - 0.5 * (2.0 * PI * n as f64 / m as f64).cos())
            .collect();
        let w2: f64 = hann.iter().map(|w| w * w).sum();
        let mut psd = vec![[0.0; 3]; bins.len()];
        let mut x = vec![[0.0; 3]; m];
        for _ in 0..segments {
            for xi in x.iter_mut() {
                d.advance(ds, &s, &mut random);
                *xi = d.velocity(&s);
            }
            for (b, &k) in bins.iter().enumerate() {
                // One DFT bin by a rotating phasor (recomputed every 256 samples against
                // drift).
                let step = (-2.0 * PI * k as f64 / m as f64).sin_cos();
                let (mut re, mut im) = ([0.0; 3], [0.0; 3]);
                let (mut c, mut sn) = (1.0, 0.0);
                for (n, (xi, w)) in x.iter().zip(&hann).enumerate() {
                    if n % 256 == 0 {
                        (sn, c) = (-2.0 * PI * (k * n) as f64 / m as f64).sin_cos();
                    }
                    for i in 0..3 {
                        re[i] += w * xi[i] * c;
                        im[i] += w * xi[i] * sn;
                    }
                    (c, sn) = (c * step.1 - sn * step.0, sn * step.1 + c * step.0);
                }
                for i in 0..3 {
                    psd[b][i] += ds * (re[i] * re[i] + im[i] * im[i]) / (PI * w2) / segments as f64;
                }
            }
        }
        let omega = |k: usize| 2.0 * PI * k as f64 / (m as f64 * ds);
        let mut worst = [0.0f64; 3];
        for i in 0..3 {
            for band in bins.chunks(8).zip(psd.chunks(8)) {
                let (ks, est) = band;
                let lo = s.length[i] * omega(ks[0]);
                if !(0.1..=40.0).contains(&lo) {
                    continue;
                }
                let measured: f64 = est.iter().map(|e| e[i]).sum::<f64>() / est.len() as f64;
                let model: f64 =
                    ks.iter().map(|&k| s.spectrum(i, omega(k))).sum::<f64>() / ks.len() as f64;
                let err = measured / model - 1.0;
                worst[i] = worst[i].max(err.abs());
                assert!(
                    err.abs() < 0.10,
                    "component {i}, L·Ω = {lo:.3}: {measured:.4e} against {model:.4e}"
                );
            }
        }
        println!("Dryden spectra: worst band of u, v, w off by {worst:.3?}");
    }

    /// The exact discretization at a coarse step: sampled every 2 m with scale lengths of 5 m,
    /// the lag-one autocorrelations are the continuous process's, e^{−Δs/L} (u) and
    /// (1 − Δs/(2L)) e^{−Δs/L} (v, w, the Dryden transverse form), and the variances σ²: within
    /// 4 standard errors over 10⁶ samples (of the correlation ≈ (1 − ρ²)/√N, of the variance
    /// ≈ σ² √(2(1 + ρ²)/((1 − ρ²) N)), the AR(1) estimate, used for all three).
    #[test]
    fn a_coarse_step_keeps_the_statistics() {
        let s = DrydenScales {
            sigma: [1.0, 2.0, 0.5],
            length: [5.0, 5.0, 5.0],
        };
        let (ds, n) = (2.0, 1_000_000);
        let mut random = Random::new(11);
        let mut d = Dryden::new(&mut random);
        let (mut prev, mut sq, mut lag) = (d.velocity(&s), [0.0; 3], [0.0; 3]);
        for _ in 0..n {
            d.advance(ds, &s, &mut random);
            let now = d.velocity(&s);
            for i in 0..3 {
                sq[i] += now[i] * now[i] / n as f64;
                lag[i] += now[i] * prev[i] / n as f64;
            }
            prev = now;
        }
        let r = ds / 5.0;
        let expected = [
            (-r).exp(),
            (1.0 - r / 2.0) * (-r).exp(),
            (1.0 - r / 2.0) * (-r).exp(),
        ];
        for i in 0..3 {
            let rho = lag[i] / sq[i];
            let var = sq[i] / s.sigma[i].powi(2);
            let nf = n as f64;
            let e = expected[i];
            let se_rho = (1.0 - e * e) / nf.sqrt();
            let se_var = (2.0 * (1.0 + e * e) / ((1.0 - e * e) * nf)).sqrt();
            println!("component {i}: rho(2 m) {rho:.4} (exact {e:.4}), variance/sigma² {var:.4}");
            assert!((rho - e).abs() < 4.0 * se_rho, "{i}: rho {rho} vs {e}");
            assert!(
                (var - 1.0).abs() < 4.0 * se_var,
                "{i}: variance ratio {var}"
            );
        }
    }

    /// Same seed, same series; the state round-trips through serde bit for bit.
    #[test]
    fn the_series_is_reproducible_and_resumable() {
        let s = scales();
        let run = |seed| {
            let mut random = Random::new(seed);
            let mut d = Dryden::new(&mut random);
            (0..100)
                .map(|_| {
                    d.advance(0.3, &s, &mut random);
                    d.velocity(&s)
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(5), run(5));
        assert_ne!(run(5), run(6));
        let mut random = Random::new(5);
        let mut d = Dryden::new(&mut random);
        d.advance(0.3, &s, &mut random);
        let bytes = postcard::to_allocvec(&(d, random)).unwrap();
        let (mut d2, mut r2): (Dryden, Random) = postcard::from_bytes(&bytes).unwrap();
        d.advance(0.3, &s, &mut random);
        d2.advance(0.3, &s, &mut r2);
        assert_eq!(d.velocity(&s), d2.velocity(&s));
    }
}
