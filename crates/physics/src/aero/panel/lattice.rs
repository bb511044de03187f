//! Ring-vortex lattices on structured vertex grids, and their unique edges.
//!
//! A lattice of `rows × (cols − 1)` ring vortices lives on a grid of `(rows + 1) × cols`
//! vertices, row index increasing downstream (leading edge → trailing edge → wake), column
//! index increasing from root to tip. Ring (r, j) runs FL (r, j) → FR (r, j + 1) →
//! BR (r + 1, j + 1) → BL (r + 1, j): on the right wing, with positive strength, its front
//! leg points to the tip (+y) and the ring induces downwash — positive lift.
//!
//! Neighbouring rings share edges. Each edge is emitted once with its **net** circulation
//! (the difference of the two rings it separates), so every filament is evaluated once in
//! the Biot–Savart sums and the discrete vorticity field is manifestly the curl of a
//! piecewise-constant doublet sheet: a sum of closed loops, whose total circulation is zero
//! (Kelvin) by construction.

/// Vertex grid, row-major, structure of arrays.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grid {
    /// Vertices per row.
    pub cols: usize,
    /// Coordinates (m).
    pub x: Vec<f64>,
    /// Coordinates (m).
    pub y: Vec<f64>,
    /// Coordinates (m).
    pub z: Vec<f64>,
}

impl Grid {
    /// Empty grid with `cols` vertices per row.
    pub fn new(cols: usize) -> Self {
        Self {
            cols,
            ..Default::default()
        }
    }

    /// Number of vertex rows.
    pub fn rows(&self) -> usize {
        self.x.len().checked_div(self.cols).unwrap_or(0)
    }

    /// Vertex (r, c).
    pub fn at(&self, r: usize, c: usize) -> [f64; 3] {
        let i = r * self.cols + c;
        [self.x[i], self.y[i], self.z[i]]
    }

    /// Move vertex (r, c) to `p`.
    pub fn set(&mut self, r: usize, c: usize, p: [f64; 3]) {
        let i = r * self.cols + c;
        [self.x[i], self.y[i], self.z[i]] = p;
    }

    /// Append a vertex (rows fill in order).
    pub fn push(&mut self, p: [f64; 3]) {
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.z.push(p[2]);
    }

    /// Remove the first `n` rows.
    pub fn drop_front_rows(&mut self, n: usize) {
        let k = (n * self.cols).min(self.x.len());
        self.x.drain(..k);
        self.y.drain(..k);
        self.z.drain(..k);
    }

    /// Mirror in the plane y = 0.
    pub fn mirror(&mut self) {
        self.y.iter_mut().for_each(|y| *y = -*y);
    }

    /// Remove all vertices.
    pub fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
    }
}

/// Which family an edge belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// Along a vertex row (spanwise), vertex row `r`, from column `j` to `j + 1`.
    Spanwise,
    /// Along a column (chordwise / streamwise), column `j`, from vertex row `r` to `r + 1`.
    Chordwise,
}

/// Visit the unique edges of a lattice with `rings` ring rows and `cols` vertex columns:
/// first the spanwise edges of vertex rows 0..=rings, then the chordwise edges of ring rows
/// 0..rings. `gamma(r, j)` is the strength of ring (r, j) (only called in range); `visit`
/// receives (kind, r, j, net circulation).
pub fn for_each_edge(
    rings: usize,
    cols: usize,
    gamma: impl Fn(usize, usize) -> f64,
    mut visit: impl FnMut(EdgeKind, usize, usize, f64),
) {
    let ns = cols.saturating_sub(1);
    let g = |r: isize, j: isize| -> f64 {
        if r < 0 || j < 0 || r as usize >= rings || j as usize >= ns {
            0.0
        } else {
            gamma(r as usize, j as usize)
        }
    };
    for r in 0..=rings {
        for j in 0..ns {
            let (ri, ji) = (r as isize, j as isize);
            visit(EdgeKind::Spanwise, r, j, g(ri, ji) - g(ri - 1, ji));
        }
    }
    for r in 0..rings {
        for j in 0..cols {
            let (ri, ji) = (r as isize, j as isize);
            visit(EdgeKind::Chordwise, r, j, g(ri, ji - 1) - g(ri, ji));
        }
    }
}

/// End points of an edge on a vertex grid given by `pt(r, c)`.
pub fn edge_ends(
    kind: EdgeKind,
    r: usize,
    j: usize,
    pt: impl Fn(usize, usize) -> [f64; 3],
) -> ([f64; 3], [f64; 3]) {
    match kind {
        EdgeKind::Spanwise => (pt(r, j), pt(r, j + 1)),
        EdgeKind::Chordwise => (pt(r, j), pt(r + 1, j)),
    }
}

/// The four legs of ring (r, j), in loop order FL → FR → BR → BL → FL.
pub fn ring_legs(
    r: usize,
    j: usize,
    pt: impl Fn(usize, usize) -> [f64; 3],
) -> [([f64; 3], [f64; 3]); 4] {
    let (fl, fr, br, bl) = (pt(r, j), pt(r, j + 1), pt(r + 1, j + 1), pt(r + 1, j));
    [(fl, fr), (fr, br), (br, bl), (bl, fl)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn net_edges_equal_sum_of_ring_legs() {
        // Random strengths on a 3 × 4 ring lattice: summing the net edges' Γ·(b − a) must
        // equal summing each ring's four legs — which is zero for closed loops — and each
        // interior edge must carry the difference of its two rings.
        let (rings, cols) = (3, 5);
        let pt = |r: usize, c: usize| {
            [
                -(r as f64) * 0.3 + 0.01 * c as f64,
                c as f64 * 0.7,
                0.05 * (r * c) as f64,
            ]
        };
        let gamma = |r: usize, j: usize| ((r * 7 + j * 3) as f64).sin() + 0.3;
        let mut moment = [0.0; 3];
        let mut n = 0;
        for_each_edge(rings, cols, gamma, |k, r, j, g| {
            let (a, b) = edge_ends(k, r, j, pt);
            for i in 0..3 {
                moment[i] += g * (b[i] - a[i]);
            }
            if k == EdgeKind::Spanwise && r == 1 && j == 2 {
                assert!((g - (gamma(1, 2) - gamma(0, 2))).abs() < 1e-15);
            }
            n += 1;
        });
        assert_eq!(n, (rings + 1) * (cols - 1) + rings * cols);
        assert!(moment.iter().all(|m| m.abs() < 1e-13), "{moment:?}");
    }
}
