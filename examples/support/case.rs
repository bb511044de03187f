//! The wind-tunnel case of the paper's Figs. 6-9 and the models compared in it, shared by the
//! figure examples. Include with `#[path = "support/case.rs"] mod case;`.
#![allow(dead_code)] // each example uses part of the API

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{
    StripModel, StripParams, StripTheory, WindTunnel, WindTunnelResult,
};
use animalopter::kinematics::WingKinematics;

/// Flapping cycles run before the last one is taken (the lag states forget their start).
pub const CYCLES: usize = 8;
/// RK4 steps per cycle (as `examples/strip_wind_tunnel.rs`).
pub const STEPS_PER_CYCLE: usize = 400;

/// Body incidence of the wind-tunnel case (rad): stream along body x.
pub const ALPHA0: f64 = 0.0;

/// The wing of the figures: the paper's (Section 6: 0.2 m × 0.08 m, 5 Hz, ±20 deg flapping,
/// 10 deg incidence, no feathering motion) with the feathering axis at the leading edge, so
/// that it is exactly PteraSoftware's reference case (`tests/reference/README.md`).
/// Without feathering motion the axis only shifts the wing by millimetres.
pub fn kinematics() -> WingKinematics<f64> {
    WingKinematics {
        feather_mean: 10f64.to_radians(),
        feather_amplitude: 0.0,
        feather_axis: 0.0,
        ..WingKinematics::paper()
    }
}

/// Whether `kin` at incidence `alpha0` is PteraSoftware's case (no feathering motion,
/// feathering axis at the leading edge, 10 deg incidence, the paper's geometry and flapping).
pub fn is_ptera_case(kin: &WingKinematics<f64>, alpha0: f64) -> bool {
    let p = WingKinematics::paper();
    kin.feather_amplitude == 0.0
        && kin.feather_axis == 0.0
        && alpha0 == 0.0
        && (kin.feather_mean - 10f64.to_radians()).abs() < 1e-12
        && (
            kin.flap_amplitude,
            kin.frequency,
            kin.span,
            kin.chord,
            kin.root_offset,
        ) == (
            p.flap_amplitude,
            p.frequency,
            p.span,
            p.chord,
            p.root_offset,
        )
}

/// Strip theory `model` (Clark Y, 20 strips, the model's default lag) in the wind tunnel at
/// `v0` (m/s), inviscid or viscous.
pub fn strip(
    kin: &WingKinematics<f64>,
    v0: f64,
    viscous: bool,
    model: StripModel,
) -> Result<WindTunnelResult, String> {
    let mut p = StripParams::new(&kin.wing(), SectionModel::clark_y()?);
    p.viscous = viscous;
    p.model = model;
    let wt = WindTunnel {
        theory: StripTheory::new(p)?,
        kin: *kin,
        v0,
        alpha0: ALPHA0,
    };
    Ok(wt.run(CYCLES, STEPS_PER_CYCLE))
}

/// Last cycle of a strip-theory run as (t/T from the cycle's start, CL, CD), both end points.
pub fn last_cycle(r: &WindTunnelResult, kin: &WingKinematics<f64>) -> Vec<[f64; 3]> {
    let from = r.t.len() - 1 - STEPS_PER_CYCLE;
    let t0 = r.t[from];
    r.t[from..]
        .iter()
        .zip(&r.coefficients[from..])
        .map(|(t, c)| [(t - t0) * kin.frequency, c.cl, c.cd])
        .collect()
}

/// Panel method (UVLM, `animalopter::aero::panel`) in the same wind-tunnel case: its last
/// flapping cycle as (t/T from the cycle's start, CL, CD), CL and CD on S = 2·span·chord.
///
/// PteraSoftware's set-up of the reference case: its time step (a wake row as long as a
/// chordwise panel, Δt = (c / n_c) / V: 80 steps per cycle at 8 m/s, 160 at 16 m/s), three
/// cycles, force-free wake; above 100 steps per cycle only the last 2 cycles of wake are
/// kept (as PteraSoftware's 16 m/s run), which bounds the cost. Both wings solved, as
/// PteraSoftware does: with the free wake the flow breaks the mirror symmetry, and only the
/// two-wing solve has PteraSoftware's statistics (the mirrored one is the symmetric flow,
/// first harmonic of CL ~5 % low: docs/panel-method.md). Barnes–Hut far wake
/// ([`TREE_THETA`](animalopter::aero::panel::TREE_THETA), < 0.2 % on the loads) on 2 threads.
pub fn panel_method(kin: &WingKinematics<f64>, v0: f64) -> Option<Vec<[f64; 3]>> {
    use animalopter::aero::panel::{PanelConfig, PanelSolver, TREE_THETA};
    use animalopter::aero::BodyMotion;
    let mut cfg = PanelConfig::reference();
    cfg.steps_per_cycle = (v0 * cfg.chordwise as f64 / kin.chord / kin.frequency).round() as usize;
    cfg.wake_cycles = if cfg.steps_per_cycle > 100 { 2 } else { 0 };
    cfg.tree_theta = TREE_THETA;
    cfg.mirror = false;
    cfg.threads = 2;
    let n = cfg.steps_per_cycle;
    let body = BodyMotion::wind_tunnel(v0, ALPHA0);
    let mut s = PanelSolver::new(cfg, *kin, 0.0);
    let steps: Vec<_> = (0..=3 * n).map(|_| s.step(&body)).collect();
    let t0 = steps[2 * n].time;
    Some(
        steps[2 * n..]
            .iter()
            .map(|l| {
                let c = s.coefficients(&l.total(), &body);
                [(l.time - t0) * kin.frequency, c.cl, c.cd]
            })
            .collect(),
    )
}

/// The strip-theory series the figures draw: (legend name, viscous, model).
pub const STRIP_SERIES: [(&str, bool, StripModel); 3] = [
    (
        "strip theory, classical, inviscid",
        false,
        StripModel::Classical,
    ),
    (
        "strip theory, classical, viscous (Clark Y polar)",
        true,
        StripModel::Classical,
    ),
    (
        "strip theory, rectangular, inviscid",
        false,
        StripModel::Rectangular,
    ),
];

/// Name of the panel-method series in the legends.
pub const PANEL_NAME: &str = "panel method (UVLM)";

/// Mean of CL and CD over a cycle given with both end points (the last row repeats the
/// first phase and is left out).
pub fn cycle_means(c: &[[f64; 3]]) -> (f64, f64) {
    let body = &c[..c.len() - 1];
    let n = body.len() as f64;
    (
        body.iter().map(|r| r[1]).sum::<f64>() / n,
        body.iter().map(|r| r[2]).sum::<f64>() / n,
    )
}
