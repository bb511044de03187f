//! Accuracy of the plant's internal RK4 step (`FlightConfig::step_fraction`, FMU parameter
//! `integrator.maxStepFraction`): 5 s of free flight from the default trim at h0 = T/50 …
//! T/400 against T/800. Each run samples V, θ and altitude 50 times per flapping cycle
//! (T/50 communication steps, a multiple of every h0 here, so no shortened steps), averages
//! each cycle (the sample mean of a periodic signal on a uniform grid is its trapezoidal
//! mean) and reports the largest difference of the cycle means from the T/800 run over the
//! 50 cycles, with the wall time of each run. Then the phugoid of `tests/flight.rs` (0.3 m/s
//! kick in V0, 100 cycles; [`animalopter::trim::measured_phugoid`]) at T/100 … T/800.
//!
//! Run: `cargo run --release --example step_fraction [-- --stall-blend DEG]` (the strip
//! theory's stall band half-width, `strip.stallBlend`; 0 is DeLaurier's sharp switch).

use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
use animalopter::trim::{measured_phugoid, DEFAULT_TRIM};
use std::time::Instant;

/// Cycle means of (V, θ, altitude) over `cycles` cycles, and the wall time (s).
fn cycle_means(
    fraction: f64,
    blend: f64,
    cycles: usize,
    section: &SectionModel,
) -> (Vec<[f64; 3]>, f64) {
    let mut cfg = FlightConfig::trimmed_default();
    cfg.step_fraction = fraction;
    cfg.strip.stall_blend = blend;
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
    let section =
        SectionModel::clark_y().expect("Clark Y polar (crates/physics/data/clarky_polar.csv)");
    let args: Vec<String> = std::env::args().collect();
    let blend = match args.iter().position(|a| a == "--stall-blend") {
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse::<f64>().ok())
            .expect("--stall-blend DEG")
            .to_radians(),
        None => FlightConfig::trimmed_default().strip.stall_blend,
    };
    let cycles = 50; // 5 s at 10 Hz
    let (reference, wall) = cycle_means(1.0 / 800.0, blend, cycles, &section);
    println!(
        "stall band ±{:.2}°; reference T/800: {wall:.2} s wall",
        blend.to_degrees()
    );
    println!("  h0     max|ΔV̄| (m/s)  max|Δθ̄| (rad)  max|Δh̄| (m)   wall (s)");
    for n in [400.0, 200.0, 100.0, 50.0] {
        let (m, wall) = cycle_means(1.0 / n, blend, cycles, &section);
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
    println!("phugoid, 0.3 m/s kick in V0:");
    for n in [100.0, 200.0, 400.0, 800.0] {
        let mut cfg = FlightConfig::trimmed_default();
        cfg.step_fraction = 1.0 / n;
        cfg.strip.stall_blend = blend;
        cfg.initial.speed += 0.3;
        let sim = FlightSim::new(cfg, section.clone()).unwrap();
        match measured_phugoid(sim, DEFAULT_TRIM.speed, 100) {
            Some((s, w)) => println!("  T/{n:<4} σ = {s:.5} 1/s, ω = {w:.5} rad/s"),
            None => println!("  T/{n:<4} no phugoid oscillation"),
        }
    }
}
