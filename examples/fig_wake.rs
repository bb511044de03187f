//! The paper's Fig. 5: the force-free wake after one flapping cycle, drawn as an SVG.
//!
//! The plant (`FlightSim`, `aeroModel = panel`, PteraSoftware's 4 × 12 lattice, 80 steps per
//! cycle, whole free wake) is held in the wind tunnel at the default trim state (V0, α0), the
//! wake starting from rest at t = 0 (no warm-up), and run for one period. Lattice and wake
//! rings (body axes, x forward, y right, z down) are drawn as quads coloured by their ring
//! strength Γ (m²/s; red positive = lifting sense, blue negative) in an oblique 3-D view and in
//! top and side projections; the `.vtp` of the same instant is written beside it (ParaView).
//!
//! usage: cargo run --release --example fig_wake -- [out.svg]   (default out/fig_wake.svg)

use animalopter::aero::polar::SectionModel;
use animalopter::flight::{AeroModel, FlightConfig, FlightSim};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;

const FONT: &str = "sans-serif";

/// One ring quad: corners (body axes, m), strength Γ (m²/s), bound (true) or wake.
struct Ring {
    corners: [[f64; 3]; 4],
    gamma: f64,
    bound: bool,
}

/// Diverging colour map: −1 blue, 0 light grey, +1 red.
fn colour(s: f64) -> RGBColor {
    let s = s.clamp(-1.0, 1.0);
    let (lo, mid, hi) = (
        [33.0, 102.0, 172.0],
        [235.0, 235.0, 235.0],
        [178.0, 24.0, 43.0],
    );
    let (a, b, f) = if s < 0.0 { (mid, lo, -s) } else { (mid, hi, s) };
    let c = |i: usize| (a[i] + (b[i] - a[i]) * f.powf(0.8)).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// A view: projection of body-axis points to (horizontal, vertical) plot coordinates and a
/// depth for the painter's ordering (larger drawn later).
struct View {
    title: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    project: fn(&[f64; 3]) -> (f64, f64, f64),
    axes: bool,
}

/// Oblique view from above, behind-right of the right wing: azimuth 35°, elevation 28°.
fn oblique(p: &[f64; 3]) -> (f64, f64, f64) {
    let (az, el) = (35f64.to_radians(), 28f64.to_radians());
    // World with z up: (x, y, −z). Camera rotates about the vertical, then tilts.
    let (x, y, z) = (p[0], p[1], -p[2]);
    let xr = x * az.cos() - y * az.sin();
    let yr = x * az.sin() + y * az.cos();
    let h = xr;
    let v = z * el.cos() + yr * el.sin();
    let depth = -yr * el.cos() + z * el.sin();
    (h, v, depth)
}

fn top(p: &[f64; 3]) -> (f64, f64, f64) {
    (p[0], p[1], -p[2])
}

fn side(p: &[f64; 3]) -> (f64, f64, f64) {
    (p[0], -p[2], p[1])
}

fn draw_view(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    view: &View,
    rings: &[Ring],
    g_max: f64,
) -> Result<(), String> {
    // (projected corners, depth, ring)
    type Quad<'a> = (Vec<(f64, f64)>, f64, &'a Ring);
    let mut quads: Vec<Quad> = rings
        .iter()
        .map(|r| {
            let pts: Vec<(f64, f64, f64)> = r.corners.iter().map(view.project).collect();
            let depth = pts.iter().map(|p| p.2).sum::<f64>() / 4.0;
            (pts.iter().map(|p| (p.0, p.1)).collect(), depth, r)
        })
        .collect();
    quads.sort_by(|a, b| a.1.total_cmp(&b.1));
    // Equal scales on both axes: pad the data box to the area's aspect ratio.
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (q, _, _) in &quads {
        for &(x, y) in q {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    let (w, h) = area.dim_in_pixel();
    let (lx, ly) = if view.axes {
        (60.0, 50.0)
    } else {
        (10.0, 10.0)
    };
    let aspect = (w as f64 - lx - 20.0) / (h as f64 - ly - 40.0);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (mut dx, mut dy) = (0.55 * (x1 - x0), 0.55 * (y1 - y0));
    if dx / dy > aspect {
        dy = dx / aspect;
    } else {
        dx = dy * aspect;
    }
    let mut b = ChartBuilder::on(area);
    b.caption(view.title, (FONT, 20)).margin(8);
    if view.axes {
        b.x_label_area_size(ly as u32).y_label_area_size(lx as u32);
    }
    let mut chart = b
        .build_cartesian_2d(
            (cx - dx) * 1e3..(cx + dx) * 1e3,
            (cy - dy) * 1e3..(cy + dy) * 1e3,
        )
        .map_err(err)?;
    if view.axes {
        chart
            .configure_mesh()
            .x_desc(view.x_label)
            .y_desc(view.y_label)
            .label_style((FONT, 14))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .axis_desc_style((FONT, 16))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .draw()
            .map_err(err)?;
    }
    let mm = |q: &Vec<(f64, f64)>| {
        q.iter()
            .map(|&(x, y)| (x * 1e3, y * 1e3))
            .collect::<Vec<_>>()
    };
    for (q, _, r) in &quads {
        let pts = mm(q);
        let fill = if r.bound {
            RGBColor(90, 90, 90).mix(0.85)
        } else {
            colour(r.gamma / g_max).mix(0.75)
        };
        chart
            .draw_series(std::iter::once(Polygon::new(pts.clone(), fill.filled())))
            .map_err(err)?;
        let mut closed = pts;
        closed.push(closed[0]);
        let edge = if r.bound {
            BLACK.mix(0.9)
        } else {
            BLACK.mix(0.25)
        };
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed,
                edge.stroke_width(1),
            )))
            .map_err(err)?;
    }
    Ok(())
}

fn draw_colour_bar(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    g_max: f64,
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let (x0, x1, y0, y1) = (w as i32 / 4, 3 * w as i32 / 4, 28, 46);
    let n = 120;
    for i in 0..n {
        let s = -1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
        let xa = x0 + (x1 - x0) * i / n;
        let xb = x0 + (x1 - x0) * (i + 1) / n;
        area.draw(&Rectangle::new(
            [(xa, y0), (xb + 1, y1)],
            colour(s).mix(0.75).filled(),
        ))
        .map_err(err)?;
    }
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))
        .map_err(err)?;
    let text = |hp| TextStyle::from((FONT, 15).into_font()).pos(Pos::new(hp, VPos::Top));
    for (s, hp) in [
        (-1.0, HPos::Center),
        (0.0, HPos::Center),
        (1.0, HPos::Center),
    ] {
        let x = x0 + ((s + 1.0) / 2.0 * (x1 - x0) as f64) as i32;
        area.draw_text(&format!("{:.4}", s * g_max), &text(hp), (x, y1 + 4))
            .map_err(err)?;
    }
    area.draw_text(
        "wake ring strength Γ (m²/s)   (bound rings grey)",
        &TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom)),
        (w as i32 / 2, y0 - 4),
    )
    .map_err(err)?;
    Ok(())
}

fn main() -> Result<(), String> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out/fig_wake.svg"));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(err)?;
    }
    let mut cfg = FlightConfig::trimmed_default();
    cfg.wind_tunnel = true;
    cfg.aero_model = AeroModel::Panel;
    cfg.panel.warm_cycles = 0;
    let section = SectionModel::clark_y().map_err(err)?;
    let mut sim = FlightSim::new(cfg.clone(), section)?;
    let period = 1.0 / cfg.vehicle.wing.frequency;
    sim.advance(period).map_err(err)?;
    let solver = sim.panel_solver().expect("panel plant");
    let mut rings = Vec::new();
    for (grid, gamma, nb) in solver.lattices() {
        let cols = grid.cols;
        for r in 0..grid.rows() - 1 {
            for j in 0..cols - 1 {
                rings.push(Ring {
                    corners: [
                        grid.at(r, j),
                        grid.at(r, j + 1),
                        grid.at(r + 1, j + 1),
                        grid.at(r + 1, j),
                    ],
                    gamma: gamma[r * (cols - 1) + j],
                    bound: r < nb,
                });
            }
        }
    }
    let g_max = rings
        .iter()
        .filter(|r| !r.bound)
        .fold(0.0f64, |m, r| m.max(r.gamma.abs()));
    let o = sim.outputs();
    let vtp = out.with_extension("vtp");
    sim.write_wake_vtp(&vtp).map_err(err)?;

    let (w, h) = (1400u32, 1290u32);
    let root = SVGBackend::new(&out, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let case = format!(
        "t = {:.3} s, V0 = {:.1} m/s, α0 = {:.1}°, f = {} Hz, {} × {} panels per wing, \
         {} steps per cycle",
        o.time,
        cfg.initial.speed,
        cfg.initial.alpha.to_degrees(),
        cfg.vehicle.wing.frequency,
        cfg.panel.chordwise,
        cfg.panel.spanwise,
        cfg.panel.steps_per_cycle
    );
    let (head, body) = root.split_vertically(72);
    let centre = |size: u32| {
        TextStyle::from((FONT, size).into_font()).pos(Pos::new(HPos::Center, VPos::Center))
    };
    let x = w as i32 / 2;
    head.draw_text(
        "Force-free wake after one flapping cycle (paper Fig. 5)",
        &centre(24),
        (x, 24),
    )
    .map_err(err)?;
    head.draw_text(&case, &centre(18), (x, 54)).map_err(err)?;
    let (upper, lower) = body.split_vertically(620);
    let (bar, views) = lower.split_vertically(80);
    let views = views.split_evenly((1, 2));
    draw_view(
        &upper,
        &View {
            title: "oblique view (from above, behind the right wing)",
            x_label: "",
            y_label: "",
            project: oblique,
            axes: false,
        },
        &rings,
        g_max,
    )?;
    draw_colour_bar(&bar, g_max)?;
    draw_view(
        &views[0],
        &View {
            title: "top view",
            x_label: "x (mm, forward)",
            y_label: "y (mm, right)",
            project: top,
            axes: true,
        },
        &rings,
        g_max,
    )?;
    draw_view(
        &views[1],
        &View {
            title: "side view",
            x_label: "x (mm, forward)",
            y_label: "−z (mm, up)",
            project: side,
            axes: true,
        },
        &rings,
        g_max,
    )?;
    root.present().map_err(err)?;
    println!(
        "wrote {} and {}: {} rings, |Γ|max wake {g_max:.4} m²/s, CL {:.3} CD {:.3} at t = {:.3} s",
        out.display(),
        vtp.display(),
        rings.len(),
        o.CL,
        o.CD,
        o.time
    );
    Ok(())
}
