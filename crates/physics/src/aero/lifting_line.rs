//! Lift slope of a flat rectangular wing by Weissinger's ¾-chord lifting line (the
//! "L-method": J. Weissinger, *The lift distribution of swept-back wings*, NACA TM 1120, 1947).
//!
//! The strip theory needs the wing's lift slope to set its finite-span factor κ (S3). Prandtl's
//! lifting line gives the elliptic wing's 2π·A/(A + 2), which for a rectangular wing of aspect
//! ratio 5 is 12 % above what lifting-surface methods give: the rectangular wing loses lift at
//! its tips, and at this aspect ratio the chordwise extent of the wing matters too. Weissinger's
//! method keeps the lifting line's single spanwise row of horseshoe vortices but puts the bound
//! vortex at the quarter chord and enforces the flow tangency at the three-quarter chord, which
//! gives the exact 2-D lift slope 2π and most of the lifting-surface correction of a finite wing
//! (`tests/strip_theory.rs` compares it with two steady vortex-lattice solutions of the same wing,
//! `tests/reference/ptera/steady_ref.csv` and `tests/reference/sharpy/`).
//!
//! Frame: x downstream, y to starboard, z up; the wing lies in the plane z = 0 with its quarter
//! chord on the y-axis, span b from −b/2 to b/2, chord c. Lengths are in chords (the result
//! depends on the aspect ratio alone).

use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;

/// Horseshoe vortices per half wing. Their edges are at y = (b/2)·sin(πk/2n), dense at the tip
/// where the loading falls to zero like a square root, and the tangency points halfway between
/// in that angle (not in y), which removes the tip's first-order discretization error: the
/// lift slope is then converged to six digits with 32 vortices (unit test
/// `converged_in_the_number_of_vortices`).
const VORTICES: usize = 32;

/// Lift slope dCL/dα (per rad) of a flat rectangular wing of aspect ratio `aspect_ratio` = b/c,
/// small angles, incompressible, by Weissinger's ¾-chord method.
pub fn rectangular_lift_slope(aspect_ratio: f64) -> f64 {
    Solution::new(aspect_ratio, VORTICES).lift_slope()
}

/// Lifting-surface factor η of a rectangular wing of aspect ratio A = `aspect_ratio`: the factor
/// on a flat section's lift slope 2π that, with Prandtl's induced angle for the reduced slope,
/// gives Weissinger's lift slope a_W:
///
/// ```text
/// a_W = η·2π · πA / (πA + η·2π),   i.e.   1/(η·2π) = 1/a_W − 1/(πA)
/// ```
///
/// Splitting the reduction so, rather than into an induced angle alone, keeps the induced
/// drag at Prandtl's CL²/(πA) whatever η is, which is what the steady vortex lattices of this
/// wing give (span efficiency 1.00-1.01: `tests/reference/ptera/steady_ref.csv`,
/// `tests/reference/sharpy/`): the rectangular wing's lower lift slope comes mostly from its
/// chordwise loading (a lifting-surface effect), not from more downwash. 1 for A → ∞.
pub fn lifting_surface_factor(aspect_ratio: f64) -> f64 {
    RectangularWing::new(aspect_ratio).lifting_surface_factor()
}

/// Spanwise loading of the rectangular wing at uniform incidence, as the share of each of
/// `strips` equal strips from root to tip of a half wing ([`RectangularWing::shares`]).
pub fn rectangular_strip_loading(aspect_ratio: f64, strips: usize) -> Vec<f64> {
    RectangularWing::new(aspect_ratio).shares(strips)
}

/// Weissinger's solution of one rectangular wing, solved once: its lift slope, lifting-surface
/// factor and strip shares all read it.
pub struct RectangularWing(Solution);

impl RectangularWing {
    /// The solution for aspect ratio `aspect_ratio`.
    pub fn new(aspect_ratio: f64) -> Self {
        Self(Solution::new(aspect_ratio, VORTICES))
    }

    /// The lifting-surface factor η ([`lifting_surface_factor`]).
    pub fn lifting_surface_factor(&self) -> f64 {
        let (a, a_w) = (self.0.aspect_ratio, self.0.lift_slope());
        1.0 / (2.0 * PI * (1.0 / a_w - 1.0 / (PI * a)))
    }

    /// The share of each of `strips` equal strips from root to tip of a half wing: the mean
    /// circulation over the strip's width divided by the mean over the half span (so the
    /// shares average to 1, and a strip theory weighted by them keeps the wing's lift at
    /// uniform incidence). They fall towards the tip, where the loading drops to zero.
    pub fn shares(&self, strips: usize) -> Vec<f64> {
        let sol = &self.0;
        let half_span = 0.5 * sol.aspect_ratio;
        // ∫ Γ dy from the root to y: Γ is constant over each horseshoe.
        let integral = |y: f64| -> f64 {
            (0..sol.gamma.len())
                .map(|k| {
                    let (a, b) = (sol.edges[k], sol.edges[k + 1].min(y));
                    if b > a {
                        sol.gamma[k] * (b - a)
                    } else {
                        0.0
                    }
                })
                .sum()
        };
        let total = integral(half_span);
        (0..strips)
            .map(|j| {
                let (a, b) = (j as f64 / strips as f64, (j + 1) as f64 / strips as f64);
                (integral(b * half_span) - integral(a * half_span)) / total * strips as f64
            })
            .collect()
    }

    /// η and the shares of `strips` strips, from the one solution.
    pub fn factor_and_shares(&self, strips: usize) -> (f64, Vec<f64>) {
        (self.lifting_surface_factor(), self.shares(strips))
    }
}

/// Weissinger's solution for the flat rectangular wing at unit incidence and unit speed, in
/// chords: horseshoe edges of the starboard half and each horseshoe's circulation.
struct Solution {
    aspect_ratio: f64,
    edges: Vec<f64>,
    gamma: DVector<f64>,
}

impl Solution {
    /// The solution with `n` vortices per half wing.
    fn new(aspect_ratio: f64, n: usize) -> Self {
        let half_span = 0.5 * aspect_ratio; // in chords
                                            // Edges of the horseshoes on the starboard half, root to tip, cosine-spaced.
        let edges: Vec<f64> = (0..=n)
            .map(|k| half_span * (0.5 * PI * k as f64 / n as f64).sin())
            .collect();
        // Tangency at the ¾-chord point of each horseshoe of the starboard half (the port half
        // is the mirror image in symmetric flight): influence of every horseshoe and its
        // mirror image, the downwash per unit circulation.
        let downwash = DMatrix::from_fn(n, n, |i, k| {
            let y = half_span * (0.5 * PI * (i as f64 + 0.5) / n as f64).sin();
            let p = Vector3::new(0.5, y, 0.0);
            let (y1, y2) = (edges[k], edges[k + 1]);
            -(horseshoe(&p, y1, y2) + horseshoe(&p, -y2, -y1)).z
        });
        // Unit free stream at α = 1 (linearised): downwash 1 at every control point.
        let gamma = downwash
            .lu()
            .solve(&DVector::from_element(n, 1.0))
            .expect("the horseshoe influence matrix of a flat wing is regular");
        Self {
            aspect_ratio,
            edges,
            gamma,
        }
    }

    /// dCL/dα: L = ρU·ΣΓΔy over both halves, CL = L / (½ρU²·b·c) with U = 1, c = 1.
    fn lift_slope(&self) -> f64 {
        let lift: f64 = (0..self.gamma.len())
            .map(|k| self.gamma[k] * (self.edges[k + 1] - self.edges[k]))
            .sum();
        2.0 * 2.0 * lift / self.aspect_ratio
    }
}

/// Velocity at `p` of a horseshoe vortex of unit circulation: bound leg on the y-axis (the
/// quarter chord) from y1 to y2 and pointing to +y, trailing legs from its ends to x = +∞.
/// In a stream along +x that circulation lifts (ρV × Γ along +z) and induces downwash behind
/// the bound leg.
fn horseshoe(p: &Vector3<f64>, y1: f64, y2: f64) -> Vector3<f64> {
    let (a, b) = (Vector3::new(0.0, y1, 0.0), Vector3::new(0.0, y2, 0.0));
    // Circulation sense: from +∞ into a, a → b, b → +∞.
    segment(p, &a, &b) + trailing(p, &b) - trailing(p, &a)
}

/// Velocity at `p` of a straight vortex segment of unit circulation from `a` to `b`
/// (Biot–Savart; zero on the segment's line).
fn segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let (r1, r2) = (p - a, p - b);
    let cross = r1.cross(&r2);
    let c2 = cross.norm_squared();
    if c2 < 1e-24 {
        return Vector3::zeros();
    }
    cross * ((b - a).dot(&(r1 / r1.norm() - r2 / r2.norm())) / (4.0 * PI * c2))
}

/// Velocity at `p` of a semi-infinite vortex of unit circulation from `a` to x = +∞.
fn trailing(p: &Vector3<f64>, a: &Vector3<f64>) -> Vector3<f64> {
    let r = p - a;
    let d = Vector3::x();
    let cross = d.cross(&r);
    let c2 = cross.norm_squared();
    if c2 < 1e-24 {
        return Vector3::zeros();
    }
    cross * ((1.0 + d.dot(&r) / r.norm()) / (4.0 * PI * c2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_d_limit_is_thin_airfoil_theory() {
        // Tangency at ¾ chord with the bound vortex at ¼ chord is exact for the 2-D flat plate.
        let slope = rectangular_lift_slope(1e5);
        assert!((slope / (2.0 * PI) - 1.0).abs() < 1e-3, "{slope}");
    }

    #[test]
    fn below_the_elliptic_wing_and_rising_with_aspect_ratio() {
        // A rectangular wing lifts less than the elliptic one of the same aspect ratio
        // (Glauert's τ > 0), and more the larger its aspect ratio.
        let mut last = 0.0;
        for a in [1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 20.0] {
            let slope = rectangular_lift_slope(a);
            assert!(slope < 2.0 * PI * a / (a + 2.0), "A = {a}: {slope}");
            assert!(slope > last);
            last = slope;
        }
    }
    #[test]
    fn converged_in_the_number_of_vortices() {
        for a in [3.0, 5.0, 7.5] {
            let slope = |n| Solution::new(a, n).lift_slope();
            let (coarse, fine) = (slope(VORTICES), slope(4 * VORTICES));
            assert!(
                (coarse / fine - 1.0).abs() < 1e-6,
                "A = {a}: {coarse} vs {fine}"
            );
        }
    }

    #[test]
    fn lifting_surface_factor_reproduces_the_slope() {
        for a in [2.0, 5.0, 7.5, 20.0] {
            let eta = lifting_surface_factor(a);
            let section = eta * 2.0 * PI;
            let slope = section * PI * a / (PI * a + section);
            assert!((slope / rectangular_lift_slope(a) - 1.0).abs() < 1e-12);
            assert!(eta > 0.0 && eta < 1.0, "A = {a}: η = {eta}");
        }
    }

    #[test]
    fn strip_loading_averages_to_one_and_falls_to_the_tip() {
        let shares = rectangular_strip_loading(5.0, 20);
        println!(
            "A = 5: a_W {:.4} /rad, η {:.4}, shares root {:.4} ... tip {:.4}",
            rectangular_lift_slope(5.0),
            lifting_surface_factor(5.0),
            shares[0],
            shares[19]
        );
        let mean = shares.iter().sum::<f64>() / 20.0;
        assert!((mean - 1.0).abs() < 1e-12, "{mean}");
        assert!(shares.windows(2).all(|w| w[1] < w[0]), "{shares:?}");
        assert!(shares[19] < 0.8 && shares[0] > 1.0, "{shares:?}");
    }
}
