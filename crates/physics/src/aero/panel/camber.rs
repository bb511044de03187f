//! Mean (camber) line of the wing section, on which the vortex lattice lies.

/// Section shape of the lattice's mean surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Camber {
    /// Flat plate (zero camber).
    Flat,
    /// Clark Y mean line from the UIUC/aerosandbox coordinates (`data/clarky.dat` of this
    /// crate, the input of the reference polar `tests/reference/polar/clarky_polar.py`): the average of upper and lower
    /// surfaces at equal chord fraction, as PteraSoftware builds its mean camber line.
    ClarkY,
}

const CLARKY_DAT: &str = include_str!("../../../data/clarky.dat");

impl Camber {
    /// Camber height z_c / c (positive up) at chord fraction `x` in [0, 1].
    pub fn height(&self, x: f64) -> f64 {
        match self {
            Camber::Flat => 0.0,
            Camber::ClarkY => {
                let (upper, lower) = surfaces(CLARKY_DAT);
                0.5 * (interp(&upper, x) + interp(&lower, x))
            }
        }
    }
}

/// Upper and lower surfaces (x ascending) of a Selig-format coordinate file: TE → upper →
/// LE → lower → TE.
/// A surface as (x, z) points, x ascending.
type Surface = Vec<(f64, f64)>;

fn surfaces(dat: &str) -> (Surface, Surface) {
    let pts: Vec<(f64, f64)> = dat
        .lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace().map(str::parse::<f64>);
            match (it.next(), it.next()) {
                (Some(Ok(x)), Some(Ok(z))) => Some((x, z)),
                _ => None,
            }
        })
        .collect();
    let le = pts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let mut upper: Vec<_> = pts[..=le].to_vec();
    upper.reverse();
    let lower = pts[le..].to_vec();
    (upper, lower)
}

/// Linear interpolation in a table with ascending x, clamped at the ends.
fn interp(t: &[(f64, f64)], x: f64) -> f64 {
    if x <= t[0].0 {
        return t[0].1;
    }
    for w in t.windows(2) {
        let ((x0, z0), (x1, z1)) = (w[0], w[1]);
        if x <= x1 {
            return if x1 > x0 {
                z0 + (z1 - z0) * (x - x0) / (x1 - x0)
            } else {
                z1
            };
        }
    }
    t[t.len() - 1].1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clarky_mean_line_has_its_known_shape() {
        // Clark Y: maximum camber ≈ 3.4–3.6 % near 40 % chord (its lower surface is nearly
        // flat from 30 % aft, so the mean line is about half the 11.7 % thickness there).
        let c = Camber::ClarkY;
        let (imax, zmax) = (0..=100)
            .map(|i| (i, c.height(i as f64 / 100.0)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!((0.03..0.04).contains(&zmax), "max camber {zmax}");
        assert!((30..=50).contains(&imax), "at {imax} %");
        assert!(c.height(0.0).abs() < 1e-9 && c.height(1.0).abs() < 2e-3);
        assert_eq!(Camber::Flat.height(0.4), 0.0);
    }
}
