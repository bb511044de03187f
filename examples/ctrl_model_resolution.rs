//! The controller's internal model against the resolution of its cycle averages (steps per
//! cycle, warm cycles): build time, the model's level trim at 10 m/s and the largest change of
//! each of the 12 coefficients (at the 5 airspeeds) against a fine fit (T/400, 8 warm cycles)
//! and the former default (T/100, 3). The table in `docs/nid-controller.md`, "Cost of the
//! internal model".
//!
//! Run: `cargo run --release --example ctrl_model_resolution`
use animalopter::aero::polar::SectionModel;
use animalopter::controller_model::controller_model_with;
use animalopter::flight::{FlightConfig, FlightSim};

fn coefs(m: &animalopter::control::longitudinal::LongitudinalModel, v: f64) -> [f64; 12] {
    let a = &m.aero;
    [
        &a.cl0,
        &a.cl_alpha,
        &a.cl_gamma0,
        &a.cl_delta_h,
        &a.cd0,
        &a.k_induced,
        &a.ct_gamma0,
        &a.cm0,
        &a.cm_alpha,
        &a.cm_q,
        &a.cm_gamma0,
        &a.cm_delta_h,
    ]
    .map(|s| s.eval(v))
}

fn f(a: &[f64; 12]) -> String {
    a.iter()
        .map(|x| format!("{x:.1e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut cfg = FlightConfig::trimmed_default();
    cfg.warm_cycles = 0;
    let sim = FlightSim::new(cfg, SectionModel::clark_y()?)?;
    let speeds = [8.0, 9.5, 11.0, 12.5, 14.0];
    let reference = controller_model_with(&sim, &speeds, 400, 8)?;
    let base = controller_model_with(&sim, &speeds, 100, 3)?;
    for (steps, warm) in [
        (100, 3),
        (100, 2),
        (100, 1),
        (80, 2),
        (64, 2),
        (60, 2),
        (50, 3),
        (50, 2),
        (40, 3),
        (40, 2),
        (32, 3),
        (25, 2),
    ] {
        let t0 = std::time::Instant::now();
        let m = match controller_model_with(&sim, &speeds, steps, warm) {
            Ok(m) => m,
            Err(e) => {
                println!("{steps} {warm}: {e}");
                continue;
            }
        };
        let dt = t0.elapsed().as_secs_f64();
        let mut worst_ref = [0.0f64; 12];
        let mut worst_base = [0.0f64; 12];
        for &v in &speeds {
            let (c, r, b) = (coefs(&m, v), coefs(&reference, v), coefs(&base, v));
            for i in 0..12 {
                worst_ref[i] = worst_ref[i].max((c[i] - r[i]).abs());
                worst_base[i] = worst_base[i].max((c[i] - b[i]).abs());
            }
        }
        let (x, u) = m.trim(10.0, 10.0).unwrap();
        println!("steps {steps} warm {warm}: {dt:.3} s; trim α {:.4}° γ0 {:.4}° δ {:.4}°\n  vs 400/8: {}\n  vs 100/3: {}", x[1].to_degrees(), u[0].to_degrees(), u[1].to_degrees(), f(&worst_ref), f(&worst_base));
    }
    let (x, u) = reference.trim(10.0, 10.0).unwrap();
    println!(
        "reference trim α {:.4}° γ0 {:.4}° δ {:.4}°",
        x[1].to_degrees(),
        u[0].to_degrees(),
        u[1].to_degrees()
    );
    Ok(())
}
