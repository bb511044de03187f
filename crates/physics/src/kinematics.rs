//! Prescribed wing kinematics (paper, Section 3: δ = δ0 sin ωt, γ = γ0 sin(ωt + λ), here with
//! a mean feathering angle γm; frames and signs in `docs/conventions.md`).
//!
//! Each rigid wing **flaps** `δ(t) = δ0 sin ωt` about the body-x line through its root leading
//! edge (positive tip up, both wings mirror images) and **feathers**
//! `γ(t) = γm + γ0 sin(ωt + λ)` about its own span axis, which crosses the chord at a fixed
//! fraction `a` of the chord behind the leading edge (positive leading edge up, same on both
//! wings).
//!
//! # Frames
//! * Body axes `O x y z`: x forward, y towards the right wing tip, z down. `O` is the midpoint
//!   of the two hinge lines, at the root leading-edge station (x = 0).
//! * Wing axes `ξ η ζ` of one wing: at rest (δ = γ = 0) parallel to the body axes, origin at the
//!   **pivot** `A`, the point where the feathering axis meets the flapping hinge line. A is
//!   fixed in the body: `A = (−a·c, ±e, 0)` with `e` the root offset. Because both rotation
//!   axes pass through A, each wing moves relative to the body as a rigid body about a fixed
//!   point, which is what makes its inertia terms in Eq. (1) tractable.
//!
//! A wing point with chordwise distance `s` behind the leading edge, spanwise distance `y_s`
//! from the root and camber height `z_c` (positive up) has wing coordinates
//! `r_w = (a·c − s, ±y_s, −z_c)` and body position `p = A + R r_w`, where
//! `R = R_x(∓δ) · R_y(γ)` (upper sign: right wing).
//!
//! Everything here is generic over the scalar so that automatic differentiation can run
//! through it.

use nalgebra::{Matrix3, RealField, Vector3};

/// Which wing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Side {
    /// The wing on +y.
    Right,
    /// The wing on −y, mirror image of the right one in the x-z plane.
    Left,
}

impl Side {
    /// Both wings, right first.
    pub const BOTH: [Side; 2] = [Side::Right, Side::Left];

    /// +1 for the right wing, −1 for the left: the sign of its span direction in body y.
    pub fn sign<T: RealField + Copy>(self) -> T {
        match self {
            Side::Right => T::one(),
            Side::Left => -T::one(),
        }
    }
}

/// Geometry and motion parameters of the wing pair. SI units, angles in rad.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WingKinematics<T> {
    /// Flapping amplitude δ0 (rad).
    pub flap_amplitude: T,
    /// Flapping frequency f = ω/2π (Hz).
    pub frequency: T,
    /// Mean feathering angle γm (rad).
    pub feather_mean: T,
    /// Feathering amplitude γ0 (rad): a control input.
    pub feather_amplitude: T,
    /// Differential feathering Δ (rad), a control input (`featherDifferential`): the right wing
    /// feathers with the amplitude γ0 + Δ/2, the left with γ0 − Δ/2 (positive Δ: more lift on
    /// the right wing's downstroke, a roll to the left).
    pub feather_differential: T,
    /// Phase λ of feathering ahead of flapping (rad).
    pub feather_phase: T,
    /// Chordwise position of the feathering axis, fraction of chord behind the leading edge.
    pub feather_axis: T,
    /// Distance from the plane of symmetry to each wing root (m).
    pub root_offset: T,
    /// Length of one wing, root to tip (m).
    pub span: T,
    /// Chord (m).
    pub chord: T,
}

impl WingKinematics<f64> {
    /// The paper's wing ([`Wing::paper`]) without feathering amplitude (γ0 = 0).
    pub fn paper() -> Self {
        Wing::paper().kinematics(0.0)
    }

    /// The wing pair without its feathering amplitude.
    pub fn wing(&self) -> Wing {
        Wing {
            flap_amplitude: self.flap_amplitude,
            frequency: self.frequency,
            feather_mean: self.feather_mean,
            feather_phase: self.feather_phase,
            feather_axis: self.feather_axis,
            root_offset: self.root_offset,
            span: self.span,
            chord: self.chord,
        }
    }
}

/// The wing pair of a vehicle: its geometry and prescribed motion, all of [`WingKinematics`]
/// but the feathering amplitude γ0, which is a control ([`crate::dynamics::Controls`]) and
/// joins at [`Wing::kinematics`]. SI units, angles in rad.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wing {
    /// Flapping amplitude δ0 (rad).
    pub flap_amplitude: f64,
    /// Flapping frequency f = ω/2π (Hz).
    pub frequency: f64,
    /// Mean feathering angle γm (rad).
    pub feather_mean: f64,
    /// Phase λ of feathering ahead of flapping (rad).
    pub feather_phase: f64,
    /// Chordwise position of the feathering axis, fraction of chord behind the leading edge.
    pub feather_axis: f64,
    /// Distance from the plane of symmetry to each wing root (m).
    pub root_offset: f64,
    /// Length of one wing, root to tip (m).
    pub span: f64,
    /// Chord (m).
    pub chord: f64,
}

impl Wing {
    /// The paper's wing (Section 6): 0.2 m × 0.08 m, 5 Hz, ±20 deg flapping, 10 deg mean
    /// feathering, feathering 90 deg ahead of flapping, quarter-chord feathering axis.
    pub fn paper() -> Self {
        Self {
            flap_amplitude: 20f64.to_radians(),
            frequency: 5.0,
            feather_mean: 10f64.to_radians(),
            feather_phase: 90f64.to_radians(),
            feather_axis: 0.25,
            root_offset: 0.001,
            span: 0.2,
            chord: 0.08,
        }
    }

    /// The wing's kinematics in scalar `T` with the feathering amplitude `gamma0` (rad).
    pub fn kinematics<T: RealField + Copy>(&self, gamma0: T) -> WingKinematics<T> {
        let cv = |x: f64| -> T { nalgebra::convert(x) };
        WingKinematics {
            flap_amplitude: cv(self.flap_amplitude),
            frequency: cv(self.frequency),
            feather_mean: cv(self.feather_mean),
            feather_amplitude: gamma0,
            feather_differential: T::zero(),
            feather_phase: cv(self.feather_phase),
            feather_axis: cv(self.feather_axis),
            root_offset: cv(self.root_offset),
            span: cv(self.span),
            chord: cv(self.chord),
        }
    }
}

/// Flapping and feathering angles with their first and second time derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingAngles<T> {
    /// δ (rad), positive tip up on both wings.
    pub flap: T,
    /// δ̇ (rad/s).
    pub flap_rate: T,
    /// δ̈ (rad/s²).
    pub flap_acc: T,
    /// γ (rad), positive leading edge up on both wings.
    pub feather: T,
    /// γ̇ (rad/s).
    pub feather_rate: T,
    /// γ̈ (rad/s²).
    pub feather_acc: T,
}

/// Where one wing is and how it moves relative to the body, in body axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingPose<T: RealField + Copy> {
    /// Which wing.
    pub side: Side,
    /// Pivot A, where the feathering axis meets the hinge line (m, from O).
    pub pivot: Vector3<T>,
    /// Rotation wing axes → body axes, `R = R_x(∓δ) R_y(γ)`.
    pub rotation: Matrix3<T>,
    /// Angular velocity of the wing relative to the body (rad/s, body axes).
    pub omega_rel: Vector3<T>,
    /// Time derivative of `omega_rel` taken in the body frame (rad/s², body axes).
    pub alpha_rel: Vector3<T>,
}

impl<T: RealField + Copy> WingKinematics<T> {
    /// Circular flapping frequency ω = 2πf (rad/s).
    pub fn omega(&self) -> T {
        T::two_pi() * self.frequency
    }

    /// Flapping period 1/f (s).
    pub fn period(&self) -> T {
        T::one() / self.frequency
    }

    /// Analytic angles, rates and accelerations of the right wing at time `t` (s)
    /// ([`Self::angles_of`]).
    pub fn angles(&self, t: T) -> WingAngles<T> {
        self.angles_of(Side::Right, t)
    }

    /// The feathering amplitude of one wing: γ0 ± Δ/2 (upper sign: right wing).
    pub fn feather_amplitude_of(&self, side: Side) -> T {
        let half = self.feather_differential * nalgebra::convert::<f64, T>(0.5);
        match side {
            Side::Right => self.feather_amplitude + half,
            Side::Left => self.feather_amplitude - half,
        }
    }

    /// Analytic angles, rates and accelerations of one wing at time `t` (s): the flapping is the
    /// same on both, the feathering amplitude [`Self::feather_amplitude_of`] the wing's.
    pub fn angles_of(&self, side: Side, t: T) -> WingAngles<T> {
        let w = self.omega();
        let (sf, cf) = (w * t).sin_cos();
        let (sg, cg) = (w * t + self.feather_phase).sin_cos();
        let d0 = self.flap_amplitude;
        let g0 = if self.feather_differential == T::zero() {
            self.feather_amplitude
        } else {
            self.feather_amplitude_of(side)
        };
        WingAngles {
            flap: d0 * sf,
            flap_rate: d0 * w * cf,
            flap_acc: -d0 * w * w * sf,
            feather: self.feather_mean + g0 * sg,
            feather_rate: g0 * w * cg,
            feather_acc: -g0 * w * w * sg,
        }
    }

    /// Pivot A of a wing in body axes (m): `(−a·c, ±e, 0)`.
    pub fn pivot(&self, side: Side) -> Vector3<T> {
        Vector3::new(
            -self.feather_axis * self.chord,
            side.sign::<T>() * self.root_offset,
            T::zero(),
        )
    }

    /// Wing coordinates (relative to the pivot) of the point `s` behind the leading edge,
    /// `y_s` out from the root, camber height `z_c` above the chord line (all m).
    pub fn wing_point(&self, side: Side, s: T, y_s: T, z_c: T) -> Vector3<T> {
        Vector3::new(
            self.feather_axis * self.chord - s,
            side.sign::<T>() * y_s,
            -z_c,
        )
    }

    /// Pose of one wing for given angles.
    pub fn pose(&self, side: Side, a: &WingAngles<T>) -> WingPose<T> {
        let sgn = side.sign::<T>();
        // Flapping: rotation about body x by ∓δ (tip up on both wings).
        let flap = -sgn * a.flap;
        let flap_rate = -sgn * a.flap_rate;
        let flap_acc = -sgn * a.flap_acc;
        let rx = rot_x(flap);
        let ry = rot_y(a.feather);
        let ex = Vector3::x();
        // Feathering axis in body axes: the flapped wing's span axis R_x ey.
        let span_axis = rx * Vector3::y();
        let w_flap = ex * flap_rate;
        let omega_rel = w_flap + span_axis * a.feather_rate;
        // d/dt (R_x ey) = w_flap × (R_x ey).
        let alpha_rel =
            ex * flap_acc + span_axis * a.feather_acc + w_flap.cross(&span_axis) * a.feather_rate;
        WingPose {
            side,
            pivot: self.pivot(side),
            rotation: rx * ry,
            omega_rel,
            alpha_rel,
        }
    }

    /// Poses of both wings (right, left) at time `t`.
    pub fn poses(&self, t: T) -> [WingPose<T>; 2] {
        let a = self.angles(t);
        let left = if self.feather_differential == T::zero() {
            a
        } else {
            self.angles_of(Side::Left, t)
        };
        [self.pose(Side::Right, &a), self.pose(Side::Left, &left)]
    }
}

impl<T: RealField + Copy> WingPose<T> {
    /// Body-axis position (m, from O) of a point with wing coordinates `r_w`.
    pub fn position(&self, r_w: &Vector3<T>) -> Vector3<T> {
        self.pivot + self.rotation * r_w
    }

    /// Velocity of a wing point relative to the body (m/s, body axes), given its body position.
    pub fn relative_velocity(&self, p: &Vector3<T>) -> Vector3<T> {
        self.omega_rel.cross(&(p - self.pivot))
    }

    /// Velocity of a wing point relative to still air (m/s, body axes): the body's velocity of
    /// O, `v_o`, plus rigid-body rotation `omega` (body rates P, Q, R) plus the wing's motion.
    pub fn inertial_velocity(
        &self,
        p: &Vector3<T>,
        v_o: &Vector3<T>,
        omega: &Vector3<T>,
    ) -> Vector3<T> {
        v_o + omega.cross(p) + self.relative_velocity(p)
    }

    /// Unit chordwise vector pointing from leading to trailing edge (body axes).
    pub fn chordwise(&self) -> Vector3<T> {
        -self.rotation.column(0).into_owned()
    }

    /// Unit spanwise vector pointing from root to tip (body axes).
    pub fn spanwise(&self) -> Vector3<T> {
        self.rotation.column(1).into_owned() * self.side.sign::<T>()
    }

    /// Unit normal of the wing surface pointing to its upper side (body axes; −z at rest).
    pub fn upper_normal(&self) -> Vector3<T> {
        -self.rotation.column(2).into_owned()
    }
}

/// Rotation about x by `a` (right-handed, active).
pub fn rot_x<T: RealField + Copy>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(o, z, z, z, c, -s, z, s, c)
}

/// Rotation about y by `a` (right-handed, active).
pub fn rot_y<T: RealField + Copy>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, z, s, z, o, z, -s, z, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin() -> WingKinematics<f64> {
        WingKinematics {
            feather_amplitude: 15f64.to_radians(),
            ..WingKinematics::paper()
        }
    }

    #[test]
    fn tips_go_up_together_and_leading_edges_pitch_up() {
        let k = kin();
        let a = WingAngles {
            flap: 0.3,
            flap_rate: 0.0,
            flap_acc: 0.0,
            feather: 0.2,
            feather_rate: 0.0,
            feather_acc: 0.0,
        };
        for side in Side::BOTH {
            let p = k.pose(side, &a);
            let tip = p.position(&k.wing_point(side, k.feather_axis * k.chord, k.span, 0.0));
            assert!(tip.z < 0.0, "{side:?} tip must be up (z < 0) for δ > 0");
            assert!((tip.y.abs() - (k.root_offset + k.span * 0.3f64.cos())).abs() < 1e-12);
            let le = p.position(&k.wing_point(side, 0.0, 0.0, 0.0));
            let te = p.position(&k.wing_point(side, k.chord, 0.0, 0.0));
            assert!(le.z < te.z, "{side:?} leading edge must be up for γ > 0");
        }
    }

    #[test]
    fn wings_are_mirror_images() {
        let k = kin();
        let [r, l] = k.poses(0.037);
        let m = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        let pr = r.position(&k.wing_point(Side::Right, 0.03, 0.12, 0.004));
        let pl = l.position(&k.wing_point(Side::Left, 0.03, 0.12, 0.004));
        assert!((m * pr - pl).norm() < 1e-15);
        let vr = r.relative_velocity(&pr);
        let vl = l.relative_velocity(&pl);
        assert!((m * vr - vl).norm() < 1e-13);
    }

    #[test]
    fn relative_velocity_matches_finite_difference() {
        let k = kin();
        let (t, h) = (0.0123, 1e-6);
        for side in Side::BOTH {
            let rw = k.wing_point(side, 0.05, 0.15, 0.003);
            let p = |t: f64| k.pose(side, &k.angles(t)).position(&rw);
            let fd = (p(t + h) - p(t - h)) / (2.0 * h);
            let pose = k.pose(side, &k.angles(t));
            let v = pose.relative_velocity(&p(t));
            assert!((fd - v).norm() < 1e-7 * v.norm().max(1.0), "{fd} vs {v}");
            let w = |t: f64| k.pose(side, &k.angles(t)).omega_rel;
            let fd_a = (w(t + h) - w(t - h)) / (2.0 * h);
            assert!((fd_a - pose.alpha_rel).norm() < 1e-5 * pose.alpha_rel.norm());
        }
    }

    #[test]
    fn angle_derivatives_are_consistent() {
        let k = kin();
        let (t, h) = (0.071, 1e-6);
        let a = k.angles(t);
        let d = |f: fn(&WingAngles<f64>) -> f64| {
            (f(&k.angles(t + h)) - f(&k.angles(t - h))) / (2.0 * h)
        };
        assert!((d(|a| a.flap) - a.flap_rate).abs() < 1e-6);
        assert!((d(|a| a.flap_rate) - a.flap_acc).abs() < 1e-4);
        assert!((d(|a| a.feather) - a.feather_rate).abs() < 1e-6);
        assert!((d(|a| a.feather_rate) - a.feather_acc).abs() < 1e-4);
    }
}
