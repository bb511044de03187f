//! Barnes–Hut approximation of the Biot–Savart sum over many filaments (the far wake).
//!
//! The filaments are sorted into a binary tree of boxes (split at the median of the
//! longest side). Seen from a point farther than `R / θ` from a box's centre (R the box's
//! radius about its centre), the box acts as one vortex particle of strength
//! `α = Σ Γ_i (b_i − a_i)` at its centre, inducing `α × r / (4π |r|³)`, corrected by the
//! next two terms of the multipole expansion (the first and second moments of the
//! filaments about the centre, exact for straight filaments): the error of a far box is
//! then of relative order θ³. Closer boxes are opened; leaves are summed exactly. The accuracy parameter is checked against the direct sum on
//! the solver's loads (`tests/panel_method.rs`).

use super::biot_savart::{induce_block, Field, Segments};

/// The opening parameter θ of the benchmark, the free-wake tests and the figures: it moves
/// the prescribed-wake loads of the reference case by 0.01 % (the check in
/// `tests/panel_method.rs` allows 0.2 %; θ = 0.5 moves them by 0.14 %).
pub const TREE_THETA: f64 = 0.4;

/// Filaments per leaf (8 and 16 target points per block: the fewest kernel evaluations
/// on the reference case's free wake, 1.1–1.2× faster than 16 and 32).
const LEAF: usize = 8;

/// Target points per block.
const TARGETS: usize = 16;

#[derive(Clone, Copy, Debug)]
struct Node {
    center: [f64; 3],
    radius: f64,
    alpha: [f64; 3],
    /// First moment M_jk = Σ Γ_i l_ij (m_i − c)_k (l the filament vector, m its midpoint).
    moment: [[f64; 3]; 3],
    /// Second moment Q_jkl = Σ Γ_i l_ij ∫ δ_k δ_l du over the filament (δ = point − c,
    /// u ∈ [−½, ½]) = Σ Γ_i l_ij (d_k d_l + l_k l_l / 12), d the midpoint offset m_i − c.
    second: [[[f64; 3]; 3]; 3],
    start: usize,
    end: usize,
    /// Index of the first child (the second is `child + 1`), 0 for a leaf.
    child: usize,
}

/// Binary k-d split of `pts`: boxes halved at the median of their longest side until they
/// hold at most `leaf` points. Returns the permutation that makes every box a contiguous
/// range, and the boxes as (start, end, first child or 0 for a leaf), root first.
fn kd_split(pts: &[[f64; 3]], leaf: usize) -> (Vec<usize>, Vec<(usize, usize, usize)>) {
    let n = pts.len();
    let mut order: Vec<usize> = (0..n).collect();
    let mut boxes = vec![];
    if n == 0 {
        return (order, boxes);
    }
    boxes.push((0, n, 0));
    let mut k = 0;
    while k < boxes.len() {
        let (s, e, _) = boxes[k];
        if e - s > leaf {
            let idx = &mut order[s..e];
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for &i in idx.iter() {
                for d in 0..3 {
                    lo[d] = lo[d].min(pts[i][d]);
                    hi[d] = hi[d].max(pts[i][d]);
                }
            }
            let axis = (0..3)
                .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
                .unwrap();
            let m = idx.len() / 2;
            idx.select_nth_unstable_by(m, |&a, &b| pts[a][axis].total_cmp(&pts[b][axis]));
            boxes[k].2 = boxes.len();
            boxes.push((s, s + m, 0));
            boxes.push((s + m, e, 0));
        }
        k += 1;
    }
    (order, boxes)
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
        let (order, boxes) = kd_split(&mid, LEAF);
        let mut nodes: Vec<Node> = boxes
            .into_iter()
            .map(|(start, end, child)| Node {
                center: [0.0; 3],
                radius: 0.0,
                alpha: [0.0; 3],
                moment: [[0.0; 3]; 3],
                second: [[[0.0; 3]; 3]; 3],
                start,
                end,
                child,
            })
            .collect();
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
            let mut q = [[[0.0; 3]; 3]; 3];
            for i in node.start..node.end {
                let (a, b) = seg.ends(i);
                let g = seg.circulation(i);
                let l = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let d = [
                    0.5 * (a[0] + b[0]) - c[0],
                    0.5 * (a[1] + b[1]) - c[1],
                    0.5 * (a[2] + b[2]) - c[2],
                ];
                for j in 0..3 {
                    for k in 0..3 {
                        m[j][k] += g * l[j] * d[k];
                        for n in 0..3 {
                            q[j][k][n] += g * l[j] * (d[k] * d[n] + l[k] * l[n] / 12.0);
                        }
                    }
                }
            }
            node.center = c;
            node.radius = r;
            node.alpha = alpha;
            node.moment = m;
            node.second = q;
        }
        Self { seg, nodes }
    }

    /// Add the velocity induced at every point of `field` on `threads` threads. The points
    /// are grouped into compact blocks of at most `TARGETS` by the same k-d split as the
    /// filaments (consecutive points of the solver's field can be spread along a whole
    /// wake row, which would open every box near the row); a box is used as a multipole for
    /// a whole block when the block's nearest point is farther than `radius / theta` from
    /// the box centre.
    pub fn add_induced(&self, field: &mut Field, theta: f64, threads: usize) {
        let n = field.len();
        if n == 0 || self.nodes.is_empty() {
            return;
        }
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|i| [field.x[i], field.y[i], field.z[i]])
            .collect();
        let (order, boxes) = kd_split(&pts, TARGETS);
        let mut blocks: Vec<(usize, usize)> = boxes
            .into_iter()
            .filter(|b| b.2 == 0)
            .map(|b| (b.0, b.1))
            .collect();
        blocks.sort_unstable();
        let x: Vec<f64> = order.iter().map(|&i| pts[i][0]).collect();
        let y: Vec<f64> = order.iter().map(|&i| pts[i][1]).collect();
        let z: Vec<f64> = order.iter().map(|&i| pts[i][2]).collect();
        let (mut u, mut v, mut w) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        // Blocks of one thread: a contiguous run of `blocks`, so a contiguous range of points.
        let work =
            |blocks: &[(usize, usize)], o: usize, u: &mut [f64], v: &mut [f64], w: &mut [f64]| {
                let mut stack = Vec::with_capacity(64);
                let mut near: Vec<(usize, usize)> = Vec::with_capacity(256);
                for &(s, e) in blocks {
                    self.block(
                        theta,
                        &mut stack,
                        &mut near,
                        (&x[s..e], &y[s..e], &z[s..e]),
                        (
                            &mut u[s - o..e - o],
                            &mut v[s - o..e - o],
                            &mut w[s - o..e - o],
                        ),
                    );
                }
            };
        let threads = threads.max(1).min(blocks.len());
        if threads == 1 {
            work(&blocks, 0, &mut u, &mut v, &mut w);
        } else {
            let per = blocks.len().div_ceil(threads);
            std::thread::scope(|sc| {
                let (mut ru, mut rv, mut rw) = (&mut u[..], &mut v[..], &mut w[..]);
                for group in blocks.chunks(per) {
                    let (o, end) = (group[0].0, group[group.len() - 1].1);
                    let (gu, tu) = std::mem::take(&mut ru).split_at_mut(end - o);
                    let (gv, tv) = std::mem::take(&mut rv).split_at_mut(end - o);
                    let (gw, tw) = std::mem::take(&mut rw).split_at_mut(end - o);
                    (ru, rv, rw) = (tu, tv, tw);
                    let work = &work;
                    sc.spawn(move || work(group, o, gu, gv, gw));
                }
            });
        }
        for (k, &i) in order.iter().enumerate() {
            field.u[i] += u[k];
            field.v[i] += v[k];
            field.w[i] += w[k];
        }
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
                // the kernel r/ρ³ expanded to first order in the filaments' offsets δ;
                // the second-order term ½ Q_jkl ∂k∂l (r_i/ρ³) crossed with the filaments
                // gives [−3 τ(P) − (3/2) (τr × r) + (15/2) (s × r) / ρ²] / (4π ρ⁵), with
                // P_ji = Q_jil r_l, τ(P)_n = ε_nji P_ji, τr_j = Q_jkk, s_j = r·P_j.
                let (a, mm, qq) = (nd.alpha, &nd.moment, &nd.second);
                let t = [
                    mm[1][2] - mm[2][1],
                    mm[2][0] - mm[0][2],
                    mm[0][1] - mm[1][0],
                ];
                let tr = [
                    qq[0][0][0] + qq[0][1][1] + qq[0][2][2],
                    qq[1][0][0] + qq[1][1][1] + qq[1][2][2],
                    qq[2][0][0] + qq[2][1][1] + qq[2][2][2],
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
                    // P_j = Q_j r (Q_j symmetric), s_j = r·P_j.
                    let pm = |j: usize| {
                        let qj = &qq[j];
                        [
                            qj[0][0] * r[0] + qj[0][1] * r[1] + qj[0][2] * r[2],
                            qj[1][0] * r[0] + qj[1][1] * r[1] + qj[1][2] * r[2],
                            qj[2][0] * r[0] + qj[2][1] * r[1] + qj[2][2] * r[2],
                        ]
                    };
                    let (p0, p1, p2) = (pm(0), pm(1), pm(2));
                    let s0 = p0[0] * r[0] + p0[1] * r[1] + p0[2] * r[2];
                    let s1 = p1[0] * r[0] + p1[1] * r[1] + p1[2] * r[2];
                    let s2 = p2[0] * r[0] + p2[1] * r[1] + p2[2] * r[2];
                    // Second-order vector, to be divided by ρ²: e = −3 τ(P) − (3/2) τr × r
                    // + (15/2) (s × r) / ρ².
                    let g = 7.5 / d2;
                    let e = [
                        -3.0 * (p1[2] - p2[1]) - 1.5 * (tr[1] * r[2] - tr[2] * r[1])
                            + g * (s1 * r[2] - s2 * r[1]),
                        -3.0 * (p2[0] - p0[2]) - 1.5 * (tr[2] * r[0] - tr[0] * r[2])
                            + g * (s2 * r[0] - s0 * r[2]),
                        -3.0 * (p0[1] - p1[0]) - 1.5 * (tr[0] * r[1] - tr[1] * r[0])
                            + g * (s0 * r[1] - s1 * r[0]),
                    ];
                    let o = 1.0 / d2;
                    u[k] += f
                        * (a[1] * r[2] - a[2] * r[1] - t[0]
                            + h * (q[1] * r[2] - q[2] * r[1])
                            + o * e[0]);
                    v[k] += f
                        * (a[2] * r[0] - a[0] * r[2] - t[1]
                            + h * (q[2] * r[0] - q[0] * r[2])
                            + o * e[1]);
                    w[k] += f
                        * (a[0] * r[1] - a[1] * r[0] - t[2]
                            + h * (q[0] * r[1] - q[1] * r[0])
                            + o * e[2]);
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
        for theta in [0.7, 0.5, 0.3, 0.15] {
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
        assert!(errs[3] < 1e-3, "{errs:?}");
        assert!(errs[3] < errs[2] && errs[2] < errs[1] && errs[1] < errs[0]);
        // Third order: from θ = 0.5 to 0.3 the error falls by about (5/3)³ = 4.6; a
        // second-order expansion would give (5/3)² = 2.8. The bound is between the two.
        assert!(errs[1] / errs[2] > (0.5f64 / 0.3).powf(2.5), "{errs:?}");
    }
}
