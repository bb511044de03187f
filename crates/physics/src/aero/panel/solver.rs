//! Time stepping of the unsteady ring-vortex lattice (paper, Section 5; Katz & Plotkin,
//! Ch. 13), set up to reproduce PteraSoftware's unsteady ring VLM on the same lattice.
//!
//! Each step, at time tₙ:
//! 1. The lattice takes the wings' poses: panel corners on the mean surface, ring vortex
//!    leading legs at the panel quarter chords, collocation points at the 3/4 chord. The
//!    trailing-edge rings' back legs sit a quarter of a step's travel behind the trailing
//!    edge (Lambert, as PteraSoftware), so the first wake row is a quarter step short.
//! 2. No penetration at the collocation points (the linear system A Γ = b, rebuilt and
//!    LU-factorised every step because flapping moves the wings relative to each other):
//!    `(V∞ + V_motion + V_wake + Σ_j A_ij Γ_j) · n_i = 0`.
//! 3. Loads from the unsteady Bernoulli equation in its vortex-lattice form: the
//!    Kutta–Joukowski force `ρ Γ_e (V_e × l_e)` on every bound filament with its net
//!    circulation Γ_e and the local relative velocity V_e, plus the dΓ/dt term
//!    `ρ (Γ − Γ_prev)/Δt · A n` of each panel.
//! 4. Kutta condition and shedding: the trailing-edge rings' current strengths become a new
//!    row of wake rings; every wake vertex moves with the local velocity (free stream plus
//!    everything induced: a force-free wake) or with the free stream only.
//!
//! Frame: body axes, moving with the body. The air at rest is seen from the body as the
//! velocity `−(v_O + ω × x)`; the wing's motion relative to the body enters through
//! backward differences of the lattice points over one step (as PteraSoftware does).
//!
//! With [`PanelConfig::mirror`], symmetric flight (no sideslip, roll or yaw rate) is solved
//! for the right wing only, with the left wing and its wake as mirror images: half the
//! unknowns and half the evaluation points, and an exactly symmetric flow (where a chaotic
//! free wake would break the symmetry, see [`PanelConfig::mirror`]). An asymmetric step turns
//! the mirror off for good.

use super::biot_savart::{CoreModel, Field, Segments};
use super::camber::Camber;
use super::lattice::{edge_ends, for_each_edge, ring_legs, EdgeKind, Grid};
use super::tree::SegmentTree;
use crate::aero::{BodyMotion, Coefficients, Loads};
use crate::kinematics::{Side, WingKinematics, WingPose};
use nalgebra::{DMatrix, DVector, Vector3};

type V3 = Vector3<f64>;

/// Wake vertices above which the bound rings' velocity at them is taken from a tree (a few
/// hundred bound filaments: the tree pays off once most vertices are far downstream).
const TREE_MIN_POINTS: usize = 1000;

fn v3(p: [f64; 3]) -> V3 {
    V3::new(p[0], p[1], p[2])
}

fn arr(v: &V3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Serde adapter for the pair of wing-frame corner sets.
mod corner_serde {
    use super::V3;
    use crate::aero::serde_vec3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct Pair(
        #[serde(with = "serde_vec3::vec")] Vec<V3>,
        #[serde(with = "serde_vec3::vec")] Vec<V3>,
    );

    pub fn serialize<S: Serializer>(c: &[Vec<V3>; 2], s: S) -> Result<S::Ok, S::Error> {
        Pair(c[0].clone(), c[1].clone()).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[Vec<V3>; 2], D::Error> {
        Pair::deserialize(d).map(|p| [p.0, p.1])
    }
}

/// Parameters of the vortex-lattice model.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PanelConfig {
    /// Chordwise panels per wing (uniform spacing).
    pub chordwise: usize,
    /// Spanwise panels per wing (uniform spacing).
    pub spanwise: usize,
    /// Section mean line.
    pub camber: Camber,
    /// Time steps per flapping cycle: Δt = T / steps. PteraSoftware's default makes a wake
    /// row as long as a chordwise panel, Δt = (c / chordwise) / V.
    pub steps_per_cycle: usize,
    /// Force-free wake (true) or wake convected with the free stream (false).
    pub free_wake: bool,
    /// Wake length kept, in cycles (rows = cycles × steps); 0 keeps the whole wake.
    pub wake_cycles: usize,
    /// Air density ρ (kg/m³).
    pub rho: f64,
    /// Vortex core regularisation of wake filaments.
    pub core: CoreModel,
    /// Core radius of the bound filaments (m). PteraSoftware 5.1.0 regularises its bound
    /// rings exactly as its wake rings, with `r_c0 = 0.03 × standard mean chord` (age 0),
    /// i.e. 2.4 mm for the 80 mm chord; zero gives its *steady* ring VLM, which has no core
    /// (`tests/reference/ptera/steady_ref.csv`). The core matters where the two wing roots
    /// interpenetrate (1 mm root gap, bottom of the stroke): there the root filaments of the
    /// wing and its mirror image cross, and a smaller core lets them induce large spurious
    /// root forces.
    pub bound_core: f64,
    /// Wake filaments ring by ring, each ring's four legs with that ring's own core (age and
    /// |Γ| in the Squire term), as PteraSoftware sums them (true); or each shared edge once
    /// with its net circulation and the mean core of the rings it borders (false: half the
    /// wake filaments). With true the prescribed-wake histories of the reference case agree
    /// with PteraSoftware's to four digits (`docs/panel-method.md`).
    #[serde(default)]
    pub ring_cores: bool,
    /// Barnes–Hut opening parameter θ for the wake's induced velocities (0 = direct sums).
    pub tree_theta: f64,
    /// Threads for the Biot–Savart sums (1 = no thread spawned).
    pub threads: usize,
    /// Join the two wing roots' wakes into one sheet: after every convection, each root wake
    /// vertex of one wing and its partner of the other (same row) move to their midpoint.
    ///
    /// Why: with a root gap of a few millimetres, each root sheds a trailing vortex of its
    /// root circulation, of opposite sense, a few millimetres from the other (the paper's
    /// roots even cross the plane of symmetry at the bottom of the stroke, 10 deg incidence
    /// about the leading edge). Such a pair drives itself at Γ/(2πd), about 10 m/s for
    /// Γ ≈ 0.4 m²/s and d ≈ 5 mm: as fast as the stream, it throws the root wake vertices
    /// forward onto the wing, whose root circulation then jumps from step to step, and
    /// through the dΓ/dt term the lift spikes (docs/panel-method.md, "Root wake"). Behind the
    /// trailing edge nothing separates the two roots' flows: the sheets meet, and there the
    /// two root vortices cancel, but for the difference of the roots' circulations, which is
    /// zero in symmetric flight. Off (PteraSoftware's model) in [`PanelConfig::reference`].
    #[serde(default)]
    pub joined_root_wake: bool,
    /// Solve symmetric flight with a mirror image of the right wing (half the cost). The
    /// flow is then exactly symmetric; with a free wake through interpenetrating wing roots
    /// (1 mm root gap) the two-wing flow breaks that symmetry by round-off growth, and its
    /// loads differ from the mirrored ones (`docs/panel-method.md`, "Free wake").
    pub mirror: bool,
}

impl PanelConfig {
    /// PteraSoftware's set-up of the reference case (`tests/reference/ptera/`): 4 × 12
    /// panels, Clark Y mean line, 80 steps per cycle, whole free wake, ρ = 1.225,
    /// ν = 1.5e-5, Squire 1e-4; initial wake core 2.4 mm (3 % of the 80 mm chord, the value
    /// PteraSoftware uses after Ramasamy & Leishman), the same 2.4 mm for the bound rings
    /// (see [`PanelConfig::bound_core`]); direct sums on one thread, mirror image in
    /// symmetric flight.
    pub fn reference() -> Self {
        Self {
            chordwise: 4,
            spanwise: 12,
            camber: Camber::ClarkY,
            steps_per_cycle: 80,
            free_wake: true,
            wake_cycles: 0,
            rho: crate::aero::SEA_LEVEL_DENSITY,
            core: CoreModel {
                initial_radius: 2.4e-3,
                viscosity: 1.5e-5,
                squire: 1e-4,
            },
            bound_core: 2.4e-3,
            ring_cores: true,
            tree_theta: 0.0,
            threads: 1,
            mirror: true,
            joined_root_wake: false,
        }
    }
}

/// One wing's lattice, wake and loads.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct WingState {
    side: Side,
    /// Ring loop orientation: +1 on the right wing; −1 on the left, whose grid is the mirror
    /// image, so that positive strength means positive lift on both.
    sign: f64,
    /// Ring vertices, (chordwise + 1) rows.
    rings: Grid,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    te: Vec<V3>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    prev_te: Vec<V3>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    colloc: Vec<V3>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    prev_colloc: Vec<V3>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    normal: Vec<V3>,
    area: Vec<f64>,
    /// Wing edges in `for_each_edge` order: midpoints, vectors, previous midpoints.
    #[serde(with = "crate::aero::serde_vec3::vec")]
    edge_mid: Vec<V3>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    edge_vec: Vec<V3>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    prev_edge_mid: Vec<V3>,
    gamma: Vec<f64>,
    gamma_prev: Vec<f64>,
    /// Wake vertices behind the trailing-edge row, oldest row first.
    wake: Grid,
    /// Wake ring strengths, oldest row first.
    wake_gamma: Vec<f64>,
    /// Age of each wake ring row (s), oldest first.
    wake_age: Vec<f64>,
    #[serde(with = "crate::aero::serde_vec3::vec")]
    panel_force: Vec<V3>,
    loads: Loads,
}

impl WingState {
    fn mirrored(&self) -> Self {
        let m = |v: &V3| V3::new(v.x, -v.y, v.z);
        let mv = |a: &[V3]| a.iter().map(m).collect::<Vec<_>>();
        let mut w = self.clone();
        w.side = Side::Left;
        w.sign = -self.sign;
        w.rings.mirror();
        w.wake.mirror();
        w.te = mv(&self.te);
        w.prev_te = mv(&self.prev_te);
        w.colloc = mv(&self.colloc);
        w.prev_colloc = mv(&self.prev_colloc);
        w.normal = mv(&self.normal);
        w.edge_mid = mv(&self.edge_mid);
        w.edge_vec = mv(&self.edge_vec);
        w.prev_edge_mid = mv(&self.prev_edge_mid);
        w.panel_force = mv(&self.panel_force);
        w.loads = mirror_loads(&self.loads);
        w
    }

    /// Number of wake ring rows.
    fn wake_rows(&self) -> usize {
        self.wake.rows()
    }

    /// Wake vertex (q, c), q = 0 the trailing-edge ring row, q ≥ 1 downstream.
    fn wake_pt(&self, q: usize, c: usize) -> [f64; 3] {
        let nc = self.rings.rows() - 1;
        if q == 0 {
            self.rings.at(nc, c)
        } else {
            self.wake.at(self.wake_rows() - q, c)
        }
    }

    /// Wake ring (q, j) strength, q = 0 the newest.
    fn wake_ring(&self, q: usize, j: usize) -> f64 {
        let ns = self.rings.cols - 1;
        self.wake_gamma[(self.wake_rows() - 1 - q) * ns + j]
    }

    fn wake_ring_age(&self, q: usize) -> f64 {
        self.wake_age[self.wake_rows() - 1 - q]
    }
}

/// Loads of the mirror image (plane y = 0) of a wing: force reflects as a vector, moment
/// as a pseudo-vector (M' = −S M with S = diag(1, −1, 1)).
fn mirror_loads(l: &Loads) -> Loads {
    Loads {
        force: V3::new(l.force.x, -l.force.y, l.force.z),
        moment: V3::new(-l.moment.x, l.moment.y, -l.moment.z),
        power: l.power,
    }
}

/// The evaluation points of one step in one [`Field`], with the velocity induced at them:
/// per stored wing its collocation points, wing edge midpoints and (free wake) wake vertices.
struct StepField {
    field: Field,
    /// Per stored wing: where its collocation points, edge midpoints and wake vertices start
    /// in `field`.
    offsets: Vec<(usize, usize, usize)>,
}

/// The unsteady vortex-lattice solver for the wing pair.
///
/// Serializable (serde) as a whole — lattice, wake, circulations and clock — so that a
/// co-simulation can save and restore it (`fmi2SerializeFMUstate`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PanelSolver {
    cfg: PanelConfig,
    kin: WingKinematics<f64>,
    dt: f64,
    time: f64,
    step: usize,
    mirror: bool,
    wings: Vec<WingState>,
    /// Wing-frame panel corners (chordwise + 1) × (spanwise + 1), right/left.
    #[serde(with = "corner_serde")]
    corners_w: [Vec<V3>; 2],
}

/// Result of one time step.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepLoads {
    /// Time of the step (s).
    pub time: f64,
    /// Loads of the right and the left wing, about O in body axes.
    pub wings: [Loads; 2],
}

impl StepLoads {
    /// Both wings together.
    pub fn total(&self) -> Loads {
        self.wings[0] + self.wings[1]
    }
}

impl PanelSolver {
    /// Solver at time `t0` (s) for the wing pair `kin`.
    pub fn new(cfg: PanelConfig, kin: WingKinematics<f64>, t0: f64) -> Self {
        let dt = kin.period() / cfg.steps_per_cycle as f64;
        let (nc, ns) = (cfg.chordwise, cfg.spanwise);
        let corners = |side: Side| -> Vec<V3> {
            let mut v = Vec::with_capacity((nc + 1) * (ns + 1));
            for i in 0..=nc {
                let xc = i as f64 / nc as f64;
                let s = xc * kin.chord;
                let zc = cfg.camber.height(xc) * kin.chord;
                for j in 0..=ns {
                    let ys = j as f64 / ns as f64 * kin.span;
                    v.push(kin.wing_point(side, s, ys, zc));
                }
            }
            v
        };
        let corners_w = [corners(Side::Right), corners(Side::Left)];
        let sides: &[Side] = if cfg.mirror {
            &[Side::Right]
        } else {
            &Side::BOTH
        };
        let wings = sides
            .iter()
            .map(|&side| WingState {
                side,
                sign: side.sign::<f64>(),
                rings: Grid::new(ns + 1),
                te: vec![],
                prev_te: vec![],
                colloc: vec![],
                prev_colloc: vec![],
                normal: vec![],
                area: vec![],
                edge_mid: vec![],
                edge_vec: vec![],
                prev_edge_mid: vec![],
                gamma: vec![0.0; nc * ns],
                gamma_prev: vec![0.0; nc * ns],
                wake: Grid::new(ns + 1),
                wake_gamma: vec![],
                wake_age: vec![],
                panel_force: vec![V3::zeros(); nc * ns],
                loads: Loads::default(),
            })
            .collect();
        Self {
            cfg,
            kin,
            dt,
            time: t0,
            step: 0,
            mirror: cfg.mirror,
            wings,
            corners_w,
        }
    }

    /// Time step Δt (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of the next step (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Model parameters.
    pub fn config(&self) -> &PanelConfig {
        &self.cfg
    }

    /// Wing kinematics; change e.g. the feathering amplitude between steps (control).
    pub fn kinematics_mut(&mut self) -> &mut WingKinematics<f64> {
        &mut self.kin
    }

    /// Reference area S = 2·span·chord (m²) of the pair.
    pub fn s_ref(&self) -> f64 {
        2.0 * self.kin.span * self.kin.chord
    }

    /// Coefficients of `loads` with S = 2·span·chord, c_ref = chord.
    pub fn coefficients(&self, loads: &Loads, body: &BodyMotion) -> Coefficients {
        Coefficients::of(loads, body, self.cfg.rho, self.s_ref(), self.kin.chord)
    }

    /// Number of wake ring rows behind each wing.
    pub fn wake_rows(&self) -> usize {
        self.wings[0].wake_rows()
    }

    /// Whether the left wing is currently a mirror image.
    pub fn is_mirrored(&self) -> bool {
        self.mirror
    }

    fn max_wake_rows(&self) -> usize {
        if self.cfg.wake_cycles == 0 {
            usize::MAX
        } else {
            self.cfg.wake_cycles * self.cfg.steps_per_cycle
        }
    }

    /// Air velocity seen at body point `x`: −(v_O + ω × x) (m/s).
    fn free_stream(body: &BodyMotion, x: &V3) -> V3 {
        -(body.velocity + body.rates.cross(x))
    }

    /// Place wing `w`'s lattice at the pose `pose`, given the corners' previous positions
    /// (for the trailing-edge velocity); returns nothing, fills the geometry.
    fn place(&mut self, w: usize, pose: &WingPose<f64>, body: &BodyMotion) {
        let (nc, ns) = (self.cfg.chordwise, self.cfg.spanwise);
        let cols = ns + 1;
        let k = if self.wings[w].side == Side::Right {
            0
        } else {
            1
        };
        let corner: Vec<V3> = self.corners_w[k].iter().map(|r| pose.position(r)).collect();
        let c = |i: usize, j: usize| corner[i * cols + j];
        let dt = self.dt;
        let up = pose.upper_normal();
        let wing = &mut self.wings[w];
        let te_now: Vec<V3> = (0..cols).map(|j| c(nc, j)).collect();
        let prev_te = if wing.te.is_empty() {
            te_now.clone()
        } else {
            wing.te.clone()
        };
        wing.prev_te = prev_te;
        wing.te = te_now;
        wing.rings.clear();
        for i in 0..nc {
            for j in 0..cols {
                wing.rings
                    .push(arr(&(c(i, j) + 0.25 * (c(i + 1, j) - c(i, j)))));
            }
        }
        for j in 0..cols {
            let p = wing.te[j];
            let v_te = (p - wing.prev_te[j]) / dt;
            let back = p + 0.25 * dt * (Self::free_stream(body, &p) - v_te);
            wing.rings.push(arr(&back));
        }
        wing.colloc.clear();
        wing.normal.clear();
        wing.area.clear();
        for i in 0..nc {
            for j in 0..ns {
                let l = c(i, j) + 0.75 * (c(i + 1, j) - c(i, j));
                let r = c(i, j + 1) + 0.75 * (c(i + 1, j + 1) - c(i, j + 1));
                wing.colloc.push(0.5 * (l + r));
                let d1 = c(i + 1, j + 1) - c(i, j);
                let d2 = c(i, j + 1) - c(i + 1, j);
                let n = d1.cross(&d2);
                wing.area.push(0.5 * n.norm());
                let n = n.normalize();
                wing.normal.push(if n.dot(&up) < 0.0 { -n } else { n });
            }
        }
        wing.edge_mid.clear();
        wing.edge_vec.clear();
        let rings = &wing.rings;
        for_each_edge(
            nc,
            cols,
            |_, _| 0.0,
            |kind, r, j, _| {
                let (a, b) = edge_ends(kind, r, j, |r, c| rings.at(r, c));
                let (a, b) = (v3(a), v3(b));
                wing.edge_mid.push(0.5 * (a + b));
                wing.edge_vec.push(b - a);
            },
        );
    }

    /// Filaments of all wakes (with images when mirrored), cores grown with age.
    fn wake_segments(&self) -> Segments {
        let mut seg = Segments::new();
        let core = self.cfg.core;
        let cols = self.cfg.spanwise + 1;
        for w in &self.wings {
            let m = w.wake_rows();
            if m == 0 {
                continue;
            }
            if self.cfg.ring_cores {
                // PteraSoftware's sums: every ring's four legs, each with the ring's own core
                // (its age and |Γ|), so a shared edge is two filaments of different cores.
                // Each edge is still evaluated once, with both (Γ, core) pairs.
                let ns = cols - 1;
                let ring = |q: usize, j: usize| {
                    let g = w.wake_ring(q, j);
                    (w.sign * g, core.radius_sq(w.wake_ring_age(q), g.abs()))
                };
                let none = (0.0, core.initial_radius * core.initial_radius);
                for q in 0..=m {
                    for j in 0..ns {
                        // Front leg of ring q (+Γ), back leg of ring q − 1 (−Γ).
                        let (a, b) = edge_ends(EdgeKind::Spanwise, q, j, |q, c| w.wake_pt(q, c));
                        let f = if q < m { ring(q, j) } else { none };
                        let r = if q > 0 { ring(q - 1, j) } else { none };
                        seg.push_pair(a, b, f, (-r.0, r.1));
                    }
                }
                for q in 0..m {
                    for j in 0..cols {
                        // Right leg of ring (q, j − 1) (+Γ), left leg of ring (q, j) (−Γ).
                        let (a, b) = edge_ends(EdgeKind::Chordwise, q, j, |q, c| w.wake_pt(q, c));
                        let l = if j > 0 { ring(q, j - 1) } else { none };
                        let r = if j < ns { ring(q, j) } else { none };
                        seg.push_pair(a, b, l, (-r.0, r.1));
                    }
                }
                continue;
            }
            for_each_edge(
                m,
                cols,
                |q, j| w.sign * w.wake_ring(q, j),
                |kind, q, j, g| {
                    let (a, b) = edge_ends(kind, q, j, |q, c| w.wake_pt(q, c));
                    // Age and |Γ| of the filament: mean over the rings it borders (each ring's
                    // core grows with its own age in PteraSoftware's ring-based sums).
                    let (mut age, mut gabs, mut n) = (0.0, 0.0, 0.0);
                    let mut add = |q: usize, j: usize| {
                        age += w.wake_ring_age(q);
                        gabs += w.wake_ring(q, j).abs();
                        n += 1.0;
                    };
                    match kind {
                        EdgeKind::Spanwise => {
                            if q > 0 {
                                add(q - 1, j);
                            }
                            if q < m {
                                add(q, j);
                            }
                        }
                        EdgeKind::Chordwise => {
                            if j > 0 {
                                add(q, j - 1);
                            }
                            if j < cols - 1 {
                                add(q, j);
                            }
                        }
                    }
                    let rc2 = core.radius_sq(age / n, gabs / n);
                    seg.push(a, b, g, rc2);
                },
            );
        }
        if self.mirror {
            seg.append_mirror_images();
        }
        seg
    }

    /// Filaments of the bound rings (current Γ), with images when mirrored.
    fn bound_segments(&self) -> Segments {
        let mut seg = Segments::new();
        let bc2 = self.cfg.bound_core * self.cfg.bound_core;
        let te2 = self.cfg.core.initial_radius.powi(2);
        let (nc, cols) = (self.cfg.chordwise, self.cfg.spanwise + 1);
        for w in &self.wings {
            let ns = cols - 1;
            for_each_edge(
                nc,
                cols,
                |r, j| w.sign * w.gamma[r * ns + j],
                |kind, r, j, g| {
                    let (a, b) = edge_ends(kind, r, j, |r, c| w.rings.at(r, c));
                    // The trailing-edge filament coincides with the first wake row's front leg:
                    // it takes the wake's initial core so that the two cancel exactly when the
                    // circulation is steady (no spurious residual filament at the edge).
                    let c2 = if kind == EdgeKind::Spanwise && r == nc {
                        te2.max(bc2)
                    } else {
                        bc2
                    };
                    seg.push(a, b, g, c2);
                },
            );
        }
        if self.mirror {
            seg.append_mirror_images();
        }
        seg
    }

    /// Advance one step with the body moving as `body`; returns the loads at this step.
    ///
    /// The steps in order, as PteraSoftware's unsteady solver takes them: the lattices take
    /// the wings' poses, the wake and bound rings' influences on the collocation points, the
    /// ring strengths, the solved bound rings' velocity at the edges and wake vertices, the
    /// loads, the shedding of a new wake row and the wake's convection.
    pub fn step(&mut self, body: &BodyMotion) -> StepLoads {
        let asymmetric = body.velocity.y != 0.0
            || body.rates.x != 0.0
            || body.rates.z != 0.0
            || self.kin.feather_differential != 0.0;
        if self.mirror && asymmetric {
            let left = self.wings[0].mirrored();
            self.wings.push(left);
            self.mirror = false;
        }
        let t = self.time;
        self.place_lattices(body);
        let (mut points, a, rhs) = self.influences(body);
        self.strengths(a, &rhs);
        self.add_bound_velocities(&mut points);
        self.loads(body, &points);
        self.shed();
        self.convect(body, &points);

        let right = self.wings[0].loads;
        let left = if self.mirror {
            mirror_loads(&right)
        } else {
            self.wings[1].loads
        };
        self.step += 1;
        self.time = t + self.dt;
        StepLoads {
            time: t,
            wings: [right, left],
        }
    }

    /// Geometry: every stored wing's lattice at its pose at the step's time tₙ (body axes, m),
    /// the previous collocation points and edge midpoints kept for the motion's backward
    /// differences. At the first step the "previous" lattice is the pose one step earlier,
    /// so the wing starts already moving rather than from an impulsive jerk of motion.
    fn place_lattices(&mut self, body: &BodyMotion) {
        let dt = self.dt;
        let t = self.time;
        for w in 0..self.wings.len() {
            let side = self.wings[w].side;
            if self.step == 0 {
                let pose0 = self.kin.pose(side, &self.kin.angles_of(side, t - dt));
                self.place(w, &pose0, body);
                let wing = &mut self.wings[w];
                wing.prev_colloc = wing.colloc.clone();
                wing.prev_edge_mid = wing.edge_mid.clone();
            } else {
                let wing = &mut self.wings[w];
                wing.prev_colloc = std::mem::take(&mut wing.colloc);
                wing.prev_edge_mid = std::mem::take(&mut wing.edge_mid);
            }
            let pose = self.kin.pose(side, &self.kin.angles_of(side, t));
            self.place(w, &pose, body);
        }
    }

    /// Influences: the evaluation points of the step (collocation points, wing edge
    /// midpoints, wake vertices when the wake is free) with the velocity the wakes induce at
    /// them (m/s, body axes), and the no-penetration system over all stored wings' panels
    /// (step 2 of the module docs): `A` the normal velocity at collocation point i of bound
    /// ring j at unit strength, `b` minus the normal velocity of the free stream, the wing's
    /// motion and the wakes there.
    fn influences(&self, body: &BodyMotion) -> (StepField, DMatrix<f64>, DVector<f64>) {
        let (nc, ns) = (self.cfg.chordwise, self.cfg.spanwise);
        let cols = ns + 1;
        let np = nc * ns;
        let dt = self.dt;
        // Evaluation points: collocation, wing edge midpoints, wake vertices (free wake).
        let mut field = Field::default();
        let mut offsets = Vec::new();
        for w in &self.wings {
            let o_c = field.len();
            w.colloc.iter().for_each(|p| {
                field.push(arr(p));
            });
            let o_e = field.len();
            w.edge_mid.iter().for_each(|p| {
                field.push(arr(p));
            });
            let o_w = field.len();
            if self.cfg.free_wake {
                for q in 0..=w.wake_rows() {
                    for c in 0..cols {
                        field.push(w.wake_pt(q, c));
                    }
                }
            }
            offsets.push((o_c, o_e, o_w));
        }
        let threads = self.cfg.threads;
        let wake_seg = self.wake_segments();
        // The tree pays off once the wake holds many filaments.
        if self.cfg.tree_theta > 0.0 && wake_seg.len() > 2000 {
            SegmentTree::new(&wake_seg).add_induced(&mut field, self.cfg.tree_theta, threads);
        } else {
            field.add_induced(&wake_seg, threads);
        }

        // No-penetration system over all stored wings' panels.
        let nw = self.wings.len();
        let n = nw * np;
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut rhs = DVector::<f64>::zeros(n);
        let bc2 = self.cfg.bound_core * self.cfg.bound_core;
        let te2 = self.cfg.core.initial_radius.powi(2);
        let mut colloc_field = Field::default();
        for w in &self.wings {
            for p in &w.colloc {
                colloc_field.push(arr(p));
            }
        }
        for (wj, w) in self.wings.iter().enumerate() {
            for r in 0..nc {
                for j in 0..ns {
                    let mut seg = Segments::new();
                    for (leg, (p, q)) in ring_legs(r, j, |r, c| w.rings.at(r, c))
                        .into_iter()
                        .enumerate()
                    {
                        // Leg 2 of the last row is the trailing-edge filament.
                        let c2 = if leg == 2 && r == nc - 1 {
                            te2.max(bc2)
                        } else {
                            bc2
                        };
                        seg.push(p, q, w.sign, c2);
                    }
                    if self.mirror {
                        seg.append_mirror_images();
                    }
                    let mut f = colloc_field.clone();
                    f.add_induced(&seg, 1);
                    let col = wj * np + r * ns + j;
                    for (wi, wi_state) in self.wings.iter().enumerate() {
                        for i in 0..np {
                            let row = wi * np + i;
                            a[(row, col)] = v3(f.velocity(row)).dot(&wi_state.normal[i]);
                        }
                    }
                }
            }
        }
        for (wi, w) in self.wings.iter().enumerate() {
            let (o_c, _, _) = offsets[wi];
            for i in 0..np {
                let c = w.colloc[i];
                let v_motion = -(c - w.prev_colloc[i]) / dt;
                let v = Self::free_stream(body, &c) + v_motion + v3(field.velocity(o_c + i));
                rhs[wi * np + i] = -v.dot(&w.normal[i]);
            }
        }
        (StepField { field, offsets }, a, rhs)
    }

    /// Strengths: the bound ring circulations Γ (m²/s, positive for positive lift on either
    /// wing) solving `A Γ = b` of [`Self::influences`], the previous step's kept for the
    /// dΓ/dt term of the loads.
    fn strengths(&mut self, a: DMatrix<f64>, rhs: &DVector<f64>) {
        let np = self.cfg.chordwise * self.cfg.spanwise;
        let gamma = a.lu().solve(rhs).expect("singular vortex-lattice system");
        for (wi, w) in self.wings.iter_mut().enumerate() {
            w.gamma_prev = std::mem::take(&mut w.gamma);
            w.gamma = gamma.rows(wi * np, np).iter().copied().collect();
            if self.step == 0 {
                // Impulsive start from rest of the circulation (no wake yet).
                w.gamma_prev = vec![0.0; np];
            }
        }
    }

    /// Adds the velocity induced by the bound rings at their solved strengths (m/s, body
    /// axes) at the edge midpoints and wake vertices of `points` (the collocation points are
    /// not needed any more). The edges (the loads) take the exact sum; the wake vertices,
    /// most of them far downstream of the wings, the tree when the wake uses it.
    fn add_bound_velocities(&self, points: &mut StepField) {
        let StepField { field, offsets } = points;
        let threads = self.cfg.threads;
        let bound_seg = self.bound_segments();
        let (mut edges, mut verts) = (Field::default(), Field::default());
        let (mut edge_index, mut vert_index) = (Vec::new(), Vec::new());
        for (wi, &(_, o_e, o_w)) in offsets.iter().enumerate() {
            let end = offsets.get(wi + 1).map_or(field.len(), |o| o.0);
            for i in o_e..end {
                let (f, index) = if i < o_w {
                    (&mut edges, &mut edge_index)
                } else {
                    (&mut verts, &mut vert_index)
                };
                index.push(i);
                f.push([field.x[i], field.y[i], field.z[i]]);
            }
        }
        edges.add_induced(&bound_seg, threads);
        if self.cfg.tree_theta > 0.0 && verts.len() > TREE_MIN_POINTS {
            SegmentTree::new(&bound_seg).add_induced(&mut verts, self.cfg.tree_theta, threads);
        } else {
            verts.add_induced(&bound_seg, threads);
        }
        for (f, index) in [(&edges, &edge_index), (&verts, &vert_index)] {
            for (k, &i) in index.iter().enumerate() {
                field.u[i] += f.u[k];
                field.v[i] += f.v[k];
                field.w[i] += f.w[k];
            }
        }
    }

    /// Loads (step 3 of the module docs): per stored wing, the Kutta–Joukowski force on every
    /// bound filament with its net circulation and local relative velocity, plus each panel's
    /// dΓ/dt force along its normal; their sum, moment about O (body axes, N and N·m) and the
    /// power the actuators deliver (W), and the forces attributed to the panels.
    fn loads(&mut self, body: &BodyMotion, points: &StepField) {
        let (nc, ns) = (self.cfg.chordwise, self.cfg.spanwise);
        let cols = ns + 1;
        let np = nc * ns;
        let dt = self.dt;
        let t = self.time;
        let StepField { field, offsets } = points;
        let rho = self.cfg.rho;
        let kin = self.kin;
        for (wi, w) in self.wings.iter_mut().enumerate() {
            let (_, o_e, _) = offsets[wi];
            let pose = kin.pose(w.side, &kin.angles_of(w.side, t));
            let mut loads = Loads::default();
            w.panel_force.iter_mut().for_each(|f| *f = V3::zeros());
            let (gam, sign) = (&w.gamma, w.sign);
            let m = w.wake_rows();
            let newest: Vec<f64> = (0..ns)
                .map(|j| if m > 0 { w.wake_ring(0, j) } else { 0.0 })
                .collect();
            let mut nets = Vec::with_capacity(w.edge_mid.len());
            for_each_edge(
                nc,
                cols,
                |r, j| sign * gam[r * ns + j],
                |kind, r, j, g| {
                    let wake_part = if kind == EdgeKind::Spanwise && r == nc {
                        sign * newest[j]
                    } else {
                        0.0
                    };
                    nets.push((kind, r, j, g + wake_part));
                },
            );
            for (e, &(kind, r, j, g)) in nets.iter().enumerate() {
                let x = w.edge_mid[e];
                let v = Self::free_stream(body, &x) - (x - w.prev_edge_mid[e]) / dt
                    + v3(field.velocity(o_e + e));
                let f = rho * g * v.cross(&w.edge_vec[e]);
                loads.force += f;
                loads.moment += x.cross(&f);
                loads.power -= f.dot(&pose.relative_velocity(&x));
                // Attribute the filament force to the panels it borders.
                let mut share = |r: usize, j: usize, s: f64| w.panel_force[r * ns + j] += s * f;
                match kind {
                    EdgeKind::Spanwise => match (r, r == nc) {
                        (0, _) => share(0, j, 1.0),
                        (_, true) => share(nc - 1, j, 1.0),
                        _ => {
                            share(r - 1, j, 0.5);
                            share(r, j, 0.5);
                        }
                    },
                    EdgeKind::Chordwise => {
                        if j == 0 {
                            share(r, 0, 1.0);
                        } else if j == ns {
                            share(r, ns - 1, 1.0);
                        } else {
                            share(r, j - 1, 0.5);
                            share(r, j, 0.5);
                        }
                    }
                }
            }
            for i in 0..np {
                let f = rho * (w.gamma[i] - w.gamma_prev[i]) / dt * w.area[i] * w.normal[i];
                let x = w.colloc[i];
                loads.force += f;
                loads.moment += x.cross(&f);
                loads.power -= f.dot(&pose.relative_velocity(&x));
                w.panel_force[i] += f;
            }
            w.loads = loads;
        }
    }

    /// Shedding (Kutta condition, step 4 of the module docs): the trailing-edge rings'
    /// strengths become the newest wake ring row, of age Δt, and every older row ages by Δt
    /// (s). The new row's vertices are the trailing-edge rings' back legs, which
    /// [`Self::convect`] carries into the wake with the rest.
    fn shed(&mut self) {
        let (nc, ns) = (self.cfg.chordwise, self.cfg.spanwise);
        let dt = self.dt;
        for w in self.wings.iter_mut() {
            let te_row = (nc - 1) * ns;
            w.wake_gamma
                .extend_from_slice(&w.gamma[te_row..te_row + ns]);
            // PteraSoftware's age of wake row c (0 = newest) when it next induces velocity:
            // (c + 1) Δt — the newest row has lived through the step that shed it.
            w.wake_age.iter_mut().for_each(|a| *a += dt);
            w.wake_age.push(dt);
        }
    }

    /// Convection: every wake vertex and the trailing-edge rings' back legs move over Δt with
    /// the local velocity (body axes, m/s): the free stream plus everything induced at them
    /// (a force-free wake, `points`) or the free stream only. The rows beyond the wake's
    /// length (`wake_cycles`) then leave, oldest first.
    fn convect(&mut self, body: &BodyMotion, points: &StepField) {
        let cols = self.cfg.spanwise + 1;
        let ns = self.cfg.spanwise;
        let dt = self.dt;
        let StepField { field, offsets } = points;
        let max_rows = self.max_wake_rows();
        let free = self.cfg.free_wake;
        for (wi, w) in self.wings.iter_mut().enumerate() {
            let (_, _, o_w) = offsets[wi];
            let m = w.wake_rows();
            let mut new = Grid::new(cols);
            // Downstream rows first in storage (oldest first): q = m … 0.
            for q in (0..=m).rev() {
                for c in 0..cols {
                    let p = v3(w.wake_pt(q, c));
                    let mut v = Self::free_stream(body, &p);
                    if free {
                        v += v3(field.velocity(o_w + q * cols + c));
                    }
                    new.push(arr(&(p + v * dt)));
                }
            }
            w.wake = new;
            let rows = w.wake_rows();
            if rows > max_rows {
                let k = rows - max_rows;
                w.wake.drop_front_rows(k);
                w.wake_gamma.drain(..k * ns);
                w.wake_age.drain(..k);
            }
        }
        if self.cfg.joined_root_wake {
            self.join_root_wakes();
        }
    }

    /// The wakes of the two wing roots as one sheet (see [`PanelConfig::joined_root_wake`]):
    /// every root wake vertex of the right wing and its partner of the left wing move to their
    /// midpoint, which in symmetric flight lies on the plane of symmetry (mirrored: the right
    /// wing's root wake vertices onto y = 0).
    fn join_root_wakes(&mut self) {
        if self.mirror {
            let wake = &mut self.wings[0].wake;
            for r in 0..wake.rows() {
                let [x, _, z] = wake.at(r, 0);
                wake.set(r, 0, [x, 0.0, z]);
            }
            return;
        }
        let [right, left] = &mut self.wings[..] else {
            unreachable!("two wings when not mirrored")
        };
        for r in 0..right.wake.rows() {
            let (a, b) = (v3(right.wake.at(r, 0)), v3(left.wake.at(r, 0)));
            let mid = arr(&(0.5 * (a + b)));
            right.wake.set(r, 0, mid);
            left.wake.set(r, 0, mid);
        }
    }

    /// Step until the solver's time reaches `t_end` (s) with the body moving as `body`;
    /// returns the loads of the last step taken (`None` if no step was due). For a
    /// co-simulation master whose communication step is not a multiple of Δt.
    pub fn advance_to(&mut self, t_end: f64, body: &BodyMotion) -> Option<StepLoads> {
        let mut last = None;
        while self.time <= t_end + 1e-9 * self.dt {
            last = Some(self.step(body));
        }
        last
    }

    /// Forces (N, body axes) on the panels of one wing, index `r · spanwise + j` (chordwise
    /// row r from the leading edge, spanwise column j from the root), at the last step.
    pub fn panel_forces(&self, side: Side) -> Vec<V3> {
        match (side, self.mirror) {
            (Side::Right, _) => self.wings[0].panel_force.clone(),
            (Side::Left, true) => self.wings[0]
                .panel_force
                .iter()
                .map(|f| V3::new(f.x, -f.y, f.z))
                .collect(),
            (Side::Left, false) => self.wings[1].panel_force.clone(),
        }
    }

    /// Ring strengths Γ (m²/s, positive lifting) of one wing at the last step.
    pub fn circulation(&self, side: Side) -> Vec<f64> {
        match (side, self.mirror) {
            (Side::Left, false) => self.wings[1].gamma.clone(),
            _ => self.wings[0].gamma.clone(),
        }
    }

    /// Kelvin's theorem, discretely: for each spanwise column of each stored wing, the sum of
    /// the net circulations of all spanwise filaments (bound and wake) along the column —
    /// the circulation about a contour enclosing the whole section of wing and wake. Zero to
    /// round-off when the wake is not truncated. Also returns Σ Γ (b − a) over every
    /// filament entering the Biot–Savart sums (zero for closed loops).
    pub fn kelvin_residuals(&self) -> (Vec<f64>, [f64; 3]) {
        let (nc, cols) = (self.cfg.chordwise, self.cfg.spanwise + 1);
        let ns = cols - 1;
        let mut strips = Vec::new();
        for w in &self.wings {
            let mut s = vec![0.0; ns];
            for_each_edge(
                nc,
                cols,
                |r, j| w.gamma[r * ns + j],
                |k, _, j, g| {
                    if k == EdgeKind::Spanwise {
                        s[j] += g;
                    }
                },
            );
            let m = w.wake_rows();
            if m > 0 {
                for_each_edge(
                    m,
                    cols,
                    |q, j| w.wake_ring(q, j),
                    |k, _, j, g| {
                        if k == EdgeKind::Spanwise {
                            s[j] += g;
                        }
                    },
                );
            }
            strips.extend(s);
        }
        let mut all = self.wake_segments();
        let b = self.bound_segments();
        let (m1, m2) = (all.circulation_moment(), b.circulation_moment());
        all.clear();
        (strips, [m1[0] + m2[0], m1[1] + m2[1], m1[2] + m2[2]])
    }

    /// Lattices for output: per wing (both, mirrors materialised), the ring vertex grid
    /// (wing then wake rows, downstream order) and ring strengths, and the number of bound
    /// ring rows.
    pub fn lattices(&self) -> Vec<(Grid, Vec<f64>, usize)> {
        let mut out = Vec::new();
        let mut push = |w: &WingState| {
            let nc = w.rings.rows() - 1;
            let ns = w.rings.cols - 1;
            let mut g = Grid::new(w.rings.cols);
            for r in 0..nc {
                for c in 0..w.rings.cols {
                    g.push(w.rings.at(r, c));
                }
            }
            for q in 0..=w.wake_rows() {
                for c in 0..w.rings.cols {
                    g.push(w.wake_pt(q, c));
                }
            }
            let mut gam = w.gamma.clone();
            for q in 0..w.wake_rows() {
                for j in 0..ns {
                    gam.push(w.wake_ring(q, j));
                }
            }
            out.push((g, gam, nc));
        };
        for w in &self.wings {
            push(w);
        }
        if self.mirror {
            push(&self.wings[0].mirrored());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A solver restored from its serialized state continues exactly as the original
    /// (bit for bit): the state holds everything the next step needs.
    #[test]
    fn serialized_state_continues_identically() {
        let cfg = PanelConfig {
            chordwise: 2,
            spanwise: 3,
            steps_per_cycle: 12,
            ..PanelConfig::reference()
        };
        let body = BodyMotion::wind_tunnel(8.0, 0.0);
        let mut a = PanelSolver::new(cfg, WingKinematics::paper(), 0.0);
        for _ in 0..5 {
            a.step(&body);
        }
        let bytes = postcard::to_stdvec(&a).unwrap();
        let mut b: PanelSolver = postcard::from_bytes(&bytes).unwrap();
        for _ in 0..4 {
            assert_eq!(a.step(&body), b.step(&body));
        }
        assert_eq!(a.wake_rows(), b.wake_rows());
    }

    #[test]
    fn advance_to_takes_every_due_step_once() {
        let cfg = PanelConfig {
            chordwise: 1,
            spanwise: 2,
            steps_per_cycle: 10,
            ..PanelConfig::reference()
        };
        let kin = WingKinematics::paper();
        let body = BodyMotion::wind_tunnel(8.0, 0.0);
        let mut s = PanelSolver::new(cfg, kin, 0.0);
        let dt = s.dt();
        // Steps at 0, dt, 2dt, 3dt are due by 3.5 dt.
        let l = s.advance_to(3.5 * dt, &body).unwrap();
        assert!((l.time - 3.0 * dt).abs() < 1e-12);
        assert!((s.time() - 4.0 * dt).abs() < 1e-12);
        assert_eq!(s.wake_rows(), 4);
        assert!(s.advance_to(3.9 * dt, &body).is_none());
    }
}
