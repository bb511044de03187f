//! Benchmark of the closed loop: 20 s of flight at a 1 ms communication step with the Rust
//! master (`crates/test-kit/src/master.rs`, ordered coupling), strip theory (the plant's default
//! `aeroModel`), the FMUs loaded from `.fmu` files. Reports the real-time factor (simulated
//! seconds per wall-clock second) of
//!   1. the plant FMU alone (same step, its start inputs) — the baseline,
//!   2. the closed loop (plant + NID controller), ordered coupling,
//!   3. the closed loop with Jacobi coupling (what generic masters do; the controller is read
//!      after its step, before it has the new measurements, so it updates twice per step),
//!   4. the same Jacobi loop with the plant on a thread of its own (`Scenario::parallel`: bit
//!      for bit the trajectory of 3, in the wall time of the slower FMU per step),
//!
//! so the controller's and the coupling's share is the difference of 2 and 1. Each is timed `--repeat`
//! times (default 3) and the best run reported, as the machine is shared.
//!
//! Initialization (instantiation to the end of ExitInitializationMode: the plant's warm-up, the
//! controller's model built from cycle-averaged strip-theory runs) is part of each run; it is
//! also timed alone (a run of zero steps) and the stepping cost per step given without it.
//!
//! `cargo run --release --example bench_closed_loop [-- --t-end 20 --step 0.001
//! --repeat 3 --plant name=value ... --controller name=value ...]`; e.g. `--plant aeroModel=2
//! --plant panel.wakeCycles=2` for the panel-method closed loop, `--controller
//! control.samplePeriod=0.005` for the controller sampled at 200 Hz (`--plant`, `--controller`
//! set a Real, Integer or Enumeration parameter before initialization).

use animalopter_test_kit::master;

use master::{Coupling, Fmu, Scenario};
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
        if a == "--plant" || a == "--controller" {
            let (name, value) = v.split_once('=').ok_or(format!("{a} {v}: name=value"))?;
            let x: f64 = value.parse().map_err(|e| format!("{value}: {e}"))?;
            let params = if a == "--plant" {
                &mut sc.plant_params
            } else {
                &mut sc.controller_params
            };
            params.push((name.to_owned(), x));
            continue;
        }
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
    let params = sc.plant_params.clone();
    let alone = best(&mut || master::plant_alone(&plant, &params, sc.t_end, sc.h))?;
    let (plant, ctrl) = (&plant, &ctrl);
    let fly = |coupling: Coupling, parallel: bool, t_end: f64| {
        let sc = Scenario {
            t_end,
            coupling,
            parallel,
            ..sc.clone()
        };
        move || master::fly(plant, ctrl, &sc, &mut |_| {}).map(|_| ())
    };
    let couplings = [
        ("closed loop", Coupling::Ordered, false),
        ("closed loop, Jacobi", Coupling::Jacobi, false),
        ("  on 2 threads", Coupling::Jacobi, true),
    ];
    let mut loops = Vec::new();
    for (what, coupling, parallel) in couplings {
        let wall = best(&mut fly(coupling, parallel, sc.t_end))?;
        // Initialization alone: the same run with no step.
        let init = best(&mut fly(coupling, parallel, 0.0))?;
        loops.push((what, wall, init));
    }
    let init_alone = best(&mut || master::plant_alone(plant, &params, 0.0, sc.h))?;
    let (_, closed, init_closed) = loops[0];
    println!(
        "{} s of flight, communication step {} s ({steps} steps), best of {repeat}{}:",
        sc.t_end,
        sc.h,
        if params.is_empty() {
            String::new()
        } else {
            format!(", plant {params:?}")
        }
    );
    println!(
        "  {:24} {:>9}  {:>15}  {:>15}  {:>9}  {:>14}",
        "", "wall", "real time", "per step", "init", "per step w/o init"
    );
    for (what, wall, init) in
        std::iter::once(("plant alone (baseline)", alone, init_alone)).chain(loops)
    {
        println!(
            "  {what:24} {wall:7.3} s  {:13.2}x  {:12.2} µs  {init:7.3} s  {:14.2} µs",
            sc.t_end / wall,
            wall / steps * 1e6,
            (wall - init) / steps * 1e6
        );
    }
    println!(
        "  controller + coupling    {:7.3} s  {:>13}   {:12.2} µs  {:7.3} s  {:14.2} µs",
        closed - alone,
        "",
        (closed - alone) / steps * 1e6,
        init_closed - init_alone,
        ((closed - init_closed) - (alone - init_alone)) / steps * 1e6
    );
    println!(
        "  closed loop / plant alone: {:.2} (with init), {:.2} (stepping only)",
        closed / alone,
        (closed - init_closed) / (alone - init_alone)
    );
    Ok(())
}
