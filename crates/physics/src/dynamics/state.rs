//! Rigid-body state of the vehicle's body frame and its attitude algebra.
//!
//! The state is that of the body axes `O x y z` (the wings' motion relative to the body is
//! prescribed, so it adds no state):
//! * `position`: O in flat-earth north-east-down axes (m); altitude = −z;
//! * `attitude`: unit quaternion `q = (q0, q1, q2, q3)`, scalar first, rotating body-axis
//!   components into earth axes, `v_E = C(q) v_B`;
//! * `velocity`: velocity of O relative to the earth (still air), body axes (m/s): (u, v, w);
//! * `rates`: body angular velocity (P, Q, R), body axes (rad/s).
//!
//! # Quaternion drift
//! The kinematic equation `q̇ = ½ q ⊗ (0, ω)` preserves |q| exactly, but a numerical
//! integrator does not. Two measures keep that harmless:
//! 1. every attitude-dependent quantity ([`dcm`]) is computed from `q/|q|`, so a norm error
//!    never distorts the rotation;
//! 2. the derivative carries the term `k (1 − |q|²) q` ([`quaternion_rate`]), which vanishes
//!    on the unit sphere and pulls the norm back with rate `2k` (k = [`QUAT_NORM_GAIN`]); it is
//!    along `q`, so it does not change the attitude `q/|q|`. Hosts may also call
//!    [`RigidBodyState::renormalize`] after each step.
//!
//! Euler angles 3-2-1 (ψ, θ, φ) are derived outputs only, so θ = ±90° is no singularity.

use nalgebra::{Matrix3, Quaternion, RealField, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// Gain (1/s) of the quaternion-norm restoring term in [`quaternion_rate`].
pub const QUAT_NORM_GAIN: f64 = 1.0;

/// Number of components in the flat state vector.
pub const STATE_LEN: usize = 13;

/// Flat state vector: `[x, y, z, q0, q1, q2, q3, u, v, w, p, q, r]`.
pub type StateVector<T> = SVector<T, STATE_LEN>;

/// Rigid-body state of the body axes (see the module docs for frames and units).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "T: Serialize", deserialize = "T: Deserialize<'de>"))]
pub struct RigidBodyState<T> {
    /// O in earth axes, north-east-down (m).
    pub position: [T; 3],
    /// Attitude quaternion (q0, q1, q2, q3), scalar first, body → earth.
    pub attitude: [T; 4],
    /// Velocity of O, body axes (m/s): (u, v, w).
    pub velocity: [T; 3],
    /// Body rates (P, Q, R), body axes (rad/s).
    pub rates: [T; 3],
}

/// Time derivative of a [`RigidBodyState`], component by component.
pub type StateDerivative<T> = RigidBodyState<T>;

/// Euler angles 3-2-1 (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerAngles<T> {
    /// Bank φ.
    pub phi: T,
    /// Elevation θ.
    pub theta: T,
    /// Heading ψ.
    pub psi: T,
}

impl<T: RealField + Copy> RigidBodyState<T> {
    /// State at `position` (NED), attitude from 3-2-1 Euler angles, body velocity and rates.
    pub fn new(
        position: Vector3<T>,
        euler: EulerAngles<T>,
        velocity: Vector3<T>,
        rates: Vector3<T>,
    ) -> Self {
        let q = quaternion_from_euler(&euler);
        Self {
            position: position.into(),
            attitude: [q.w, q.i, q.j, q.k],
            velocity: velocity.into(),
            rates: rates.into(),
        }
    }

    /// Wings-level symmetric flight at `altitude` (m) over the origin, heading north: airspeed
    /// `speed` (m/s) at angle of attack `alpha`, pitch angle `theta` (rad), no rates — the
    /// plant's initial state from `V0`, `alpha0`, `theta0`, `altitude0`.
    pub fn symmetric_flight(altitude: T, speed: T, alpha: T, theta: T) -> Self {
        let z = T::zero();
        Self::new(
            Vector3::new(z, z, -altitude),
            EulerAngles {
                phi: z,
                theta,
                psi: z,
            },
            Vector3::new(speed * alpha.cos(), z, speed * alpha.sin()),
            Vector3::zeros(),
        )
    }

    /// Position of O, earth axes (m).
    pub fn position(&self) -> Vector3<T> {
        Vector3::from(self.position)
    }
    /// Attitude quaternion (nalgebra layout).
    pub fn quaternion(&self) -> Quaternion<T> {
        let [w, i, j, k] = self.attitude;
        Quaternion::new(w, i, j, k)
    }
    /// Velocity of O, body axes (m/s).
    pub fn velocity(&self) -> Vector3<T> {
        Vector3::from(self.velocity)
    }
    /// Body rates, body axes (rad/s).
    pub fn rates(&self) -> Vector3<T> {
        Vector3::from(self.rates)
    }
    /// Direction cosines body → earth, from the normalized quaternion.
    pub fn body_to_earth(&self) -> Matrix3<T> {
        dcm(&self.quaternion())
    }
    /// Euler angles 3-2-1.
    pub fn euler(&self) -> EulerAngles<T> {
        euler_from_quaternion(&self.quaternion())
    }
    /// Altitude above the flat earth, −z (m).
    pub fn altitude(&self) -> T {
        -self.position[2]
    }
    /// Airspeed V, angle of attack α = atan2(w, u) and sideslip β = asin(v/V) of O in still air.
    pub fn air_data(&self) -> (T, T, T) {
        let [u, v, w] = self.velocity;
        let speed = (u * u + v * v + w * w).sqrt();
        let beta = if speed > T::zero() {
            (v / speed).asin()
        } else {
            T::zero()
        };
        (speed, w.atan2(u), beta)
    }
    /// Scale the quaternion back to unit norm (a projection hosts may apply after each step).
    pub fn renormalize(&mut self) {
        let n = self.quaternion().norm();
        if n > T::zero() {
            for c in &mut self.attitude {
                *c /= n;
            }
        }
    }

    /// Pack into `[x, y, z, q0, q1, q2, q3, u, v, w, p, q, r]`.
    pub fn to_vector(&self) -> StateVector<T> {
        // Element by element: an iterator chain here does not optimize as well, and the
        // evaluation cache packs the state at every right-hand side.
        let (x, q, v, w) = (&self.position, &self.attitude, &self.velocity, &self.rates);
        StateVector::<T>::from([
            x[0], x[1], x[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], w[0], w[1], w[2],
        ])
    }

    /// Unpack from the layout of [`Self::to_vector`].
    pub fn from_vector(y: &StateVector<T>) -> Self {
        Self {
            position: [y[0], y[1], y[2]],
            attitude: [y[3], y[4], y[5], y[6]],
            velocity: [y[7], y[8], y[9]],
            rates: [y[10], y[11], y[12]],
        }
    }
}

/// Direction cosine matrix body → earth of the rotation `q/|q|` (any nonzero `q`).
pub fn dcm<T: RealField + Copy>(q: &Quaternion<T>) -> Matrix3<T> {
    let n2 = q.norm_squared();
    let s = (T::one() + T::one()) / n2;
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let o = T::one();
    Matrix3::new(
        o - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        o - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        o - s * (x * x + y * y),
    )
}

/// `q̇ = ½ q ⊗ (0, ω) + k (1 − |q|²) q`, ω in body axes (see the module docs on drift).
pub fn quaternion_rate<T: RealField + Copy>(
    q: &Quaternion<T>,
    omega: &Vector3<T>,
) -> Quaternion<T> {
    let half: T = nalgebra::convert(0.5);
    let k: T = nalgebra::convert(QUAT_NORM_GAIN);
    let w = Quaternion::new(T::zero(), omega.x, omega.y, omega.z);
    q * w * half + q * (k * (T::one() - q.norm_squared()))
}

/// Quaternion of the 3-2-1 rotation ψ (about z), θ (about the new y), φ (about the new x).
pub fn quaternion_from_euler<T: RealField + Copy>(e: &EulerAngles<T>) -> Quaternion<T> {
    let half: T = nalgebra::convert(0.5);
    let (sf, cf) = (e.phi * half).sin_cos();
    let (st, ct) = (e.theta * half).sin_cos();
    let (sp, cp) = (e.psi * half).sin_cos();
    Quaternion::new(
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    )
}

/// Euler angles 3-2-1 of `q/|q|`; θ is clamped into [−π/2, π/2] against round-off.
pub fn euler_from_quaternion<T: RealField + Copy>(q: &Quaternion<T>) -> EulerAngles<T> {
    let c = dcm(q);
    let s = (-c[(2, 0)]).clamp(-T::one(), T::one());
    EulerAngles {
        phi: c[(2, 1)].atan2(c[(2, 2)]),
        theta: s.asin(),
        psi: c[(1, 0)].atan2(c[(0, 0)]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{rot_x, rot_y};

    fn rot_z(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }

    #[test]
    fn dcm_is_the_321_rotation_and_euler_round_trips() {
        // Independent construction: C = Rz(ψ) Ry(θ) Rx(φ) for body → earth.
        for &(phi, theta, psi) in &[
            (0.3, -0.4, 2.0),
            (-2.5, 1.2, -0.7),
            (0.1, 1.5, 0.2),
            (0.1, 0.5 * std::f64::consts::PI, 0.2),
        ] {
            let e = EulerAngles { phi, theta, psi };
            let q = quaternion_from_euler(&e);
            let c = dcm(&q);
            let c_ref = rot_z(psi) * rot_y(theta) * rot_x(phi);
            assert!((c - c_ref).norm() < 1e-14, "{c} vs {c_ref}");
            // A non-unit quaternion describes the same rotation.
            assert!((dcm(&(q * 3.0)) - c_ref).norm() < 1e-14);
            if theta.abs() < 1.5 {
                let back = euler_from_quaternion(&q);
                assert!((back.phi - phi).abs() < 1e-12);
                assert!((back.theta - theta).abs() < 1e-12);
                assert!((back.psi - psi).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn quaternion_rate_matches_rotation_rate_and_restores_norm() {
        // Ċ = C [ω]× for body rates ω: compare with the derivative of dcm along q̇.
        let q = quaternion_from_euler(&EulerAngles {
            phi: 0.4,
            theta: -0.3,
            psi: 1.1,
        });
        let w = Vector3::new(0.7, -1.3, 0.4);
        let qd = quaternion_rate(&q, &w);
        let h = 1e-6;
        let cd = (dcm(&(q + qd * h)) - dcm(&(q - qd * h))) / (2.0 * h);
        assert!((cd - dcm(&q) * w.cross_matrix()).norm() < 1e-8);
        // Norm restoring term points inward when |q| > 1 and outward when |q| < 1.
        let big = q * 1.1;
        assert!(big.dot(&quaternion_rate(&big, &w)) < 0.0);
        let small = q * 0.9;
        assert!(small.dot(&quaternion_rate(&small, &w)) > 0.0);
    }

    #[test]
    fn vector_round_trip_and_serde() {
        let s = RigidBodyState::new(
            Vector3::new(1.0, 2.0, -10.0),
            EulerAngles {
                phi: 0.1,
                theta: 0.2,
                psi: 0.3,
            },
            Vector3::new(8.0, 0.1, 0.5),
            Vector3::new(0.01, 0.02, 0.03),
        );
        assert_eq!(RigidBodyState::from_vector(&s.to_vector()), s);
        let bytes = postcard::to_allocvec(&s).unwrap();
        let back: RigidBodyState<f64> = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(back, s);
        assert_eq!(s.altitude(), 10.0);
    }
}
