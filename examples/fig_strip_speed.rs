//! The paper's Figs. 8-9: cycle-mean lift and drag coefficients against wind-tunnel speed
//! (8, 12, 14, 16 m/s), strip theory inviscid and viscous, the panel method when it exists
//! (`support/case.rs`, `panel_method`), and PteraSoftware's free-wake UVLM where it was run.
//!
//! Run: `cargo run --release --example fig_strip_speed` → `out/figures/strip_speed.{svg,csv}`

#[path = "support/case.rs"]
mod case;
#[path = "support/plot.rs"]
mod plot;
#[path = "support/ptera.rs"]
mod ptera;

use plot::{Figure, PanelSpec, Series, Style};
use std::path::Path;

/// The paper's wind-tunnel speeds (Section 6), m/s.
const SPEEDS: [f64; 4] = [8.0, 12.0, 14.0, 16.0];

/// PteraSoftware free-wake runs of this case: (speed m/s, file). At 16 m/s only a run with the
/// wake truncated to 2 cycles exists; at 8 m/s that truncation moves CL by 0.3 %, CD by 0.8 %.
const PTERA_RUNS: [(f64, &str); 2] = [
    (8.0, "hist_V8_pitch0_inc10_clarky_free_c4s12.csv"),
    (16.0, "hist_V16_pitch0_inc10_clarky_free_c4s12_mwc2.csv"),
];

/// (V, CL mean, CD mean) of one model at every speed.
type Means = Vec<(f64, f64, f64)>;

fn main() -> Result<(), String> {
    let kin = case::kinematics();
    let mut models: Vec<(String, Style, Means)> = Vec::new();
    for (name, viscous, model) in case::STRIP_SERIES {
        let mut m = Means::new();
        for v in SPEEDS {
            let r = case::strip(&kin, v, viscous, model)?;
            m.push((v, r.cl_mean, r.cd_mean));
        }
        models.push((name.into(), Style::LineMarkers, m));
    }
    let panel: Means = SPEEDS
        .iter()
        .filter_map(|&v| {
            let (cl, cd) = case::cycle_means(&case::panel_method(&kin, v)?);
            Some((v, cl, cd))
        })
        .collect();
    if panel.is_empty() {
        println!("note: panel method not wired yet (support/case.rs, panel_method)");
    } else {
        models.push((case::PANEL_NAME.into(), Style::LineMarkers, panel));
    }
    if case::is_ptera_case(&kin, case::ALPHA0) {
        let period = 1.0 / kin.frequency;
        let m: Means = PTERA_RUNS
            .iter()
            .filter_map(|&(v, f)| {
                let [cl, cd, _] = ptera::History::load(f)?.last_cycle_stats(period);
                Some((v, cl, cd))
            })
            .collect();
        if !m.is_empty() {
            models.push((
                "PteraSoftware UVLM, free wake (inviscid; CD of 5-point median)".into(),
                Style::Markers,
                m,
            ));
        }
    } else {
        println!("note: case differs from PteraSoftware's; reference points left out");
    }

    println!(
        "{:64} {:>6} {:>8} {:>8}",
        "model", "V m/s", "CL mean", "CD mean"
    );
    for (name, _, m) in &models {
        for (v, cl, cd) in m {
            println!("{name:64} {v:6.1} {cl:8.4} {cd:8.4}");
        }
    }

    let panel = |y_label: &str, pick: fn(&(f64, f64, f64)) -> f64| PanelSpec {
        zero_line: true,
        x_range: Some((7.0, 17.0)),
        ..PanelSpec::new(
            y_label,
            "wind-tunnel speed V (m/s)",
            models
                .iter()
                .map(|(n, s, m)| {
                    Series::new(n.as_str(), m.iter().map(|r| (r.0, pick(r))).collect(), *s)
                })
                .collect(),
        )
    };
    let title = "Wind tunnel, 5 Hz, ±20° flapping, 10° incidence: cycle-mean lift and drag \
                 (paper Figs. 8-9)";
    Figure::new(title)
        .panel(panel("mean lift coefficient C_L (-)", |r| r.1))
        .panel(panel("mean drag coefficient C_D (-), < 0: thrust", |r| r.2))
        .save(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/out/figures/strip_speed"
        )))
}
