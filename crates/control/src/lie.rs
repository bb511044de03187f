//! Lie derivatives and relative degree (paper, Section 7, Eqs. 7 and 9) by forward-mode
//! automatic differentiation.
//!
//! `L_F φ(x) = ∇φ(x) · F(x)` is the derivative of φ along the vector field F. Rather than forming
//! gradients, each Lie derivative is one **directional** derivative: seed the state with the
//! dual number `x + ε F(x)` and read the ε part of `φ`. `L_F^k h` nests k such seeds, so the
//! scalar type becomes `Dual<Dual<…<T>>>` with k levels; the model is generic over the scalar
//! ([`AdScalar`]) and never differentiated by hand. The cost is a few model evaluations in small
//! dual numbers, independent of the state dimension.
//!
//! The nesting depth is a type, so the order is dispatched with a `match` up to
//! [`MAX_ORDER`]; orders above it are reported as "no relative degree found".

use super::affine::{AdScalar, ControlAffine};
use nalgebra::{SMatrix, SVector};
use num_dual::Dual;

/// Highest Lie-derivative order `k` in `L_F^k h` (and `L_G L_F^(k-1) h`) this module
/// computes, hence the highest relative degree it can detect.
pub const MAX_ORDER: usize = 4;

/// A smooth map from the N states to P values that accepts every [`AdScalar`].
pub trait StateFunction<const N: usize, const P: usize> {
    /// The map at `x`.
    fn eval<T: AdScalar>(&self, x: &SVector<T, N>) -> SVector<T, P>;
}

/// Seed the state `x` with the tangent `dir`: the dual vector `x + ε dir`.
fn seed<T: AdScalar, const N: usize>(
    x: &SVector<T, N>,
    dir: &SVector<T, N>,
) -> SVector<Dual<T>, N> {
    x.zip_map(dir, Dual::new)
}

/// The outputs `y = h(x)` of a system, as a [`StateFunction`].
struct Outputs<'a, S, const M: usize>(&'a S);

impl<S, const N: usize, const M: usize, const P: usize> StateFunction<N, P> for Outputs<'_, S, M>
where
    S: ControlAffine<N, M, P>,
{
    fn eval<T: AdScalar>(&self, x: &SVector<T, N>) -> SVector<T, P> {
        self.0.h(x)
    }
}

/// The vector field a Lie derivative is taken along.
#[derive(Clone, Copy, Debug)]
enum Field {
    /// The drift F.
    Drift,
    /// The j-th control vector field G_j.
    Input(usize),
}

/// `L_F φ` or `L_{G_j} φ`: the derivative of `inner` along `field`.
struct Along<'a, S, Phi, const M: usize> {
    system: &'a S,
    inner: Phi,
    field: Field,
}

impl<S, Phi, const N: usize, const M: usize, const P: usize> StateFunction<N, P>
    for Along<'_, S, Phi, M>
where
    S: ControlAffine<N, M, P>,
    Phi: StateFunction<N, P>,
{
    fn eval<T: AdScalar>(&self, x: &SVector<T, N>) -> SVector<T, P> {
        let dir: SVector<T, N> = match self.field {
            Field::Drift => self.system.f(x),
            Field::Input(j) => self.system.g(x).column(j).into_owned(),
        };
        self.inner.eval(&seed(x, &dir)).map(|d| d.eps)
    }
}

/// Lie derivatives of the outputs of a control-affine system.
#[derive(Clone, Copy, Debug)]
pub struct Lie<'a, S, const N: usize, const M: usize, const P: usize> {
    system: &'a S,
}

/// `L_F^k h` as a [`StateFunction`], for a literal k, applied to `$apply`.
macro_rules! with_drift_power {
    ($self:ident, $k:expr, |$phi:ident| $apply:expr) => {{
        let s = $self.system;
        let h0 = Outputs::<S, M>(s);
        // One more derivative along the drift F.
        macro_rules! along_f {
            ($inner:expr) => {
                Along::<S, _, M> {
                    system: s,
                    inner: $inner,
                    field: Field::Drift,
                }
            };
        }
        match $k {
            0 => {
                let $phi = h0;
                $apply
            }
            1 => {
                let $phi = along_f!(h0);
                $apply
            }
            2 => {
                let $phi = along_f!(along_f!(h0));
                $apply
            }
            3 => {
                let $phi = along_f!(along_f!(along_f!(h0)));
                $apply
            }
            4 => {
                let $phi = along_f!(along_f!(along_f!(along_f!(h0))));
                $apply
            }
            k => panic!("Lie derivative order {k} exceeds MAX_ORDER = {MAX_ORDER}"),
        }
    }};
}

impl<'a, S, const N: usize, const M: usize, const P: usize> Lie<'a, S, N, M, P>
where
    S: ControlAffine<N, M, P>,
{
    /// Lie derivatives of `system`'s outputs.
    pub fn new(system: &'a S) -> Self {
        Self { system }
    }

    /// `L_F^k h(x)` for all outputs (k = 0 gives h itself), `k ≤ MAX_ORDER`.
    ///
    /// # Panics
    /// If `k > MAX_ORDER`.
    pub fn drift(&self, k: usize, x: &SVector<f64, N>) -> SVector<f64, P> {
        with_drift_power!(self, k, |phi| phi.eval(x))
    }

    /// The matrix `[L_{G_j} L_F^k h_i(x)]` (row i: output, column j: control), `k < MAX_ORDER`.
    /// Its row i at `k = r_i − 1` is row i of the decoupling matrix D (Eq. 7).
    ///
    /// # Panics
    /// If `k ≥ MAX_ORDER`.
    pub fn input(&self, k: usize, x: &SVector<f64, N>) -> SMatrix<f64, P, M> {
        assert!(
            k < MAX_ORDER,
            "L_G L_F^{k} h exceeds MAX_ORDER = {MAX_ORDER}"
        );
        let mut out = SMatrix::<f64, P, M>::zeros();
        for j in 0..M {
            let col = with_drift_power!(self, k, |phi| Along::<S, _, M> {
                system: self.system,
                inner: phi,
                field: Field::Input(j),
            }
            .eval(x));
            out.set_column(j, &col);
        }
        out
    }

    /// Relative degrees r_i of the outputs at `x`: the smallest r with
    /// `max_j |L_{G_j} L_F^(r−1) h_i(x)| > threshold` (the threshold in the units of
    /// `y_i^(r) / u_j`).
    ///
    /// This is a pointwise test: at a point where `L_G L_F^(r−1) h_i` happens to vanish the
    /// detected degree is too high, so call it at a regular operating point (e.g. the trim).
    pub fn relative_degree(
        &self,
        x: &SVector<f64, N>,
        threshold: f64,
    ) -> Result<[usize; P], RelativeDegreeError> {
        let mut r = [0usize; P];
        let mut found = [false; P];
        for k in 0..MAX_ORDER {
            let lg = self.input(k, x);
            for i in 0..P {
                if !found[i] && lg.row(i).amax() > threshold {
                    r[i] = k + 1;
                    found[i] = true;
                }
            }
            if found.iter().all(|&f| f) {
                return Ok(r);
            }
        }
        let output = found.iter().position(|&f| !f).unwrap_or(0);
        Err(RelativeDegreeError::NotFound { output })
    }
}

/// Why the relative degree could not be established.
#[derive(Clone, Debug, PartialEq)]
pub enum RelativeDegreeError {
    /// No control reaches output `output` within `MAX_ORDER` derivatives at this point.
    NotFound {
        /// Index of the output.
        output: usize,
    },
    /// The detected relative degrees differ from the ones the controller was designed for.
    Unexpected {
        /// Detected degrees.
        detected: Vec<usize>,
        /// Expected degrees.
        expected: Vec<usize>,
    },
}

impl std::fmt::Display for RelativeDegreeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotFound { output } => write!(
                f,
                "output {output}: no control appears within {MAX_ORDER} derivatives (relative degree undefined here)"
            ),
            Self::Unexpected { detected, expected } => {
                write!(f, "relative degrees {detected:?}, expected {expected:?}")
            }
        }
    }
}

impl std::error::Error for RelativeDegreeError {}

#[cfg(test)]
mod tests {
    use super::super::test_systems::{fd_lie, Chain3, Pendulum};
    use super::*;

    /// AD Lie derivatives of the pendulum against the hand-derived formulas (see
    /// [`Pendulum`]). Dual numbers are exact to rounding: tolerance 1e-12 relative.
    #[test]
    fn pendulum_lie_derivatives_match_hand_derivation() {
        let s = Pendulum {
            a: 9.81,
            b: 0.3,
            k: 1.7,
        };
        let lie = Lie::new(&s);
        for &(x1, x2) in &[(0.3, -0.7), (-1.2, 2.0), (2.5, 0.1)] {
            let x = SVector::from([x1, x2]);
            let f2 = -s.a * f64::sin(x1) - s.b * x2;
            let expect_lf = (1.0 + x1 * x1) * x2;
            let expect_lf2 = 2.0 * x1 * x2 * x2 + (1.0 + x1 * x1) * f2;
            let expect_lglf = (1.0 + x1 * x1) * s.k * (2.0 + f64::cos(x1));
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
            assert!(close(lie.drift(0, &x)[0], x1 + x1.powi(3) / 3.0));
            assert!(close(lie.drift(1, &x)[0], expect_lf));
            assert!(close(lie.drift(2, &x)[0], expect_lf2));
            assert_eq!(lie.input(0, &x)[(0, 0)], 0.0);
            assert!(close(lie.input(1, &x)[(0, 0)], expect_lglf));
        }
    }

    /// AD against nested central differences for L_F h, L_F² h, L_F³ h and L_G L_F^k h on the
    /// order-3 chain. The FD reference has truncation error O(eps²) ≈ 1e-8 per level and
    /// rounding ≈ 1e-16/eps per level; tolerance 1e-5 relative covers three nested levels.
    #[test]
    fn chain_lie_derivatives_match_finite_differences() {
        let s = Chain3;
        let lie = Lie::new(&s);
        let x = SVector::from([0.7, -0.4, 1.3]);
        let f = |x: &SVector<f64, 3>| s.f(x);
        let g0 = |x: &SVector<f64, 3>| -> SVector<f64, 3> { s.g(x).column(0).into_owned() };
        let h = |x: &SVector<f64, 3>| s.h(x);
        let lf1 = |x: &SVector<f64, 3>| fd_lie(&h, &f(x), x, 1e-4);
        let lf2 = |x: &SVector<f64, 3>| fd_lie(&lf1, &f(x), x, 1e-3);
        let lf3 = |x: &SVector<f64, 3>| fd_lie(&lf2, &f(x), x, 1e-2);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * b.abs().max(1.0);
        assert!(close(lie.drift(1, &x)[0], lf1(&x)[0]));
        assert!(close(lie.drift(2, &x)[0], lf2(&x)[0]));
        assert!(close(lie.drift(3, &x)[0], lf3(&x)[0]));
        assert!(close(
            lie.input(1, &x)[(0, 0)],
            fd_lie(&lf1, &g0(&x), &x, 1e-3)[0]
        ));
        assert!(close(
            lie.input(2, &x)[(0, 0)],
            fd_lie(&lf2, &g0(&x), &x, 1e-2)[0]
        ));
        // Hand check of the last one: y''' = x3' + 2 x1 x2 → L_G L_F² h = 1.
        assert!(close(lie.input(2, &x)[(0, 0)], 1.0));
    }

    #[test]
    fn relative_degrees_are_detected() {
        let x = SVector::from([0.3, -0.7]);
        let p = Pendulum {
            a: 9.81,
            b: 0.3,
            k: 1.7,
        };
        assert_eq!(Lie::new(&p).relative_degree(&x, 1e-9), Ok([2]));
        let x3 = SVector::from([0.7, -0.4, 1.3]);
        assert_eq!(Lie::new(&Chain3).relative_degree(&x3, 1e-9), Ok([3]));
        // Without input gain the output is never reached.
        let dead = Pendulum {
            a: 9.81,
            b: 0.3,
            k: 0.0,
        };
        assert_eq!(
            Lie::new(&dead).relative_degree(&x, 1e-9),
            Err(RelativeDegreeError::NotFound { output: 0 })
        );
    }
}
