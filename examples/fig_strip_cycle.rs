//! The paper's Figs. 6-7: lift and drag coefficients over one flapping cycle at 8 m/s in the
//! wind tunnel, strip theory inviscid and viscous, the panel method when it exists
//! (`support/case.rs`, `panel_method`), and PteraSoftware's free-wake UVLM as reference.
//!
//! Run: `cargo run --release --example fig_strip_cycle` → `out/figures/strip_cycle_V8.{svg,csv}`

#[path = "support/case.rs"]
mod case;
#[path = "support/plot.rs"]
mod plot;
#[path = "support/ptera.rs"]
mod ptera;

use plot::{Figure, PanelSpec, Series, Style};
use std::path::Path;

/// Stream speed of Figs. 6-7 (m/s).
const V0: f64 = 8.0;
/// PteraSoftware run at 8 m/s with the whole free wake kept.
const PTERA_FILE: &str = "hist_V8_pitch0_inc10_clarky_free_c4s12.csv";

fn main() -> Result<(), String> {
    let kin = case::kinematics();
    // (name, style, last cycle [t/T, CL, CD])
    let mut curves: Vec<(String, Style, Vec<[f64; 3]>)> = Vec::new();
    for (name, viscous, model) in case::STRIP_SERIES {
        let r = case::strip(&kin, V0, viscous, model)?;
        println!(
            "{name:40} CL mean {:.4}  CD mean {:.4}  CL amplitude {:.4}",
            r.cl_mean, r.cd_mean, r.cl_amplitude
        );
        curves.push((name.into(), Style::Line, case::last_cycle(&r, &kin)));
    }
    match case::panel_method(&kin, V0) {
        Some(c) => {
            let (cl, cd) = case::cycle_means(&c);
            println!("{:40} CL mean {cl:.4}  CD mean {cd:.4}", case::PANEL_NAME);
            curves.push((case::PANEL_NAME.into(), Style::Line, c));
        }
        None => println!("note: panel method not wired yet (support/case.rs, panel_method)"),
    }
    if case::is_ptera_case(&kin, case::ALPHA0) {
        if let Some(h) = ptera::History::load(PTERA_FILE) {
            let period = 1.0 / kin.frequency;
            let r = h.last_cycle(period);
            let t0 = h.t[r.start];
            // Raw samples, spikes included (the median filter makes steps of them).
            let c: Vec<[f64; 3]> = r
                .map(|i| [(h.t[i] - t0) / period, h.cl[i], h.cd[i]])
                .collect();
            let [cl, cdm, amp] = h.last_cycle_stats(period);
            println!(
                "{:40} CL mean {cl:.4}  CD mean {cdm:.4}  CL amplitude {amp:.4}",
                "PteraSoftware (CD mean: 5-point median)"
            );
            curves.push((
                "PteraSoftware UVLM, free wake (inviscid), each time step".into(),
                Style::Markers,
                c,
            ));
        }
    } else {
        println!("note: case differs from PteraSoftware's; reference curve left out");
    }

    let panel = |y_label: &str, k: usize| PanelSpec {
        zero_line: true,
        x_range: Some((0.0, 1.0)),
        ..PanelSpec::new(
            y_label,
            "t/T (-), flapping δ = 20° sin(2π t/T)",
            curves
                .iter()
                .map(|(n, s, c)| {
                    Series::new(n.as_str(), c.iter().map(|r| (r[0], r[k])).collect(), *s)
                })
                .collect(),
        )
    };
    Figure::new(format!(
        "Wind tunnel, V = {V0} m/s, 5 Hz, ±20° flapping, 10° incidence: lift and drag over a cycle \
         (paper Figs. 6-7)"
    ))
    .panel(panel("lift coefficient C_L (-)", 1))
    .panel(panel("drag coefficient C_D (-), < 0: thrust", 2))
    .save(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/out/figures/strip_cycle_V8"
    )))
}
