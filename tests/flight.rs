//! The free-flying plant (`animalopter::flight`) and its trim (`animalopter::trim`).

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{StripParams, StripTheory, WindTunnel};
use animalopter::dynamics::Controls;
use animalopter::flight::{AeroModel, FlightConfig, FlightError, FlightSim, FlightState};
use animalopter::trim::{longitudinal_jacobian, Trim, DEFAULT_TRIM};

fn clark() -> SectionModel {
    SectionModel::clark_y()
        .expect("Clark Y polar crates/physics/data/clarky_polar.csv (from tests/reference/polar)")
}

fn trimmed() -> FlightSim {
    FlightSim::new(FlightConfig::trimmed_default(), clark()).unwrap()
}

#[test]
fn wind_tunnel_mode_reproduces_the_wind_tunnel_runner() {
    // Same strip theory, same RK4 grid: FlightSim held in the stream against WindTunnel::run.
    let mut cfg = FlightConfig::trimmed_default();
    cfg.wind_tunnel = true;
    cfg.warm_cycles = 0;
    cfg.initial.speed = 8.0;
    cfg.initial.alpha = 0.05;
    cfg.controls = Controls::new(0.2, 0.0);
    let mut sim = FlightSim::new(cfg.clone(), clark()).unwrap();
    let n = sim.steps_per_cycle() as usize;
    let cycles = 4;
    let kin = cfg.vehicle.kinematics(0.2);
    let wt = WindTunnel {
        theory: StripTheory::new(StripParams::new(&cfg.vehicle.wing, clark())).unwrap(),
        kin,
        v0: 8.0,
        alpha0: 0.05,
    };
    let r = wt.run(cycles, n);
    let mut worst: f64 = 0.0;
    for i in 1..=cycles * n {
        sim.advance(sim.internal_step()).unwrap();
        let o = sim.outputs();
        let c = r.coefficients[i];
        worst = worst
            .max((o.CL - c.cl).abs())
            .max((o.CD - c.cd).abs())
            .max((o.Cm - c.cm).abs());
        assert_eq!(o.u, 8.0 * 0.05f64.cos(), "body held fixed");
    }
    // Both are RK4 on the same grid; only the summation order differs: round-off.
    println!("largest coefficient difference {worst:.2e}");
    assert!(worst < 1e-11, "{worst}");
    // Cycle means: trapezoid over the cycle (FlightSim) vs the sample mean of the runner; they
    // differ by (f(T) − f(0)) / 2N, the non-periodicity of the last cycle.
    let o = sim.outputs();
    let cl = &r.coefficients;
    let bound = (cl[cycles * n].cl - cl[(cycles - 1) * n].cl).abs() / (2 * n) as f64 + 1e-12;
    println!(
        "CL_mean {} vs {} (bound {bound:.1e}); CD_mean {} vs {}",
        o.CL_mean, r.cl_mean, o.CD_mean, r.cd_mean
    );
    assert!((o.CL_mean - r.cl_mean).abs() <= bound);
    let bound_d = (cl[cycles * n].cd - cl[(cycles - 1) * n].cd).abs() / (2 * n) as f64 + 1e-12;
    assert!((o.CD_mean - r.cd_mean).abs() <= bound_d);
}

#[test]
fn symmetric_flight_keeps_the_lateral_states_at_zero() {
    // Mirror-symmetric wings, tails on the plane of symmetry, wings-level start: the lateral
    // states must stay zero (round-off of the mirrored strip loads is 1e-12 relative).
    let mut sim = trimmed();
    sim.advance(1.0).unwrap();
    let o = sim.outputs();
    let lat = [o.v, o.p, o.r, o.phi, o.psi, o.y, o.Fy, o.Mx, o.Mz];
    println!("lateral after 1 s: {lat:?}");
    assert!(lat.iter().all(|x| x.abs() < 1e-10), "{lat:?}");
}

fn body_vector(s: &FlightState) -> Vec<f64> {
    let mut v = s.body.to_vector().as_slice().to_vec();
    v.extend_from_slice(&s.lag);
    v
}

#[test]
fn communication_steps_do_not_change_the_result() {
    // h0 = T/100 = 1 ms: 1 ms and 10 ms communication steps land on the same
    // internal grid, so the results are bit-identical. A 0.7 ms step shortens internal steps;
    // it must agree to the integrator's error, estimated as the difference between grids of
    // T/100 and T/200 (16/15 of the T/100 error, RK4 being fourth order with the smooth stall
    // band; the 0.7 ms run's steps are all at most h0).
    let run = |comm: f64, total: f64, fraction: f64| {
        let mut cfg = FlightConfig::trimmed_default();
        cfg.step_fraction = fraction;
        let mut sim = FlightSim::new(cfg, clark()).unwrap();
        let steps = (total / comm).round() as usize;
        for _ in 0..steps {
            sim.advance(comm).unwrap();
        }
        assert!((sim.time() - total).abs() < 1e-12, "{}", sim.time());
        sim
    };
    let a = run(1e-3, 0.21, 1.0 / 100.0);
    let b = run(1e-2, 0.21, 1.0 / 100.0);
    assert_eq!(a.state(), b.state(), "bit-identical on the same grid");
    let c = run(0.7e-3, 0.21, 1.0 / 100.0);
    let fine = run(1e-2, 0.21, 1.0 / 200.0);
    let diff = |x: &FlightSim, y: &FlightSim| {
        body_vector(x.state())
            .iter()
            .zip(body_vector(y.state()))
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    let (d_comm, d_grid) = (diff(&a, &c), diff(&a, &fine));
    println!("0.7 ms vs 1 ms: {d_comm:.2e}; T/100 vs T/200 grid: {d_grid:.2e}");
    let (va, vc) = (body_vector(a.state()), body_vector(c.state()));
    let k = (0..va.len()).max_by(|&i, &j| (va[i] - vc[i]).abs().total_cmp(&(va[j] - vc[j]).abs()));
    println!("largest at component {k:?} of {}", va.len());
    assert!(d_comm > 0.0 && d_comm < d_grid, "{d_comm} vs {d_grid}");
}

#[test]
fn a_restored_state_continues_bit_identically() {
    let mut sim = trimmed();
    sim.advance(0.0537).unwrap(); // off the grid: the restored state is mid-interval
    let bytes = postcard::to_allocvec(sim.state()).unwrap();
    let saved: FlightState = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(&saved, sim.state());
    let mut other = trimmed();
    other.advance(0.3).unwrap(); // somewhere else entirely
    other.set_state(saved).unwrap();
    let mut copy = sim.clone();
    for s in [&mut sim, &mut other, &mut copy] {
        s.advance(0.1).unwrap();
    }
    assert_eq!(sim.state(), other.state());
    assert_eq!(sim.state(), copy.state());
    assert_eq!(sim.outputs(), other.outputs());
}

#[test]
fn divergence_is_reported_and_the_last_good_state_kept() {
    let mut cfg = FlightConfig::trimmed_default();
    cfg.initial.altitude = 0.3;
    cfg.initial.theta = -0.8; // 46° nose down: into the ground within a fraction of a second
    let mut sim = FlightSim::new(cfg, clark()).unwrap();
    let mut err = None;
    for _ in 0..1000 {
        if let Err(e) = sim.advance(1e-2) {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("ground impact");
    println!("{e}");
    assert!(matches!(e, FlightError::GroundImpact { .. }), "{e:?}");
    let last = sim.state().clone();
    assert!(sim.outputs().altitude >= 0.0);
    assert!(sim.advance(1e-2).is_err(), "stays failed");
    assert_eq!(sim.state(), &last, "state not modified by the failed steps");
    assert!(matches!(sim.advance(0.0), Err(FlightError::BadStep(_))));
    // An impossible panel lattice is refused at construction (the panel plant itself:
    // tests/flight_panel.rs).
    let mut cfg = FlightConfig::trimmed_default();
    cfg.aero_model = AeroModel::Panel;
    cfg.panel.steps_per_cycle = 2;
    let e = FlightSim::new(cfg, clark()).unwrap_err();
    assert!(e.contains("stepsPerCycle"), "{e}");
}

#[test]
fn committed_start_values_match_a_fresh_trim() {
    // DEFAULT_TRIM was printed by examples/trim_table.rs. The periodic trim converges to a
    // periodicity of 1e-4 m/s, 1e-5 rad and 1e-3 rad/s per cycle; with Jacobian entries of order
    // 0.1–1 per unit that leaves V0, α0, θ0 and the controls uncertain by ~1e-4 (tolerance 5e-4)
    // and Q0 by ~1e-3 / |e^{λT} − 1| ≈ 1.3e-3 for the short period (tolerance 5e-3 rad/s).
    let t = Trim::at(DEFAULT_TRIM.speed).unwrap();
    let (p, d) = (t.point, DEFAULT_TRIM);
    println!("fresh {p:?}\ncommitted {d:?}");
    for (a, b) in [
        (p.initial_speed, d.initial_speed),
        (p.alpha, d.alpha),
        (p.theta, d.theta),
        (p.feather_amplitude, d.feather_amplitude),
        (p.tail_deflection, d.tail_deflection),
    ] {
        assert!((a - b).abs() < 5e-4, "{a} vs {b}");
    }
    assert!((p.pitch_rate - d.pitch_rate).abs() < 5e-3);
}

#[test]
fn ten_seconds_of_free_flight_from_trim_stay_at_trim() {
    // From the committed periodic trim, fixed controls: the cycle means of V, α, θ stay within
    // 1 % of the trim's. The cycle-averaged linearization says why: all its eigenvalues are
    // printed and must have negative real parts for this to hold.
    let sim0 = trimmed();
    let trim = Trim::at(DEFAULT_TRIM.speed).unwrap();
    let a = longitudinal_jacobian(&sim0, &DEFAULT_TRIM);
    let eig = a.complex_eigenvalues();
    println!("cycle-averaged linearization (u, w, q, θ):\n{a:.4}eigenvalues {eig:.4}");
    let mut sim = sim0.clone();
    let n = sim.steps_per_cycle() as usize;
    let mut worst = [0.0f64; 3];
    let h0 = sim.internal_step();
    for cycle in 0..100 {
        let mut m = [0.0; 3];
        for _ in 0..n {
            sim.advance(h0).unwrap();
            let s = sim.state().body;
            let (v, alpha, _) = s.air_data();
            m[0] += v / n as f64;
            m[1] += alpha / n as f64;
            m[2] += s.euler().theta / n as f64;
        }
        let rel = [
            (m[0] - trim.point.speed).abs() / trim.point.speed,
            (m[1] - trim.mean_alpha).abs() / trim.mean_alpha.abs(),
            (m[2] - trim.mean_theta).abs() / trim.mean_theta.abs(),
        ];
        for i in 0..3 {
            worst[i] = worst[i].max(rel[i]);
        }
        if cycle % 20 == 19 {
            println!("t = {:.1} s: mean V, α, θ = {m:.5?}", sim.time());
        }
    }
    println!("largest relative deviations of the cycle means (V, α, θ): {worst:?}");
    assert!(eig.iter().all(|e| e.re < 0.0), "unstable mode: {eig}");
    assert!(worst.iter().all(|w| *w < 0.01), "{worst:?}");
}

#[test]
fn the_controllers_cycle_model_trims_where_the_plant_does() {
    // The controller's LongitudinalModel filled from cycle-averaged strip-theory runs must trim
    // where the plant's cycle-averaged model does (same physics, affine fit about a base point
    // within ~0.5° of the trim: the fit's own error is second order in that distance) and near
    // the plant's periodic trim (which adds the body's ripple: 0.7° of γ0 at 10 m/s).
    let sim = trimmed();
    let t0 = std::time::Instant::now();
    let speeds = [8.0, 9.5, 11.0, 12.5, 14.0];
    let model = animalopter::control::cycle_model::build(&sim, &speeds).unwrap();
    println!(
        "controller model built in {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    let (x, u) = model.trim(10.0, 10.0).expect("model trim");
    let averaged = Trim::averaged(&sim, 10.0, &DEFAULT_TRIM).unwrap().point;
    let periodic = Trim::at(10.0).unwrap();
    println!(
        "model: α {:.3}°, γ0 {:.3}°, δ_H {:.3}°",
        x[1].to_degrees(),
        u[0].to_degrees(),
        u[1].to_degrees()
    );
    println!(
        "averaged trim: α {:.3}°, γ0 {:.3}°, δ_H {:.3}°; periodic: mean α {:.3}°, γ0 {:.3}°, δ_H {:.3}°",
        averaged.alpha.to_degrees(),
        averaged.feather_amplitude.to_degrees(),
        averaged.tail_deflection.to_degrees(),
        periodic.mean_alpha.to_degrees(),
        periodic.point.feather_amplitude.to_degrees(),
        periodic.point.tail_deflection.to_degrees()
    );
    let deg = 1f64.to_radians();
    assert!((x[1] - averaged.alpha).abs() < 0.1 * deg);
    assert!((u[0] - averaged.feather_amplitude).abs() < 0.3 * deg);
    assert!((u[1] - averaged.tail_deflection).abs() < 0.1 * deg);
    assert!((x[1] - periodic.mean_alpha).abs() < 0.2 * deg);
    assert!((u[0] - periodic.point.feather_amplitude).abs() < 1.0 * deg);
    assert!((u[1] - periodic.point.tail_deflection).abs() < 0.2 * deg);
}

#[test]
fn the_phugoid_decays_as_the_linearizations_predict() {
    // A 0.3 m/s kick in V0 from the trim excites mainly the phugoid (the short period decays
    // within 0.3 s). Its cycle-mean airspeed response, measured from successive extrema
    // (decay rate σ) and the zero crossings (damped frequency ω), against the Floquet exponent
    // of the periodic orbit and the eigenvalue of the cycle-averaged model. σ must agree with
    // both within 15 % (extrema of a signal sampled once per cycle are off by up to half a
    // cycle, ≈ 3 % of σ over the 8 s measured, plus the linearizations' finite differences).
    // ω is printed, not asserted: with the smooth stall band (±1.5°) the measured 1.41 rad/s
    // is within 4 % of both linearizations (1.35, 1.45), while DeLaurier's sharp switch
    // (`strip.stallBlend = 0`) shifts the measured one further from them. Both linearizations treat the lag states as relaxed within a
    // cycle, but the slowest term of the Theodorsen fit decays at (2U/c)·0.0069 ≈ 1.7 1/s at
    // 10 m/s, as slow as the phugoid itself (docs/vehicle.md).
    let sim0 = trimmed();
    let floquet = animalopter::trim::floquet_exponents(&sim0, &DEFAULT_TRIM).unwrap();
    let averaged = longitudinal_jacobian(&sim0, &DEFAULT_TRIM).complex_eigenvalues();
    println!("Floquet exponents {floquet:.4?}\naveraged-model eigenvalues {averaged:.4}");
    let phugoid = *floquet
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| a.norm().total_cmp(&b.norm()))
        .expect("oscillatory phugoid");
    let mut cfg = FlightConfig::trimmed_default();
    cfg.initial.speed += 0.3;
    // Deviation from the trim's mean speed; the periodic trim's own mean is DEFAULT_TRIM.speed.
    let (sigma, omega) = animalopter::trim::measured_phugoid(
        FlightSim::new(cfg, clark()).unwrap(),
        DEFAULT_TRIM.speed,
        100,
    )
    .expect("phugoid extrema and zero crossings");
    println!("measured phugoid: σ = {sigma:.4} 1/s, ω = {omega:.4} rad/s; Floquet {phugoid:.4}");
    let averaged_phugoid = averaged
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap();
    assert!((sigma - phugoid.re).abs() < 0.15 * phugoid.re.abs());
    assert!((sigma - averaged_phugoid.re).abs() < 0.15 * averaged_phugoid.re.abs());
}
