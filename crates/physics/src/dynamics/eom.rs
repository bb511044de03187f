//! Newton–Euler equations of the body with two wings in prescribed motion (paper, Eq. 1).
//!
//! Unknowns: the body-frame derivatives `v̇ = (u̇, v̇, ẇ)` of the velocity of O and
//! `ω̇ = (Ṗ, Q̇, Ṙ)` of the body rates. Derivation (body axes throughout; `docs/dynamics.md`
//! has it in full):
//!
//! For every rigid part i (body, right wing, left wing) with mass mᵢ, CG at `rᵢ` from O, CG
//! velocity `ṙᵢ` and acceleration `r̈ᵢ` relative to the body, inertia `Iᵢ` about its CG,
//! angular velocity `ωᵢ = ω + ωᵢ,rel`, the absolute CG acceleration is
//! `aᵢ = v̇ + ω×v + ω̇×rᵢ + ω×(ω×rᵢ) + 2ω×ṙᵢ + r̈ᵢ` and the absolute angular acceleration is
//! `ω̇ + αᵢ,rel + ω×ωᵢ,rel`. Summing d'Alembert's inertial loads of all parts (the joint forces
//! between body and wings cancel) gives, about O,
//!
//! ```text
//! Σ mᵢ aᵢ                                   = F + m g
//! Σ [rᵢ × mᵢ aᵢ + Iᵢ ω̇ᵢ,abs + ωᵢ × Iᵢ ωᵢ]   = M_O + S × g
//! ```
//!
//! with `F`, `M_O` the external (aerodynamic, tail, drag) force and moment about O, `g` the
//! gravity vector in body axes and `S = Σ mᵢ rᵢ` the static moment. Collecting the unknowns:
//!
//! ```text
//! ┌ m E     −[S]× ┐ ┌ v̇ ┐   ┌ F' ┐
//! └ [S]×    I_O   ┘ └ ω̇ ┘ = └ M' ┘
//! F' = F + m g − Σ mᵢ [ω×v + ω×(ω×rᵢ) + 2ω×ṙᵢ + r̈ᵢ]
//! M' = M_O + S×g − Σ { rᵢ × mᵢ [ω×v + ω×(ω×rᵢ) + 2ω×ṙᵢ + r̈ᵢ]
//!                      + Iᵢ (αᵢ,rel + ω×ωᵢ,rel) + ωᵢ × Iᵢ ωᵢ }
//! ```
//!
//! The 6×6 matrix is symmetric positive definite. It is solved exactly by block elimination:
//! `ω̇ = I_G⁻¹ (M' − r_G × F')`, `v̇ = (F' + S × ω̇)/m`, where `I_G = I_O + m[r_G]×²` is the
//! inertia about the instantaneous system CG (the Schur complement of `m E`).

use super::mass::{PartMotion, SystemMass};
use super::state::{dcm, quaternion_rate, RigidBodyState, StateDerivative};
use crate::aero::Loads;
use nalgebra::{Matrix3, Matrix6, Quaternion, RealField, Vector3, Vector6};

/// External force and moment about O, body axes (gravity excluded: the EOM adds it per part).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrench<T: RealField + Copy> {
    /// Force (N).
    pub force: Vector3<T>,
    /// Moment about O (N·m).
    pub moment: Vector3<T>,
}

impl<T: RealField + Copy> Wrench<T> {
    /// No load.
    pub fn zero() -> Self {
        Self {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        }
    }
    /// Force `f` applied at the point `r` (from O).
    pub fn force_at(f: Vector3<T>, r: &Vector3<T>) -> Self {
        Self {
            force: f,
            moment: r.cross(&f),
        }
    }
}

impl<T: RealField + Copy> std::ops::Add for Wrench<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl<T: RealField + Copy> From<&Loads> for Wrench<T> {
    fn from(l: &Loads) -> Self {
        let c = |v: &Vector3<f64>| v.map(nalgebra::convert::<f64, T>);
        Self {
            force: c(&l.force),
            moment: c(&l.moment),
        }
    }
}

/// The generalized forces `(F', M')` of the module docs: external loads and gravity minus the
/// inertial loads that do not depend on the unknowns (transport, centripetal, Coriolis,
/// relative and gyroscopic terms of every part). `sys` is the parts' [`SystemMass`] (it depends
/// on time only, so the plant sums it once per time point).
pub fn generalized_forces<T: RealField + Copy>(
    parts: &[PartMotion<T>],
    sys: &SystemMass<T>,
    v: &Vector3<T>,
    omega: &Vector3<T>,
    gravity: &Vector3<T>,
    ext: &Wrench<T>,
) -> (Vector3<T>, Vector3<T>) {
    let two = T::one() + T::one();
    let mut f = ext.force + gravity * sys.mass;
    let mut m = ext.moment + sys.static_moment.cross(gravity);
    let w_v = omega.cross(v);
    for p in parts {
        // Acceleration of the part's CG not proportional to (v̇, ω̇): transport (ω×v),
        // centripetal, Coriolis (paper: the J_Ω ẋ_c terms, doubled) and relative.
        let a0 = w_v + omega.cross(&omega.cross(&p.r)) + omega.cross(&p.r_dot) * two + p.r_ddot;
        let fi = a0 * p.mass;
        f -= fi;
        let w_abs = omega + p.omega_rel;
        // Paper's J_B^{R,L}: the wings' inertia acting on their relative angular acceleration
        // and on the gyroscopic coupling of the absolute rate (P ∓ δ̇, Q + γ̇, R in Eq. 1).
        m -= p.r.cross(&fi)
            + p.inertia_cg * (p.alpha_rel + omega.cross(&p.omega_rel))
            + w_abs.cross(&(p.inertia_cg * w_abs));
    }
    (f, m)
}

/// The 6×6 mass matrix `[[m E, −[S]×], [[S]×, I_O]]` of the unknowns `[v̇; ω̇]`, from the
/// parts' summed [`SystemMass`].
pub fn mass_matrix<T: RealField + Copy>(sys: &SystemMass<T>) -> Matrix6<T> {
    let s = sys.static_moment.cross_matrix();
    let mut mm = Matrix6::zeros();
    mm.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * sys.mass));
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
    mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
    mm.fixed_view_mut::<3, 3>(3, 3).copy_from(&sys.inertia_o);
    mm
}

/// Body-frame accelerations `(v̇, ω̇)` of O's velocity and of the body rates (see the module
/// docs). `v`, `omega`: velocity of O and body rates; `gravity`: gravity vector in body axes
/// (m/s²); `ext`: external loads about O. Returns NaNs if the inertia is not positive definite.
pub fn accelerations<T: RealField + Copy>(
    parts: &[PartMotion<T>],
    v: &Vector3<T>,
    omega: &Vector3<T>,
    gravity: &Vector3<T>,
    ext: &Wrench<T>,
) -> (Vector3<T>, Vector3<T>) {
    let sys = SystemMass::of(parts);
    let (f, m) = generalized_forces(parts, &sys, v, omega, gravity, ext);
    // Block elimination: the Schur complement of m E is I_G.
    let omega_dot = match sys.inertia_cg.cholesky() {
        Some(ch) => ch.solve(&(m - sys.cg.cross(&f))),
        None => Vector3::repeat(T::zero() / T::zero()),
    };
    let v_dot = (f + sys.static_moment.cross(&omega_dot)) / sys.mass;
    (v_dot, omega_dot)
}

/// As [`accelerations`], with external loads that depend linearly on the accelerations:
/// `ext_total = ext − A [v̇; ω̇]` with the (6×6, body axes, about O) added-mass matrix `A` of,
/// e.g., the wings' apparent mass. Solves `(M + A) [v̇; ω̇] = [F'; M']` by Cholesky, with LU
/// where that fails (A need not be symmetric). Returns NaNs if singular. `sys` and
/// `mass_matrix` are the parts' [`SystemMass`] and its [`mass_matrix`] (they depend on time
/// only, so the plant computes them once per time point).
#[allow(clippy::too_many_arguments)]
pub fn accelerations_with_added_mass<T: RealField + Copy>(
    parts: &[PartMotion<T>],
    sys: &SystemMass<T>,
    mass_matrix: &Matrix6<T>,
    v: &Vector3<T>,
    omega: &Vector3<T>,
    gravity: &Vector3<T>,
    ext: &Wrench<T>,
    added_mass: &Matrix6<T>,
) -> (Vector3<T>, Vector3<T>) {
    let (f, m) = generalized_forces(parts, sys, v, omega, gravity, ext);
    let rhs = Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
    // The generalized mass of body, wings and apparent air mass is the matrix of a kinetic
    // energy: symmetric positive definite, so Cholesky (half the work of LU, no pivoting;
    // the strip theory's added mass Σ k J Jᵀ is symmetric by construction). LU where it
    // fails (parameters that make the quadratic form indefinite), NaN where both do.
    let total = mass_matrix + added_mass;
    let x = match total.cholesky() {
        Some(c) => c.solve(&rhs),
        None => total
            .lu()
            .solve(&rhs)
            .unwrap_or_else(|| Vector6::repeat(T::zero() / T::zero())),
    };
    (
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
    )
}

/// Mechanical power (W) the wing actuators deliver against the wings' inertia and weight,
/// `Σ_k τ_k · ω_k,rel`, for the motion `(v, ω)` and the accelerations `(v̇, ω̇)` from
/// [`accelerations`]. The actuator torque on wing k about its pivot A_k follows from Euler's
/// equation of the wing alone about A_k (the joint force at A_k has no moment there):
/// `τ_k = (r_k − A_k) × m_k (a_k − g) + I_k ω̇_k,abs + ω_k × I_k ω_k − M_aero,A_k`; its reaction
/// acts on the body, so the net power is `τ_k · ω_k,rel`. This function returns the part without
/// `M_aero`; the plant's `power` output is this plus the aerodynamic power of [`Loads::power`].
pub fn wing_inertial_power<T: RealField + Copy>(
    parts: &[PartMotion<T>],
    v: &Vector3<T>,
    omega: &Vector3<T>,
    v_dot: &Vector3<T>,
    omega_dot: &Vector3<T>,
    gravity: &Vector3<T>,
) -> T {
    let two = T::one() + T::one();
    let mut power = T::zero();
    for p in parts {
        let a = v_dot
            + omega.cross(v)
            + omega_dot.cross(&p.r)
            + omega.cross(&omega.cross(&p.r))
            + omega.cross(&p.r_dot) * two
            + p.r_ddot;
        let w_abs = omega + p.omega_rel;
        let w_dot_abs = omega_dot + p.alpha_rel + omega.cross(&p.omega_rel);
        let tau = (p.r - p.pivot).cross(&((a - gravity) * p.mass))
            + p.inertia_cg * w_dot_abs
            + w_abs.cross(&(p.inertia_cg * w_abs));
        power += tau.dot(&p.omega_rel);
    }
    power
}

/// Gravity vector in body axes for the attitude `q` (earth z down, magnitude `g`).
pub fn gravity_body<T: RealField + Copy>(q: &Quaternion<T>, g: T) -> Vector3<T> {
    dcm(q).transpose() * Vector3::new(T::zero(), T::zero(), g)
}

/// Full state derivative: position (earth), quaternion, and the accelerations above.
pub fn state_derivative<T: RealField + Copy>(
    parts: &[PartMotion<T>],
    state: &RigidBodyState<T>,
    ext: &Wrench<T>,
    g: T,
) -> StateDerivative<T> {
    let q = state.quaternion();
    let (v, w) = (state.velocity(), state.rates());
    let (v_dot, w_dot) = accelerations(parts, &v, &w, &gravity_body(&q, g), ext);
    let x_dot = dcm(&q) * v;
    let q_dot = quaternion_rate(&q, &w);
    RigidBodyState {
        position: x_dot.into(),
        attitude: [q_dot.w, q_dot.i, q_dot.j, q_dot.k],
        velocity: v_dot.into(),
        rates: w_dot.into(),
    }
}

/// Momenta of the system computed directly from the parts' motion (not from the EOM):
/// used by the conservation tests and available as diagnostics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momenta<T: RealField + Copy> {
    /// Linear momentum `Σ mᵢ vᵢ`, earth axes (kg·m/s).
    pub linear: Vector3<T>,
    /// Angular momentum about the system CG, `Σ [(rᵢ − r_G) × mᵢ vᵢ + Iᵢ ωᵢ]`, earth axes.
    pub angular_cg: Vector3<T>,
    /// System CG position, earth axes (m).
    pub cg: Vector3<T>,
    /// Kinetic energy `Σ ½ mᵢ |vᵢ|² + ½ ωᵢ·Iᵢ ωᵢ` (J).
    pub kinetic_energy: T,
}

/// [`Momenta`] of the system in `state` with the parts' instantaneous motion.
pub fn momenta<T: RealField + Copy>(
    parts: &[PartMotion<T>],
    state: &RigidBodyState<T>,
) -> Momenta<T> {
    let c = state.body_to_earth();
    let (v, w) = (state.velocity(), state.rates());
    let sys = SystemMass::of(parts);
    let half: T = nalgebra::convert(0.5);
    let mut lin = Vector3::zeros();
    let mut ang = Vector3::zeros();
    let mut ke = T::zero();
    for p in parts {
        let vi = v + w.cross(&p.r) + p.r_dot;
        let wi = w + p.omega_rel;
        lin += vi * p.mass;
        ang += (p.r - sys.cg).cross(&vi) * p.mass + p.inertia_cg * wi;
        ke += (vi.norm_squared() * p.mass + wi.dot(&(p.inertia_cg * wi))) * half;
    }
    Momenta {
        linear: c * lin,
        angular_cg: c * ang,
        cg: state.position() + c * sys.cg,
        kinetic_energy: ke,
    }
}
