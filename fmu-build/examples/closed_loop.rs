//! The closed loop of the paper's Section 7 (Figs. 11-16) as a co-simulation of the two FMUs:
//! `Animalopter` (plant) and `NidController`, loaded from their `.fmu` files with rust-fmi and
//! coupled by the fixed-step master of `support/master.rs` (coupling documented there).
//!
//! Scenario: level flight from a perturbed start (airspeed and angle of attack off the plant's
//! default trim), a step in the commanded airspeed, then a step in the commanded altitude.
//! Writes `closed_loop.csv` (time, every plant output, controls, references) and SVG figures
//! of α, θ, V, Q, δ_H, γ0 and the trajectory to the output directory.
//!
//! ```text
//! cargo run --release -p fmu-build                      # builds target/fmu/*.fmu
//! cargo run --release -p fmu-build --example closed_loop -- [OPTIONS]
//!   --out DIR          output directory (default out/closed_loop)
//!   --fmu-dir DIR      where Animalopter.fmu and NidController.fmu are (default target/fmu)
//!   --t-end S          simulated time, s (default 25)
//!   --step S           communication step, s (default 0.001)
//!   --dv0 M/S          initial airspeed minus the trim V0 (default -0.5)
//!   --dalpha0 DEG      initial angle of attack and pitch minus the trim (default 2)
//!   --v-step T,DV      time and size of the V_ref step (default 5,0.5)
//!   --altitude-step T,DH  time and size of the altitude_ref step (default 12,2)
//!   --coupling ordered|jacobi  (default ordered)
//!   --parallel         with jacobi: the plant on a thread of its own (the same trajectory)
//!   --plant NAME=VALUE     set a plant parameter (repeatable), e.g. body.mass=0.06
//!   --plant-int NAME=VALUE  set an Integer or Enumeration plant parameter (repeatable),
//!                          e.g. aeroModel=2 (panel), panel.stepsPerCycle=20
//!   --controller NAME=VALUE  set a controller parameter (repeatable)
//!   --no-plots         CSV only
//! ```

#[path = "support/master.rs"]
mod master;
#[path = "../../examples/support/plot.rs"]
mod plot;

use master::{Coupling, Fmu, Scenario, Trajectory};
use plot::{Figure, PanelSpec, Series, Style};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    out: PathBuf,
    fmu_dir: PathBuf,
    scenario: Scenario,
    plots: bool,
}

fn pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s.split_once(',').ok_or(format!("expected T,VALUE: {s}"))?;
    Ok((num(a)?, num(b)?))
}

fn num(s: &str) -> Result<f64, String> {
    s.trim().parse().map_err(|e| format!("{s}: {e}"))
}

fn assignment(s: &str) -> Result<(String, f64), String> {
    let (n, v) = s
        .split_once('=')
        .ok_or(format!("expected NAME=VALUE: {s}"))?;
    Ok((n.to_owned(), num(v)?))
}

fn parse() -> Result<Options, String> {
    let mut o = Options {
        out: PathBuf::from("out/closed_loop"),
        fmu_dir: master::fmu_dir(),
        scenario: Scenario::default(),
        plots: true,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        let sc = &mut o.scenario;
        match a.as_str() {
            "--out" => o.out = PathBuf::from(value()?),
            "--fmu-dir" => o.fmu_dir = PathBuf::from(value()?),
            "--t-end" => sc.t_end = num(&value()?)?,
            "--step" => sc.h = num(&value()?)?,
            "--dv0" => sc.dv0 = num(&value()?)?,
            "--dalpha0" => sc.dalpha0 = num(&value()?)?.to_radians(),
            "--v-step" => sc.v_step = pair(&value()?)?,
            "--altitude-step" => sc.altitude_step = pair(&value()?)?,
            "--coupling" => {
                sc.coupling = match value()?.as_str() {
                    "ordered" => Coupling::Ordered,
                    "jacobi" => Coupling::Jacobi,
                    other => return Err(format!("unknown coupling {other}")),
                }
            }
            "--plant" => sc.plant_params.push(assignment(&value()?)?),
            "--plant-int" => {
                let (name, v) = assignment(&value()?)?;
                if v.fract() != 0.0 || v.abs() > i32::MAX as f64 {
                    return Err(format!("--plant-int {name}: {v} is not an integer"));
                }
                sc.plant_integers.push((name, v as i32));
            }
            "--controller" => sc.controller_params.push(assignment(&value()?)?),
            "--no-plots" => o.plots = false,
            "--parallel" => sc.parallel = true,
            "--help" | "-h" => {
                eprintln!("see the doc comment of fmu-build/examples/closed_loop.rs");
                std::process::exit(0);
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    if !(o.scenario.h > 0.0 && o.scenario.t_end > 0.0) {
        return Err("--step and --t-end must be positive".into());
    }
    Ok(o)
}

/// A time series panel: `cols` of `tr` against time, scaled by `scale`.
fn panel(tr: &Trajectory, y_label: &str, cols: &[(&str, &str, Style)], scale: f64) -> PanelSpec {
    let t = tr.col("time");
    PanelSpec::new(
        y_label,
        "time t (s)",
        cols.iter()
            .map(|(col, name, style)| {
                let y = tr.col(col);
                Series::new(
                    *name,
                    t.iter().zip(&y).map(|(&t, &y)| (t, y * scale)).collect(),
                    *style,
                )
            })
            .collect(),
    )
}

fn figures(tr: &Trajectory, out: &Path, title: &str) -> Result<(), String> {
    let deg = 180.0 / std::f64::consts::PI;
    let l = Style::Line;
    let d = Style::Dashed;
    let figs = [
        (
            "fig_airspeed",
            Figure::new(format!("{title}: airspeed (paper Fig. 11)")).panel(panel(
                tr,
                "V (m/s)",
                &[("V", "V", l), ("V_ref", "V_ref", d)],
                1.0,
            )),
        ),
        (
            "fig_alpha",
            Figure::new(format!("{title}: angle of attack (Fig. 12)")).panel(panel(
                tr,
                "α (deg)",
                &[("alpha", "α", l)],
                deg,
            )),
        ),
        (
            "fig_theta",
            Figure::new(format!("{title}: pitch angle (Fig. 13)")).panel(panel(
                tr,
                "θ (deg)",
                &[("theta", "θ", l), ("theta_ref", "θ_ref", d)],
                deg,
            )),
        ),
        (
            "fig_pitch_rate",
            Figure::new(format!("{title}: pitch rate (Fig. 14)")).panel(panel(
                tr,
                "Q (deg/s)",
                &[("q", "Q", l)],
                deg,
            )),
        ),
        (
            "fig_controls",
            Figure::new(format!("{title}: controls (Fig. 15)"))
                .panel(panel(tr, "δ_H (deg)", &[("tailDeflection", "δ_H", l)], deg))
                .panel(panel(tr, "γ0 (deg)", &[("featherAmplitude", "γ0", l)], deg)),
        ),
        (
            "fig_trajectory",
            Figure::new(format!("{title}: trajectory (Fig. 16)"))
                .panel(PanelSpec::new(
                    "altitude (m)",
                    "x, distance north (m)",
                    vec![Series::new(
                        "flight path",
                        tr.col("x").into_iter().zip(tr.col("altitude")).collect(),
                        l,
                    )],
                ))
                .panel(panel(
                    tr,
                    "altitude (m)",
                    &[
                        ("altitude", "altitude", l),
                        ("altitude_ref", "altitude_ref", d),
                    ],
                    1.0,
                )),
        ),
    ];
    for (name, fig) in figs {
        let path = out.join(format!("{name}.svg"));
        fig.save_svg(&path)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn run() -> Result<(), String> {
    let o = parse()?;
    let plant = Fmu::load(&o.fmu_dir, "Animalopter")?;
    let ctrl = Fmu::load(&o.fmu_dir, "NidController")?;
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    if master::plant_is_placeholder(&plant)? {
        eprintln!("note: the Animalopter FMU is still the placeholder without flight physics (state held, zero loads)");
    }
    let sc = &o.scenario;
    let wall = Instant::now();
    // Called every 100 steps; a line every second of flight time.
    let mut next_report = 1.0;
    let mut progress = |t: f64| {
        if t >= next_report - 1e-9 {
            next_report += 1.0;
            let rtf = t / wall.elapsed().as_secs_f64();
            eprint!(
                "\rclosed loop: t = {t:6.2} / {:.2} s  ({rtf:.2}x real time)   ",
                sc.t_end
            );
            let _ = std::io::stderr().flush();
        }
    };
    let tr = master::fly(&plant, &ctrl, sc, &mut progress)?;
    let secs = wall.elapsed().as_secs_f64();
    eprintln!(
        "\rclosed loop: {:.2} s simulated in {secs:.2} s wall ({:.2}x real time), step {} s, {:?} coupling",
        sc.t_end,
        sc.t_end / secs,
        sc.h,
        sc.coupling
    );
    let csv = o.out.join("closed_loop.csv");
    tr.write_csv(&csv)?;
    eprintln!("wrote {}", csv.display());
    if o.plots {
        figures(&tr, &o.out, "Closed loop, NID controller")?;
    }
    Ok(())
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed_loop: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
