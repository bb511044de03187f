//! Induced velocity of straight vortex segments (Biot–Savart law) with a viscous core.
//!
//! A segment from `a` to `b` of circulation Γ induces at `p`
//!
//! ```text
//! v = Γ/(4π) · (r1 × r2) · (|r1| + |r2|)(|r1||r2| − r1·r2) / (|r1||r2| (|r1 × r2|² + r_c² |r0|²)),
//! r1 = p − a,  r2 = p − b,  r0 = b − a,
//! ```
//!
//! the classical straight-filament formula (Katz & Plotkin, Eq. 10.115) regularised with the
//! core model of Nguyen et al. (2016) as PteraSoftware uses it: the term `r_c²|r0|²` in the
//! denominator makes the velocity go smoothly to zero on the filament instead of diverging,
//! with `r_c` the core radius. Wake cores grow with age (Ramasamy & Leishman, Lamb–Oseen with
//! Squire's turbulent viscosity, see [`CoreModel`]). Every segment gets at least a numerical
//! core of `ε^{1/4} |r0|` so that points on a filament (a load point at a leg centre) give
//! exactly zero rather than 0/0.
//!
//! Layout: structure of arrays, so that the inner loop over evaluation points (the segment
//! held fixed) compiles to packed SIMD arithmetic without reductions.

use multiversion::multiversion;

/// Floor of the core radius as a fraction of the segment length: ε^{1/4}. It balances the
/// bias a core puts on close, legitimate evaluations (≈ fraction²) against round-off at
/// points meant to lie on the filament (≈ ε / fraction²).
const CORE_FLOOR_FRACTION: f64 = 1.220_703_125e-4; // f64::EPSILON^(1/4)

/// Growth law of a wake vortex core: `r_c² = r_c0² + 4 λ (ν + a_s |Γ|) t` with Lamb's
/// constant λ = 1.25643 (Lamb–Oseen vortex), kinematic viscosity ν, Squire's parameter a_s
/// (turbulent viscosity ∝ |Γ|) and the age t of the filament. Bound filaments have t = 0.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CoreModel {
    /// Initial core radius r_c0 of wake filaments (m).
    pub initial_radius: f64,
    /// Kinematic viscosity ν (m²/s).
    pub viscosity: f64,
    /// Squire's parameter a_s (–). PteraSoftware uses 1e-4 (Ananthan & Leishman, 2004).
    pub squire: f64,
}

impl CoreModel {
    /// Lamb's constant of the Lamb–Oseen vortex core growth.
    pub const LAMB: f64 = 1.25643;

    /// Core radius squared (m²) of a wake filament of age `age` (s) and circulation
    /// magnitude `gamma_abs` (m²/s).
    pub fn radius_sq(&self, age: f64, gamma_abs: f64) -> f64 {
        self.initial_radius * self.initial_radius
            + 4.0 * Self::LAMB * (self.viscosity + self.squire * gamma_abs) * age
    }
}

/// A set of straight vortex segments, structure of arrays.
#[derive(Clone, Debug, Default)]
pub struct Segments {
    ax: Vec<f64>,
    ay: Vec<f64>,
    az: Vec<f64>,
    bx: Vec<f64>,
    by: Vec<f64>,
    bz: Vec<f64>,
    /// Γ / 4π.
    g: Vec<f64>,
    /// r_c² |r0|².
    c2: Vec<f64>,
    /// A second filament on the same line (a ring edge shared by two rings of different
    /// cores, as PteraSoftware sums them): its Γ / 4π (0 if none) ...
    g2: Vec<f64>,
    /// ... and its r_c² |r0|². The geometric part of the kernel is computed once for both.
    c2b: Vec<f64>,
}

impl Segments {
    /// Empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.g.len()
    }

    /// True when there is no segment.
    pub fn is_empty(&self) -> bool {
        self.g.is_empty()
    }

    /// Remove all segments, keeping the allocations.
    pub fn clear(&mut self) {
        for v in [
            &mut self.ax,
            &mut self.ay,
            &mut self.az,
            &mut self.bx,
            &mut self.by,
            &mut self.bz,
            &mut self.g,
            &mut self.c2,
            &mut self.g2,
            &mut self.c2b,
        ] {
            v.clear();
        }
    }

    /// Add the segment `a → b` of circulation `gamma` (m²/s) and core radius squared
    /// `core_sq` (m², raised to the numerical floor). Segments with zero circulation are
    /// skipped: they induce nothing.
    pub fn push(&mut self, a: [f64; 3], b: [f64; 3], gamma: f64, core_sq: f64) {
        self.push_pair(a, b, (gamma, core_sq), (0.0, core_sq));
    }

    /// Add two coincident segments `a → b` with circulations and core radii squared
    /// `(gamma, core_sq)` and `(gamma2, core_sq2)` (m²/s, m²): exactly the sum of the two,
    /// at the cost of one (a shared ring edge whose rings have different cores).
    pub fn push_pair(
        &mut self,
        a: [f64; 3],
        b: [f64; 3],
        (gamma, core_sq): (f64, f64),
        (gamma2, core_sq2): (f64, f64),
    ) {
        if gamma == 0.0 && gamma2 == 0.0 {
            return;
        }
        let r0 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l2 = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
        if l2 == 0.0 {
            return;
        }
        let floor = CORE_FLOOR_FRACTION * CORE_FLOOR_FRACTION * l2;
        self.ax.push(a[0]);
        self.ay.push(a[1]);
        self.az.push(a[2]);
        self.bx.push(b[0]);
        self.by.push(b[1]);
        self.bz.push(b[2]);
        self.g.push(gamma / (4.0 * std::f64::consts::PI));
        self.c2.push(core_sq.max(floor) * l2);
        self.g2.push(gamma2 / (4.0 * std::f64::consts::PI));
        self.c2b.push(core_sq2.max(floor) * l2);
    }

    /// Append the mirror images in the plane y = 0 of all segments present: the image of a
    /// filament under a reflection carries the opposite circulation (a reflection reverses
    /// the sense of rotation), so that image + original satisfy v_y = 0 on the plane.
    pub fn append_mirror_images(&mut self) {
        let n = self.len();
        for i in 0..n {
            self.ax.push(self.ax[i]);
            self.ay.push(-self.ay[i]);
            self.az.push(self.az[i]);
            self.bx.push(self.bx[i]);
            self.by.push(-self.by[i]);
            self.bz.push(self.bz[i]);
            self.g.push(-self.g[i]);
            self.c2.push(self.c2[i]);
            self.g2.push(-self.g2[i]);
            self.c2b.push(self.c2b[i]);
        }
    }

    /// End points of segment `i`.
    pub fn ends(&self, i: usize) -> ([f64; 3], [f64; 3]) {
        (
            [self.ax[i], self.ay[i], self.az[i]],
            [self.bx[i], self.by[i], self.bz[i]],
        )
    }

    /// Circulation Γ of segment `i` (m²/s).
    pub fn circulation(&self, i: usize) -> f64 {
        4.0 * std::f64::consts::PI * (self.g[i] + self.g2[i])
    }

    /// The segments in the order `order`.
    pub fn permuted(&self, order: &[usize]) -> Self {
        let p = |v: &[f64]| order.iter().map(|&i| v[i]).collect::<Vec<_>>();
        Self {
            ax: p(&self.ax),
            ay: p(&self.ay),
            az: p(&self.az),
            bx: p(&self.bx),
            by: p(&self.by),
            bz: p(&self.bz),
            g: p(&self.g),
            c2: p(&self.c2),
            g2: p(&self.g2),
            c2b: p(&self.c2b),
        }
    }

    /// Total circulation-weighted vector Σ Γ (b − a) (m³/s): zero for any set of closed
    /// vortex loops, whatever their strengths, so a direct check of the topology of the
    /// assembled filaments.
    pub fn circulation_moment(&self) -> [f64; 3] {
        let mut s = [0.0; 3];
        let k = 4.0 * std::f64::consts::PI;
        for i in 0..self.len() {
            let g = k * (self.g[i] + self.g2[i]);
            s[0] += g * (self.bx[i] - self.ax[i]);
            s[1] += g * (self.by[i] - self.ay[i]);
            s[2] += g * (self.bz[i] - self.az[i]);
        }
        s
    }
}

/// Evaluation points and their accumulated velocities, structure of arrays.
#[derive(Clone, Debug, Default)]
pub struct Field {
    /// Point coordinates (m).
    pub x: Vec<f64>,
    /// Point coordinates (m).
    pub y: Vec<f64>,
    /// Point coordinates (m).
    pub z: Vec<f64>,
    /// Accumulated velocity (m/s).
    pub u: Vec<f64>,
    /// Accumulated velocity (m/s).
    pub v: Vec<f64>,
    /// Accumulated velocity (m/s).
    pub w: Vec<f64>,
}

impl Field {
    /// Remove all points.
    pub fn clear(&mut self) {
        for a in [
            &mut self.x,
            &mut self.y,
            &mut self.z,
            &mut self.u,
            &mut self.v,
            &mut self.w,
        ] {
            a.clear();
        }
    }

    /// Add a point with zero velocity; returns its index.
    pub fn push(&mut self, p: [f64; 3]) -> usize {
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.z.push(p[2]);
        self.u.push(0.0);
        self.v.push(0.0);
        self.w.push(0.0);
        self.x.len() - 1
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there is no point.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Velocity at point `i`.
    pub fn velocity(&self, i: usize) -> [f64; 3] {
        [self.u[i], self.v[i], self.w[i]]
    }

    /// Add the velocity induced by `seg` at every point, using `threads` threads (≥ 1).
    pub fn add_induced(&mut self, seg: &Segments, threads: usize) {
        let n = self.len();
        if n == 0 || seg.is_empty() {
            return;
        }
        let threads = threads.max(1).min(n.div_ceil(64));
        if threads == 1 {
            induce(
                seg,
                &self.x,
                &self.y,
                &self.z,
                &mut self.u,
                &mut self.v,
                &mut self.w,
            );
            return;
        }
        let chunk = n.div_ceil(threads);
        std::thread::scope(|s| {
            let it = self
                .x
                .chunks(chunk)
                .zip(self.y.chunks(chunk))
                .zip(self.z.chunks(chunk))
                .zip(self.u.chunks_mut(chunk))
                .zip(self.v.chunks_mut(chunk))
                .zip(self.w.chunks_mut(chunk));
            for (((((x, y), z), u), v), w) in it {
                s.spawn(move || induce(seg, x, y, z, u, v, w));
            }
        });
    }
}

/// Points per cache block: six arrays of this many f64 stay in L1 while the segments stream.
const BLOCK: usize = 256;

/// Kernel: add the velocity induced by all segments at the points (x, y, z) to (u, v, w).
fn induce(
    seg: &Segments,
    x: &[f64],
    y: &[f64],
    z: &[f64],
    u: &mut [f64],
    v: &mut [f64],
    w: &mut [f64],
) {
    let n = x.len();
    let mut start = 0;
    while start < n {
        let end = (start + BLOCK).min(n);
        let r = start..end;
        induce_block(
            seg,
            &[(0, seg.len())],
            (&x[r.clone()], &y[r.clone()], &z[r.clone()]),
            (&mut u[r.clone()], &mut v[r.clone()], &mut w[r]),
        );
        start = end;
    }
}

/// Kernel on one block of points (a few hundred at most, so they stay in L1) and the
/// segments in the index ranges `ranges`, compiled for each vector width of x86-64 and chosen
/// at run time from the CPU's features: AVX-512 (8 lanes), AVX2 with FMA (4), else the SSE2
/// baseline every x86-64 CPU has (2). The points are the vector lanes and each accumulates its
/// segments in the same order on every path; Rust never fuses a multiply and an add, so every
/// path gives the same bits (unit test below).
#[multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+fma"))]
pub(crate) fn induce_block(
    seg: &Segments,
    ranges: &[(usize, usize)],
    xyz: (&[f64], &[f64], &[f64]),
    uvw: (&mut [f64], &mut [f64], &mut [f64]),
) {
    induce_block_baseline(seg, ranges, xyz, uvw)
}

/// [`induce_block`]'s body, inlined into each of its versions (called directly: the baseline).
#[inline(always)]
pub(crate) fn induce_block_baseline(
    seg: &Segments,
    ranges: &[(usize, usize)],
    (x, y, z): (&[f64], &[f64], &[f64]),
    (u, v, w): (&mut [f64], &mut [f64], &mut [f64]),
) {
    let m = x.len();
    let (y, z) = (&y[..m], &z[..m]);
    let (u, v, w) = (&mut u[..m], &mut v[..m], &mut w[..m]);
    for &(s, e) in ranges {
        // The range's arrays sliced once: no bounds check per segment.
        let (ax, ay, az) = (&seg.ax[s..e], &seg.ay[s..e], &seg.az[s..e]);
        let (bx, by, bz) = (&seg.bx[s..e], &seg.by[s..e], &seg.bz[s..e]);
        let (gs, c2s, g2s, c2bs) = (&seg.g[s..e], &seg.c2[s..e], &seg.g2[s..e], &seg.c2b[s..e]);
        for e in 0..ax.len() {
            let (ax, ay, az) = (ax[e], ay[e], az[e]);
            let (bx, by, bz) = (bx[e], by[e], bz[e]);
            let (g, c2) = (gs[e], c2s[e]);
            let (g2, c2b) = (g2s[e], c2bs[e]);
            for k in 0..m {
                let (r1x, r1y, r1z) = (x[k] - ax, y[k] - ay, z[k] - az);
                let (r2x, r2y, r2z) = (x[k] - bx, y[k] - by, z[k] - bz);
                let cx = r1y * r2z - r1z * r2y;
                let cy = r1z * r2x - r1x * r2z;
                let cz = r1x * r2y - r1y * r2x;
                let cross2 = cx * cx + cy * cy + cz * cz;
                let r1 = (r1x * r1x + r1y * r1y + r1z * r1z).sqrt();
                let r2 = (r2x * r2x + r2y * r2y + r2z * r2z).sqrt();
                let r12 = r1 * r2;
                let dot = r1x * r2x + r1y * r2y + r1z * r2z;
                // On a vertex r12 = 0 and the numerator vanishes with it: the tiny addend
                // turns 0/0 into 0 without a branch, keeping the loop vectorised.
                // Both filaments on this line share the geometry; one division for the two:
                // g/d1 + g2/d2 = (g d2 + g2 d1) / (d1 d2).
                let (d1, d2) = (cross2 + c2, cross2 + c2b);
                let f = (r1 + r2) * (r12 - dot) * (g * d2 + g2 * d1)
                    / (r12 * d1 * d2 + f64::MIN_POSITIVE);
                u[k] += f * cx;
                v[k] += f * cy;
                w[k] += f * cz;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel's signature, to run either version.
    type Kernel = fn(
        &Segments,
        &[(usize, usize)],
        (&[f64], &[f64], &[f64]),
        (&mut [f64], &mut [f64], &mut [f64]),
    );

    #[test]
    fn every_vector_path_gives_the_baseline_bits() {
        // Filaments and points spread over a few chords, a point at a vertex and one on a
        // filament among them, cores of both kinds: the dispatched kernel (the widest vectors
        // this CPU has) against the SSE2 baseline, bit for bit.
        let mut seg = Segments::new();
        let r = |k: usize, j: usize| (((k * 7919 + j * 104729) % 1000) as f64 / 1000.0 - 0.5) * 0.2;
        for k in 0..97 {
            let a = [r(k, 0), r(k, 1), r(k, 2)];
            let b = [a[0] + 0.01, a[1] + r(k, 3) * 0.1, a[2]];
            seg.push(a, b, r(k, 4) * 3.0, if k % 3 == 0 { 0.0 } else { 1e-6 });
        }
        let mut pts: Vec<[f64; 3]> = (0..301).map(|k| [r(k, 5), r(k, 6), r(k, 7)]).collect();
        pts[0] = seg.ends(3).0;
        let (a, b) = seg.ends(5);
        pts[1] = std::array::from_fn(|d| 0.5 * (a[d] + b[d]));
        let coords = |d: usize| pts.iter().map(|p| p[d]).collect::<Vec<_>>();
        let (x, y, z) = (coords(0), coords(1), coords(2));
        let run = |f: Kernel| {
            let (mut u, mut v, mut w) = (vec![0.0; 301], vec![0.0; 301], vec![0.0; 301]);
            f(
                &seg,
                &[(0, 40), (40, 97)],
                (&x, &y, &z),
                (&mut u, &mut v, &mut w),
            );
            [u, v, w]
                .concat()
                .iter()
                .map(|c| c.to_bits())
                .collect::<Vec<_>>()
        };
        let dispatched = run(induce_block);
        assert!(dispatched.iter().filter(|&&b| b != 0).count() > 800);
        assert_eq!(dispatched, run(induce_block_baseline));
    }

    /// Induced velocity by a numerical line integral of dl × r / |r|³ (no core), the
    /// independent definition of the Biot–Savart law.
    fn quadrature(a: [f64; 3], b: [f64; 3], gamma: f64, p: [f64; 3]) -> [f64; 3] {
        let n = 200_000;
        let mut v = [0.0; 3];
        let dl = [
            (b[0] - a[0]) / n as f64,
            (b[1] - a[1]) / n as f64,
            (b[2] - a[2]) / n as f64,
        ];
        for i in 0..n {
            let s = (i as f64 + 0.5) / n as f64;
            let q = [
                a[0] + s * (b[0] - a[0]),
                a[1] + s * (b[1] - a[1]),
                a[2] + s * (b[2] - a[2]),
            ];
            let r = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
            let r3 = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).powf(1.5);
            let c = [
                dl[1] * r[2] - dl[2] * r[1],
                dl[2] * r[0] - dl[0] * r[2],
                dl[0] * r[1] - dl[1] * r[0],
            ];
            for k in 0..3 {
                v[k] += gamma / (4.0 * std::f64::consts::PI) * c[k] / r3;
            }
        }
        v
    }

    #[test]
    fn segment_matches_line_integral() {
        let (a, b) = ([0.1, -0.2, 0.05], [0.3, 0.5, -0.1]);
        let mut s = Segments::new();
        s.push(a, b, 1.7, 0.0);
        let mut f = Field::default();
        for p in [[0.4, 0.1, 0.3], [-0.5, 2.0, 0.1], [0.2, 0.15, 0.03]] {
            f.push(p);
        }
        f.add_induced(&s, 1);
        for i in 0..f.len() {
            let q = quadrature(a, b, 1.7, [f.x[i], f.y[i], f.z[i]]);
            let v = f.velocity(i);
            // The numerical core floor biases by ≈ (ε^¼ |r0| / d)² ≤ 4e-6 at these
            // distances d ≥ 0.05 m; the midpoint quadrature error is far smaller.
            for k in 0..3 {
                assert!(
                    (v[k] - q[k]).abs() < 1e-5 * (1.0 + q[k].abs()),
                    "{v:?} vs {q:?}"
                );
            }
        }
    }

    #[test]
    fn core_scales_velocity_by_lamb_oseen_like_factor() {
        // Opposite the middle of a long segment at distance d, the core r_c multiplies the
        // velocity by d² / (d² + r_c²) (the regularisation's definition; exact where
        // |r1 × r2| = |r0| d).
        // Segment of length 2 (its numerical floor 2.4e-4 m stays below every r_c here).
        let (a, b) = ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        for (d, rc) in [(0.01, 0.005), (0.002, 0.002), (0.05, 0.001)] {
            let mut s = Segments::new();
            s.push(a, b, 1.0, rc * rc);
            let mut f = Field::default();
            f.push([0.0, d, 0.0]);
            f.add_induced(&s, 1);
            // Core-free finite segment, Γ = 1: (1 / 4πd)(cos θ1 − cos θ2).
            let ideal = 2.0 / (1.0 + d * d).sqrt() / (4.0 * std::f64::consts::PI * d);
            let ratio = f.velocity(0)[2].abs() / ideal;
            let expect = d * d / (d * d + rc * rc);
            assert!((ratio - expect).abs() < 1e-6, "{ratio} vs {expect}");
        }
    }

    /// A pair of coincident filaments of different cores induces exactly the sum of the two
    /// pushed separately.
    #[test]
    fn pair_equals_sum_of_its_filaments() {
        let (a, b) = ([0.1, -0.2, 0.05], [0.3, 0.5, -0.1]);
        let mut one = Segments::new();
        one.push(a, b, 1.3, 4e-4);
        one.push(a, b, -0.9, 9e-3);
        let mut pair = Segments::new();
        pair.push_pair(a, b, (1.3, 4e-4), (-0.9, 9e-3));
        let pts = [[0.2, 0.1, 0.0], [0.2, 0.15, -0.02], [1.0, -1.0, 0.5]];
        let (mut f, mut g) = (Field::default(), Field::default());
        for p in pts {
            f.push(p);
            g.push(p);
        }
        f.add_induced(&one, 1);
        g.add_induced(&pair, 1);
        for i in 0..pts.len() {
            let (u, v) = (f.velocity(i), g.velocity(i));
            for k in 0..3 {
                assert!(
                    (u[k] - v[k]).abs() <= 1e-13 * u[k].abs().max(1e-12),
                    "{u:?} {v:?}"
                );
            }
        }
        assert!((pair.circulation(0) - one.circulation(0) - one.circulation(1)).abs() < 1e-15);
    }

    #[test]
    fn on_filament_and_vertices_give_zero_and_threads_agree() {
        let mut s = Segments::new();
        s.push([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1.0, 0.0);
        s.push([0.0, 1.0, 0.0], [1.0, 1.0, 0.3], -0.4, 1e-4);
        let mut f = Field::default();
        f.push([0.5, 0.0, 0.0]);
        f.push([0.0, 0.0, 0.0]);
        f.push([2.0, 0.0, 0.0]);
        f.add_induced(&s, 1);
        let v_lone = Segments {
            ax: vec![0.0],
            ay: vec![1.0],
            az: vec![0.0],
            bx: vec![1.0],
            by: vec![1.0],
            bz: vec![0.3],
            g: vec![s.g[1]],
            c2: vec![s.c2[1]],
            g2: vec![0.0],
            c2b: vec![s.c2[1]],
        };
        let mut g = Field::default();
        for i in 0..3 {
            g.push([f.x[i], f.y[i], f.z[i]]);
        }
        g.add_induced(&v_lone, 1);
        for i in 0..3 {
            let (a, b) = (f.velocity(i), g.velocity(i));
            for k in 0..3 {
                assert!(a[k].is_finite() && (a[k] - b[k]).abs() < 1e-15);
            }
        }
        // Many points on 3 threads equal 1 thread bit for bit (same per-point order).
        let mut h1 = Field::default();
        for i in 0..1000 {
            let t = i as f64 * 0.01;
            h1.push([t.sin(), t.cos(), 0.1 * t]);
        }
        let mut h3 = h1.clone();
        h1.add_induced(&s, 1);
        h3.add_induced(&s, 3);
        assert_eq!(h1.u, h3.u);
        assert_eq!(h1.w, h3.w);
    }
}
