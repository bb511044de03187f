//! The closed loop of the paper's Section 8 (Figs. 11-16) as a co-simulation of the two FMUs:
//! `Animalopter` (plant) and `NidController`, loaded from their `.fmu` files with rust-fmi and
//! coupled by the fixed-step master of `crates/test-kit/src/master.rs` (coupling documented there).
//!
//! Scenario: level flight from a perturbed start (airspeed and angle of attack off the plant's
//! default trim), a step in the commanded airspeed, then a step in the commanded altitude.
//! Writes `closed_loop.csv` (time, every plant output, controls, references) and SVG figures
//! of α, θ, V, q, δ_H, γ0 and the trajectory to the output directory; each signal that ripples
//! at the flapping frequency is drawn raw (thin, light) under its cycle mean (bold). With
//! `--turbulence` the third FMU, `Atmosphere`, gives the plant its wind (Dryden turbulence of
//! that severity along the track), the CSV gains the wind, and `fig_turbulence.svg` sets V, α
//! and the altitude beside the same flight in still air.
//!
//! ```text
//! cargo run --release -p fmu-build                      # builds target/fmu/*.fmu
//! cargo run --release --example closed_loop -- --help   # the options ([`usage`])
//! ```

use animalopter_test_kit::master;
#[path = "support/plot.rs"]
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
    /// The Atmosphere's parameters, if it is in the loop.
    air: Option<Vec<(String, f64)>>,
}

/// `turbulence.severity` by item name, from the Atmosphere's variable table.
fn severity(name: &str) -> Result<f64, String> {
    animalopter::models::Atmosphere::table()
        .item_value("turbulence.severity", name)
        .map(f64::from)
        .map_err(|e| format!("--turbulence {name}: {e}"))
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

/// `NAME=ITEM` for an Enumeration plant parameter given by item name (`aeroModel=panel`): the
/// name and the item's value, from the plant's variable table (the one its modelDescription is
/// generated from; rust-fmi does not read enumeration items). `None` if the value is a number.
fn plant_item(s: &str) -> Result<Option<(String, i32)>, String> {
    let (n, v) = s
        .split_once('=')
        .ok_or(format!("expected NAME=VALUE: {s}"))?;
    if v.trim().parse::<f64>().is_ok() {
        return Ok(None);
    }
    let value = animalopter::models::Plant::table()
        .item_value(n, v.trim())
        .map_err(|e| format!("{s}: not a number, and {e}"))?;
    Ok(Some((n.to_owned(), value)))
}

/// The output directory without `--out` (relative to the working directory).
const DEFAULT_OUT: &str = "out/closed_loop";

/// `x` without the rounding noise of a unit conversion (e.g. 2° → rad → deg).
fn clean(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The `--help` text, with the defaults of [`Scenario::default`] and [`master::fmu_dir`].
fn usage() -> String {
    let d = Scenario::default();
    let coupling = match d.coupling {
        Coupling::Ordered => "ordered",
        Coupling::Jacobi => "jacobi",
    };
    format!(
        "\
Flies the paper's closed-loop scenario (Section 8, Figs. 11-16) with the Animalopter and
NidController FMUs and writes closed_loop.csv and the SVG figures to the output directory.

usage: cargo run --release --example closed_loop -- [OPTIONS]
       ./run-main [OPTIONS]   (builds the FMUs first, then this with --out out/closed_loop)

Options (default in brackets):
  --out DIR                output directory [{DEFAULT_OUT}]
  --fmu-dir DIR            where Animalopter.fmu and NidController.fmu are, built by
                           `cargo run --release -p fmu-build` [$ANIMALOPTER_FMU_DIR, else
                           <workspace>/target/fmu; now {fmu_dir}]
  --t-end S                simulated time, s [{t_end}]
  --step S                 communication step, s [{h}]
  --dv0 M/S                initial airspeed minus the plant's trim V0, m/s [{dv0}]
  --dalpha0 DEG            initial angle of attack and pitch minus the trim, deg [{dalpha0}]
  --v-step T,DV            time (s) and size (m/s) of the step in V_ref [{vt},{vd}]
  --altitude-step T,DH     time (s) and size (m) of the step in altitude_ref [{ht},{hd}]
  --coupling ordered|jacobi  how the FMUs exchange values (crates/test-kit/src/master.rs)
                           [{coupling}]
  --parallel               with jacobi: the plant on a thread of its own (the same trajectory)
                           [off]
  --plant NAME=VALUE       set a plant parameter before initialization, repeatable, e.g.
                           body.mass=0.06, or an Enumeration by item name, e.g.
                           aeroModel=panel (panel method) [none]
  --plant-int NAME=VALUE   set an Integer or Enumeration plant parameter, repeatable, e.g.
                           aeroModel=2 (= panel), panel.stepsPerCycle=20 [none]
  --controller NAME=VALUE  set a controller parameter, repeatable [none]
  --turbulence SEVERITY    fly in Dryden turbulence from the Atmosphere FMU (light,
                           moderate, severe: MIL-F-8785C low-altitude model), and draw
                           fig_turbulence.svg against the same flight in still air [still air]
  --atmosphere NAME=VALUE  set an Atmosphere parameter, repeatable (puts it in the loop), e.g.
                           turbulence.seed=7, wind.speed=3, gust.amplitude=1 [none]
  --no-plots               write the CSV only [figures on]
  -h, --help               print this text
",
        fmu_dir = std::fs::canonicalize(master::fmu_dir())
            .unwrap_or_else(|_| master::fmu_dir())
            .display(),
        t_end = d.t_end,
        h = d.h,
        dv0 = d.dv0,
        dalpha0 = clean(d.dalpha0.to_degrees()),
        vt = d.v_step.0,
        vd = d.v_step.1,
        ht = d.altitude_step.0,
        hd = d.altitude_step.1,
    )
}

fn parse() -> Result<Options, String> {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        print!("{}", usage());
        std::process::exit(0);
    }
    let mut o = Options {
        out: PathBuf::from(DEFAULT_OUT),
        fmu_dir: master::fmu_dir(),
        scenario: Scenario::default(),
        plots: true,
        air: None,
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
            "--plant" => {
                let v = value()?;
                match plant_item(&v)? {
                    Some(item) => sc.plant_integers.push(item),
                    None => sc.plant_params.push(assignment(&v)?),
                }
            }
            "--plant-int" => {
                let v = value()?;
                if let Some(item) = plant_item(&v)? {
                    sc.plant_integers.push(item);
                    continue;
                }
                let (name, v) = assignment(&v)?;
                if v.fract() != 0.0 || v.abs() > i32::MAX as f64 {
                    return Err(format!("--plant-int {name}: {v} is not an integer"));
                }
                sc.plant_integers.push((name, v as i32));
            }
            "--controller" => sc.controller_params.push(assignment(&value()?)?),
            "--turbulence" => {
                let level = severity(&value()?)?;
                let air = o.air.get_or_insert_with(Vec::new);
                air.push(("turbulence.severity".into(), level));
            }
            "--atmosphere" => {
                let a = assignment(&value()?)?;
                o.air.get_or_insert_with(Vec::new).push(a);
            }
            "--no-plots" => o.plots = false,
            "--parallel" => sc.parallel = true,
            other => return Err(format!("unknown option {other}")),
        }
    }
    if !(o.scenario.h > 0.0 && o.scenario.t_end > 0.0) {
        return Err("--step and --t-end must be positive".into());
    }
    Ok(o)
}

/// The flapping frequency the plant flies with (Hz): its `flap.frequency` parameter as the
/// scenario sets it, else the FMU's start value.
fn flapping_frequency(plant: &Fmu, sc: &Scenario) -> f64 {
    sc.plant_params
        .iter()
        .rev()
        .find(|(name, _)| name == "flap.frequency")
        .map_or_else(|| plant.start("flap.frequency"), |(_, f)| *f)
}

/// Mean of each run of `n` consecutive points, both coordinates: over one flapping period of
/// samples this is the cycle mean, placed at the window's mean time (its centre), so it lags
/// nothing. Empty if there are fewer than `n` points.
fn cycle_mean(points: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    points
        .windows(n.max(1))
        .map(|w| {
            let (sx, sy) = w
                .iter()
                .fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x, sy + y));
            (sx / n as f64, sy / n as f64)
        })
        .collect()
}

/// How the figures draw a signal that ripples at the flapping frequency: raw, thin and light,
/// under its cycle mean, a moving average over `samples` points (one period `period`, s).
struct Ripple {
    samples: usize,
    period: f64,
}

/// Ripple below which a signal is drawn alone, without its cycle mean: the median distance of
/// the raw samples from the mean, as a share of the signal's range. At 0.1 % of the range the
/// ripple spans less than a pixel of a panel, and the mean would only hide the raw line (the
/// controls, computed from cycle-averaged measurements, and the altitude, fall below it).
const VISIBLE_RIPPLE: f64 = 1e-3;

/// Median |raw − mean| of one coordinate over its range (`mean[i]` is centred on
/// `raw[i + n/2]`).
fn ripple_share(
    raw: &[(f64, f64)],
    mean: &[(f64, f64)],
    n: usize,
    c: fn(&(f64, f64)) -> f64,
) -> f64 {
    let (lo, hi) = raw
        .iter()
        .map(c)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let mut dev: Vec<f64> = mean
        .iter()
        .zip(&raw[n / 2..])
        .map(|(m, r)| (c(r) - c(m)).abs())
        .collect();
    // A flat (or empty, lo = +inf) signal has no ripple to show.
    if dev.is_empty() || hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return 0.0;
    }
    dev.sort_by(f64::total_cmp);
    dev[dev.len() / 2] / (hi - lo)
}

impl Ripple {
    /// The raw `points` (Faint) and their cycle mean (Line, same colour), named after `symbol`;
    /// the raw signal alone (Line) when its ripple is below [`VISIBLE_RIPPLE`], the run is
    /// shorter than a period or a period holds fewer than two samples.
    fn series(&self, symbol: &str, points: Vec<(f64, f64)>) -> Vec<Series> {
        let mean_name = format!(
            "{symbol}, cycle mean (moving average over 1/f = {} s)",
            clean(self.period)
        );
        let n = self.samples;
        let mean = if n >= 2 {
            cycle_mean(&points, n)
        } else {
            Vec::new()
        };
        let ripple =
            ripple_share(&points, &mean, n, |p| p.0).max(ripple_share(&points, &mean, n, |p| p.1));
        if ripple <= VISIBLE_RIPPLE {
            return vec![Series::new(symbol, points, Style::Line)];
        }
        vec![
            Series::new(format!("{symbol}, raw"), points, Style::Faint).colour_of(&mean_name),
            Series::new(mean_name, mean, Style::Line),
        ]
    }
}

/// Column `col` of `tr` against time, scaled by `scale`.
fn against_time(tr: &Trajectory, col: &str, scale: f64) -> Vec<(f64, f64)> {
    tr.col("time")
        .into_iter()
        .zip(tr.col(col))
        .map(|(t, y)| (t, y * scale))
        .collect()
}

/// A panel against time of the rippling signals `signals` (column, symbol) and the commands
/// `commands` (column, symbol, dashed), all scaled by `scale`.
fn panel(
    tr: &Trajectory,
    ripple: &Ripple,
    y_label: &str,
    signals: &[(&str, &str)],
    commands: &[(&str, &str)],
    scale: f64,
) -> PanelSpec {
    let mut series = Vec::new();
    for (col, symbol) in signals {
        series.extend(ripple.series(symbol, against_time(tr, col, scale)));
    }
    for (col, symbol) in commands {
        series.push(Series::new(
            *symbol,
            against_time(tr, col, scale),
            Style::Dashed,
        ));
    }
    PanelSpec::new(y_label, "time t (s)", series)
}

fn figures(tr: &Trajectory, ripple: &Ripple, out: &Path, title: &str) -> Result<(), String> {
    let deg = 180.0 / std::f64::consts::PI;
    let p = |y_label: &str, signals: &[(&str, &str)], commands: &[(&str, &str)], scale: f64| {
        panel(tr, ripple, y_label, signals, commands, scale)
    };
    let path: Vec<(f64, f64)> = tr.col("x").into_iter().zip(tr.col("altitude")).collect();
    let figs = [
        (
            "fig_alpha",
            Figure::new(format!("{title}: angle of attack α (paper Fig. 11)")).panel(p(
                "angle of attack α (deg)",
                &[("alpha", "α")],
                &[],
                deg,
            )),
        ),
        (
            "fig_theta",
            Figure::new(format!("{title}: pitch angle θ (paper Fig. 12)")).panel(p(
                "pitch angle θ (deg)",
                &[("theta", "θ")],
                &[("theta_ref", "θ_ref, pitch command")],
                deg,
            )),
        ),
        (
            "fig_airspeed",
            Figure::new(format!("{title}: airspeed V (paper Fig. 13)")).panel(p(
                "airspeed V (m/s)",
                &[("V", "V")],
                &[("V_ref", "V_ref, command")],
                1.0,
            )),
        ),
        (
            "fig_pitch_rate",
            Figure::new(format!("{title}: pitch rate q (paper Fig. 14)")).panel(p(
                "pitch rate q (deg/s)",
                &[("q", "q")],
                &[],
                deg,
            )),
        ),
        (
            "fig_controls",
            Figure::new(format!(
                "{title}: tail deflection δ_H (paper Fig. 15) and feathering amplitude γ0"
            ))
            .panel(p(
                "tail deflection δ_H (deg)",
                &[("tailDeflection", "δ_H")],
                &[],
                deg,
            ))
            .panel(p(
                "feathering amplitude γ0 (deg)",
                &[("featherAmplitude", "γ0")],
                &[],
                deg,
            )),
        ),
        (
            "fig_trajectory",
            Figure::new(format!("{title}: trajectory (paper Fig. 16)"))
                .panel(PanelSpec::new(
                    "altitude (m)",
                    "x, distance north (m)",
                    ripple.series("flight path", path),
                ))
                .panel(p(
                    "altitude (m)",
                    &[("altitude", "altitude")],
                    &[("altitude_ref", "altitude_ref, command")],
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
    // Why a step is refused or discarded, in the FMUs' own words, on stderr.
    master::log_fmu_messages();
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
    let air_fmu = match &o.air {
        Some(_) => Some(Fmu::load(&o.fmu_dir, "Atmosphere")?),
        None => None,
    };
    let tr = match (&air_fmu, &o.air) {
        (Some(fmu), Some(params)) => {
            let air = master::Air {
                fmu,
                params: params.clone(),
            };
            master::fly_in_air(&plant, &ctrl, &air, sc, &mut progress)?
        }
        _ => master::fly(&plant, &ctrl, sc, &mut progress)?,
    };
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
        let period = 1.0 / flapping_frequency(&plant, sc);
        let ripple = Ripple {
            samples: (period / sc.h).round() as usize,
            period,
        };
        figures(&tr, &ripple, &o.out, "Closed loop, NID controller")?;
        if o.air.is_some() {
            eprintln!("closed loop in still air, for the comparison");
            let still = master::fly(&plant, &ctrl, sc, &mut |_| {})?;
            turbulence_figure(&tr, &still, &ripple, &o.out)?;
        }
    }
    Ok(())
}

/// `fig_turbulence.svg`: V, α and the altitude in the Atmosphere's wind against still air,
/// and the wind itself; each as its cycle mean over the raw signal.
fn turbulence_figure(
    windy: &Trajectory,
    still: &Trajectory,
    ripple: &Ripple,
    out: &Path,
) -> Result<(), String> {
    let deg = 180.0 / std::f64::consts::PI;
    let both = |y_label: &str, col: &str, scale: f64| {
        let mut series = ripple.series("in the wind", against_time(windy, col, scale));
        series.extend(ripple.series("still air", against_time(still, col, scale)));
        PanelSpec::new(y_label, "time t (s)", series)
    };
    let wind: Vec<Series> = [
        ("wind.north", "north"),
        ("wind.east", "east"),
        ("wind.down", "down"),
    ]
    .iter()
    .map(|(col, name)| Series::new(*name, against_time(windy, col, 1.0), Style::Line))
    .collect();
    let fig = Figure::new("Closed loop in turbulence (Atmosphere FMU) and in still air")
        .panel(both("airspeed V (m/s)", "V", 1.0))
        .panel(both("angle of attack α (deg)", "alpha", deg))
        .panel(both("altitude (m)", "altitude", 1.0))
        .panel(PanelSpec::new("wind (m/s)", "time t (s)", wind));
    let path = out.join("fig_turbulence.svg");
    fig.save_svg(&path)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed_loop: {e} (--help lists the options)");
            std::process::ExitCode::FAILURE
        }
    }
}
