//! Control-affine systems (paper, Section 7, Eqs. 4-5).
//!
//! The NID law needs a model of the form
//!
//! ```text
//!     x' = F(x) + G(x) u        (Eq. 4),   dim x = N, dim u = M
//!     y  = h(x)                 (Eq. 5),   dim y = P
//! ```
//!
//! The model is written once, generic over the scalar, so that the Lie derivatives of
//! [`super::lie`] can push forward-mode dual numbers (nested to any depth) through it instead of
//! differentiating by hand.

use nalgebra::{SMatrix, SVector};
use num_dual::DualNum;

/// The scalars a control-affine model must accept: `f64` and every (nested) forward-mode dual
/// number over `f64`.
///
/// Why not `nalgebra::RealField`: num-dual 0.15 implements `RealField` only for single-level
/// duals over a float (`Dual<f64>`), not for `Dual<Dual<f64>>`. The Lie derivatives
/// `L_F^k h` with k ≥ 2 need the nested ones, so models use the `DualNum` methods
/// (`sin`, `cos`, `sqrt`, `powi`, `recip`, `re`, ...) and the arithmetic operators only.
pub trait AdScalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> AdScalar for T {}

/// Lift an `f64` constant into any [`AdScalar`] (its derivative parts are zero).
#[inline]
pub fn c<T: AdScalar>(value: f64) -> T {
    T::from(value)
}

/// A control-affine system `x' = F(x) + G(x) u`, `y = h(x)` (Eqs. 4-5) with `N` states,
/// `M` controls and `P` outputs. Units and frames are those of the implementing model.
pub trait ControlAffine<const N: usize, const M: usize, const P: usize> {
    /// Drift vector field F(x) (Eq. 4).
    fn f<T: AdScalar>(&self, x: &SVector<T, N>) -> SVector<T, N>;

    /// Control input matrix G(x) (Eq. 4); column j is the vector field G_j of control u_j.
    fn g<T: AdScalar>(&self, x: &SVector<T, N>) -> SMatrix<T, N, M>;

    /// Outputs y = h(x) (Eq. 5).
    fn h<T: AdScalar>(&self, x: &SVector<T, N>) -> SVector<T, P>;

    /// The state derivative x' = F(x) + G(x) u for a given control (plain `f64`), for
    /// simulating the model itself.
    fn rhs(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.f(x) + self.g(x) * u
    }
}

/// One classical fourth-order Runge-Kutta step of `x' = F(x) + G(x) u` with `u` held constant
/// over the step (zero-order hold, as a sampled controller applies it).
pub fn rk4_step<S, const N: usize, const M: usize, const P: usize>(
    system: &S,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    dt: f64,
) -> SVector<f64, N>
where
    S: ControlAffine<N, M, P>,
{
    let k1 = system.rhs(x, u);
    let k2 = system.rhs(&(x + k1 * (0.5 * dt)), u);
    let k3 = system.rhs(&(x + k2 * (0.5 * dt)), u);
    let k4 = system.rhs(&(x + k3 * dt), u);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
}
