//! Explicit Runge–Kutta integrators for the plant's non-stiff ODE `y' = f(t, y)`.
//!
//! * [`rk4_step`]: the classical fixed-step fourth-order method (global error O(h⁴)).
//! * [`dopri5_step`]: one step of the embedded Dormand–Prince 5(4) pair, returning the
//!   fifth-order solution and the difference to the embedded fourth-order one as an error
//!   estimate; [`dopri5_integrate`] drives it with a standard step-size controller.
//!
//! Both work on stack vectors `SVector<T, N>` (no allocation on the hot path) and are generic
//! over the scalar so that they can also propagate dual numbers.

use nalgebra::{RealField, SVector};

/// One classical RK4 step of size `h` from `(t, y)`.
pub fn rk4_step<T, const N: usize, F>(f: &mut F, t: T, y: &SVector<T, N>, h: T) -> SVector<T, N>
where
    T: RealField + Copy,
    F: FnMut(T, &SVector<T, N>) -> SVector<T, N>,
{
    let two = T::one() + T::one();
    let half = h / two;
    let k1 = f(t, y);
    let k2 = f(t + half, &(y + k1 * half));
    let k3 = f(t + half, &(y + k2 * half));
    let k4 = f(t + h, &(y + k3 * h));
    let six: T = nalgebra::convert(6.0);
    y + (k1 + (k2 + k3) * two + k4) * (h / six)
}

/// Integrate from `t0` over `n` fixed RK4 steps of size `h`; `after_step` may project the state
/// (e.g. renormalize the attitude quaternion) after every step.
pub fn rk4_integrate<T, const N: usize, F, P>(
    f: &mut F,
    t0: T,
    y0: SVector<T, N>,
    h: T,
    n: usize,
    mut after_step: P,
) -> SVector<T, N>
where
    T: RealField + Copy,
    F: FnMut(T, &SVector<T, N>) -> SVector<T, N>,
    P: FnMut(&mut SVector<T, N>),
{
    let mut y = y0;
    for i in 0..n {
        let t = t0 + h * nalgebra::convert::<f64, T>(i as f64);
        y = rk4_step(f, t, &y, h);
        after_step(&mut y);
    }
    y
}

// Dormand & Prince (1980) coefficients, "RK5(4)7M".
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also row 7 of A: the method is FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth minus embedded fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// One Dormand–Prince 5(4) step: `(y5, err)` with `y5` the fifth-order solution at `t + h` and
/// `err = y5 − y4` the local error estimate of the embedded fourth-order solution.
pub fn dopri5_step<const N: usize, F>(
    f: &mut F,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> (SVector<f64, N>, SVector<f64, N>)
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = f(t, y);
    let k2 = f(t + C2 * h, &(y + k1 * (A21 * h)));
    let k3 = f(t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h));
    let k4 = f(t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
    let k5 = f(
        t + C5 * h,
        &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
    );
    let k6 = f(
        t + h,
        &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
    );
    let y5 = y + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
    let k7 = f(t + h, &y5);
    let err = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
    (y5, err)
}

/// Adaptive Dormand–Prince integration from `t0` to `t1` with mixed error tolerance
/// `atol + rtol·|y|` per component (RMS norm). Returns the state at `t1` and the number of
/// accepted steps, or `None` if the step size underflows (a singular or NaN right-hand side).
pub fn dopri5_integrate<const N: usize, F>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y0: SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> Option<(SVector<f64, N>, usize)>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let span = t1 - t0;
    if span == 0.0 {
        return Some((y0, 0));
    }
    let dir = span.signum();
    let (mut t, mut y) = (t0, y0);
    let mut h = span.abs() * 1e-3 * dir;
    let mut steps = 0;
    while (t1 - t) * dir > 0.0 {
        if (t + h - t1) * dir > 0.0 {
            h = t1 - t;
        }
        if h.abs() < 1e-14 * (1.0 + t.abs()) {
            return None;
        }
        let (y5, err) = dopri5_step(f, t, &y, h);
        let mut s = 0.0;
        for i in 0..N {
            let sc = atol + rtol * y[i].abs().max(y5[i].abs());
            s += (err[i] / sc).powi(2);
        }
        let e = (s / N.max(1) as f64).sqrt();
        if !e.is_finite() {
            h *= 0.25;
            continue;
        }
        if e <= 1.0 {
            t += h;
            y = y5;
            steps += 1;
        }
        // Standard controller for a 4th-order error estimate, safety 0.9, growth in [0.2, 5].
        let fac = if e == 0.0 {
            5.0
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= fac;
    }
    Some((y, steps))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector1, Vector2};

    /// y' = y cos t, y(0) = 1: y = exp(sin t), a non-autonomous test (time enters the stages).
    fn f_exp_sin(t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        y * t.cos()
    }

    /// Harmonic oscillator x'' = −x: exact rotation in phase space.
    fn f_osc(_t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], -y[0])
    }

    fn rk4_error(n: usize) -> f64 {
        let t1 = 2.0;
        let y = rk4_integrate(
            &mut f_exp_sin,
            0.0,
            Vector1::new(1.0),
            t1 / n as f64,
            n,
            |_| {},
        );
        (y[0] - t1.sin().exp()).abs()
    }

    #[test]
    fn rk4_converges_with_order_four() {
        // Halving h must divide the global error by 2⁴ = 16; the observed order over three
        // halvings must lie within 0.1 of 4 (it approaches 4 as h → 0, far above round-off).
        let e: Vec<f64> = [20, 40, 80, 160].iter().map(|&n| rk4_error(n)).collect();
        for w in e.windows(2) {
            let order = (w[0] / w[1]).log2();
            println!("RK4 error {:.3e} -> {:.3e}, order {order:.3}", w[0], w[1]);
            assert!((order - 4.0).abs() < 0.1, "order {order}");
        }
    }

    #[test]
    fn rk4_is_exact_for_cubic_polynomials() {
        // y' = 3t² + 2t + 1 ⇒ y = t³ + t² + t: RK4 (Simpson's rule here) integrates it exactly.
        let mut f = |t: f64, _y: &Vector1<f64>| Vector1::new(3.0 * t * t + 2.0 * t + 1.0);
        let y = rk4_integrate(&mut f, 0.0, Vector1::new(0.0), 0.3, 10, |_| {});
        let t = 3.0f64;
        assert!((y[0] - (t * t * t + t * t + t)).abs() < 1e-12 * 39.0);
    }

    #[test]
    fn dopri5_step_has_fifth_order_local_error() {
        // Local error of one step is O(h⁶) for the 5th-order solution: halving h divides it by
        // 64 (observed order of the local error within 0.3 of 6), and the embedded estimate
        // scales as h⁵.
        let y0 = Vector2::new(1.0, 0.0);
        let exact = |t: f64| Vector2::new(t.cos(), -t.sin());
        let local = |h: f64| {
            let (y5, err) = dopri5_step(&mut f_osc, 0.0, &y0, h);
            ((y5 - exact(h)).norm(), err.norm())
        };
        let (e1, d1) = local(0.2);
        let (e2, d2) = local(0.1);
        let p = (e1 / e2).log2();
        let q = (d1 / d2).log2();
        println!("DOPRI5 local error order {p:.3}, estimate order {q:.3}");
        assert!((p - 6.0).abs() < 0.3, "local order {p}");
        assert!((q - 5.0).abs() < 0.3, "estimate order {q}");
    }

    #[test]
    fn dopri5_adaptive_meets_its_tolerance() {
        // Ten periods of the oscillator: the global error must stay within a small multiple of
        // the requested tolerance (step-size control only bounds the local error).
        let t1 = 20.0 * std::f64::consts::PI;
        for tol in [1e-6, 1e-9] {
            let (y, steps) =
                dopri5_integrate(&mut f_osc, 0.0, t1, Vector2::new(1.0, 0.0), tol, tol).unwrap();
            let err = (y - Vector2::new(1.0, 0.0)).norm();
            println!("DOPRI5 tol {tol:e}: {steps} steps, global error {err:.2e}");
            assert!(err < 100.0 * tol, "err {err}");
        }
        let (y, _) =
            dopri5_integrate(&mut f_exp_sin, 0.0, 2.0, Vector1::new(1.0), 1e-10, 1e-12).unwrap();
        assert!((y[0] - 2f64.sin().exp()).abs() < 1e-8);
    }
}
