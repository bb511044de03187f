//! Real-time factor of the free-flying plant (`FlightSim`, the physics of the `Animalopter`
//! FMU): 20 s of free flight from the default trim at 1 ms communication steps
//! (`FlightSim::advance(1e-3)` 20 000 times), with the baseline measured in the same run:
//! the same flight with the added-mass matrix from six extra strip evaluations at unit body
//! accelerations (`FlightSim::set_unit_acceleration_added_mass`, the direct construction:
//! 7 strip evaluations per right-hand side instead of 1). Construction (warm-up) is not timed.
//!
//! Prints wall time, real-time factor (simulated / wall time) of each and their ratio, and
//! the largest difference of the final body states (the two agree to round-off growth).
//! The machine is shared: run it twice; the ratio is more stable than the absolute factors.
//!
//! Run: `cargo run --release --example bench_plant [seconds] [--no-baseline]
//! [--steps-per-cycle=N]` (default 20 s at the default internal step; `--no-baseline` times
//! the one-pass plant only, e.g. under a profiler).

use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .map(|s| s.parse().expect("flight time in seconds"))
        .unwrap_or(20.0);
    let steps_per_cycle: Option<f64> = args
        .iter()
        .find_map(|a| a.strip_prefix("--steps-per-cycle="))
        .map(|s| s.parse().expect("internal steps per flapping cycle"));
    let steps = (seconds / 1e-3).round() as usize;
    let section =
        SectionModel::clark_y().expect("Clark Y polar (crates/physics/data/clarky_polar.csv)");
    let mut cfg = FlightConfig::trimmed_default();
    if let Some(n) = steps_per_cycle {
        cfg.step_fraction = 1.0 / n;
    }
    println!(
        "plant: strip theory, {} strips/wing, internal step T/{} , {steps} steps of 1 ms",
        cfg.strip.count,
        (1.0 / cfg.step_fraction).ceil()
    );
    let run = |reference: bool| {
        let mut sim = FlightSim::new(cfg.clone(), section.clone()).unwrap();
        sim.set_unit_acceleration_added_mass(reference);
        let start = Instant::now();
        for _ in 0..steps {
            sim.advance(1e-3)
                .expect("free flight from trim stays bounded");
        }
        let wall = start.elapsed().as_secs_f64();
        (wall, sim.state().body.to_vector())
    };
    let (fast, x_fast) = run(false);
    println!(
        "one-pass added mass:        {fast:8.3} s wall, real-time factor {:8.1}",
        seconds / fast
    );
    if args.iter().any(|a| a == "--no-baseline") {
        return;
    }
    let (slow, x_slow) = run(true);
    println!(
        "unit-acceleration baseline: {slow:8.3} s wall, real-time factor {:8.1}",
        seconds / slow
    );
    println!("speed-up: {:.2}×", slow / fast);
    println!(
        "max |final body state difference|: {:.3e}",
        (x_fast - x_slow).amax()
    );
}
