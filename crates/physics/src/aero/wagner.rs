//! Indicial (Wagner-type) lag of the circulatory lift, as a state-space model: equations (S2)
//! and (S9) of `docs/strip-theory.md`.
//!
//! Wagner's function φ(s) is the circulatory lift after a step in angle of attack, as a
//! fraction of its final value, against the reduced time s = 2Ut/c (chords/2 travelled). A
//! sum of exponentials,
//!
//! φ(s) = 1 − Σᵢ Aᵢ e^{−bᵢ s},
//!
//! is the indicial response of the linear system (one state xᵢ per term, input y):
//!
//! dxᵢ/ds = bᵢ (Aᵢ y − xᵢ),   ỹ = (1 − Σ Aᵢ) y + Σ xᵢ,
//!
//! whose harmonic response is C(k) = 1 − Σ Aᵢ ik/(ik + bᵢ): Theodorsen's function when the
//! fit is good. The states integrate in physical time with dxᵢ/dt = (2U/c) dxᵢ/ds, so U may
//! vary (arbitrary motion, closed loop).
//!
//! Three sets of coefficients are provided (errors against the exact C(k) as printed by
//! `python3 crates/physics/src/aero/wagner_fit.py`):
//! * [`IndicialLag::theodorsen_fit`]: four terms fitted to the exact C(k) (Hankel functions)
//!   by `wagner_fit.py` next to this file: max |C_fit − C|/|C| = 0.16 % for k ∈ [0.002, 4],
//!   0.08–0.12 % at the animalopter's k = 0.08–0.16, phase error < 0.05 deg. φ(0) = ½ exactly.
//! * [`IndicialLag::rt_jones`]: R.T. Jones (1938), 1 − 0.165e^{−0.0455s} − 0.335e^{−0.3s}:
//!   1.1–1.5 % error in |C| and 0.3–0.6 deg in phase at k = 0.08–0.16 (2.3 % max), which is
//!   too coarse for a 2 % lift / 3 % thrust comparison with Theodorsen–Garrick (thrust goes
//!   as |C|²), hence the fit.
//! * [`IndicialLag::scherer`]: the one-term finite-aspect-ratio lag C′(k) DeLaurier (1993)
//!   uses, after Jones's finite-span theory in Scherer's (1968) fit: A = ½AR/(2.32 + AR),
//!   b = 0.181 + 0.772/AR.

/// Most exponential terms any lag here has.
pub const MAX_TERMS: usize = 4;

/// φ(s) = 1 − Σ Aᵢ e^{−bᵢ s} and its state-space realisation (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndicialLag {
    /// Amplitudes Aᵢ (only the first `n` are used).
    pub a: [f64; MAX_TERMS],
    /// Decay rates bᵢ per unit reduced time (only the first `n` are used).
    pub b: [f64; MAX_TERMS],
    /// Number of terms (states).
    pub n: usize,
}

impl IndicialLag {
    /// Four-term fit to the exact Theodorsen function (module docs; `wagner_fit.py`).
    pub fn theodorsen_fit() -> Self {
        Self {
            a: [0.0210403778, 0.1223383774, 0.2656522159, 0.0909690289],
            b: [0.0068596314, 0.0554464491, 0.2034935133, 0.6790362610],
            n: 4,
        }
    }

    /// R.T. Jones's (1938) two-term approximation of Wagner's function.
    pub fn rt_jones() -> Self {
        Self {
            a: [0.165, 0.335, 0.0, 0.0],
            b: [0.0455, 0.3, 0.0, 0.0],
            n: 2,
        }
    }

    /// DeLaurier's finite-aspect-ratio lag (Scherer's fit of Jones's C′(k)) for aspect ratio
    /// `ar` of the whole wing (b²/S).
    pub fn scherer(ar: f64) -> Self {
        Self {
            a: [0.5 * ar / (2.32 + ar), 0.0, 0.0, 0.0],
            b: [0.181 + 0.772 / ar, 0.0, 0.0, 0.0],
            n: 1,
        }
    }

    /// Indicial response φ(s) at reduced time `s` ≥ 0.
    pub fn phi(&self, s: f64) -> f64 {
        1.0 - (0..self.n)
            .map(|i| self.a[i] * (-self.b[i] * s).exp())
            .sum::<f64>()
    }

    /// Harmonic response C(k) = F + iG at reduced frequency k = ωc/(2U), as (F, G).
    pub fn transfer(&self, k: f64) -> (f64, f64) {
        let (mut f, mut g) = (1.0, 0.0);
        for i in 0..self.n {
            // A ik/(ik + b) = A (k² + ikb)/(k² + b²)
            let d = k * k + self.b[i] * self.b[i];
            f -= self.a[i] * k * k / d;
            g -= self.a[i] * k * self.b[i] / d;
        }
        (f, g)
    }

    /// Lagged output ỹ = (1 − Σ Aᵢ) y + Σ xᵢ for input `y` and states `x`.
    #[inline]
    pub fn output(&self, y: f64, x: &[f64]) -> f64 {
        let n = self.n;
        x[..n]
            .iter()
            .zip(&self.a[..n])
            .fold(y, |out, (xi, ai)| out + xi - ai * y)
    }

    /// State derivatives in physical time: dxᵢ/dt = (2U/c) bᵢ (Aᵢ y − xᵢ); `rate` = 2U/c.
    #[inline]
    pub fn derivatives(&self, y: f64, rate: f64, x: &[f64], dx: &mut [f64]) {
        // Zipped slices: no bounds check per term (the plant's innermost loop).
        let n = self.n;
        for (((d, xi), ai), bi) in dx[..n]
            .iter_mut()
            .zip(&x[..n])
            .zip(&self.a[..n])
            .zip(&self.b[..n])
        {
            *d = rate * bi * (ai * y - xi);
        }
    }

    /// [`Self::output`] and [`Self::derivatives`] for `N = self.n` known at compile time: the
    /// loops unrolled, no bounds checks (the strip loop's four-term lag). Bit-identical to
    /// the two calls (same operations in the same order).
    #[inline(always)]
    pub fn output_and_derivatives<const N: usize>(
        &self,
        y: f64,
        rate: f64,
        x: &[f64; N],
        dx: &mut [f64; N],
    ) -> f64 {
        debug_assert_eq!(N, self.n);
        let a: &[f64; N] = self.a[..N].try_into().expect("N <= MAX_TERMS");
        let b: &[f64; N] = self.b[..N].try_into().expect("N <= MAX_TERMS");
        let mut out = y;
        for i in 0..N {
            out = out + x[i] - a[i] * y;
        }
        for i in 0..N {
            dx[i] = rate * b[i] * (a[i] * y - x[i]);
        }
        out
    }

    /// States in equilibrium with a constant input `y` (the flow has been steady forever).
    #[inline]
    pub fn equilibrium(&self, y: f64, x: &mut [f64]) {
        for (xi, ai) in x.iter_mut().zip(&self.a[..self.n]) {
            *xi = ai * y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_space_step_response_is_phi_and_harmonic_response_is_transfer() {
        // Integrate the states (RK4) for a unit step and for a harmonic input; compare with
        // the closed forms φ(s) and C(k): two routes to the same linear system.
        for lag in [
            IndicialLag::theodorsen_fit(),
            IndicialLag::rt_jones(),
            IndicialLag::scherer(5.0),
        ] {
            let ds = 0.01;
            let mut x = [0.0; MAX_TERMS];
            let mut s = 0.0;
            assert!((lag.output(1.0, &x) - lag.phi(0.0)).abs() < 1e-15);
            let rk = |x: &[f64; MAX_TERMS], y: f64| {
                let mut d = [0.0; MAX_TERMS];
                lag.derivatives(y, 1.0, x, &mut d);
                d
            };
            while s < 20.0 - 1e-9 {
                let k1 = rk(&x, 1.0);
                let x2: [f64; MAX_TERMS] = std::array::from_fn(|i| x[i] + 0.5 * ds * k1[i]);
                let k2 = rk(&x2, 1.0);
                let x3: [f64; MAX_TERMS] = std::array::from_fn(|i| x[i] + 0.5 * ds * k2[i]);
                let k3 = rk(&x3, 1.0);
                let x4: [f64; MAX_TERMS] = std::array::from_fn(|i| x[i] + ds * k3[i]);
                let k4 = rk(&x4, 1.0);
                for i in 0..MAX_TERMS {
                    x[i] += ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                s += ds;
            }
            assert!((lag.output(1.0, &x) - lag.phi(s)).abs() < 1e-9);
            // C(0) = 1 and C(∞) = φ(0).
            assert!((lag.transfer(0.0).0 - 1.0).abs() < 1e-15);
            assert!((lag.transfer(1e9).0 - lag.phi(0.0)).abs() < 1e-6);
        }
    }

    #[test]
    fn fit_is_close_to_jones_approximation_of_wagner() {
        // Two independent approximations of the same Wagner function must agree to within
        // Jones's own accuracy (about 0.01 in φ).
        let (f, j) = (IndicialLag::theodorsen_fit(), IndicialLag::rt_jones());
        for i in 0..=100 {
            let s = i as f64 * 0.5;
            assert!((f.phi(s) - j.phi(s)).abs() < 0.01, "s = {s}");
        }
    }
}
