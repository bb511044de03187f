//! Whole-system checks of the equations of motion against independent results
//! (conservation laws computed from the motion, analytic solutions, a second formulation).

use super::eom::{
    accelerations, accelerations_with_added_mass, gravity_body, mass_matrix, momenta,
    state_derivative, wing_inertial_power, Wrench,
};
use super::integrator::rk4_step;
use super::mass::{MassModel, PartMass, SystemMass};
use super::state::{EulerAngles, RigidBodyState, StateVector};
use super::vehicle::{Controls, VehicleParams};
use crate::kinematics::{Wing, WingKinematics};
use nalgebra::Vector3;

/// Integrate `rhs` with fixed-step RK4 from `s0` over `n` steps of `h`, renormalizing the
/// quaternion after each step; `probe` sees every state (including the first).
fn run(
    s0: RigidBodyState<f64>,
    h: f64,
    n: usize,
    mut rhs: impl FnMut(f64, &RigidBodyState<f64>) -> RigidBodyState<f64>,
    mut probe: impl FnMut(f64, &RigidBodyState<f64>),
) -> RigidBodyState<f64> {
    let mut f = |t: f64, y: &StateVector<f64>| rhs(t, &RigidBodyState::from_vector(y)).to_vector();
    let mut y = s0.to_vector();
    probe(0.0, &s0);
    for i in 0..n {
        let t = i as f64 * h;
        y = rk4_step(&mut f, t, &y, h);
        let mut s = RigidBodyState::from_vector(&y);
        s.renormalize();
        y = s.to_vector();
        probe(t + h, &s);
    }
    RigidBodyState::from_vector(&y)
}

/// A deliberately lopsided body (products of inertia, CG off O) with heavy wings, so that
/// every coupling term of the EOM matters.
fn heavy_wing_model(kin: &WingKinematics<f64>, wing_mass: f64) -> MassModel {
    MassModel {
        body: PartMass {
            mass: 0.05,
            cg: [-0.03, 0.002, 0.012],
            inertia: [
                [3.0e-5, 2.0e-6, -4.0e-6],
                [2.0e-6, 2.5e-4, 1.0e-6],
                [-4.0e-6, 1.0e-6, 2.6e-4],
            ],
        },
        wing: PartMass::flat_plate_wing(&kin.wing(), wing_mass),
    }
}

fn flapping_kin() -> WingKinematics<f64> {
    WingKinematics {
        feather_amplitude: 20f64.to_radians(),
        ..WingKinematics::paper()
    }
}

fn initial_state() -> RigidBodyState<f64> {
    RigidBodyState::new(
        Vector3::new(0.0, 0.0, -10.0),
        EulerAngles {
            phi: 0.2,
            theta: 0.4,
            psi: -0.5,
        },
        Vector3::new(8.0, 0.3, -0.5),
        Vector3::new(0.5, -0.3, 0.8),
    )
}

#[test]
fn vacuum_flapping_conserves_momenta_and_moves_cg_uniformly() {
    // Gravity and aerodynamics off; wings 5 g each (20 × the paper's) flapping and feathering.
    // RK4 at 1000 steps per cycle (h = 0.2 ms, ωh = 0.006): the local error ~(ωh)⁵ ≈ 1e-11 of
    // the wings' share is mostly periodic and cancels over a cycle; tolerance 1e-9 relative
    // (the errors are printed).
    let kin = flapping_kin();
    let mm = heavy_wing_model(&kin, 0.005);
    let parts = |t: f64| mm.parts(&kin.poses(t));
    let s0 = initial_state();
    let m0 = momenta(&parts(0.0), &s0);
    let m_tot = SystemMass::of(&parts(0.0)).mass;
    let per_cycle = 1000;
    let h = kin.period() / per_cycle as f64;
    let (mut e_lin, mut e_ang, mut e_cg) = (0.0f64, 0.0f64, 0.0f64);
    run(
        s0,
        h,
        10 * per_cycle,
        |t, s| state_derivative(&parts(t), s, &Wrench::zero(), 0.0),
        |t, _s| {
            let m = momenta(&parts(t), _s);
            e_lin = e_lin.max((m.linear - m0.linear).norm() / m0.linear.norm());
            e_ang = e_ang.max((m.angular_cg - m0.angular_cg).norm() / m0.angular_cg.norm());
            let cg = m0.cg + m0.linear / m_tot * t;
            e_cg = e_cg.max((m.cg - cg).norm() / (m0.linear.norm() / m_tot * t).max(1e-3));
        },
    );
    println!("vacuum: max rel. error linear {e_lin:.2e}, angular about CG {e_ang:.2e}, CG path {e_cg:.2e}");
    assert!(e_lin < 1e-9, "linear momentum drift {e_lin}");
    assert!(e_ang < 1e-9, "angular momentum drift {e_ang}");
    assert!(e_cg < 1e-9, "CG path deviation {e_cg}");
}

#[test]
fn vacuum_feathering_counter_rotates_the_body() {
    // Start at rest, wings feathering only (no flapping), both wings alike: the system's
    // angular momentum stays zero, so the body pitches opposite to the wings, Q·γ̇ < 0
    // whenever the wings feather, and the pitch rate ratio is of the order of the inertia
    // ratio (a pure rotation would give Q/γ̇ = −I_wings/I_total about the feather axis).
    let kin = WingKinematics {
        flap_amplitude: 0.0,
        feather_amplitude: 0.3,
        ..WingKinematics::paper()
    };
    let mm = heavy_wing_model(&kin, 0.005);
    let parts = |t: f64| mm.parts(&kin.poses(t));
    let s0 = RigidBodyState::new(
        Vector3::zeros(),
        EulerAngles {
            phi: 0.0,
            theta: 0.0,
            psi: 0.0,
        },
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let h = kin.period() / 2000.0;
    let scale = {
        // angular momentum of the wings' own feathering at its fastest (t = T/4), the
        // natural scale for an absolute tolerance on a momentum that should stay zero
        let p = &parts(kin.period() / 4.0)[1];
        (p.inertia_cg * p.omega_rel).norm() + p.mass * p.r.norm() * p.r_dot.norm()
    };
    let mut worst_h = 0.0f64;
    let mut n_checked = 0;
    run(
        s0,
        h,
        4000,
        |t, s| state_derivative(&parts(t), s, &Wrench::zero(), 0.0),
        |t, s| {
            let m = momenta(&parts(t), s);
            worst_h = worst_h.max(m.angular_cg.norm() / scale);
            let g_dot = kin.angles(t).feather_rate;
            if g_dot.abs() > 0.1 * kin.feather_amplitude * kin.omega() {
                assert!(
                    s.rates[1] * g_dot < 0.0,
                    "t={t}: Q={} γ̇={g_dot}",
                    s.rates[1]
                );
                n_checked += 1;
            }
        },
    );
    println!("feathering: |H_G|/scale ≤ {worst_h:.2e}, {n_checked} samples counter-rotate");
    assert!(worst_h < 1e-9 && n_checked > 3000);
}

#[test]
fn massless_wings_reduce_to_rigid_body_and_conserve_energy() {
    // Massless wings still flap: the body must behave as a free rigid body. Asymmetric body
    // (products of inertia, CG off O), fast tumbling: energy, linear and angular momentum
    // constant to 1e-9 relative (RK4, h = 1e-4 s, |ω|h ≈ 6e-4: drift ≈ 1e-13 per step).
    let kin = flapping_kin();
    let mm = heavy_wing_model(&kin, 0.0);
    let parts = |t: f64| mm.parts(&kin.poses(t));
    let mut s0 = initial_state();
    s0.rates = [3.0, -2.0, 5.0];
    let m0 = momenta(&parts(0.0), &s0);
    let mut worst = [0.0f64; 3];
    run(
        s0,
        1e-4,
        20000,
        |t, s| state_derivative(&parts(t), s, &Wrench::zero(), 0.0),
        |t, s| {
            let m = momenta(&parts(t), s);
            worst[0] = worst[0].max((m.kinetic_energy / m0.kinetic_energy - 1.0).abs());
            worst[1] = worst[1].max((m.angular_cg - m0.angular_cg).norm() / m0.angular_cg.norm());
            worst[2] = worst[2].max((m.linear - m0.linear).norm() / m0.linear.norm());
        },
    );
    println!(
        "massless wings: energy {:.2e}, H_G {:.2e}, P {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&e| e < 1e-9), "{worst:?}");
}

#[test]
fn massless_wings_accelerations_match_textbook_cg_equations() {
    // Second formulation: a_G = F/m + g, I_G ω̇ + ω × I_G ω = M_G (about the CG), then
    // v̇_O = a_G − ω×v − ω̇×r_G − ω×(ω×r_G). Must agree with the EOM about O to round-off.
    let kin = flapping_kin();
    let mm = heavy_wing_model(&kin, 0.0);
    let parts = mm.parts(&kin.poses(0.013));
    let sys = SystemMass::of(&parts);
    let v = Vector3::new(7.0, -0.4, 1.2);
    let w = Vector3::new(0.9, 2.1, -1.4);
    let g = Vector3::new(1.0, -2.0, 9.0);
    let ext = Wrench {
        force: Vector3::new(0.1, 0.02, -0.6),
        moment: Vector3::new(1e-3, -2e-3, 5e-4),
    };
    let (vd, wd) = accelerations(&parts, &v, &w, &g, &ext);
    let r = sys.cg;
    let i_g = sys.inertia_cg;
    let m_g = ext.moment - r.cross(&ext.force);
    let wd_ref = i_g.try_inverse().unwrap() * (m_g - w.cross(&(i_g * w)));
    let a_g = ext.force / sys.mass + g;
    let vd_ref = a_g - w.cross(&v) - wd_ref.cross(&r) - w.cross(&w.cross(&r));
    assert!((wd - wd_ref).norm() < 1e-12 * wd_ref.norm());
    assert!((vd - vd_ref).norm() < 1e-12 * vd_ref.norm());
}

#[test]
fn symmetric_top_precesses_at_the_analytic_rate() {
    // Torque-free symmetric top (I1 = I2 about the CG, CG off O, O moving): body-frame
    // ω1 + iω2 = A e^{iΩt}, Ω = (I3 − I1)/I1 · ω3, and the figure axis precesses about H at
    // |H|/I1 in space. RK4 with h = 1e-4 s over 2 s, |Ω|h = 1.5e-3: phase error ~1e-11 —
    // tolerance 1e-8 on ω (A = 1 rad/s) and 1e-8 relative on the precession angle.
    let (i1, i3) = (2.0e-4, 5.0e-4);
    let mm = MassModel {
        body: PartMass {
            mass: 0.05,
            cg: [-0.02, 0.0, 0.01],
            inertia: [[i1, 0.0, 0.0], [0.0, i1, 0.0], [0.0, 0.0, i3]],
        },
        wing: PartMass::flat_plate_wing(&Wing::paper(), 0.0),
    };
    let kin = WingKinematics::paper();
    let parts = mm.parts(&kin.poses(0.0));
    let (a, w3) = (1.0, 10.0);
    let omega_body = (i3 - i1) / i1 * w3;
    let mut s0 = initial_state();
    s0.rates = [a, 0.0, w3];
    let h_g = momenta(&parts, &s0).angular_cg;
    let prec = h_g.norm() / i1;
    let hu = h_g / h_g.norm();
    // Azimuth of the figure axis about H, from an earth-fixed reference direction ⟂ H.
    let e_ref = (s0.body_to_earth() * Vector3::z()).cross(&hu).normalize();
    let azimuth = |s: &RigidBodyState<f64>| {
        let e3 = s.body_to_earth() * Vector3::z();
        let e3p = e3 - hu * e3.dot(&hu);
        let (x, y) = (e3p.dot(&e_ref.cross(&hu)), e3p.dot(&e_ref));
        y.atan2(x)
    };
    let az0 = azimuth(&s0);
    let (mut worst_w, mut unwrapped, mut last) = (0.0f64, 0.0f64, az0);
    let (h, n) = (1e-4, 20000);
    run(
        s0,
        h,
        n,
        |_, s| state_derivative(&parts, s, &Wrench::zero(), 0.0),
        |t, s| {
            let expect = Vector3::new(a * (omega_body * t).cos(), a * (omega_body * t).sin(), w3);
            worst_w = worst_w.max((s.rates() - expect).norm());
            let az = azimuth(s);
            let mut d = az - last;
            if d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
            } else if d < -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
            }
            unwrapped += d;
            last = az;
        },
    );
    let t_end = h * n as f64;
    let rate_err = (unwrapped.abs() - prec * t_end).abs() / (prec * t_end);
    println!(
        "top: max |ω − analytic| {worst_w:.2e}; precession {:.6} rad/s vs |H|/I1 {prec:.6} (rel {rate_err:.1e})",
        unwrapped.abs() / t_end
    );
    assert!(worst_w < 1e-8);
    assert!(rate_err < 1e-8);
}

#[test]
fn free_fall_is_exact() {
    // Wings at rest (with mass), no rates: v̇ = g_body is constant, so O moves on the exact
    // parabola and RK4 reproduces it to round-off (tolerance 1e-12 relative to the distance).
    // Then with flapping wings the system CG (not O) follows the same parabola, to RK4
    // accuracy (1e-9 relative).
    let g = 9.80665;
    let still = WingKinematics {
        flap_amplitude: 0.0,
        feather_amplitude: 0.0,
        ..WingKinematics::paper()
    };
    let mm = heavy_wing_model(&still, 0.005);
    let s0 = {
        let mut s = initial_state();
        s.rates = [0.0; 3];
        s
    };
    let v0_e = s0.body_to_earth() * s0.velocity();
    let parabola = |x0: Vector3<f64>, v0: Vector3<f64>, t: f64| {
        x0 + v0 * t + Vector3::new(0.0, 0.0, 0.5 * g * t * t)
    };
    let parts = mm.parts(&still.poses(0.0));
    let mut worst = 0.0f64;
    run(
        s0,
        0.01,
        200,
        |_, s| state_derivative(&parts, s, &Wrench::zero(), g),
        |t, s| {
            let exact = parabola(s0.position(), v0_e, t);
            worst =
                worst.max((s.position() - exact).norm() / (exact - s0.position()).norm().max(1.0));
        },
    );
    println!("free fall of O (rigid): max rel. error {worst:.2e}");
    assert!(worst < 1e-12);

    let kin = flapping_kin();
    let mm = heavy_wing_model(&kin, 0.005);
    let parts = |t: f64| mm.parts(&kin.poses(t));
    let m0 = momenta(&parts(0.0), &s0);
    let m_tot = SystemMass::of(&parts(0.0)).mass;
    let mut worst = 0.0f64;
    run(
        s0,
        kin.period() / 4000.0,
        4000 * 10,
        |t, s| state_derivative(&parts(t), s, &Wrench::zero(), g),
        |t, s| {
            let cg = momenta(&parts(t), s).cg;
            let exact = parabola(m0.cg, m0.linear / m_tot, t);
            worst = worst.max((cg - exact).norm() / (exact - m0.cg).norm().max(1.0));
        },
    );
    println!("free fall of the CG (flapping): max rel. error {worst:.2e}");
    assert!(worst < 1e-9);
}

/// Quasi-steady stand-in for the wing aerodynamics (symmetric in the wings, and symmetric
/// in the plane of symmetry): lift from α, a drag, applied at the wings' quarter chord.
fn toy_wing_loads(p: &VehicleParams, s: &RigidBodyState<f64>) -> Wrench<f64> {
    let (v, a, b) = s.air_data();
    let q = 0.5 * p.air_density * v * v * 2.0 * p.wing.span * p.wing.chord;
    let cl = 4.3 * (a + p.wing.feather_mean);
    let (ca, sa) = (a.cos(), a.sin());
    let lift = Vector3::new(sa, 0.0, -ca) * (q * cl);
    let drag = -Vector3::new(ca * b.cos(), b.sin(), sa * b.cos()) * (q * 0.05);
    Wrench::force_at(lift + drag, &Vector3::new(-0.25 * p.wing.chord, 0.0, 0.0))
}

#[test]
fn symmetric_flight_stays_symmetric_and_lateral_disturbance_is_finite() {
    // Symmetric wings and loads, CG and inertia symmetric: lateral states (v, p, r, φ, ψ, y)
    // stay zero to round-off (1e-12) over 10 cycles with gravity, tails and body drag on.
    let p = VehicleParams::default();
    let ctl = Controls::new(0.1, 0.05);
    let s0 = RigidBodyState::new(
        Vector3::new(0.0, 0.0, -10.0),
        EulerAngles {
            phi: 0.0,
            theta: 0.02,
            psi: 0.0,
        },
        Vector3::new(8.0, 0.0, 0.2),
        Vector3::zeros(),
    );
    let rhs =
        |t: f64, s: &RigidBodyState<f64>| p.derivative(t, s, &ctl, &toy_wing_loads(&p, s), 0.5);
    let h = p.kinematics(0.0).period() / 200.0;
    let mut worst = 0.0f64;
    let end = run(s0, h, 2000, rhs, |_, s| {
        let e = s.euler();
        let lat = [
            s.velocity[1],
            s.rates[0],
            s.rates[2],
            e.phi,
            e.psi,
            s.position[1],
        ];
        worst = lat.iter().fold(worst, |w, x| w.max(x.abs()));
    });
    println!(
        "symmetric flight: max |lateral| {worst:.1e}; end {:?}",
        end.velocity
    );
    assert!(worst < 1e-12);
    assert!(end.to_vector().iter().all(|x| x.is_finite()));

    // Lateral disturbance: sideslip, roll and yaw rates. Evolves without NaN and the fin's
    // weathercock stiffness keeps the sideslip bounded (it does not diverge in 1 s).
    let mut s1 = s0;
    s1.velocity[1] = 0.8;
    s1.rates = [1.0, 0.0, 0.5];
    let mut max_beta = 0.0f64;
    let end = run(s1, h, 2000, rhs, |_, s| {
        assert!(s.to_vector().iter().all(|x| x.is_finite()));
        max_beta = max_beta.max(s.air_data().2.abs());
    });
    println!(
        "lateral disturbance: max |β| {max_beta:.3} rad; end rates {:?}",
        end.rates
    );
    assert!(
        end.rates.iter().any(|x| x.abs() > 1e-6),
        "lateral motion must be excited"
    );
    assert!(max_beta < 0.5);
}

#[test]
fn dual_numbers_differentiate_the_same_equations() {
    // ∂(state derivative)/∂(w, q, δ_H) by forward-mode AD (num_dual::Dual64) against central
    // differences with h = 1e-6: truncation ~h²·f''' and round-off ~1e-16/h, so 1e-6
    // relative (of the largest entry) is a safe and still sharp bound.
    use num_dual::Dual64;
    let p = VehicleParams::default();
    let s0 = RigidBodyState::new(
        Vector3::new(0.0, 0.0, -10.0),
        EulerAngles {
            phi: 0.1,
            theta: 0.05,
            psi: 0.2,
        },
        Vector3::new(8.0, 0.3, 0.4),
        Vector3::new(0.2, 0.3, -0.1),
    );
    let wing = Wrench {
        force: Vector3::new(-0.05, 0.0, -0.5),
        moment: Vector3::new(0.0, 1e-3, 0.0),
    };
    let eval = |dw: f64, dq: f64, dd: f64| {
        let mut s = s0;
        s.velocity[2] += dw;
        s.rates[1] += dq;
        let c = Controls::new(0.2, 0.05 + dd);
        p.derivative(0.0137, &s, &c, &wing, 0.5).to_vector()
    };
    for k in 0..3 {
        let seed = |i: usize, x: f64| {
            if i == k {
                Dual64::from(x).derivative()
            } else {
                Dual64::from(x)
            }
        };
        let mut s: RigidBodyState<Dual64> = RigidBodyState {
            position: s0.position.map(Dual64::from),
            attitude: s0.attitude.map(Dual64::from),
            velocity: s0.velocity.map(Dual64::from),
            rates: s0.rates.map(Dual64::from),
        };
        s.velocity[2] = seed(0, s0.velocity[2]);
        s.rates[1] = seed(1, s0.rates[1]);
        let c = Controls::new(Dual64::from(0.2), seed(2, 0.05));
        let wd = Wrench {
            force: wing.force.map(Dual64::from),
            moment: wing.moment.map(Dual64::from),
        };
        let ad = p
            .derivative(Dual64::from(0.0137), &s, &c, &wd, Dual64::from(0.5))
            .to_vector()
            .map(|x| x.eps);
        let h = 1e-6;
        let d = |x: f64| match k {
            0 => eval(x, 0.0, 0.0),
            1 => eval(0.0, x, 0.0),
            _ => eval(0.0, 0.0, x),
        };
        let fd = (d(h) - d(-h)) / (2.0 * h);
        let err = (ad - fd).amax() / fd.amax();
        println!(
            "AD vs FD, variable {k}: rel. error {err:.1e}, |∂f| max {:.3e}",
            fd.amax()
        );
        assert!(err < 1e-6, "{ad} vs {fd}");
        assert!(ad.amax() > 0.0);
    }
}

#[test]
fn actuator_power_balances_the_mechanical_energy() {
    // No aerodynamics, gravity on, heavy flapping-feathering wings: the work of the wing
    // actuators equals the change of kinetic plus potential energy, E = T − m g z_G (NED).
    // Energy from `momenta` (independent of the power formula), ∫P dt by Simpson's rule on the
    // RK4 samples (h = T/1000): both errors ~1e-12 of the energy swing; tolerance 1e-8 relative
    // to ∫|P| dt.
    let g = 9.80665;
    let kin = flapping_kin();
    let mm = heavy_wing_model(&kin, 0.005);
    let parts = |t: f64| mm.parts(&kin.poses(t));
    let m_tot = SystemMass::of(&parts(0.0)).mass;
    let energy = |t: f64, s: &RigidBodyState<f64>| {
        let m = momenta(&parts(t), s);
        m.kinetic_energy - m_tot * g * m.cg.z
    };
    let power = |t: f64, s: &RigidBodyState<f64>| {
        let p = parts(t);
        let (v, w) = (s.velocity(), s.rates());
        let gb = gravity_body(&s.quaternion(), g);
        let (vd, wd) = accelerations(&p, &v, &w, &gb, &Wrench::zero());
        wing_inertial_power(&p, &v, &w, &vd, &wd, &gb)
    };
    let s0 = initial_state();
    let n = 2000;
    let h = kin.period() / 1000.0;
    let (mut pw, mut en) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
    run(
        s0,
        h,
        n,
        |t, s| state_derivative(&parts(t), s, &Wrench::zero(), g),
        |t, s| {
            pw.push(power(t, s));
            en.push(energy(t, s));
        },
    );
    // Compare the running Simpson integral with E(t) − E(0) at every even sample, so that a
    // periodic error (which would cancel over whole cycles) is caught too.
    let abs_work: f64 = pw.iter().map(|p| p.abs()).sum::<f64>() * h;
    let (mut work, mut worst) = (0.0f64, 0.0f64);
    for j in (2..=n).step_by(2) {
        work += (pw[j - 2] + 4.0 * pw[j - 1] + pw[j]) * h / 3.0;
        worst = worst.max((work - (en[j] - en[0])).abs());
    }
    let err = worst / abs_work;
    println!("actuator work vs ΔE: max deviation {worst:.2e} J of ∫|P| {abs_work:.3e} J (rel. {err:.1e})");
    assert!(err < 1e-8);
}

#[test]
fn full_6x6_solve_agrees_with_block_elimination_and_added_mass_acts_as_mass() {
    // Second solution method: LU of the assembled 6×6 system against the Schur-complement
    // elimination, at a state with every term active (heavy wings in motion, rates, gravity):
    // round-off only, 1e-12 relative. Then a translational added mass a·E on a body whose CG is
    // at O with no rotation must give v̇ = F/(m + a) + m g/(m + a) exactly (1e-14).
    let kin = flapping_kin();
    let mm = heavy_wing_model(&kin, 0.005);
    let parts = mm.parts(&kin.poses(0.021));
    let v = Vector3::new(8.0, 0.5, -1.0);
    let w = Vector3::new(1.5, -0.7, 2.2);
    let g = Vector3::new(-1.0, 0.5, 9.7);
    let ext = Wrench {
        force: Vector3::new(0.05, -0.1, -0.4),
        moment: Vector3::new(2e-3, 1e-3, -5e-4),
    };
    let (vd, wd) = accelerations(&parts, &v, &w, &g, &ext);
    let zero = nalgebra::Matrix6::zeros();
    let sys = SystemMass::of(&parts);
    let mmat = mass_matrix(&sys);
    let (vd2, wd2) = accelerations_with_added_mass(&parts, &sys, &mmat, &v, &w, &g, &ext, &zero);
    assert!((vd - vd2).norm() < 1e-12 * vd.norm() && (wd - wd2).norm() < 1e-12 * wd.norm());
    assert!((mmat - mmat.transpose()).norm() == 0.0 && mmat.cholesky().is_some());

    let point = MassModel {
        body: PartMass {
            mass: 0.05,
            cg: [0.0; 3],
            inertia: [[1e-4, 0.0, 0.0], [0.0, 2e-4, 0.0], [0.0, 0.0, 3e-4]],
        },
        wing: PartMass::flat_plate_wing(&kin.wing(), 0.0),
    };
    let parts = point.parts(&kin.poses(0.0));
    let a = 0.002;
    let mut added = nalgebra::Matrix6::zeros();
    for i in 0..3 {
        added[(i, i)] = a;
    }
    let z = Vector3::zeros();
    let sys = SystemMass::of(&parts);
    let (vd, wd) =
        accelerations_with_added_mass(&parts, &sys, &mass_matrix(&sys), &v, &z, &g, &ext, &added);
    let expect = (ext.force + g * 0.05) / (0.05 + a);
    assert!(
        (vd - expect).norm() < 1e-14 * expect.norm(),
        "{vd} vs {expect}"
    );
    // No static moment and no rotation: the moment equation is I ω̇ = M_O.
    let wd_ref = point.body.inertia_mat::<f64>().try_inverse().unwrap() * ext.moment;
    assert!((wd - wd_ref).norm() < 1e-12 * wd_ref.norm());
}
