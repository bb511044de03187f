//! PteraSoftware reference histories (`tests/reference/ptera/`, see `tests/reference/README.md`),
//! read at run time.
//!
//! Include from an example with `#[path = "support/ptera.rs"] mod ptera;`.
#![allow(dead_code)] // each example uses part of the API

use animalopter::aero::strip::first_harmonic;
use std::ops::Range;
use std::path::PathBuf;

/// The reference folder `tests/reference/ptera/`.
pub fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/ptera")
}

/// One PteraSoftware run: time (s), CL and CD (S = 0.032 m², both wings) per step.
pub struct History {
    pub file: String,
    pub t: Vec<f64>,
    pub cl: Vec<f64>,
    pub cd: Vec<f64>,
}

impl History {
    /// Reads `file` from [`dir`]; `None` (with a note on stderr) if it is not there.
    pub fn load(file: &str) -> Option<Self> {
        let path = dir().join(file);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("note: {}: {e}; PteraSoftware data left out", path.display());
                return None;
            }
        };
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next()?.split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n);
        let (it, icl, icd) = (col("t_s")?, col("CL")?, col("CD")?);
        let mut h = Self {
            file: file.to_string(),
            t: Vec::new(),
            cl: Vec::new(),
            cd: Vec::new(),
        };
        for l in lines.filter(|l| !l.trim().is_empty()) {
            let r: Vec<f64> = l
                .split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect();
            h.t.push(r[it]);
            h.cl.push(r[icl]);
            h.cd.push(r[icd]);
        }
        (h.t.len() > 2).then_some(h)
    }

    /// Indices of the last complete cycle of `period` (s), both end points: PteraSoftware's
    /// time step is uniform (read from the `t_s` column).
    pub fn last_cycle(&self, period: f64) -> Range<usize> {
        let n = (period / (self.t[1] - self.t[0])).round() as usize;
        self.t.len() - 1 - n..self.t.len()
    }

    /// CD after the README's 5-point median filter against isolated wake-vortex spikes.
    pub fn cd_median5(&self) -> Vec<f64> {
        let cd = &self.cd;
        (0..cd.len())
            .map(|i| {
                let mut w = cd[i.saturating_sub(2)..(i + 3).min(cd.len())].to_vec();
                w.sort_by(f64::total_cmp);
                w[w.len() / 2]
            })
            .collect()
    }

    /// Last cycle statistics (one end point, the samples being periodic): CL mean, CD mean
    /// (median-filtered), CL first-harmonic amplitude at frequency `1/period`.
    pub fn last_cycle_stats(&self, period: f64) -> [f64; 3] {
        let r = self.last_cycle(period);
        let r = r.start..r.end - 1;
        let n = r.len() as f64;
        let omega = 2.0 * std::f64::consts::PI / period;
        let (m, (re, im)) = first_harmonic(&self.t[r.clone()], &self.cl[r.clone()], omega);
        let cd_mean = self.cd_median5()[r].iter().sum::<f64>() / n;
        [m, cd_mean, re.hypot(im)]
    }
}
