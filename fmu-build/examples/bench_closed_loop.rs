//! Benchmark of the closed loop: 20 s of flight at a 1 ms communication step with the Rust
//! master (`support/master.rs`, ordered coupling), strip theory (the plant's default
//! `aeroModel`), the FMUs loaded from `.fmu` files. Reports the real-time factor (simulated
//! seconds per wall-clock second) of
//!   1. the plant FMU alone (same step, its start inputs) — the baseline,
//!   2. the closed loop (plant + NID controller),
//!
//! so the controller's and the coupling's share is the difference. Each is timed `--repeat`
//! times (default 3) and the best run reported, as the machine is shared.
//!
//! `cargo run --release -p fmu-build --example bench_closed_loop [-- --t-end 20 --step 0.001 --repeat 3]`

#[path = "support/master.rs"]
mod master;

use master::{Fmu, Scenario};
use std::time::Instant;

fn main() -> Result<(), String> {
    let mut sc = Scenario {
        t_end: 20.0,
        ..Scenario::default()
    };
    let mut repeat = 3;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let v = args.next().ok_or(format!("{a} needs a value"))?;
        let x: f64 = v.parse().map_err(|e| format!("{v}: {e}"))?;
        match a.as_str() {
            "--t-end" => sc.t_end = x,
            "--step" => sc.h = x,
            "--repeat" => repeat = x as usize,
            other => return Err(format!("unknown option {other}")),
        }
    }
    let dir = master::fmu_dir();
    let plant = Fmu::load(&dir, "Animalopter")?;
    let ctrl = Fmu::load(&dir, "NidController")?;
    if master::plant_is_placeholder(&plant)? {
        println!("note: the Animalopter FMU is the placeholder without flight physics; the baseline measures the FMI layer only");
    }
    let best = |f: &mut dyn FnMut() -> Result<(), String>| -> Result<f64, String> {
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            let t0 = Instant::now();
            f()?;
            best = best.min(t0.elapsed().as_secs_f64());
        }
        Ok(best)
    };
    let steps = (sc.t_end / sc.h).round();
    let alone = best(&mut || master::plant_alone(&plant, sc.t_end, sc.h))?;
    let closed = best(&mut || master::fly(&plant, &ctrl, &sc, &mut |_| {}).map(|_| ()))?;
    println!(
        "{} s of flight, communication step {} s ({steps} steps), best of {repeat}:",
        sc.t_end, sc.h
    );
    for (what, wall) in [("plant alone (baseline)", alone), ("closed loop", closed)] {
        println!(
            "  {what:24} {wall:8.3} s wall  {:8.2}x real time  {:7.2} µs per step",
            sc.t_end / wall,
            wall / steps * 1e6
        );
    }
    println!(
        "  controller + coupling    {:8.2} µs per step",
        (closed - alone) / steps * 1e6
    );
    Ok(())
}
