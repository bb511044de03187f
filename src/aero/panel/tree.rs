//! Barnes–Hut approximation of the Biot–Savart sum over many filaments (the far wake).
//!
//! The filaments are sorted into a binary tree of boxes (split at the median of the
//! longest side). Seen from a point farther than `R / θ` from a box's centre (R the box's
//! radius about its centre), the box acts as one vortex particle of strength
//! `α = Σ Γ_i (b_i − a_i)` at its centre, inducing `α × r / (4π |r|³)`, corrected by the
//! next term of the multipole expansion (the first moments of the filaments about the
//! centre): the error of a far box is then of relative order θ². Closer boxes are opened;
//! leaves are summed exactly. The accuracy parameter is checked against the direct sum on
//! the solver's loads (`tests/panel_method.rs`).

use super::biot_savart::{induce_block, Field, Segments};

/// Filaments per leaf.
const LEAF: usize = 16;

/// Target points per block.
const TARGETS: usize = 32;

#[derive(Clone, Copy, Debug)]
struct Node {
    center: [f64; 3],
    radius: f64,
    alpha: [f64; 3],
    /// First moment M_jk = Σ Γ_i l_ij (m_i − c)_k (l the filament vector, m its midpoint).
    moment: [[f64; 3]; 3],
    start: usize,
    end: usize,
    /// Index of the first child (the second is `child + 1`), 0 for a leaf.
    child: usize,
}

/// A tree over a set of filaments.
#[derive(Clone, Debug)]
pub struct SegmentTree {
    seg: Segments,
    nodes: Vec<Node>,
}

impl SegmentTree {
    /// Build the tree over `seg` (copied and reordered).
    pub fn new(seg: &Segments) -> Self {
        let n = seg.len();
        let mid: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let (a, b) = seg.ends(i);
                [
                    0.5 * (a[0] + b[0]),
                    0.5 * (a[1] + b[1]),
                    0.5 * (a[2] + b[2]),
                ]
            })
            .collect();
        let mut order: Vec<usize> = (0..n).collect();
        let mut nodes = vec![];
        if n > 0 {
            nodes.push(Node {
                center: [0.0; 3],
                radius: 0.0,
                alpha: [0.0; 3],
                moment: [[0.0; 3]; 3],
                start: 0,
                end: n,
                child: 0,
            });
            let mut k = 0;
            while k < nodes.len() {
                let (s, e) = (nodes[k].start, nodes[k].end);
                if e - s > LEAF {
                    let idx = &mut order[s..e];
                    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                    for &i in idx.iter() {
                        for d in 0..3 {
                            lo[d] = lo[d].min(mid[i][d]);
                            hi[d] = hi[d].max(mid[i][d]);
                        }
                    }
                    let axis = (0..3)
                        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
                        .unwrap();
                    let m = idx.len() / 2;
                    idx.select_nth_unstable_by(m, |&a, &b| mid[a][axis].total_cmp(&mid[b][axis]));
                    let c = nodes.len();
                    nodes[k].child = c;
                    for (s2, e2) in [(s, s + m), (s + m, e)] {
                        nodes.push(Node {
                            center: [0.0; 3],
                            radius: 0.0,
                            alpha: [0.0; 3],
                            moment: [[0.0; 3]; 3],
                            start: s2,
                            end: e2,
                            child: 0,
                        });
                    }
                }
                k += 1;
            }
        }
        let seg = seg.permuted(&order);
        // Moments: centre of the midpoints, radius enclosing every end point, α.
        for node in nodes.iter_mut() {
            let mut c = [0.0; 3];
            let mut alpha = [0.0; 3];
            for i in node.start..node.end {
                let (a, b) = seg.ends(i);
                let g = seg.circulation(i);
                for d in 0..3 {
                    c[d] += 0.5 * (a[d] + b[d]);
                    alpha[d] += g * (b[d] - a[d]);
                }
            }
            let cnt = (node.end - node.start) as f64;
            c.iter_mut().for_each(|x| *x /= cnt);
            let mut r: f64 = 0.0;
            for i in node.start..node.end {
                let (a, b) = seg.ends(i);
                for p in [a, b] {
                    let d2 = (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
                    r = r.max(d2.sqrt());
                }
            }
            let mut m = [[0.0; 3]; 3];
            for i in node.start..node.end {
                let (a, b) = seg.ends(i);
                let g = seg.circulation(i);
                for j in 0..3 {
                    for k in 0..3 {
                        m[j][k] += g * (b[j] - a[j]) * (0.5 * (a[k] + b[k]) - c[k]);
                    }
                }
            }
            node.center = c;
            node.radius = r;
            node.alpha = alpha;
            node.moment = m;
        }
        Self { seg, nodes }
    }

    /// Add the velocity induced at every point of `field` on `threads` threads. Points are
    /// taken in blocks of consecutive indices (the solver's points are spatially ordered);
    /// a box is used as a multipole for a whole block when the block's nearest point is
    /// farther than `radius / theta` from the box centre.
    pub fn add_induced(&self, field: &mut Field, theta: f64, threads: usize) {
        let n = field.len();
        if n == 0 || self.nodes.is_empty() {
            return;
        }
        let threads = threads.max(1).min(n.div_ceil(TARGETS));
        // Chunks are whole numbers of blocks.
        let chunk = n.div_ceil(threads).div_ceil(TARGETS) * TARGETS;
        let work =
            |x: &[f64], y: &[f64], z: &[f64], u: &mut [f64], v: &mut [f64], w: &mut [f64]| {
                let mut stack = Vec::with_capacity(64);
                let mut near: Vec<(usize, usize)> = Vec::with_capacity(256);
                let mut s = 0;
                while s < x.len() {
                    let e = (s + TARGETS).min(x.len());
                    self.block(
                        theta,
                        &mut stack,
                        &mut near,
                        (&x[s..e], &y[s..e], &z[s..e]),
                        (&mut u[s..e], &mut v[s..e], &mut w[s..e]),
                    );
                    s = e;
                }
            };
        if threads == 1 {
            work(
                &field.x,
                &field.y,
                &field.z,
                &mut field.u,
                &mut field.v,
                &mut field.w,
            );
            return;
        }
        std::thread::scope(|s| {
            let it = field
                .x
                .chunks(chunk)
                .zip(field.y.chunks(chunk))
                .zip(field.z.chunks(chunk))
                .zip(field.u.chunks_mut(chunk))
                .zip(field.v.chunks_mut(chunk))
                .zip(field.w.chunks_mut(chunk));
            for (((((x, y), z), u), v), w) in it {
                let work = &work;
                s.spawn(move || work(x, y, z, u, v, w));
            }
        });
    }

    /// One block of target points.
    fn block(
        &self,
        theta: f64,
        stack: &mut Vec<usize>,
        near: &mut Vec<(usize, usize)>,
        (x, y, z): (&[f64], &[f64], &[f64]),
        (u, v, w): (&mut [f64], &mut [f64], &mut [f64]),
    ) {
        let m = x.len();
        let cnt = m as f64;
        let cb = [
            x.iter().sum::<f64>() / cnt,
            y.iter().sum::<f64>() / cnt,
            z.iter().sum::<f64>() / cnt,
        ];
        let rb = (0..m)
            .map(|k| {
                ((x[k] - cb[0]).powi(2) + (y[k] - cb[1]).powi(2) + (z[k] - cb[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        stack.clear();
        near.clear();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let nd = &self.nodes[i];
            let d = ((cb[0] - nd.center[0]).powi(2)
                + (cb[1] - nd.center[1]).powi(2)
                + (cb[2] - nd.center[2]).powi(2))
            .sqrt();
            if (d - rb) * theta > nd.radius {
                // v = [α × r − t + 3 (q × r) / ρ²] / (4π ρ³), q = M r, t_n = ε_njm M_jm:
                // the kernel expanded to first order in the filaments' offsets.
                let (a, mm) = (nd.alpha, &nd.moment);
                let t = [
                    mm[1][2] - mm[2][1],
                    mm[2][0] - mm[0][2],
                    mm[0][1] - mm[1][0],
                ];
                let c = nd.center;
                for k in 0..m {
                    let r = [x[k] - c[0], y[k] - c[1], z[k] - c[2]];
                    let d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                    let f = 1.0 / (4.0 * std::f64::consts::PI * d2 * d2.sqrt());
                    let q = [
                        mm[0][0] * r[0] + mm[0][1] * r[1] + mm[0][2] * r[2],
                        mm[1][0] * r[0] + mm[1][1] * r[1] + mm[1][2] * r[2],
                        mm[2][0] * r[0] + mm[2][1] * r[1] + mm[2][2] * r[2],
                    ];
                    let h = 3.0 / d2;
                    u[k] +=
                        f * (a[1] * r[2] - a[2] * r[1] - t[0] + h * (q[1] * r[2] - q[2] * r[1]));
                    v[k] +=
                        f * (a[2] * r[0] - a[0] * r[2] - t[1] + h * (q[2] * r[0] - q[0] * r[2]));
                    w[k] +=
                        f * (a[0] * r[1] - a[1] * r[0] - t[2] + h * (q[0] * r[1] - q[1] * r[0]));
                }
            } else if nd.child == 0 {
                near.push((nd.start, nd.end));
            } else {
                stack.push(nd.child);
                stack.push(nd.child + 1);
            }
        }
        induce_block(&self.seg, near, (x, y, z), (u, v, w));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_matches_direct_sum_and_converges_with_theta() {
        // A wavy sheet of 40 × 60 short filaments (a wake), points on and off it.
        let mut seg = Segments::new();
        let p = |i: usize, j: usize| {
            let (x, y) = (-0.01 * i as f64, 0.01 * j as f64);
            [x, y, 0.01 * (7.0 * x).sin() * (3.0 * y).cos()]
        };
        for i in 0..40 {
            for j in 0..60 {
                let g = ((i * 13 + j * 7) as f64).sin();
                seg.push(p(i, j), p(i, j + 1), g, 1e-6);
                seg.push(p(i, j), p(i + 1, j), -0.7 * g, 1e-6);
            }
        }
        let mut field = Field::default();
        for k in 0..300 {
            let t = k as f64 * 0.37;
            field.push([
                -0.2 * (1.0 + t.sin()),
                0.3 * (1.0 + (1.3 * t).cos()),
                0.05 * (2.1 * t).sin(),
            ]);
        }
        let mut direct = field.clone();
        direct.add_induced(&seg, 1);
        let norm = direct
            .u
            .iter()
            .chain(&direct.v)
            .chain(&direct.w)
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        let mut errs = vec![];
        for theta in [0.5, 0.3, 0.15] {
            let mut f = field.clone();
            SegmentTree::new(&seg).add_induced(&mut f, theta, 2);
            let e = (0..f.len())
                .map(|i| {
                    (f.u[i] - direct.u[i]).powi(2)
                        + (f.v[i] - direct.v[i]).powi(2)
                        + (f.w[i] - direct.w[i]).powi(2)
                })
                .sum::<f64>()
                .sqrt()
                / norm;
            errs.push(e);
        }
        println!("relative errors {errs:?}");
        assert!(errs[2] < 1e-3, "{errs:?}");
        assert!(errs[2] < errs[1] && errs[1] < errs[0]);
    }
}
