//! Benchmark and reference run of the unsteady vortex-lattice solver: the PteraSoftware
//! reference case (paper's wing, 4 × 12 panels, 80 steps per cycle, 3 cycles, 8 m/s).
//!
//! usage: cargo run --release --example bench_panel -- [V] [--prescribed] [--threads N]
//!        [--cycles N] [--wake-cycles N] [--theta θ] [--full] [--flap deg] [--core m]
//!        [--bound-core m] [--csv out.csv]; GAP=<m> sets the root gap (default 1 mm).
//!
//! PteraSoftware 5.1.0 takes 120 s for this case (4 × 12, 80 steps/cycle, 3 cycles, free
//! wake, 8 m/s) on a quiet machine of this class (`shared/reference/README.md`).

use animalopter::aero::panel::{PanelConfig, PanelSolver};
use animalopter::aero::BodyMotion;
use animalopter::kinematics::WingKinematics;
use std::io::Write;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut v = 8.0;
    let mut cfg = PanelConfig::reference();
    let mut cycles = 3;
    let mut csv = None;
    let mut flap = 20f64.to_radians();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--prescribed" => cfg.free_wake = false,
            "--full" => cfg.mirror = false,
            "--threads" => {
                i += 1;
                cfg.threads = args[i].parse().unwrap();
            }
            "--cycles" => {
                i += 1;
                cycles = args[i].parse().unwrap();
            }
            "--wake-cycles" => {
                i += 1;
                cfg.wake_cycles = args[i].parse().unwrap();
            }
            "--core" => {
                i += 1;
                cfg.core.initial_radius = args[i].parse().unwrap();
            }
            "--flap" => {
                i += 1;
                flap = args[i].parse::<f64>().unwrap().to_radians();
            }
            "--theta" => {
                i += 1;
                cfg.tree_theta = args[i].parse().unwrap();
            }
            "--bound-core" => {
                i += 1;
                cfg.bound_core = args[i].parse().unwrap();
            }
            "--csv" => {
                i += 1;
                csv = Some(args[i].clone());
            }
            s => v = s.parse().expect("speed"),
        }
        i += 1;
    }
    let kin = WingKinematics {
        feather_axis: 0.0,
        root_offset: std::env::var("GAP")
            .map(|s| s.parse().unwrap())
            .unwrap_or(1e-3),
        flap_amplitude: flap,
        ..WingKinematics::paper()
    };
    // Ptera's default step: a wake row as long as a chordwise panel.
    cfg.steps_per_cycle = (kin.period() * v / (kin.chord / cfg.chordwise as f64)).round() as usize;
    let body = BodyMotion::wind_tunnel(v, 0.0);
    let mut s = PanelSolver::new(cfg, kin, 0.0);
    let n = cycles * cfg.steps_per_cycle + 1;
    let mut out = csv.map(|p| std::fs::File::create(p).unwrap());
    if let Some(f) = out.as_mut() {
        writeln!(f, "step,t_s,CL,CD,Cm,Fy,Mx,wall_step_s,wake_rows").unwrap();
    }
    let t0 = Instant::now();
    let mut last = t0;
    let mut report = vec![];
    for k in 0..n {
        let l = s.step(&body);
        let c = s.coefficients(&l.total(), &body);
        let now = Instant::now();
        let ws = (now - last).as_secs_f64();
        last = now;
        if k % (cfg.steps_per_cycle / 4).max(1) == 0 || k + 1 == n {
            report.push((k, s.wake_rows(), ws));
        }
        if let Some(f) = out.as_mut() {
            let tot = l.total();
            writeln!(
                f,
                "{k},{},{},{},{},{},{},{ws},{}",
                l.time,
                c.cl,
                c.cd,
                c.cm,
                tot.force.y,
                tot.moment.x,
                s.wake_rows()
            )
            .unwrap();
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "V = {v} m/s, {}x{} panels, {} steps/cycle, {cycles} cycles, {} wake, threads {}: wall {wall:.2} s",
        cfg.chordwise,
        cfg.spanwise,
        cfg.steps_per_cycle,
        if cfg.free_wake { "free" } else { "prescribed" },
        cfg.threads
    );
    println!("step  wake_rows  wake_filaments  cost_of_step_s");
    for (k, rows, ws) in report {
        let filaments = 2 * ((rows + 1) * cfg.spanwise + rows * (cfg.spanwise + 1));
        println!("{k:5} {rows:10} {filaments:15} {ws:14.6}");
    }
}
