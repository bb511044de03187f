//! Benchmark and reference run of the unsteady vortex-lattice solver: the PteraSoftware
//! reference case (paper's wing, 4 × 12 panels, 80 steps per cycle, 3 cycles, 8 m/s).
//!
//! usage: cargo run --release --example bench_panel -- [V] [--prescribed] [--threads N]
//!        [--cycles N] [--wake-cycles N] [--theta θ] [--full] [--flap deg] [--core m]
//!        [--bound-core m] [--net-edges] [--joined] [--csv out.csv]; GAP=<m> sets the root gap (default 1 mm).
//!        A run whose wake reaches 400 rows (`--cycles 6` at 80 steps per cycle, whole wake)
//!        also prints the exponent p of the per-step cost against the wake size, cost ∝ rows^p,
//!        fitted over 80-400 rows.
//!        `--convergence` prints the lattice × time-step convergence table of the
//!        prescribed-wake case at V (4×12, 6×16, 8×24 panels; 40, 80, 160 steps per cycle).
//!        `--ensemble M` runs M copies of the case with the free stream changed by k·10⁻¹²
//!        relative (k = 0 … M − 1) and prints each one's last-cycle statistics and their
//!        mean and spread (the free wake is chaotic: docs/panel-method.md); `--lattice CxS`
//!        sets the panels per wing.
//!
//! `examples/bench_panel_vs_ptera.sh` times PteraSoftware 5.1.0 and this solver on the same
//! case side by side.

use animalopter::aero::panel::{PanelConfig, PanelSolver};
use animalopter::aero::strip::first_harmonic;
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
    let mut convergence = false;
    let mut ensemble = 0;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--convergence" => convergence = true,
            "--net-edges" => cfg.ring_cores = false,
            "--prescribed" => cfg.free_wake = false,
            "--full" => cfg.mirror = false,
            "--joined" => cfg.joined_root_wake = true,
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
            "--ensemble" => {
                i += 1;
                ensemble = args[i].parse().unwrap();
            }
            "--lattice" => {
                i += 1;
                let (c, s) = args[i].split_once('x').expect("CxS");
                cfg.chordwise = c.parse().unwrap();
                cfg.spanwise = s.parse().unwrap();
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
    if convergence {
        return convergence_table(cfg, kin, v, cycles);
    }
    // Ptera's default step: a wake row as long as a chordwise panel.
    cfg.steps_per_cycle = (kin.period() * v / (kin.chord / cfg.chordwise as f64)).round() as usize;
    if ensemble > 0 {
        return ensemble_table(cfg, kin, v, cycles, ensemble);
    }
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
    // (wake rows, cost of the step) of every step, for the scaling fit.
    let mut costs = vec![];
    for k in 0..n {
        let l = s.step(&body);
        let c = s.coefficients(&l.total(), &body);
        let now = Instant::now();
        let ws = (now - last).as_secs_f64();
        last = now;
        costs.push((s.wake_rows(), ws));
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
    match scaling_exponent(&costs, FIT_ROWS) {
        Some((p, steps)) => println!(
            "per-step cost ∝ wake_rows^p over {}-{} rows ({steps} steps, least squares in log-log): p = {p:.2}",
            FIT_ROWS.0, FIT_ROWS.1
        ),
        None => println!(
            "scaling fit: needs a wake of {} rows (e.g. --cycles {} at 80 steps per cycle, whole wake)",
            FIT_ROWS.1,
            FIT_ROWS.1.div_ceil(cfg.steps_per_cycle) + 1
        ),
    }
}

/// Wake sizes (rows) over which the per-step cost is fitted against the wake size.
const FIT_ROWS: (usize, usize) = (80, 400);

/// Exponent p of `cost ∝ rows^p`, fitted by least squares to (ln rows, ln cost) of the steps
/// whose wake has `range.0..=range.1` rows, and the number of steps; `None` unless the run
/// reached `range.1` rows (a fit over part of the range would claim a different thing).
fn scaling_exponent(costs: &[(usize, f64)], range: (usize, usize)) -> Option<(f64, usize)> {
    if costs.iter().all(|&(r, _)| r < range.1) {
        return None;
    }
    let pts: Vec<(f64, f64)> = costs
        .iter()
        .filter(|&&(r, c)| (range.0..=range.1).contains(&r) && c > 0.0)
        .map(|&(r, c)| ((r as f64).ln(), c.ln()))
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxy: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = pts.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    Some((sxy / sxx, pts.len()))
}

/// Last-cycle statistics of a run of `cycles` cycles with the free stream `v (1 + eps)`:
/// mean CL (trapezoid, both end points), first-harmonic amplitude of CL, mean of the 5-point
/// median-filtered CD (as `tests/reference/ptera/analyze_ptera.py`), and the largest side
/// force coefficient |CY| (coefficients with the dynamic pressure of `v`).
fn run_stats(
    cfg: PanelConfig,
    kin: WingKinematics<f64>,
    v: f64,
    cycles: usize,
    eps: f64,
) -> [f64; 4] {
    let body = BodyMotion::wind_tunnel(v * (1.0 + eps), 0.0);
    let nominal = BodyMotion::wind_tunnel(v, 0.0);
    let mut s = PanelSolver::new(cfg, kin, 0.0);
    let n = cfg.steps_per_cycle;
    let qs = 0.5 * cfg.rho * v * v * s.s_ref();
    let (mut t, mut cl, mut cd, mut cy) = (vec![], vec![], vec![], 0.0f64);
    for k in 0..=cycles * n {
        let l = s.step(&body);
        let c = s.coefficients(&l.total(), &nominal);
        t.push(l.time);
        cl.push(c.cl);
        cd.push(c.cd);
        if k >= (cycles - 1) * n {
            cy = cy.max((l.total().force.y / qs).abs());
        }
    }
    let med: Vec<f64> = (0..cd.len())
        .map(|i| {
            let mut w: Vec<f64> = (i as isize - 2..=i as isize + 2)
                .map(|j| {
                    cd.get(j as usize)
                        .copied()
                        .filter(|_| j >= 0)
                        .unwrap_or(0.0)
                })
                .collect();
            w.sort_by(f64::total_cmp);
            w[2]
        })
        .collect();
    let last = cl.len() - 1 - n;
    let trap = |y: &[f64]| {
        (0..n)
            .map(|i| 0.5 * (y[last + i] + y[last + i + 1]))
            .sum::<f64>()
            / n as f64
    };
    let (_, (re, im)) = first_harmonic(&t[last..last + n], &cl[last..last + n], kin.omega());
    [trap(&cl), re.hypot(im), trap(&med), cy]
}

/// Last-cycle statistics of `members` runs perturbed at round-off level, with their spread.
fn ensemble_table(
    cfg: PanelConfig,
    kin: WingKinematics<f64>,
    v: f64,
    cycles: usize,
    members: usize,
) {
    println!(
        "V = {v} m/s, {}x{} panels, {} steps/cycle, {} wake ({} cycles kept), {}: free stream × (1 + k·1e-12)",
        cfg.chordwise,
        cfg.spanwise,
        cfg.steps_per_cycle,
        if cfg.free_wake { "free" } else { "prescribed" },
        cfg.wake_cycles,
        if cfg.mirror { "mirrored half" } else { "both wings" }
    );
    println!("   k  CL mean  CL h1   CD mean  |CY| max (last cycle)  wall (s)");
    let mut all = vec![];
    for k in 0..members {
        let t0 = Instant::now();
        let st = run_stats(cfg, kin, v, cycles, k as f64 * 1e-12);
        println!(
            "{k:4}  {:.4}   {:.4}  {:.4}   {:.3}                 {:.1}",
            st[0],
            st[1],
            st[2],
            st[3],
            t0.elapsed().as_secs_f64()
        );
        all.push(st);
    }
    let m = members as f64;
    for (q, name) in ["CL mean", "CL h1", "CD mean", "|CY| max"]
        .iter()
        .enumerate()
    {
        let mean = all.iter().map(|s| s[q]).sum::<f64>() / m;
        let var = all.iter().map(|s| (s[q] - mean).powi(2)).sum::<f64>() / (m - 1.0).max(1.0);
        let lo = all.iter().map(|s| s[q]).fold(f64::INFINITY, f64::min);
        let hi = all.iter().map(|s| s[q]).fold(f64::NEG_INFINITY, f64::max);
        println!(
            "{name}: mean {mean:.4}, sd {:.4}, range {lo:.4} … {hi:.4}",
            var.sqrt()
        );
    }
}

/// Convergence of the prescribed-wake case in lattice and time step.
fn convergence_table(base: PanelConfig, kin: WingKinematics<f64>, v: f64, cycles: usize) {
    println!(
        "prescribed wake, V = {v} m/s, root gap {} mm, {cycles} cycles, last cycle; tree θ = {}, {} threads",
        kin.root_offset * 1e3,
        base.tree_theta,
        base.threads
    );
    println!("| lattice (c×s) | steps/cycle | CL mean | CL first harmonic | CD mean | wall (s) |");
    println!("|---|---|---|---|---|---|");
    for (nc, ns) in [(4, 12), (6, 16), (8, 24)] {
        for steps in [40, 80, 160] {
            let cfg = PanelConfig {
                chordwise: nc,
                spanwise: ns,
                steps_per_cycle: steps,
                free_wake: false,
                ..base
            };
            let t0 = Instant::now();
            let [m, a, d, _] = run_stats(cfg, kin, v, cycles, 0.0);
            println!(
                "| {nc}×{ns} | {steps} | {m:.4} | {a:.4} | {d:.4} | {:.1} |",
                t0.elapsed().as_secs_f64()
            );
        }
    }
}
