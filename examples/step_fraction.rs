//! Accuracy of the plant's internal RK4 step (`FlightConfig::step_fraction`, FMU parameter
//! `integrator.maxStepFraction`): 5 s of free flight from the default trim at h0 = T/50 …
//! T/400 against T/800. Each run samples V, θ and altitude 50 times per flapping cycle
//! (T/50 communication steps, a multiple of every h0 here, so no shortened steps), averages
//! each cycle (the sample mean of a periodic signal on a uniform grid is its trapezoidal
//! mean) and reports the largest difference of the cycle means from the T/800 run over the
//! 50 cycles, with the wall time of each run.
//!
//! Run: `cargo run --release --example step_fraction`

use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
use std::time::Instant;

/// Cycle means of (V, θ, altitude) over `cycles` cycles, and the wall time (s).
fn cycle_means(fraction: f64, cycles: usize, section: &SectionModel) -> (Vec<[f64; 3]>, f64) {
    let mut cfg = FlightConfig::trimmed_default();
    cfg.step_fraction = fraction;
    let mut sim = FlightSim::new(cfg, section.clone()).unwrap();
    let period = 1.0 / sim.config().vehicle.wing.frequency;
    const SAMPLES: usize = 50;
    let start = Instant::now();
    let mut means = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let mut sum = [0.0; 3];
        for _ in 0..SAMPLES {
            let o = sim.outputs();
            for (s, x) in sum.iter_mut().zip([o.V, o.theta, o.altitude]) {
                *s += x / SAMPLES as f64;
            }
            sim.advance(period / SAMPLES as f64).unwrap();
        }
        means.push(sum);
    }
    (means, start.elapsed().as_secs_f64())
}

fn main() {
    let section = SectionModel::clark_y().expect("Clark Y polar (shared/reference/polar)");
    let cycles = 50; // 5 s at 10 Hz
    let (reference, wall) = cycle_means(1.0 / 800.0, cycles, &section);
    println!("reference T/800: {wall:.2} s wall");
    println!("  h0     max|ΔV̄| (m/s)  max|Δθ̄| (rad)  max|Δh̄| (m)   wall (s)");
    for n in [400.0, 200.0, 100.0, 50.0] {
        let (m, wall) = cycle_means(1.0 / n, cycles, &section);
        let mut err = [0.0f64; 3];
        for (a, b) in m.iter().zip(&reference) {
            for i in 0..3 {
                err[i] = err[i].max((a[i] - b[i]).abs());
            }
        }
        println!(
            "  T/{n:<4} {:14.3e} {:14.3e} {:13.3e} {wall:9.2}",
            err[0], err[1], err[2]
        );
    }
}
