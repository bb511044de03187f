//! Small plotting support for the project's figures, on `plotters` (SVG backend only, so no
//! fontconfig is needed; the SVG names the font family and the viewer renders the text).
//!
//! A [`Figure`] is a title and one legend (for all panels) over one or several panels stacked
//! vertically, so the legend never hides data; a [`PanelSpec`] holds
//! axis labels (with units: the caller converts, e.g. rad → deg) and the [`Series`] drawn in
//! it. A signal that ripples at the flapping frequency reads best as its raw samples drawn
//! [`Style::Faint`] under its cycle mean drawn [`Style::Line`] in the same colour
//! ([`Series::colour_of`]). Ranges are automatic, from the finite data, padded by 5 % each
//! side. Every figure can also write the plotted numbers as CSV beside the SVG
//! ([`Figure::save`]).
//!
//! Include from an example with `#[path = "support/plot.rs"] mod plot;`.
#![allow(dead_code)] // each example uses part of the API

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::fmt::Write as _;
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Solid line.
    Line,
    /// Dashed line.
    Dashed,
    /// Filled circles at the points, no line.
    Markers,
    /// Solid line through filled circles.
    LineMarkers,
    /// Thin line in a light tint of the series' colour, drawn beneath the other styles: the
    /// raw signal under a bold mean.
    Faint,
}

/// One named curve or point set, `(x, y)` in the panel's units.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Data points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line or markers.
    pub style: Style,
    /// Name of the series whose colour this one takes (`None`: its own).
    pub colour_key: Option<String>,
}

impl Series {
    /// A series of `style` named `name`.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Self {
            name: name.into(),
            points,
            style,
            colour_key: None,
        }
    }

    /// Draws this series in the colour of the series named `key` (e.g. the raw signal in the
    /// colour of its mean).
    pub fn colour_of(mut self, key: impl Into<String>) -> Self {
        self.colour_key = Some(key.into());
        self
    }

    /// The name whose colour this series is drawn in.
    fn key(&self) -> &str {
        self.colour_key.as_deref().unwrap_or(&self.name)
    }
}

/// `c` mixed with white, `share` of `c` (0: white, 1: `c`).
fn tint(c: RGBColor, share: f64) -> RGBColor {
    let mix = |v: u8| (share * v as f64 + (1.0 - share) * 255.0).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// Share of the series' colour in a [`Style::Faint`] line.
const FAINT_SHARE: f64 = 0.4;

/// One panel: axes, labels and series. A series' colour follows its name (or
/// [`Series::colour_of`]) and its legend entry its name, so the same model keeps its colour in
/// every panel of a figure.
#[derive(Clone, Debug, Default)]
pub struct PanelSpec {
    /// Vertical-axis label with units, e.g. `"C_L (-)"` or `"α (deg)"`.
    pub y_label: String,
    /// Horizontal-axis label with units.
    pub x_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Draw a thin horizontal line at y = 0 (e.g. drag/thrust boundary) if it is in range.
    pub zero_line: bool,
    /// Fixed x range instead of the automatic one (e.g. `Some((0.0, 1.0))` for t/T).
    pub x_range: Option<(f64, f64)>,
}

/// A titled page of stacked panels.
#[derive(Clone, Debug)]
pub struct Figure {
    title: String,
    panels: Vec<PanelSpec>,
    /// Page width (px).
    pub width: u32,
    /// Height of each panel (px).
    pub panel_height: u32,
}

/// Colour-blind-safe qualitative palette (Okabe & Ito), in series order.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

const FONT: &str = "sans-serif";
/// Most tick labels per axis.
const X_TICKS: usize = 11;
const Y_TICKS: usize = 8;

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("plot: {e:?}")
}

/// `[lo, hi]` of the finite values, padded by 5 % of the span each side (a flat series gets
/// ±5 % of its magnitude, or ±1 if it is zero, so the axis never collapses).
pub fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

/// Fewest decimals that write every tick plotters puts on `lo..hi` (at most `n`) exactly, so
/// that all labels of an axis have the same number of digits.
fn tick_decimals((lo, hi): (f64, f64), n: usize) -> usize {
    let ticks = RangedCoordf64::from(lo..hi).key_points(n);
    let tol = 1e-9 * (hi - lo);
    (0..9)
        .find(|&d| {
            ticks.iter().all(|t| {
                let back: f64 = format!("{t:.d$}").parse().unwrap_or(f64::NAN);
                (back - t).abs() <= tol
            })
        })
        .unwrap_or(9)
}

/// Tick label of `v` with `d` decimals on the axis `range`: rounding noise at zero is written
/// 0 (not "-0.00"), and negatives get a typographic minus.
fn tick_label(v: f64, d: usize, range: (f64, f64)) -> String {
    let v = if v.abs() < 1e-9 * (range.1 - range.0) {
        0.0
    } else {
        v
    };
    format!("{v:.d$}").replacen('-', "\u{2212}", 1)
}

impl PanelSpec {
    /// A panel with the given labels and series, automatic ranges, no zero line.
    pub fn new(
        y_label: impl Into<String>,
        x_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Self {
            y_label: y_label.into(),
            x_label: x_label.into(),
            series,
            ..Self::default()
        }
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        let x = self
            .x_range
            .unwrap_or_else(|| padded_range(pts().map(|p| p.0)));
        let y = padded_range(pts().map(|p| p.1));
        (x, y)
    }

    fn draw(&self, area: &Area, colour_of: &dyn Fn(&str) -> RGBColor) -> Result<(), String> {
        let (xr, yr) = self.ranges();
        let dx = tick_decimals(xr, X_TICKS);
        let dy = tick_decimals(yr, Y_TICKS);
        let mut chart = ChartBuilder::on(area)
            .margin(14)
            .margin_right(28)
            .x_label_area_size(48)
            .y_label_area_size(76)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .bold_line_style(RGBColor(210, 210, 210))
            .light_line_style(RGBColor(238, 238, 238))
            .max_light_lines(1)
            .x_labels(X_TICKS)
            .y_labels(Y_TICKS)
            .x_label_formatter(&|v| tick_label(*v, dx, xr))
            .y_label_formatter(&|v| tick_label(*v, dy, yr))
            .draw()
            .map_err(err)?;
        if self.zero_line && yr.0 < 0.0 && yr.1 > 0.0 {
            let grey = RGBColor(90, 90, 90).stroke_width(1);
            chart
                .draw_series(LineSeries::new([(xr.0, 0.0), (xr.1, 0.0)], grey))
                .map_err(err)?;
        }
        let faint_first = self
            .series
            .iter()
            .filter(|s| s.style == Style::Faint)
            .chain(self.series.iter().filter(|s| s.style != Style::Faint));
        for s in faint_first {
            let c = colour_of(s.key());
            let line = c.stroke_width(2);
            let pts = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            if s.style == Style::Faint {
                chart
                    .draw_series(LineSeries::new(pts, tint(c, FAINT_SHARE).stroke_width(1)))
                    .map_err(err)?;
                continue;
            }
            if matches!(s.style, Style::Line | Style::LineMarkers) {
                chart
                    .draw_series(LineSeries::new(pts.clone(), line))
                    .map_err(err)?;
            }
            if s.style == Style::Dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts.clone(), 9, 5, line))
                    .map_err(err)?;
            }
            if matches!(s.style, Style::Markers | Style::LineMarkers) {
                chart
                    .draw_series(pts.map(|p| Circle::new(p, 4, c.filled())))
                    .map_err(err)?;
            }
        }
        Ok(())
    }
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Legend key (24 px wide) of `style` in colour `c`, left end at `(x, y)` (pixels).
fn draw_key(area: &Area, style: Style, c: RGBColor, (x, y): (i32, i32)) -> Result<(), String> {
    let line = c.stroke_width(2);
    let ends = vec![(x, y), (x + KEY_W, y)];
    match style {
        Style::Line | Style::LineMarkers => area.draw(&PathElement::new(ends, line)),
        Style::Dashed => area.draw(&DashedPathElement::new(ends, 9, 5, line)),
        Style::Markers => Ok(()),
        // 2 px in the key, where 1 px of a light tint would hardly show.
        Style::Faint => area.draw(&PathElement::new(
            ends,
            tint(c, FAINT_SHARE).stroke_width(2),
        )),
    }
    .map_err(err)?;
    if matches!(style, Style::Markers | Style::LineMarkers) {
        area.draw(&Circle::new((x + KEY_W / 2, y), 4, c.filled()))
            .map_err(err)?;
    }
    Ok(())
}

const KEY_W: i32 = 24;
const LEGEND_FONT: u32 = 16;
const LEGEND_ROW: i32 = 26;

/// Legend entries flowed into rows across `width` px: (row, x offset) per entry. Text width
/// is estimated (0.5 em per character: no font metrics without fontconfig), generously.
fn legend_layout(names: &[String], width: i32) -> Vec<(i32, i32)> {
    let (mut row, mut x) = (0, 0);
    let left = 90;
    names
        .iter()
        .map(|n| {
            let w = KEY_W + 8 + (0.5 * LEGEND_FONT as f64 * n.chars().count() as f64) as i32 + 28;
            if x > 0 && left + x + w > width - 20 {
                row += 1;
                x = 0;
            }
            let at = (row, left + x);
            x += w;
            at
        })
        .collect()
}

const TITLE_FONT: u32 = 24;
const TITLE_ROW: u32 = 30;

/// The title broken at spaces into lines that fit `width` px (text width estimated at
/// 0.55 em per character: no font metrics without fontconfig). A short parenthesis, such as
/// "(paper Fig. 11)", stays on one line.
fn title_lines(title: &str, width: i32) -> Vec<String> {
    let fits = ((width - 40) as f64 / (0.55 * TITLE_FONT as f64)) as usize;
    let mut words: Vec<String> = Vec::new();
    for w in title.split(' ') {
        match words.last_mut() {
            Some(g) if g.starts_with('(') && !g.contains(')') && g.chars().count() < 20 => {
                g.push(' ');
                g.push_str(w);
            }
            _ => words.push(w.to_owned()),
        }
    }
    let mut lines: Vec<String> = Vec::new();
    for word in &words {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + word.chars().count() <= fits => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.clone()),
        }
    }
    lines
}

impl Figure {
    /// An empty figure titled `title`, 960 px wide, 420 px per panel.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            panels: Vec::new(),
            width: 960,
            panel_height: 420,
        }
    }

    /// Page width and height per panel (px); e.g. 960 × 260 for six stacked panels.
    pub fn size(mut self, width: u32, panel_height: u32) -> Self {
        self.width = width;
        self.panel_height = panel_height;
        self
    }

    /// Adds a panel below the others.
    pub fn panel(mut self, p: PanelSpec) -> Self {
        self.panels.push(p);
        self
    }

    /// Series names in order of first appearance, with the style and the colour key of that
    /// appearance.
    fn legend_entries(&self) -> (Vec<String>, Vec<Style>, Vec<String>) {
        let mut names: Vec<String> = Vec::new();
        let mut styles = Vec::new();
        let mut keys = Vec::new();
        for s in self.panels.iter().flat_map(|p| &p.series) {
            if !names.contains(&s.name) {
                names.push(s.name.clone());
                styles.push(s.style);
                keys.push(s.key().to_owned());
            }
        }
        (names, styles, keys)
    }

    /// Writes the figure as SVG to `path`.
    pub fn save_svg(&self, path: &Path) -> Result<(), String> {
        let n = self.panels.len().max(1) as u32;
        let (names, styles, keys) = self.legend_entries();
        // One palette colour per colour key, in order of first appearance.
        let mut colours: Vec<&str> = Vec::new();
        for k in &keys {
            if !colours.contains(&k.as_str()) {
                colours.push(k);
            }
        }
        let colour_of = |key: &str| {
            let i = colours.iter().position(|k| *k == key).unwrap_or(0);
            PALETTE[i % PALETTE.len()]
        };
        let layout = legend_layout(&names, self.width as i32);
        let rows = layout.last().map_or(0, |l| l.0 + 1);
        let title = title_lines(&self.title, self.width as i32);
        let title_h = TITLE_ROW * title.len() as u32 + 14;
        let legend_h = (rows * LEGEND_ROW + 8) as u32;
        let height = title_h + legend_h + n * self.panel_height;
        let root = SVGBackend::new(path, (self.width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (head, body) = root.split_vertically(title_h);
        let centred = TextStyle::from((FONT, TITLE_FONT).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        for (i, line) in title.iter().enumerate() {
            let y = 7 + TITLE_ROW as i32 * i as i32 + TITLE_ROW as i32 / 2;
            head.draw_text(line, &centred, (self.width as i32 / 2, y))
                .map_err(err)?;
        }
        let (legend, panels) = body.split_vertically(legend_h);
        let text = TextStyle::from((FONT, LEGEND_FONT).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (i, (name, (row, x))) in names.iter().zip(&layout).enumerate() {
            let y = row * LEGEND_ROW + LEGEND_ROW / 2;
            draw_key(&legend, styles[i], colour_of(&keys[i]), (*x, y))?;
            legend
                .draw_text(name, &text, (x + KEY_W + 8, y))
                .map_err(err)?;
        }
        for (p, area) in self.panels.iter().zip(panels.split_evenly((n as usize, 1))) {
            p.draw(&area, &colour_of)?;
        }
        root.present().map_err(err)
    }

    /// The plotted numbers in long form: one row per point,
    /// `panel,y_label,x_label,series,x,y` (panels numbered from 1, text fields quoted).
    pub fn to_csv(&self) -> String {
        let q = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
        let mut out = String::from("panel,y_label,x_label,series,x,y\n");
        for (i, p) in self.panels.iter().enumerate() {
            for s in &p.series {
                for (x, y) in &s.points {
                    let _ = writeln!(
                        out,
                        "{},{},{},{},{x:e},{y:e}",
                        i + 1,
                        q(&p.y_label),
                        q(&p.x_label),
                        q(&s.name)
                    );
                }
            }
        }
        out
    }

    /// Writes `<stem>.svg` and `<stem>.csv` (the plotted data), creating the directory.
    pub fn save(&self, stem: &Path) -> Result<(), String> {
        if let Some(dir) = stem.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        let svg = stem.with_extension("svg");
        self.save_svg(&svg)?;
        let csv = stem.with_extension("csv");
        std::fs::write(&csv, self.to_csv()).map_err(|e| format!("{}: {e}", csv.display()))?;
        println!("wrote {} and {}", svg.display(), csv.display());
        Ok(())
    }
}
