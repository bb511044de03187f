//! Cycle-averaged level-flight trim of the default vehicle with the strip theory.
//!
//! Unknowns: α (= θ, level flight), δ_H and γ0, continued from 12 m/s downwards. Equations: the cycle means of the body-axis
//! force (x, z) and of the pitching moment about the system CG vanish. The wings' mean loads
//! come from a strip-theory wind-tunnel run at (V, α) (6 cycles, the last one averaged); the
//! tails and body drag are quasi-steady with the downwash of the wings' mean CL; gravity acts
//! at the system CG of the rest pose. The wings' inertial loads average to zero over a cycle
//! of periodic motion and are left out. Newton with a finite-difference Jacobian; converged
//! when the residual force is below 1e-5 N (2e-5 of the weight: the strip theory's stall
//! switching makes the means slightly non-smooth, so Newton stalls near 1e-5).
//!
//! Run: `cargo run --release --example trim_estimate`

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{StripParams, StripTheory, WindTunnel};
use animalopter::aero::Loads;
use animalopter::dynamics::{RigidBodyState, SystemMass, VehicleParams, Wrench};
use nalgebra::{Matrix3, Vector3};

/// Mean residuals (X, Z, M_cg) and (CL_mean, CD_mean) of the wings.
fn residual(
    p: &VehicleParams,
    clark: &SectionModel,
    v0: f64,
    x: &Vector3<f64>,
) -> (Vector3<f64>, f64, f64) {
    let (alpha, dh, g0) = (x[0], x[1], x[2]);
    let kin = p.kinematics(g0);
    let wt = WindTunnel {
        theory: StripTheory::new(StripParams::new(&p.wing, clark.clone())).unwrap(),
        kin,
        v0,
        alpha0: alpha,
    };
    let steps = 400;
    let r = wt.run(6, steps);
    let last = &r.loads[r.loads.len() - steps..];
    let mean = last.iter().fold(Loads::default(), |a, l| a + *l);
    let wing = Wrench::<f64>::from(&Loads {
        force: mean.force / steps as f64,
        moment: mean.moment / steps as f64,
        power: 0.0,
    });
    let s = RigidBodyState::symmetric_flight(0.0, v0, alpha, alpha);
    let total = wing + p.airframe_loads(&s, dh, r.cl_mean);
    let sys = SystemMass::of(&p.mass_model().parts(&p.kinematics(0.0).poses(0.0)));
    let g_b = s.body_to_earth().transpose() * Vector3::new(0.0, 0.0, p.gravity);
    let f = total.force + g_b * sys.mass;
    let m_cg = total.moment - sys.cg.cross(&total.force);
    (
        Vector3::new(f.x, f.z, m_cg.y / p.wing.chord),
        r.cl_mean,
        r.cd_mean,
    )
}

fn main() {
    // Optional overrides for design scans: TRIM_FREQ (Hz), TRIM_FLAP (deg), TRIM_DRAG_AREA (m²),
    // TRIM_G0 (deg, start value of γ0).
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    let mut p = VehicleParams::default();
    if let Some(f) = env("TRIM_FREQ") {
        p.wing.frequency = f;
    }
    if let Some(d) = env("TRIM_FLAP") {
        p.wing.flap_amplitude = d.to_radians();
    }
    if let Some(a) = env("TRIM_DRAG_AREA") {
        p.body_drag_area = a;
    }
    let clark = SectionModel::clark_y().unwrap();
    println!(
        "mass {:.4} kg, f = {} Hz, delta0 = {:.0} deg",
        p.total_mass(),
        p.wing.frequency,
        p.wing.flap_amplitude.to_degrees()
    );
    println!("  V   alpha=theta  delta_H   gamma0   CL_w     CD_w    |res|    Cm_alpha  dX/dgamma0 (N/rad)");
    // Two trim branches may exist (thrust rises with γ0 from 0, peaks, then falls): the start
    // value TRIM_G0 (deg) selects one.
    let mut x = Vector3::new(-0.17, 0.08, env("TRIM_G0").unwrap_or(8.0).to_radians());
    for v0 in [12.0, 11.0, 10.0, 9.0, 8.0, 7.0, 6.0] {
        let mut ok = false;
        for _ in 0..15 {
            let (r0, _, _) = residual(&p, &clark, v0, &x);
            if r0.norm() < 1e-5 {
                ok = true;
                break;
            }
            let h = 1e-4;
            let mut j = Matrix3::zeros();
            for k in 0..3 {
                let mut xp = x;
                xp[k] += h;
                let (rp, _, _) = residual(&p, &clark, v0, &xp);
                j.set_column(k, &((rp - r0) / h));
            }
            let Some(inv) = j.try_inverse() else { break };
            let mut dx = inv * r0;
            let n = dx.norm();
            if n > 0.1 {
                dx *= 0.1 / n;
            }
            x -= dx;
        }
        let (r, cl, cd) = residual(&p, &clark, v0, &x);
        // Static stability and thrust control derivative at the trim, central differences of
        // half a degree (wide enough to step over the stall switching's small kinks).
        let d = 0.5f64.to_radians();
        let at = |k: usize, s: f64| {
            let mut y = x;
            y[k] += s;
            residual(&p, &clark, v0, &y).0
        };
        let qs = 0.5 * p.air_density * v0 * v0 * 2.0 * p.wing.span * p.wing.chord;
        let cm_alpha = (at(0, d)[2] - at(0, -d)[2]) / (2.0 * d) / qs;
        let dx_dg0 = (at(2, d)[0] - at(2, -d)[0]) / (2.0 * d);
        println!(
            "{v0:4.1}  {:8.2}  {:8.2}  {:8.2}  {cl:7.4}  {cd:7.4}  {:.1e}  {cm_alpha:8.3}  {dx_dg0:8.3}{}",
            x[0].to_degrees(),
            x[1].to_degrees(),
            x[2].to_degrees(),
            r.norm(),
            if ok { "" } else { "  (not converged)" }
        );
    }
}
