//! Section (2-D airfoil) data for the strip theory: the Clark Y polar table shipped with the
//! plant FMU, and the flat plate.
//!
//! The table ([`CLARK_Y_POLAR`], `data/clarky_polar.csv`, see its header for the tool that
//! produced it) gives CL, CD and CM about the quarter chord against angle of attack at a few
//! Reynolds numbers. The strip theory does not look CL up directly: like DeLaurier's model it
//! needs a handful of *section constants* per Reynolds number (lift slope, zero-lift angle,
//! profile drag, moment about the aerodynamic centre, the two stall angles), which
//! [`SectionModel`] derives once at construction and interpolates linearly in Re at run time.
//!
//! Clamping: outside the table's angle range the coefficients of the nearest tabulated angle
//! are returned; outside its Reynolds range those of the nearest tabulated Re. Both are
//! documented approximations, not extrapolations: low-Re section data do not extrapolate.
//!
//! The mean line rows (`camber,x/c,z/c`) of the file give the inviscid (thin-airfoil) zero-lift
//! angle and moment used when `aero.viscous = false`.

use std::f64::consts::PI;
use std::path::Path;

/// Window of angles (rad) over which the lift slope and zero-lift angle are fitted: the
/// attached, nearly linear part of all three low-Re Clark Y polars (−2 … +6 deg).
const LINEAR_FIT_WINDOW: (f64, f64) = (-2.0 * PI / 180.0, 6.0 * PI / 180.0);

/// Stall angle of the flat plate, both signs (rad): thin plates at Re ≈ 10⁴–10⁵ separate from
/// the leading edge near 8–10 deg; 10 deg is taken, symmetric.
const FLAT_PLATE_STALL: f64 = 10.0 * PI / 180.0;

/// Lift, drag and quarter-chord pitching-moment coefficients of a section.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SectionCoefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient about the quarter chord, nose up positive.
    pub cm: f64,
}

/// One tabulated polar at a single Reynolds number.
#[derive(Clone, Debug, PartialEq)]
struct Polar {
    re: f64,
    /// Angles of attack (rad), strictly increasing.
    alpha: Vec<f64>,
    coef: Vec<SectionCoefficients>,
}

/// A polar table: CL, CD, CM(c/4) against angle of attack at several Reynolds numbers, plus
/// the section's mean line.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarTable {
    /// Polars sorted by increasing Reynolds number.
    polars: Vec<Polar>,
    /// Mean line (x/c, z/c), x increasing from 0 to 1, z up; may be empty.
    camber: Vec<(f64, f64)>,
}

/// The column header the parser requires.
const HEADER: &str = "Re,alpha_deg,CL,CD,CM_c4";

impl PolarTable {
    /// Reads a polar file (format: see the header of `clarky_polar.csv`).
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            format!(
                "cannot read the section polar '{}': {e}; ship the polar file there \
                 (the FMU ships it as resources/clarky_polar.csv) or choose wing.section = flatPlate",
                path.display()
            )
        })?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The Clark Y table shipped with the plant FMU ([`CLARK_Y_POLAR`], built in).
    pub fn clark_y() -> Result<Self, String> {
        Self::parse(CLARK_Y_POLAR).map_err(|e| format!("the built-in Clark Y polar: {e}"))
    }

    /// Parses the text of a polar file. Lines starting with `#` and blank lines are ignored;
    /// the first other line must be the header `Re,alpha_deg,CL,CD,CM_c4`; data rows have
    /// those five numbers; `camber,x/c,z/c` rows give the mean line.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut header_seen = false;
        let mut rows: Vec<(f64, f64, SectionCoefficients)> = Vec::new();
        let mut camber = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            let n = i + 1;
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            if !header_seen {
                if line.replace(' ', "") != HEADER {
                    return Err(format!(
                        "line {n}: expected the header '{HEADER}', found '{line}'"
                    ));
                }
                header_seen = true;
                continue;
            }
            // Up to five fields without collecting them (an FMU parses this table at every
            // instantiation); `count` is the number the line has.
            let mut fields = [""; 5];
            let mut count = 0;
            for (k, f) in line.split(',').enumerate() {
                if let Some(slot) = fields.get_mut(k) {
                    *slot = f.trim();
                }
                count = k + 1;
            }
            let num = |s: &str, what: &str| -> Result<f64, String> {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("line {n}: {what} '{s}' is not a finite number"))
            };
            if fields[0] == "camber" {
                if count != 3 {
                    return Err(format!(
                        "line {n}: a camber row needs 'camber,x/c,z/c' (3 fields), found {count}"
                    ));
                }
                camber.push((num(fields[1], "x/c")?, num(fields[2], "z/c")?));
                continue;
            }
            if count != 5 {
                return Err(format!(
                    "line {n}: a data row needs 5 fields ({HEADER}), found {count}"
                ));
            }
            let re = num(fields[0], "Re")?;
            if re <= 0.0 {
                return Err(format!("line {n}: Re must be positive, found {re}"));
            }
            let alpha = num(fields[1], "alpha_deg")?.to_radians();
            let c = SectionCoefficients {
                cl: num(fields[2], "CL")?,
                cd: num(fields[3], "CD")?,
                cm: num(fields[4], "CM_c4")?,
            };
            rows.push((re, alpha, c));
        }
        if !header_seen {
            return Err(format!("no header line '{HEADER}' found"));
        }
        let mut polars: Vec<Polar> = Vec::new();
        for (re, alpha, c) in rows {
            let p = match polars.iter_mut().find(|p| p.re == re) {
                Some(p) => p,
                None => {
                    polars.push(Polar {
                        re,
                        alpha: Vec::new(),
                        coef: Vec::new(),
                    });
                    polars.last_mut().expect("just pushed")
                }
            };
            if let Some(&last) = p.alpha.last() {
                if alpha <= last {
                    return Err(format!(
                        "Re {re}: angles must increase strictly within a Reynolds number \
                         (found {:.3} deg after {:.3} deg)",
                        alpha.to_degrees(),
                        last.to_degrees()
                    ));
                }
            }
            p.alpha.push(alpha);
            p.coef.push(c);
        }
        if polars.is_empty() {
            return Err("the table has no data rows".into());
        }
        for p in &polars {
            if p.alpha.len() < 2 {
                return Err(format!("Re {}: at least two angles are needed", p.re));
            }
        }
        polars.sort_by(|a, b| a.re.total_cmp(&b.re));
        if camber.len() == 1 {
            return Err("the mean line needs at least two camber rows".into());
        }
        for w in camber.windows(2) {
            if w[1].0 <= w[0].0 {
                return Err(format!(
                    "camber rows must have strictly increasing x/c (found {} after {})",
                    w[1].0, w[0].0
                ));
            }
        }
        Ok(Self { polars, camber })
    }

    /// Tabulated Reynolds numbers, increasing.
    pub fn reynolds_numbers(&self) -> Vec<f64> {
        self.polars.iter().map(|p| p.re).collect()
    }

    /// CL, CD, CM(c/4) at angle `alpha` (rad) and Reynolds number `re`: linear in angle within
    /// each polar, linear in Re between polars; clamped to the table at both ends of both.
    pub fn coefficients(&self, alpha: f64, re: f64) -> SectionCoefficients {
        let (i, j, w) = bracket(self.polars.len(), |k| self.polars[k].re, re);
        let a = self.polars[i].at(alpha);
        let b = self.polars[j].at(alpha);
        SectionCoefficients {
            cl: a.cl + w * (b.cl - a.cl),
            cd: a.cd + w * (b.cd - a.cd),
            cm: a.cm + w * (b.cm - a.cm),
        }
    }

    /// Thin-airfoil zero-lift angle and moment about the quarter chord of the mean line,
    /// `(α_L0 (rad), Cm_c/4)`, or `None` without camber rows.
    ///
    /// With x = ½(1 − cos θ) and a piecewise linear mean line (slope s on each segment):
    /// α_L0 = −(1/π) ∫₀^π (dz/dx)(cos θ − 1) dθ, A_n = (2/π) ∫₀^π (dz/dx) cos nθ dθ,
    /// Cm_c/4 = (π/4)(A₂ − A₁) (thin-airfoil theory); the integrals are exact per segment.
    pub fn thin_airfoil(&self) -> Option<(f64, f64)> {
        if self.camber.len() < 2 {
            return None;
        }
        let theta = |x: f64| (1.0 - 2.0 * x).clamp(-1.0, 1.0).acos();
        let (mut i0, mut a1, mut a2) = (0.0, 0.0, 0.0);
        for w in self.camber.windows(2) {
            let ((x0, z0), (x1, z1)) = (w[0], w[1]);
            let s = (z1 - z0) / (x1 - x0);
            let (t0, t1) = (theta(x0), theta(x1));
            i0 += s * ((t1.sin() - t1) - (t0.sin() - t0));
            a1 += s * (t1.sin() - t0.sin()) * 2.0 / PI;
            a2 += s * ((2.0 * t1).sin() - (2.0 * t0).sin()) / 2.0 * 2.0 / PI;
        }
        Some((-i0 / PI, PI / 4.0 * (a2 - a1)))
    }
}

impl Polar {
    fn at(&self, alpha: f64) -> SectionCoefficients {
        let (i, j, w) = bracket(self.alpha.len(), |k| self.alpha[k], alpha);
        let (a, b) = (self.coef[i], self.coef[j]);
        SectionCoefficients {
            cl: a.cl + w * (b.cl - a.cl),
            cd: a.cd + w * (b.cd - a.cd),
            cm: a.cm + w * (b.cm - a.cm),
        }
    }

    /// Least-squares line CL = a (α − α_L0) over `LINEAR_FIT_WINDOW`.
    fn linear_fit(&self) -> Result<(f64, f64), String> {
        let (lo, hi) = LINEAR_FIT_WINDOW;
        let pts: Vec<(f64, f64)> = self
            .alpha
            .iter()
            .zip(&self.coef)
            .filter(|(a, _)| **a >= lo - 1e-9 && **a <= hi + 1e-9)
            .map(|(a, c)| (*a, c.cl))
            .collect();
        if pts.len() < 3 {
            return Err(format!(
                "Re {}: fewer than 3 angles between {:.0} and {:.0} deg to fit the lift slope",
                self.re,
                lo.to_degrees(),
                hi.to_degrees()
            ));
        }
        let n = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
        let (mx, my) = (sx / n, sy / n);
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let slope = sxy / sxx;
        if slope <= 0.0 {
            return Err(format!("Re {}: the lift slope is not positive", self.re));
        }
        Ok((slope, mx - my / slope))
    }

    /// Stall angles: the first local maximum of CL above, and the first local minimum below,
    /// the zero-lift angle; the table's end angle if CL keeps rising (falling) to the end.
    fn stall_angles(&self, alpha0: f64) -> (f64, f64) {
        let n = self.alpha.len();
        let start = self
            .alpha
            .iter()
            .position(|&a| a >= alpha0)
            .unwrap_or(n - 1);
        let mut hi = start;
        while hi + 1 < n && self.coef[hi + 1].cl > self.coef[hi].cl {
            hi += 1;
        }
        let mut lo = start;
        while lo > 0 && self.coef[lo - 1].cl < self.coef[lo].cl {
            lo -= 1;
        }
        (self.alpha[lo], self.alpha[hi])
    }
}

/// Indices `i ≤ j` and weight `w ∈ [0, 1]` so that `x ≈ (1−w) x_i + w x_j` in the increasing
/// sequence `x(0..n)`; clamped at both ends.
fn bracket(n: usize, x: impl Fn(usize) -> f64, v: f64) -> (usize, usize, f64) {
    if n == 1 || v <= x(0) {
        return (0, 0, 0.0);
    }
    if v >= x(n - 1) {
        return (n - 1, n - 1, 0.0);
    }
    // Small tables (≤ 61 rows): a linear scan is as fast as bisection here.
    let mut i = 0;
    while x(i + 1) < v {
        i += 1;
    }
    (i, i + 1, (v - x(i)) / (x(i + 1) - x(i)))
}

/// The Clark Y polar (`data/clarky_polar.csv` of this crate; its header names the tool that
/// made it), built into the library: tests, examples and [`Trim::at`](crate::trim::Trim::at)
/// need no file at run time, and no path of the build machine reaches the binaries. Both FMUs
/// ship it as `resources/clarky_polar.csv`.
pub const CLARK_Y_POLAR: &str = include_str!("../../data/clarky_polar.csv");

/// The section constants the strip theory uses at one Reynolds number.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SectionConstants {
    /// Reynolds number these constants belong to.
    pub re: f64,
    /// 2-D lift slope dCL/dα (1/rad).
    pub lift_slope: f64,
    /// Zero-lift angle α_L0 (rad), negative for positive camber (DeLaurier's α0 is −α_L0).
    pub zero_lift_angle: f64,
    /// Profile drag coefficient acting on the chordwise flow (the minimum CD of the polar):
    /// the friction term of DeLaurier's chordwise force.
    pub cd0: f64,
    /// Moment coefficient about the quarter chord at zero lift, nose up positive.
    pub cm_ac: f64,
    /// Positive stall angle (rad): the strip separates above it.
    pub stall_max: f64,
    /// Negative stall angle (rad): the strip separates below it.
    pub stall_min: f64,
}

/// Cross-flow normal-force coefficient of a flat plate, CN = 1.98 sin α (Hoerner; DeLaurier's
/// separated branch): the separated section beyond the angles a table has, and the flat
/// plate's.
pub const CROSS_FLOW_DRAG: f64 = 1.98;

/// Section model of the strips: constants per Reynolds number, and the separated section's
/// forces.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SectionModel {
    kind: SectionKind,
    /// Thin-airfoil zero-lift angle (rad) and Cm_c/4 of the mean line: the inviscid section.
    inviscid: (f64, f64),
    /// The table's forces normal and along the chord per Reynolds number, increasing Re
    /// (empty for the flat plate): the separated branch of the strip theory.
    chord_forces: Vec<ChordForces>,
}

/// One polar's force coefficients in chord axes, on ½ρV²c: CN = CL cos α + CD sin α (normal,
/// towards the upper side) and CT = CL sin α − CD cos α (along the chord, forward).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct ChordForces {
    re: f64,
    /// Angles of attack (rad), strictly increasing.
    alpha: Vec<f64>,
    cn: Vec<f64>,
    ct: Vec<f64>,
}

impl ChordForces {
    fn of(p: &Polar) -> Self {
        let (cn, ct) = p
            .alpha
            .iter()
            .zip(&p.coef)
            .map(|(a, c)| {
                let (s, co) = a.sin_cos();
                (c.cl * co + c.cd * s, c.cl * s - c.cd * co)
            })
            .unzip();
        Self {
            re: p.re,
            alpha: p.alpha.clone(),
            cn,
            ct,
        }
    }

    /// (CN, CT) at `alpha`: linear between the rows; beyond the table's angles continued
    /// from its end row as the flat plate in cross flow grows, CN_end + 1.98 (sin α −
    /// sin α_end), CT_end (continuous, and the cross flow's rise to deep stall).
    fn at(&self, alpha: f64) -> (f64, f64) {
        let n = self.alpha.len();
        let end = if alpha < self.alpha[0] {
            Some(0)
        } else if alpha > self.alpha[n - 1] {
            Some(n - 1)
        } else {
            None
        };
        if let Some(e) = end {
            let cn = self.cn[e] + CROSS_FLOW_DRAG * (alpha.sin() - self.alpha[e].sin());
            return (cn, self.ct[e]);
        }
        let (i, j, w) = bracket(n, |k| self.alpha[k], alpha);
        (
            self.cn[i] + w * (self.cn[j] - self.cn[i]),
            self.ct[i] + w * (self.ct[j] - self.ct[i]),
        )
    }
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
enum SectionKind {
    /// Constants at the table's Reynolds numbers, increasing Re.
    Table(Vec<SectionConstants>),
    FlatPlate,
}

impl SectionModel {
    /// The flat plate: lift slope 2π, α_L0 = 0, Cm_ac = 0, ±10 deg stall, and the turbulent
    /// flat-plate skin friction DeLaurier uses, Cdf = 0.89/(log₁₀ Re)^2.58 (Hoerner 1965).
    pub fn flat_plate() -> Self {
        Self {
            kind: SectionKind::FlatPlate,
            inviscid: (0.0, 0.0),
            chord_forces: Vec::new(),
        }
    }

    /// Constants derived from a polar table, one set per tabulated Reynolds number.
    pub fn from_table(table: &PolarTable) -> Result<Self, String> {
        let mut cs = Vec::with_capacity(table.polars.len());
        for p in &table.polars {
            let (lift_slope, zero_lift_angle) = p.linear_fit()?;
            let (stall_min, stall_max) = p.stall_angles(zero_lift_angle);
            let cd0 = p.coef.iter().map(|c| c.cd).fold(f64::INFINITY, f64::min);
            cs.push(SectionConstants {
                re: p.re,
                lift_slope,
                zero_lift_angle,
                cd0,
                cm_ac: p.at(zero_lift_angle).cm,
                stall_max,
                stall_min,
            });
        }
        let inviscid = table.thin_airfoil().ok_or_else(|| {
            "the polar file has no 'camber,x/c,z/c' rows: the inviscid section needs the mean line"
                .to_string()
        })?;
        Ok(Self {
            kind: SectionKind::Table(cs),
            inviscid,
            chord_forces: table.polars.iter().map(ChordForces::of).collect(),
        })
    }

    /// The Clark Y section from the built-in polar ([`CLARK_Y_POLAR`], the table both FMUs
    /// ship).
    pub fn clark_y() -> Result<Self, String> {
        Self::from_table(&PolarTable::clark_y()?)
    }

    /// Viscous section constants at Reynolds number `re`, linear in Re between the tabulated
    /// ones and clamped to the nearest outside the table.
    #[inline]
    pub fn at(&self, re: f64) -> SectionConstants {
        match &self.kind {
            SectionKind::FlatPlate => SectionConstants {
                re,
                lift_slope: 2.0 * PI,
                zero_lift_angle: 0.0,
                cd0: 0.89 / re.max(10.0).log10().powf(2.58),
                cm_ac: 0.0,
                stall_max: FLAT_PLATE_STALL,
                stall_min: -FLAT_PLATE_STALL,
            },
            SectionKind::Table(cs) => {
                let (i, j, w) = bracket(cs.len(), |k| cs[k].re, re);
                let (a, b) = (cs[i], cs[j]);
                let l = |x: f64, y: f64| x + w * (y - x);
                SectionConstants {
                    re,
                    lift_slope: l(a.lift_slope, b.lift_slope),
                    zero_lift_angle: l(a.zero_lift_angle, b.zero_lift_angle),
                    cd0: l(a.cd0, b.cd0),
                    cm_ac: l(a.cm_ac, b.cm_ac),
                    stall_max: l(a.stall_max, b.stall_max),
                    stall_min: l(a.stall_min, b.stall_min),
                }
            }
        }
    }

    /// The inviscid section (`aero.viscous = false`): thin-airfoil lift slope 2π, the mean
    /// line's thin-airfoil zero-lift angle and Cm_ac, no drag, never stalls.
    pub fn inviscid(&self) -> SectionConstants {
        SectionConstants {
            re: f64::INFINITY,
            lift_slope: 2.0 * PI,
            zero_lift_angle: self.inviscid.0,
            cd0: 0.0,
            cm_ac: self.inviscid.1,
            stall_max: f64::INFINITY,
            stall_min: f64::NEG_INFINITY,
        }
    }

    /// Force coefficients of the separated section at Reynolds number `re` and angle `alpha`
    /// (rad) from the chord, on ½ρV²c: (CN normal to the chord, towards the upper side; CT
    /// along it, forward). From the polar where it has the angle (linear in α and in Re
    /// between the tabulated ones, Re clamped outside), continued beyond its angles as the flat
    /// plate in cross flow grows. `None` for the flat plate, whose separated section is that
    /// cross flow alone, CN = 1.98 sin α, CT = 0 (DeLaurier's separated branch).
    pub fn separated(&self, re: f64, alpha: f64) -> Option<(f64, f64)> {
        let f = &self.chord_forces;
        if f.is_empty() {
            return None;
        }
        let (i, j, w) = bracket(f.len(), |k| f[k].re, re);
        let (a, b) = (f[i].at(alpha), f[j].at(alpha));
        Some((a.0 + w * (b.0 - a.0), a.1 + w * (b.1 - a.1)))
    }

    /// Tabulated Reynolds numbers (empty for the flat plate, whose friction is a formula).
    pub fn reynolds_numbers(&self) -> Vec<f64> {
        match &self.kind {
            SectionKind::Table(cs) => cs.iter().map(|c| c.re).collect(),
            SectionKind::FlatPlate => Vec::new(),
        }
    }
}

/// [`SectionModel::at`] for the strip loop, which looks the section up once per strip and
/// evaluation: per table interval the row at its start and the constants' slopes in Re are
/// stored, so a lookup is one product per constant instead of a division (on the strip's
/// critical path) and a difference. The same constants as [`SectionModel::at`] up to rounding.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionLookup {
    model: SectionModel,
    /// Per table interval: its first Re, the constants there and their slopes d/dRe
    /// (lift slope, zero-lift angle, cd0, cm_ac, stall_max, stall_min).
    intervals: Vec<(f64, [f64; 6], [f64; 6])>,
}

impl SectionModel {
    /// This model prepared for many lookups ([`SectionLookup`]).
    pub fn lookup(&self) -> SectionLookup {
        let values = |c: &SectionConstants| {
            [
                c.lift_slope,
                c.zero_lift_angle,
                c.cd0,
                c.cm_ac,
                c.stall_max,
                c.stall_min,
            ]
        };
        let intervals = match &self.kind {
            SectionKind::Table(cs) => cs
                .windows(2)
                .map(|w| {
                    let (a, b) = (values(&w[0]), values(&w[1]));
                    let d = w[1].re - w[0].re;
                    (w[0].re, a, std::array::from_fn(|k| (b[k] - a[k]) / d))
                })
                .collect(),
            SectionKind::FlatPlate => Vec::new(),
        };
        SectionLookup {
            model: self.clone(),
            intervals,
        }
    }
}

impl SectionLookup {
    /// The section constants at Reynolds number `re` (linear in Re, clamped outside).
    #[inline(always)]
    pub fn at(&self, re: f64) -> SectionConstants {
        let SectionKind::Table(cs) = &self.model.kind else {
            return self.model.at(re);
        };
        let n = self.intervals.len();
        // As `bracket`: the end rows exactly outside the table (n = 0: the one row), NaN
        // constants for a NaN.
        if n == 0 || re <= cs[0].re {
            return SectionConstants { re, ..cs[0] };
        }
        if re >= cs[n].re {
            return SectionConstants { re, ..cs[n] };
        }
        let mut i = 0;
        while i + 1 < n && self.intervals[i + 1].0 < re {
            i += 1;
        }
        let (re0, v, s) = &self.intervals[i];
        let dre = re - re0;
        let l = |k: usize| v[k] + dre * s[k];
        SectionConstants {
            re,
            lift_slope: l(0),
            zero_lift_angle: l(1),
            cd0: l(2),
            cm_ac: l(3),
            stall_max: l(4),
            stall_min: l(5),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows of the reference summary for one tool: (Re, column → value).
    fn reference_summary(tool: &str) -> Vec<std::collections::HashMap<String, String>> {
        let text = std::fs::read_to_string(reference_dir().join("polar/clarky_polar_summary.csv"))
            .expect("reference polar summary");
        let mut lines = text.lines();
        let head: Vec<String> = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_string)
            .collect();
        lines
            .filter(|l| l.starts_with(tool))
            .map(|l| {
                head.iter()
                    .cloned()
                    .zip(l.split(',').map(str::to_string))
                    .collect()
            })
            .collect()
    }

    /// The repository's reference data (`tests/reference/`, see its README).
    fn reference_dir() -> std::path::PathBuf {
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/reference"
        ))
        .to_path_buf()
    }

    #[test]
    fn shipped_table_reproduces_reference_polar_rows() {
        // The shipped file must be the NeuralFoil table: compare every row at test time.
        let t = PolarTable::clark_y().unwrap();
        let text =
            std::fs::read_to_string(reference_dir().join("polar/clarky_polar_neuralfoil.csv"))
                .unwrap();
        let mut n = 0;
        for l in text.lines().skip(1) {
            let f: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            let c = t.coefficients(f[1].to_radians(), f[0]);
            assert!((c.cl - f[2]).abs() < 1e-5 && (c.cd - f[3]).abs() < 1e-5);
            assert!((c.cm - f[4]).abs() < 1e-5);
            n += 1;
        }
        assert_eq!(n, 183);
    }

    #[test]
    fn lookup_is_the_section_model() {
        // The strip loop's lookup against `SectionModel::at` (another formula for the same
        // interpolation: weights vs slopes): equal to rounding inside the table, the end rows
        // exactly outside it, NaN for NaN.
        let s = SectionModel::clark_y().unwrap();
        let lookup = s.lookup();
        let res = s.reynolds_numbers();
        let (lo, hi) = (res[0], res[res.len() - 1]);
        for k in 0..=200 {
            let re = lo * 0.5 + (hi * 1.5 - lo * 0.5) * k as f64 / 200.0;
            let (a, b) = (s.at(re), lookup.at(re));
            for (x, y) in [
                (a.lift_slope, b.lift_slope),
                (a.zero_lift_angle, b.zero_lift_angle),
                (a.cd0, b.cd0),
                (a.cm_ac, b.cm_ac),
                (a.stall_max, b.stall_max),
                (a.stall_min, b.stall_min),
            ] {
                assert!(
                    (x - y).abs() <= 1e-13 * x.abs().max(1e-3),
                    "Re {re}: {x} vs {y}"
                );
            }
            if re <= lo || re >= hi {
                assert_eq!(a, b, "Re {re}");
            }
        }
        assert!(lookup.at(f64::NAN).lift_slope.is_nan());
    }

    #[test]
    fn interpolation_is_linear_and_clamped() {
        let t = PolarTable::parse(
            "# test\nRe,alpha_deg,CL,CD,CM_c4\n1e4,0,0,0.1,0\n1e4,10,1,0.2,0\n\
             2e4,0,0.2,0.1,0\n2e4,10,1.2,0.2,0\n",
        )
        .unwrap();
        let a5 = 5f64.to_radians();
        assert!((t.coefficients(a5, 1e4).cl - 0.5).abs() < 1e-12);
        assert!((t.coefficients(a5, 1.5e4).cl - 0.6).abs() < 1e-12);
        // Clamped in Re and in angle.
        assert!((t.coefficients(a5, 1e6).cl - 0.7).abs() < 1e-12);
        assert!((t.coefficients(1.0, 1e3).cl - 1.0).abs() < 1e-12);
    }

    #[test]
    fn malformed_files_give_errors_that_say_what_to_fix() {
        let e = PolarTable::load(Path::new("/nonexistent/polar.csv")).unwrap_err();
        assert!(e.contains("cannot read") && e.contains("flatPlate"), "{e}");
        let e = PolarTable::parse("Re,alpha,CL\n").unwrap_err();
        assert!(e.contains("line 1") && e.contains("header"), "{e}");
        let e = PolarTable::parse("Re,alpha_deg,CL,CD,CM_c4\n4e4,1,0.1,x,0\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("CD"), "{e}");
        let e = PolarTable::parse("Re,alpha_deg,CL,CD,CM_c4\n4e4,1,0.1,0.1\n").unwrap_err();
        assert!(e.contains("5 fields"), "{e}");
        let e =
            PolarTable::parse("Re,alpha_deg,CL,CD,CM_c4\n4e4,1,0,0,0\n4e4,0,0,0,0\n").unwrap_err();
        assert!(e.contains("increase"), "{e}");
        let t = PolarTable::parse("Re,alpha_deg,CL,CD,CM_c4\n4e4,0,0,0,0\n4e4,1,0.1,0,0\n");
        let e = SectionModel::from_table(&t.unwrap()).unwrap_err();
        assert!(e.contains("fewer than 3"), "{e}");
    }

    #[test]
    fn derived_constants_agree_with_reference_summary() {
        // Independent: the summary was computed by the reference script from the same tool;
        // its lift slope / α0 use other windows (0..6, 2..8 deg), so ours (−2..6 deg) must lie
        // between them; CD_min must match exactly; the stall angle of the first CL peak too.
        let s = SectionModel::clark_y().unwrap();
        for row in reference_summary("neuralfoil") {
            let re: f64 = row["Re"].parse().unwrap();
            let c = s.at(re);
            let g = |k: &str| row[k].parse::<f64>().unwrap();
            let (a1, a2) = (g("CLalpha_per_rad_0to6deg"), g("CLalpha_per_rad_2to8deg"));
            println!(
                "Re {re}: slope {:.3}/rad (ref {a1}, {a2}), alpha_L0 {:.3} deg, cd0 {:.5}, \
                 cm_ac {:.4}, stall {:.1}/{:.1} deg",
                c.lift_slope,
                c.zero_lift_angle.to_degrees(),
                c.cd0,
                c.cm_ac,
                c.stall_min.to_degrees(),
                c.stall_max.to_degrees()
            );
            assert!(c.lift_slope > 0.9 * a1.min(a2) && c.lift_slope < 1.1 * a1.max(a2));
            // α_L0 within 1 deg of the reference's interpolated zero crossing.
            assert!((c.zero_lift_angle.to_degrees() - g("alpha0_deg_interp")).abs() < 1.0);
            // The summary rounds to 5 decimals.
            assert!((c.cd0 - g("CD_min")).abs() < 1e-5);
            assert!((c.stall_max.to_degrees() - g("alpha_stall_deg")).abs() < 1e-9);
            assert!(c.stall_min < c.zero_lift_angle && c.stall_max > c.zero_lift_angle);
        }
    }

    #[test]
    fn thin_airfoil_mean_line_matches_inviscid_panel_solution() {
        // XFOIL's inviscid (Re = 0) zero-lift angle includes thickness, which thin-airfoil
        // theory does not; for a 12 % section the two differ by a few tenths of a degree.
        let s = SectionModel::clark_y().unwrap();
        let inv = s.inviscid();
        let x = &reference_summary("xfoil")
            .into_iter()
            .find(|r| r["Re"] == "0.0")
            .unwrap();
        let a0_ref: f64 = x["alpha0_deg_interp"].parse().unwrap();
        let cm_ref: f64 = x["CM_c4_at_alpha0"].parse().unwrap();
        println!(
            "thin airfoil alpha_L0 {:.3} deg (XFOIL inviscid {a0_ref}), cm_ac {:.4} ({cm_ref})",
            inv.zero_lift_angle.to_degrees(),
            inv.cm_ac
        );
        assert!((inv.zero_lift_angle.to_degrees() - a0_ref).abs() < 0.3);
        assert!((inv.cm_ac - cm_ref).abs() < 0.01);
        // A flat mean line has none: α_L0 = 0 exactly.
        let flat = PolarTable::parse(
            "Re,alpha_deg,CL,CD,CM_c4\n1,0,0,0,0\n1,1,0,0,0\ncamber,0,0\ncamber,1,0\n",
        )
        .unwrap();
        assert_eq!(flat.thin_airfoil(), Some((0.0, 0.0)));
    }

    #[test]
    fn flat_plate_is_symmetric_and_friction_falls_with_reynolds_number() {
        let s = SectionModel::flat_plate();
        let (a, b) = (s.at(4e4), s.at(8e4));
        assert_eq!(a.stall_min, -a.stall_max);
        assert_eq!(a.zero_lift_angle, 0.0);
        assert!(b.cd0 < a.cd0 && a.cd0 > 0.0);
    }
}
