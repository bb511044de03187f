//! Dryden turbulence (MIL-F-8785C §3.7.2, MIL-HDBK-1797 App. A): three velocity components
//! of frozen turbulence, sampled along the distance `s` flown through the air (Taylor's
//! hypothesis: the vehicle moves through a pattern fixed in the air mass, so the spatial
//! frequency Ω (rad/m) is what matters, not time).
//!
//! One-sided spectra, Ω in rad/m, `σ` the intensity and `L` the scale length of each
//! component:
//!
//! ```text
//! Φ_u(Ω) = σ_u² (2 L_u / π) / (1 + (L_u Ω)²)
//! Φ_v(Ω) = σ_v² (L_v / π) (1 + 3 (L_v Ω)²) / (1 + (L_v Ω)²)²      (the same form for w)
//! ```
//!
//! Each is the output of a linear filter driven by white noise in `s`: the longitudinal
//! component a first-order one, `1/(1 + L p)`, the transverse ones `(1 + √3 L p)/(1 + L p)²`
//! (p the Laplace variable of `s`). The filters are discretized *exactly* over any step `Δs`:
//! the state moves with `e^{A Δs}` and receives noise of covariance `P − e^{A Δs} P e^{Aᵀ Δs}`, `P`
//! the stationary covariance (a Gauss-Markov process sampled at any spacing has exactly the
//! continuous process's statistics), so the series is right for any airspeed and step, and the
//! variance of each component is σ² exactly.

use super::random::Random;
use serde::{Deserialize, Serialize};

/// Metres per foot (the standards give their formulas in ft).
const FOOT: f64 = 0.3048;

/// Intensity σ (m/s) and scale length L (m) of the three turbulence components, in the
/// turbulence axes (u along the horizontal track through the air, v to its right, w down).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DrydenScales {
    /// σ_u, σ_v, σ_w (m/s).
    pub sigma: [f64; 3],
    /// L_u, L_v, L_w (m).
    pub length: [f64; 3],
}

impl DrydenScales {
    /// The low-altitude model (MIL-F-8785C, MIL-HDBK-1797; altitudes 10 … 1000 ft, clamped
    /// there): with h in ft, `L_w = h`, `L_u = L_v = h / (0.177 + 0.000823 h)^1.2`,
    /// `σ_w = 0.1 W20`, `σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4`; `w20` the mean wind speed
    /// at 20 ft (m/s): 15 kt light, 30 kt moderate, 45 kt severe.
    pub fn low_altitude(altitude: f64, w20: f64) -> Self {
        let h = (altitude / FOOT).clamp(10.0, 1000.0);
        let k = 0.177 + 0.000823 * h;
        let sigma_w = 0.1 * w20;
        let sigma_uv = sigma_w / k.powf(0.4);
        let l_uv = h / k.powf(1.2) * FOOT;
        Self {
            sigma: [sigma_uv, sigma_uv, sigma_w],
            length: [l_uv, l_uv, h * FOOT],
        }
    }

    /// The one-sided power spectral density of component `i` (0 = u, 1 = v, 2 = w) at the
    /// spatial frequency `omega` (rad/m), in (m/s)²/(rad/m).
    pub fn spectrum(&self, i: usize, omega: f64) -> f64 {
        let (s2, l) = (self.sigma[i].powi(2), self.length[i]);
        let x = (l * omega).powi(2);
        if i == 0 {
            s2 * 2.0 * l / std::f64::consts::PI / (1.0 + x)
        } else {
            s2 * l / std::f64::consts::PI * (1.0 + 3.0 * x) / (1.0 + x).powi(2)
        }
    }
}

/// The three shaping filters' states, free of the intensities, so that the scales may
/// change with altitude along the way (`Serialize`: a series can be saved and resumed bit for
/// bit).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Dryden {
    /// Longitudinal: the first-order filter's state, of unit variance.
    u: f64,
    /// Transverse v, w: the two cascaded first-order stages `y1' = −y1/L + ξ`,
    /// `y2' = −y2/L + y1` of `1/(1 + L p)²` under unit-intensity noise, normalized by their
    /// scale: `z = (y1/√L, y2/L^{3/2})`, whose stationary covariance is the same for every L.
    vw: [[f64; 2]; 2],
}

impl Dryden {
    /// A series started from its stationary distribution: the first sample is already a
    /// draw of the turbulence, not a calm that builds up.
    pub fn new(random: &mut Random) -> Self {
        let mut d = Dryden {
            u: random.normal(),
            vw: [[0.0; 2]; 2],
        };
        let [l11, l21, l22] = cholesky(STATIONARY);
        for state in d.vw.iter_mut() {
            let (n1, n2) = (random.normal(), random.normal());
            *state = [l11 * n1, l21 * n1 + l22 * n2];
        }
        d
    }

    /// The turbulence velocity (u, v, w in the turbulence axes, m/s) now.
    pub fn velocity(&self, scales: &DrydenScales) -> [f64; 3] {
        [
            scales.sigma[0] * self.u,
            transverse_output(&self.vw[0], scales.sigma[1]),
            transverse_output(&self.vw[1], scales.sigma[2]),
        ]
    }

    /// Advances the series by `ds` metres of flight through the air (exact for any `ds` ≥ 0).
    pub fn advance(&mut self, ds: f64, scales: &DrydenScales, random: &mut Random) {
        if ds <= 0.0 {
            return;
        }
        // Longitudinal: x ← a x + √(1 − a²) n (unit variance; σ_u scales the output).
        let a = (-ds / scales.length[0]).exp();
        self.u = a * self.u + (1.0 - a * a).max(0.0).sqrt() * random.normal();
        for (k, z) in self.vw.iter_mut().enumerate() {
            let r = ds / scales.length[k + 1];
            let e = (-r).exp();
            // e^{A Δs} for A = [[−1/L, 0], [1, −1/L]] is e^{−Δs/L} [[1, 0], [Δs, 1]]; on the
            // normalized states, e^{−r} [[1, 0], [r, 1]] with r = Δs/L.
            let phi = [[e, 0.0], [e * r, e]];
            let q = noise_covariance(&phi, STATIONARY);
            let [l11, l21, l22] = cholesky(q);
            let (n1, n2) = (random.normal(), random.normal());
            let moved = [phi[0][0] * z[0], phi[1][0] * z[0] + phi[1][1] * z[1]];
            *z = [moved[0] + l11 * n1, moved[1] + l21 * n1 + l22 * n2];
        }
    }
}

/// The stationary covariance [P11, P12, P22] of the normalized cascade states: the Lyapunov
/// equation's solution L/2, L²/4, L³/4 for `y1' = −y1/L + ξ`, `y2' = −y2/L + y1` under
/// unit-intensity white noise, divided by L, L², L³.
const STATIONARY: [f64; 3] = [0.5, 0.25, 0.25];

/// `P − Φ P Φᵀ` for a lower-triangular 2×2 `Φ` and symmetric `P` = [P11, P12, P22].
fn noise_covariance(phi: &[[f64; 2]; 2], p: [f64; 3]) -> [f64; 3] {
    let [p11, p12, p22] = p;
    let (a, c, d) = (phi[0][0], phi[1][0], phi[1][1]);
    // Φ P Φᵀ with Φ = [[a, 0], [c, d]].
    let m11 = a * a * p11;
    let m12 = a * (c * p11 + d * p12);
    let m22 = c * c * p11 + 2.0 * c * d * p12 + d * d * p22;
    [p11 - m11, p12 - m12, p22 - m22]
}

/// The Cholesky factor [l11, l21, l22] of a symmetric positive semi-definite 2×2 matrix
/// [a11, a21, a22] (zero where round-off leaves a tiny negative pivot).
fn cholesky([a11, a21, a22]: [f64; 3]) -> [f64; 3] {
    let l11 = a11.max(0.0).sqrt();
    let l21 = if l11 > 0.0 { a21 / l11 } else { 0.0 };
    let l22 = (a22 - l21 * l21).max(0.0).sqrt();
    [l11, l21, l22]
}

/// The transverse filter's output `σ L^{−3/2} (√3 L y1 + (1 − √3) y2) = σ (√3 z1 + (1 − √3) z2)`:
/// the numerator `1 + √3 L p` of the Dryden form on the cascade `1/(p + 1/L)²`, scaled to
/// variance σ² (with the stationary covariance above, `√3 z1 + (1 − √3) z2` has variance
/// 3/2 + (√3 − 3)/2 + (4 − 2√3)/4 = 1).
fn transverse_output(z: &[f64; 2], sigma: f64) -> f64 {
    let r3 = 3f64.sqrt();
    sigma * (r3 * z[0] + (1.0 - r3) * z[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The low-altitude scales at 100 ft in moderate turbulence (W20 = 30 kt), worked by hand
    /// from the standard's formulas: k = 0.177 + 0.0823 = 0.2593; L_u = 100 / k^1.2 ft.
    #[test]
    fn low_altitude_scales_follow_the_formulas() {
        let knot = 1852.0 / 3600.0;
        let s = DrydenScales::low_altitude(100.0 * FOOT, 30.0 * knot);
        let k: f64 = 0.2593;
        assert!((s.length[2] - 30.48).abs() < 1e-9);
        assert!((s.length[0] / FOOT - 100.0 / k.powf(1.2)).abs() < 1e-9);
        assert!((s.sigma[2] - 3.0 * knot).abs() < 1e-12);
        assert!((s.sigma[0] - 3.0 * knot / k.powf(0.4)).abs() < 1e-12);
    }

    /// The Dryden forms integrate to σ² over 0 … ∞ (the definition of the one-sided PSD's
    /// normalization): a check of the spectra's constants, by quadrature in Ω = tan(θ)/L.
    #[test]
    fn the_spectra_integrate_to_the_variance() {
        let s = DrydenScales {
            sigma: [1.3, 0.7, 0.9],
            length: [40.0, 25.0, 10.0],
        };
        for i in 0..3 {
            let n = 20000;
            let l = s.length[i];
            let integral: f64 = (0..n)
                .map(|k| {
                    let th = (k as f64 + 0.5) / n as f64 * std::f64::consts::FRAC_PI_2;
                    let omega = th.tan() / l;
                    s.spectrum(i, omega) / (l * th.cos().powi(2))
                })
                .sum::<f64>()
                * std::f64::consts::FRAC_PI_2
                / n as f64;
            assert!(
                (integral / s.sigma[i].powi(2) - 1.0).abs() < 1e-6,
                "{i}: {integral}"
            );
        }
    }
}
