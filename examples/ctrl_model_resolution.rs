//! The controller's internal model (`build_at`, the lag states on their periodic
//! orbit) against the resolution of its cycle averages, T/400 … T/25 (RK4 steps per flapping
//! cycle; the controller's default is `cycle_model::STEPS_PER_CYCLE`, its FMU parameter
//! `model.stepsPerCycle`): for each, the build time, the model's level trim at 10 m/s and the
//! three largest changes of the 12 coefficients (at the 5 airspeeds of the controller's grid,
//! relative to the column's largest value) against the finest fit, T/400.
//!
//! Run: `cargo run --release --example ctrl_model_resolution`
use animalopter::aero::polar::SectionModel;
use animalopter::control::cycle_model::{build_at, coefficient_columns};
use animalopter::control::longitudinal::LongitudinalModel;
use animalopter::flight::{FlightConfig, FlightSim};

const NAMES: [&str; 12] = [
    "CL0", "CLα", "CL_γ0", "CL_δH", "CD0", "k", "CT_γ0", "Cm0", "Cmα", "Cmq", "Cm_γ0", "Cm_δH",
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut cfg = FlightConfig::trimmed_default();
    // The model holds the body and solves the lag states' orbits itself: the plant's warm-up
    // at construction would only cost time.
    cfg.warm_cycles = 0;
    let sim = FlightSim::new(cfg, SectionModel::clark_y()?)?;
    let speeds = [8.0, 9.5, 11.0, 12.5, 14.0];
    let reference = build_at(&sim, &speeds, 400)?;
    let scale: Vec<f64> = (0..12)
        .map(|i| {
            speeds
                .iter()
                .map(|&v| coefficient_columns(&reference, v)[i].abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let report = |name: String, m: &LongitudinalModel, dt: f64| {
        let mut worst = [0.0f64; 12];
        for &v in &speeds {
            let (c, r) = (
                coefficient_columns(m, v),
                coefficient_columns(&reference, v),
            );
            for i in 0..12 {
                worst[i] = worst[i].max((c[i] - r[i]).abs() / scale[i]);
            }
        }
        let mut order: Vec<usize> = (0..12).collect();
        order.sort_by(|&a, &b| worst[b].total_cmp(&worst[a]));
        let largest = order[..3]
            .iter()
            .map(|&i| format!("{} {:.1e}", NAMES[i], worst[i]))
            .collect::<Vec<_>>()
            .join(", ");
        let (x, u) = m.trim(10.0, 10.0).expect("trim");
        println!(
            "{name}: {dt:.3} s; trim α {:.4}° γ0 {:.4}° δ_H {:.4}°; largest: {largest}",
            x[1].to_degrees(),
            u[0].to_degrees(),
            u[1].to_degrees()
        );
    };
    for steps in [400, 200, 100, 80, 64, 50, 40, 32, 25] {
        let t0 = std::time::Instant::now();
        match build_at(&sim, &speeds, steps) {
            Ok(m) => report(format!("T/{steps}"), &m, t0.elapsed().as_secs_f64()),
            Err(e) => println!("T/{steps}: {e}"),
        }
    }
    Ok(())
}
