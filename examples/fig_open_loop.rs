//! Open-loop free flight of the default plant (strip theory, full 6-DOF, flapping), controls
//! fixed at the periodic trim of 10 m/s: α, θ, V, pitch rate q and the trajectory (altitude over
//! distance) for 6 s from the trim and from two perturbed starts (V0 + 0.5 m/s; θ0 + 2°). Thin
//! light lines are the instantaneous values at every internal step, the bold lines with markers
//! in the same colour the cycle means.
//!
//! Writes `out/figures/open_loop.{svg,csv}`. Run:
//! `cargo run --release --example fig_open_loop`

#[path = "support/plot.rs"]
mod plot;

use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
use plot::{Figure, PanelSpec, Series, Style};

/// One sample: (t, α°, θ°, V, q°/s, x, h).
type Row = [f64; 7];

/// Histories at every internal step and the cycle means.
fn fly(cfg: FlightConfig, seconds: f64) -> Result<(Vec<Row>, Vec<Row>), String> {
    let mut sim = FlightSim::new(cfg, SectionModel::clark_y()?)?;
    let n = sim.steps_per_cycle() as usize;
    let h0 = sim.internal_step();
    let (mut all, mut means) = (Vec::new(), Vec::new());
    let cycles = (seconds * sim.config().vehicle.wing.frequency).round() as usize;
    for _ in 0..cycles {
        let mut m = [0.0; 7];
        for _ in 0..n {
            if let Err(e) = sim.advance(h0) {
                println!("stopped: {e}");
                return Ok((all, means));
            }
            let o = sim.outputs();
            let row = [
                o.time,
                o.alpha.to_degrees(),
                o.theta.to_degrees(),
                o.V,
                o.q.to_degrees(),
                o.x,
                o.altitude,
            ];
            for (a, b) in m.iter_mut().zip(row) {
                *a += b / n as f64;
            }
            all.push(row);
        }
        means.push(m);
    }
    Ok((all, means))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = FlightConfig::trimmed_default();
    let mut fast = base.clone();
    fast.initial.speed += 0.5;
    let mut nose_up = base.clone();
    nose_up.initial.theta += 2f64.to_radians();
    let runs = [("trim", base), ("V0 + 0.5 m/s", fast), ("θ0 + 2°", nose_up)];
    let mut panels: Vec<(String, Vec<Series>)> = [
        "angle of attack α (deg)",
        "pitch angle θ (deg)",
        "airspeed V (m/s)",
        "pitch rate q (deg/s)",
    ]
    .iter()
    .map(|l| (l.to_string(), Vec::new()))
    .collect();
    let mut traj = Vec::new();
    for (name, cfg) in runs {
        let t0 = std::time::Instant::now();
        let (all, means) = fly(cfg, 6.0)?;
        println!("{name}: {:.2} s wall", t0.elapsed().as_secs_f64());
        let mean_name = format!("{name}, cycle mean");
        let pair = |x: usize, y: usize| {
            let raw = all.iter().map(|r| (r[x], r[y])).collect();
            let mean = means.iter().map(|r| (r[x], r[y])).collect();
            [
                Series::new(format!("{name}, raw"), raw, Style::Faint).colour_of(&mean_name),
                Series::new(&mean_name, mean, Style::LineMarkers),
            ]
        };
        for (k, (_, series)) in panels.iter_mut().enumerate() {
            series.extend(pair(0, k + 1));
        }
        traj.extend(pair(5, 6));
        if let Some(m) = means.last() {
            println!(
                "  last cycle mean: α {:.3}°, θ {:.3}°, V {:.4} m/s, q {:.4} deg/s, altitude {:.3} m",
                m[1], m[2], m[3], m[4], m[6]
            );
        }
    }
    let mut fig =
        Figure::new("Open loop from the 10 m/s trim (strip theory, fixed controls)").size(960, 260);
    for (label, series) in panels {
        fig = fig.panel(PanelSpec::new(label, "time t (s)", series));
    }
    fig = fig.panel(PanelSpec::new(
        "altitude (m)",
        "x, distance north (m)",
        traj,
    ));
    let stem = concat!(env!("CARGO_MANIFEST_DIR"), "/out/figures/open_loop");
    std::fs::create_dir_all(std::path::Path::new(stem).parent().unwrap())?;
    fig.save(std::path::Path::new(stem))?;
    Ok(())
}
