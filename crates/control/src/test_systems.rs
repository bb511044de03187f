//! Small control-affine systems with hand-derivable Lie derivatives, for the tests of
//! [`super::lie`] and [`super::nid`], and a finite-difference reference.

use super::affine::{AdScalar, ControlAffine};
use nalgebra::{SMatrix, SVector};

/// A damped pendulum with state-dependent input gain and a nonlinear output:
/// x1' = x2, x2' = −a sin x1 − b x2 + k (2 + cos x1) u, y = x1 + x1³/3.
/// Hand-derived: L_G h = 0, L_F h = (1 + x1²) x2,
/// L_F² h = 2 x1 x2² + (1 + x1²)(−a sin x1 − b x2), L_G L_F h = (1 + x1²) k (2 + cos x1).
pub struct Pendulum {
    pub a: f64,
    pub b: f64,
    pub k: f64,
}

impl ControlAffine<2, 1, 1> for Pendulum {
    fn f<T: AdScalar>(&self, x: &SVector<T, 2>) -> SVector<T, 2> {
        SVector::from([x[1], -x[0].sin() * self.a - x[1] * self.b])
    }
    fn g<T: AdScalar>(&self, x: &SVector<T, 2>) -> SMatrix<T, 2, 1> {
        SMatrix::from([[T::zero(), (x[0].cos() + 2.0) * self.k]])
    }
    fn h<T: AdScalar>(&self, x: &SVector<T, 2>) -> SVector<T, 1> {
        SVector::from([x[0] + x[0].powi(3) / 3.0])
    }
}

/// A chain of three integrators with a nonlinearity: x1' = x2, x2' = x3 + x1², x3' = −x3 + u,
/// y = x1: relative degree 3.
pub struct Chain3;

impl ControlAffine<3, 1, 1> for Chain3 {
    fn f<T: AdScalar>(&self, x: &SVector<T, 3>) -> SVector<T, 3> {
        SVector::from([x[1], x[2] + x[0] * x[0], -x[2]])
    }
    fn g<T: AdScalar>(&self, _x: &SVector<T, 3>) -> SMatrix<T, 3, 1> {
        SMatrix::from([[T::zero(), T::zero(), T::one()]])
    }
    fn h<T: AdScalar>(&self, x: &SVector<T, 3>) -> SVector<T, 1> {
        SVector::from([x[0]])
    }
}

/// Central-difference Lie derivative `∇φ(x) · v(x)` (step `eps` per coordinate): the
/// independent reference for the AD Lie derivatives.
pub fn fd_lie<const N: usize, const P: usize>(
    phi: &dyn Fn(&SVector<f64, N>) -> SVector<f64, P>,
    field: &SVector<f64, N>,
    x: &SVector<f64, N>,
    eps: f64,
) -> SVector<f64, P> {
    let mut out = SVector::<f64, P>::zeros();
    for k in 0..N {
        let step = eps * x[k].abs().max(1.0);
        let mut xp = *x;
        let mut xm = *x;
        xp[k] += step;
        xm[k] -= step;
        out += (phi(&xp) - phi(&xm)) * (field[k] / (2.0 * step));
    }
    out
}

/// x1' = x3 u1 + u2, x2' = u1 + x3 u2, x3' = 0, y = (x1, x2): D = [[x3, 1], [1, x3]] is
/// singular at x3 = ±1. Row-scaled, its singular values are (x3 + 1)/√(x3² + 1) and
/// |x3 − 1|/√(x3² + 1).
pub struct Crossed;

impl ControlAffine<3, 2, 2> for Crossed {
    fn f<T: AdScalar>(&self, _x: &SVector<T, 3>) -> SVector<T, 3> {
        SVector::zeros()
    }
    fn g<T: AdScalar>(&self, x: &SVector<T, 3>) -> SMatrix<T, 3, 2> {
        SMatrix::from([[x[2], T::one(), T::zero()], [T::one(), x[2], T::zero()]])
    }
    fn h<T: AdScalar>(&self, x: &SVector<T, 3>) -> SVector<T, 2> {
        SVector::from([x[0], x[1]])
    }
}
