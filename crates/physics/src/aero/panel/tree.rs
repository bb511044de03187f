//! Barnes–Hut approximation of the Biot–Savart sum over many filaments (the far wake).
//!
//! The filaments are sorted into a binary tree of boxes (split at the median of the
//! longest side). Seen from a point farther than `R / θ` from a box's centre (R the box's
//! radius about its centre), the box acts as one vortex particle of strength
//! `α = Σ Γ_i (b_i − a_i)` at its centre, inducing `α × r / (4π |r|³)`, corrected by the
//! next two terms of the multipole expansion (the first and second moments of the
//! filaments about the centre, exact for straight filaments): the error of a far box is
//! then of relative order θ³. Closer boxes are opened; leaves are summed exactly. The
//! opening parameter's effect on the solver's loads is checked against the direct sum
//! (`tests/panel_method.rs`).

use super::biot_savart::{induce_block_baseline, Field, Segments};
use multiversion::multiversion;

/// The opening parameter θ of the benchmark, the free-wake tests and the figures. On the
/// reference case with the prescribed wake it moves the last cycle's loads by a small
/// fraction of the 0.2 % the check in `tests/panel_method.rs` allows (`docs/panel-method.md`).
pub const TREE_THETA: f64 = 0.4;

/// Filaments per leaf. With [`TARGETS`] it trades direct kernel evaluations against tree
/// overhead; `examples/bench_panel.rs` times the reference case when changing either.
const LEAF: usize = 8;

/// Target points per block.
const TARGETS: usize = 16;

#[derive(Clone, Copy, Debug)]
struct Node {
    center: [f64; 3],
    radius: f64,
    /// The far field's coefficients, each divided by 4π (see `far_field`): α, the first
    /// moment's antisymmetric part t, 3 M, the second moment's linear term C and 7.5 Q in
    /// the basis of the symmetric monomials of r.
    alpha: [f64; 3],
    t: [f64; 3],
    m3: [[f64; 3]; 3],
    c: [[f64; 3]; 3],
    s: [[f64; 6]; 3],
    start: usize,
    end: usize,
    /// Index of the first child (the second is `child + 1`), 0 for a leaf.
    child: usize,
}

/// Raw moments of a box about its centre: α = Σ Γ_i l_i; first moment
/// M_jk = Σ Γ_i l_ij (m_i − c)_k (l the filament vector, m its midpoint); second moment
/// Q_jkl = Σ Γ_i l_ij ∫ δ_k δ_l du over the filament (δ = point − c, u ∈ [−½, ½])
/// = Σ Γ_i l_ij (d_k d_l + l_k l_l / 12), d the midpoint offset m_i − c.
#[derive(Clone, Copy, Default)]
struct Moments {
    alpha: [f64; 3],
    m: [[f64; 3]; 3],
    q: [[[f64; 3]; 3]; 3],
}

impl Moments {
    /// Of the filaments (midpoint, vector, Γ) about `c`.
    fn of(fil: &[([f64; 3], [f64; 3], f64)], c: [f64; 3]) -> Self {
        let mut o = Self::default();
        for &(mid, l, g) in fil {
            let d = [mid[0] - c[0], mid[1] - c[1], mid[2] - c[2]];
            for j in 0..3 {
                let gl = g * l[j];
                o.alpha[j] += gl;
                for k in 0..3 {
                    o.m[j][k] += gl * d[k];
                    for n in k..3 {
                        o.q[j][k][n] += gl * (d[k] * d[n] + l[k] * l[n] / 12.0);
                    }
                }
            }
        }
        o.symmetrize();
        o
    }

    /// Add a child's moments, taken about its centre, shifted to this box's centre: with
    /// s = c_child − c, d = d_child + s, so M += α ⊗ s and
    /// Q_jkl += M_jk s_l + M_jl s_k + α_j s_k s_l (the parallel-axis theorem of the moments).
    fn add_shifted(&mut self, ch: &Moments, s: [f64; 3]) {
        for j in 0..3 {
            self.alpha[j] += ch.alpha[j];
            for k in 0..3 {
                self.m[j][k] += ch.m[j][k] + ch.alpha[j] * s[k];
                for n in k..3 {
                    self.q[j][k][n] += ch.q[j][k][n]
                        + ch.m[j][k] * s[n]
                        + ch.m[j][n] * s[k]
                        + ch.alpha[j] * s[k] * s[n];
                }
            }
        }
        self.symmetrize();
    }

    /// Q_jkl is symmetric in k, l: fill the lower part from the upper.
    fn symmetrize(&mut self) {
        for j in 0..3 {
            for k in 0..3 {
                for n in 0..k {
                    self.q[j][k][n] = self.q[j][n][k];
                }
            }
        }
    }
}

/// Binary k-d split of `pts`: boxes halved at the median of their longest side until they
/// hold at most `leaf` points (with `even`, at an even index: the target blocks then hold
/// an even number of points, two per vector register in the kernel, but the last). Returns
/// the permutation that makes every box a contiguous range, and the boxes as (start, end,
/// first child or 0 for a leaf), root first.
fn kd_split(pts: &[[f64; 3]], leaf: usize, even: bool) -> (Vec<usize>, Vec<(usize, usize, usize)>) {
    let n = pts.len();
    let mut order: Vec<usize> = (0..n).collect();
    let mut boxes = vec![];
    if n == 0 {
        return (order, boxes);
    }
    boxes.push((0, n, 0));
    let coord: [Vec<f64>; 3] = std::array::from_fn(|d| pts.iter().map(|p| p[d]).collect());
    let mut k = 0;
    while k < boxes.len() {
        let (s, e, _) = boxes[k];
        if e - s > leaf {
            let idx = &mut order[s..e];
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for &i in idx.iter() {
                for d in 0..3 {
                    let x = coord[d][i];
                    lo[d] = if x < lo[d] { x } else { lo[d] };
                    hi[d] = if x > hi[d] { x } else { hi[d] };
                }
            }
            let axis = (0..3)
                .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
                .unwrap();
            let m = if even {
                (idx.len() / 2) & !1
            } else {
                idx.len() / 2
            };
            // The order of `total_cmp` (the comparisons decide the permutation), with the
            // plain comparison first: it settles every pair but equal values.
            let key = &coord[axis];
            idx.select_nth_unstable_by(m, |&a, &b| {
                let (x, y) = (key[a], key[b]);
                if x < y {
                    std::cmp::Ordering::Less
                } else if x > y {
                    std::cmp::Ordering::Greater
                } else {
                    x.total_cmp(&y)
                }
            });
            boxes[k].2 = boxes.len();
            boxes.push((s, s + m, 0));
            boxes.push((s + m, e, 0));
        }
        k += 1;
    }
    (order, boxes)
}

/// The node of a box with centre `c`, radius `radius`, moments `mo` and index range and
/// child `(start, end, child)`: the far-field coefficients, precomputed once per box. The
/// velocity at r = x − c, ρ = |r|, is
///
/// ```text
/// 4π v = (α × r − t) / ρ³ + [3 (M r) × r + C r] / ρ⁵ + 7.5 (s × r) / ρ⁷,
/// ```
///
/// the kernel r/ρ³ expanded to first order in the filaments' offsets δ (t_n = ε_njm M_jm),
/// and the second-order term ½ Q_jkl ∂k∂l (r_i/ρ³) crossed with the filaments:
/// [−3 τ(P) − (3/2) (τr × r) + (15/2) (s × r) / ρ²] / ρ⁵ with P_ji = Q_jil r_l,
/// τ(P)_n = ε_nji P_ji = T_nl r_l, τr_j = Q_jkk, s_j = r·P_j = r·Q_j r; so
/// C r = −3 T r − (3/2) τr × r.
fn far_field(
    mo: &Moments,
    c: [f64; 3],
    radius: f64,
    (start, end, child): (usize, usize, usize),
) -> Node {
    let k = 1.0 / (4.0 * std::f64::consts::PI);
    let (a, m, q) = (mo.alpha, &mo.m, &mo.q);
    let tm: [[f64; 3]; 3] = [
        std::array::from_fn(|l| q[1][2][l] - q[2][1][l]),
        std::array::from_fn(|l| q[2][0][l] - q[0][2][l]),
        std::array::from_fn(|l| q[0][1][l] - q[1][0][l]),
    ];
    let tr: [f64; 3] = std::array::from_fn(|j| q[j][0][0] + q[j][1][1] + q[j][2][2]);
    let x = [
        [0.0, -tr[2], tr[1]],
        [tr[2], 0.0, -tr[0]],
        [-tr[1], tr[0], 0.0],
    ];
    Node {
        center: c,
        radius,
        alpha: a.map(|v| k * v),
        t: [
            k * (m[1][2] - m[2][1]),
            k * (m[2][0] - m[0][2]),
            k * (m[0][1] - m[1][0]),
        ],
        m3: m.map(|row| row.map(|v| 3.0 * k * v)),
        c: std::array::from_fn(|i| std::array::from_fn(|l| k * (-3.0 * tm[i][l] - 1.5 * x[i][l]))),
        s: std::array::from_fn(|j| {
            let qj = &q[j];
            let w = 7.5 * k;
            [
                w * qj[0][0],
                w * qj[1][1],
                w * qj[2][2],
                2.0 * w * qj[0][1],
                2.0 * w * qj[0][2],
                2.0 * w * qj[1][2],
            ]
        }),
        start,
        end,
        child,
    }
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
        let (order, boxes) = kd_split(&mid, LEAF, false);
        let seg = seg.permuted(&order);
        let fil: Vec<([f64; 3], [f64; 3], f64)> = (0..n)
            .map(|i| {
                let (a, b) = seg.ends(i);
                (
                    [
                        0.5 * (a[0] + b[0]),
                        0.5 * (a[1] + b[1]),
                        0.5 * (a[2] + b[2]),
                    ],
                    [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
                    seg.circulation(i),
                )
            })
            .collect();
        // Centres (of the midpoints) and moments bottom up: the children follow their parent
        // in `boxes`, so a reverse sweep meets every child before its parent. A leaf's
        // moments come from its filaments, a parent's from its children's, shifted.
        let nb = boxes.len();
        let mut center = vec![[0.0; 3]; nb];
        let mut mom = vec![Moments::default(); nb];
        for k in (0..nb).rev() {
            let (s, e, child) = boxes[k];
            if child == 0 {
                let mut c = [0.0; 3];
                for f in &fil[s..e] {
                    c.iter_mut().zip(f.0).for_each(|(c, m)| *c += m);
                }
                let cnt = (e - s) as f64;
                c.iter_mut().for_each(|x| *x /= cnt);
                center[k] = c;
                mom[k] = Moments::of(&fil[s..e], c);
            } else {
                let (c1, c2) = (child, child + 1);
                let (n1, n2) = (
                    (boxes[c1].1 - boxes[c1].0) as f64,
                    (boxes[c2].1 - boxes[c2].0) as f64,
                );
                let c: [f64; 3] =
                    std::array::from_fn(|d| (n1 * center[c1][d] + n2 * center[c2][d]) / (n1 + n2));
                let mut m = Moments::default();
                for ch in [c1, c2] {
                    let sh = std::array::from_fn(|d| center[ch][d] - c[d]);
                    m.add_shifted(&mom[ch], sh);
                }
                center[k] = c;
                mom[k] = m;
            }
        }
        let nodes = boxes
            .iter()
            .enumerate()
            .map(|(k, &(start, end, child))| {
                let c = center[k];
                // Radius enclosing every end point (the largest squared distance, one root).
                let mut r2: f64 = 0.0;
                for i in start..end {
                    let (a, b) = seg.ends(i);
                    for p in [a, b] {
                        r2 = r2.max(
                            (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2),
                        );
                    }
                }
                far_field(&mom[k], c, r2.sqrt(), (start, end, child))
            })
            .collect();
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
        let (order, boxes) = kd_split(&pts, TARGETS, true);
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
                    tree_block(
                        &self.nodes,
                        &self.seg,
                        theta,
                        (&mut stack, &mut near),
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
}

/// One block of target points for [`SegmentTree::add_induced`]: the far boxes' multipoles and
/// the near leaves' exact sums, compiled for each vector width of x86-64 and chosen at run time
/// as [`super::biot_savart::induce_block`] (whose baseline body it inlines); every path gives
/// the same bits (test below).
#[multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+fma"))]
fn tree_block(
    nodes: &[Node],
    seg: &Segments,
    theta: f64,
    (stack, near): (&mut Vec<usize>, &mut Vec<(usize, usize)>),
    xyz: (&[f64], &[f64], &[f64]),
    uvw: (&mut [f64], &mut [f64], &mut [f64]),
) {
    tree_block_baseline(nodes, seg, theta, (stack, near), xyz, uvw)
}

/// [`tree_block`]'s body, inlined into each of its versions (called directly: the baseline).
#[inline(always)]
fn tree_block_baseline(
    nodes: &[Node],
    seg: &Segments,
    theta: f64,
    (stack, near): (&mut Vec<usize>, &mut Vec<(usize, usize)>),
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
        .map(|k| ((x[k] - cb[0]).powi(2) + (y[k] - cb[1]).powi(2) + (z[k] - cb[2]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    stack.clear();
    near.clear();
    stack.push(0);
    while let Some(i) = stack.pop() {
        let nd = &nodes[i];
        let d = ((cb[0] - nd.center[0]).powi(2)
            + (cb[1] - nd.center[1]).powi(2)
            + (cb[2] - nd.center[2]).powi(2))
        .sqrt();
        if (d - rb) * theta > nd.radius {
            // The far field (`far_field`), 4π folded into the coefficients.
            let (al, t, m3, cm, sq, c) = (nd.alpha, nd.t, &nd.m3, &nd.c, &nd.s, nd.center);
            let dot = |a: &[f64; 3], r: &[f64; 3]| a[0] * r[0] + a[1] * r[1] + a[2] * r[2];
            let cross = |a: [f64; 3], r: [f64; 3]| {
                [
                    a[1] * r[2] - a[2] * r[1],
                    a[2] * r[0] - a[0] * r[2],
                    a[0] * r[1] - a[1] * r[0],
                ]
            };
            for k in 0..m {
                let r = [x[k] - c[0], y[k] - c[1], z[k] - c[2]];
                let d2 = dot(&r, &r);
                let ir = 1.0 / d2.sqrt();
                let i2 = ir * ir;
                let f3 = i2 * ir;
                let ar = cross(al, r);
                let mr = cross([dot(&m3[0], &r), dot(&m3[1], &r), dot(&m3[2], &r)], r);
                let mono = [
                    r[0] * r[0],
                    r[1] * r[1],
                    r[2] * r[2],
                    r[0] * r[1],
                    r[0] * r[2],
                    r[1] * r[2],
                ];
                let sj = |j: usize| -> f64 { (0..6).map(|i| sq[j][i] * mono[i]).sum() };
                let e = cross([sj(0), sj(1), sj(2)], r);
                let vel: [f64; 3] = std::array::from_fn(|i| {
                    f3 * (ar[i] - t[i] + i2 * (mr[i] + dot(&cm[i], &r) + i2 * e[i]))
                });
                u[k] += vel[0];
                v[k] += vel[1];
                w[k] += vel[2];
            }
        } else if nd.child == 0 {
            near.push((nd.start, nd.end));
        } else {
            stack.push(nd.child);
            stack.push(nd.child + 1);
        }
    }
    // Adjacent leaves (siblings, mostly) as one range.
    near.sort_unstable();
    let mut merged = 0;
    for k in 1..near.len() {
        if near[k].0 == near[merged].1 {
            near[merged].1 = near[k].1;
        } else {
            merged += 1;
            near[merged] = near[k];
        }
    }
    near.truncate(merged + 1);
    induce_block_baseline(seg, near, (x, y, z), (u, v, w));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wavy sheet of `ni` × `nj` cells, two filaments each (spanwise and chordwise, 1 cm),
    /// of varied circulation: a wake.
    fn wavy_sheet(ni: usize, nj: usize) -> Segments {
        let mut seg = Segments::new();
        let p = |i: usize, j: usize| {
            let (x, y) = (-0.01 * i as f64, 0.01 * j as f64);
            [x, y, 0.01 * (7.0 * x).sin() * (3.0 * y).cos()]
        };
        for i in 0..ni {
            for j in 0..nj {
                let g = ((i * 13 + j * 7) as f64).sin();
                seg.push(p(i, j), p(i, j + 1), g, 1e-6);
                seg.push(p(i, j), p(i + 1, j), -0.7 * g, 1e-6);
            }
        }
        seg
    }

    #[test]
    fn every_vector_path_gives_the_baseline_bits() {
        // A wavy sheet of 20 × 30 cells; blocks of 16 points near it (leaves summed exactly)
        // and far from it (multipoles): the dispatched block (the widest vectors this CPU has)
        // against the SSE2 baseline, bit for bit.
        let tree = SegmentTree::new(&wavy_sheet(20, 30));
        for offset in [0.005, 0.5] {
            let pts = |d: usize| -> Vec<f64> {
                (0..16)
                    .map(|k| {
                        let t = k as f64 * 0.37;
                        [-0.1 + 0.02 * t.sin(), 0.15 + 0.02 * t.cos(), offset][d]
                    })
                    .collect()
            };
            let (x, y, z) = (pts(0), pts(1), pts(2));
            let run = |dispatched: bool| {
                let (mut u, mut v, mut w) = (vec![0.0; 16], vec![0.0; 16], vec![0.0; 16]);
                let (mut stack, mut near) = (vec![], vec![]);
                let args = (&mut stack, &mut near);
                let uvw = (&mut u[..], &mut v[..], &mut w[..]);
                if dispatched {
                    tree_block(&tree.nodes, &tree.seg, TREE_THETA, args, (&x, &y, &z), uvw);
                } else {
                    tree_block_baseline(
                        &tree.nodes,
                        &tree.seg,
                        TREE_THETA,
                        args,
                        (&x, &y, &z),
                        uvw,
                    );
                }
                [u, v, w]
                    .concat()
                    .iter()
                    .map(|c| c.to_bits())
                    .collect::<Vec<_>>()
            };
            let fast = run(true);
            assert!(fast.iter().all(|&b| b != 0), "offset {offset}");
            assert_eq!(fast, run(false), "offset {offset}");
        }
    }

    #[test]
    fn tree_matches_direct_sum_and_converges_with_theta() {
        // A wavy sheet of 40 × 60 cells of short filaments (a wake), points on and off it.
        let seg = wavy_sheet(40, 60);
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
