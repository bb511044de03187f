//! The plant driven by the panel method (`aeroModel = panel`): wind tunnel against a direct
//! `PanelSolver` run, free flight from the trim, save/restore, symmetry, roll stability of
//! the explicit coupling.

use animalopter::aero::panel::PanelSolver;
use animalopter::aero::polar::SectionModel;
use animalopter::aero::{BodyMotion, Coefficients};
use animalopter::dynamics::Controls;
use animalopter::flight::{AeroModel, FlightConfig, FlightSim, FlightState};

fn clark() -> SectionModel {
    SectionModel::clark_y()
        .expect("Clark Y polar crates/physics/data/clarky_polar.csv (from tests/reference/polar)")
}

/// Trimmed default plant on a coarse lattice (2 × 6 panels, 20 steps per cycle, 2 wake
/// cycles) so that seconds of flight take seconds of computing.
fn coarse() -> FlightConfig {
    let mut cfg = FlightConfig::trimmed_default();
    cfg.aero_model = AeroModel::Panel;
    cfg.panel.chordwise = 2;
    cfg.panel.spanwise = 6;
    cfg.panel.steps_per_cycle = 20;
    cfg.panel.wake_cycles = 2;
    cfg.panel.warm_cycles = 2;
    cfg
}

#[test]
fn wind_tunnel_mode_reproduces_a_direct_panel_solver_run() {
    let mut cfg = coarse();
    cfg.wind_tunnel = true;
    cfg.initial.speed = 8.0;
    cfg.initial.alpha = 0.05;
    cfg.controls = Controls::new(0.2, 0.0);
    cfg.panel.warm_cycles = 1;
    let mut sim = FlightSim::new(cfg.clone(), clark()).unwrap();
    let n = cfg.panel.steps_per_cycle;
    let period = 1.0 / cfg.vehicle.wing.frequency;
    let dt = period / n as f64;
    // The same solver, started one cycle before t = 0 (the plant's warm-up), stepped directly.
    let body = BodyMotion::wind_tunnel(8.0, 0.05);
    let mut direct = PanelSolver::new(
        cfg.panel.panel_config(&cfg.vehicle),
        cfg.vehicle.kinematics(0.2),
        -period,
    );
    for _ in 0..n {
        direct.step(&body);
    }
    let mut worst: f64 = 0.0;
    let mut cl_sum = 0.0;
    let mut cl_ends = Vec::new();
    for k in 0..=2 * n {
        let l = direct.step(&body);
        let c = direct.coefficients(&l.total(), &body);
        if (n..2 * n).contains(&k) {
            cl_sum += c.cl;
        }
        if k == n || k == 2 * n {
            cl_ends.push(c.cl);
        }
        if k > 0 {
            sim.advance(dt).unwrap();
        }
        let o = sim.outputs();
        assert!((o.time - l.time).abs() < 1e-12, "{} vs {}", o.time, l.time);
        worst = worst
            .max((o.CL - c.cl).abs())
            .max((o.CD - c.cd).abs())
            .max((o.Cm - c.cm).abs());
    }
    // Same solver, same inputs, same order of operations: identical to round-off (the
    // coefficients are O(1); 1e-12 leaves room for the time being accumulated differently).
    println!("largest coefficient difference {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
    // The cycle mean of the second cycle (the plant closes it at t = 2T) is the trapezoid
    // over the plant's grid (h0) of the held loads: with L_k held on [kΔt_p, (k+1)Δt_p) that is
    // exactly (1/n) Σ_{k=n}^{2n−1} L_k + (h0 / 2T)(L_2n − L_n) — to round-off.
    let o = sim.outputs();
    let expected =
        cl_sum / n as f64 + sim.internal_step() * (cl_ends[1] - cl_ends[0]) / (2.0 * period);
    println!(
        "CL_mean {} vs the direct run's {expected} (difference {:.1e})",
        o.CL_mean,
        (o.CL_mean - expected).abs()
    );
    assert!((o.CL_mean - expected).abs() < 1e-12);
    assert!(sim.panel_solver().unwrap().is_mirrored());
}

#[test]
fn free_flight_from_trim_two_seconds_stable_finite_and_symmetric() {
    let cfg = coarse();
    let mut sim = FlightSim::new(cfg.clone(), clark()).unwrap();
    let mut strip_cfg = cfg.clone();
    strip_cfg.aero_model = AeroModel::Strip;
    strip_cfg.warm_cycles = 6;
    let mut strip = FlightSim::new(strip_cfg, clark()).unwrap();
    let o0 = sim.outputs();
    let t0 = std::time::Instant::now();
    let (mut v_lo, mut v_hi, mut q_max, mut dtheta_max) = (f64::MAX, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..200 {
        sim.advance(0.01).unwrap();
        strip.advance(0.01).unwrap();
        let o = sim.outputs();
        // Symmetric flight stays exactly symmetric (mirror-image lattice; loads cancel exactly).
        assert_eq!(
            [o.v, o.p, o.r, o.phi, o.psi, o.y, o.Fy, o.Mx, o.Mz],
            [0.0; 9]
        );
        v_lo = v_lo.min(o.V);
        v_hi = v_hi.max(o.V);
        q_max = q_max.max(o.q.abs());
        dtheta_max = dtheta_max.max((o.theta - o0.theta).abs());
    }
    let (o, s) = (sim.outputs(), strip.outputs());
    println!(
        "2 s panel ({:.1} s cpu): V {v_lo:.3}..{v_hi:.3}, |q| ≤ {q_max:.3}, |Δθ| ≤ {dtheta_max:.3}, \
         CL_mean {:.4} CD_mean {:.4}; strip at 2 s: V {:.3} θ {:.4} CL_mean {:.4} CD_mean {:.4}; \
         panel θ {:.4}",
        t0.elapsed().as_secs_f64(),
        o.CL_mean,
        o.CD_mean,
        s.V,
        s.theta,
        s.CL_mean,
        s.CD_mean,
        o.theta
    );
    assert!(sim.panel_solver().unwrap().is_mirrored());
    // The panel method is not in trim at the strip theory's trim: held in the stream at the
    // initial state, its wings' mean pitching moment differs (independent wind-tunnel runs
    // of both models, same warm-up). Free flight must drift the way that imbalance says.
    let held = |model| {
        let mut c = cfg.clone();
        c.wind_tunnel = true;
        c.aero_model = model;
        FlightSim::new(c, clark()).unwrap().cm_mean()
    };
    let (cm_panel, cm_strip) = (held(AeroModel::Panel), held(AeroModel::Strip));
    println!("wind tunnel at the trim state: Cm_mean panel {cm_panel:.4}, strip {cm_strip:.4}");
    let theta_drift = o.theta - o0.theta;
    assert!(
        theta_drift * (cm_panel - cm_strip) > 0.0,
        "pitch drift {theta_drift} vs moment imbalance {}",
        cm_panel - cm_strip
    );
    // Stable: no numerical divergence (a wake blow-up or the lagged-apparent-mass loop of the
    // module docs grows by orders of magnitude within a few cycles): over 2 s the speed stays
    // within [0.75, 1.5] V0, the pitch rate below 5 rad/s (strip theory's flapping ripple
    // ~1 rad/s) and the attitude within 1 rad of the start, for the slow pitch-down drift.
    let v0 = cfg.initial.speed;
    assert!(v_lo > 0.75 * v0 && v_hi < 1.5 * v0, "{v_lo} {v_hi}");
    assert!(q_max < 5.0, "{q_max}");
    assert!(dtheta_max < 1.0, "{dtheta_max}");
}

#[test]
fn save_and_restore_continue_bit_identically() {
    let mut cfg = coarse();
    cfg.panel.warm_cycles = 0;
    let mut a = FlightSim::new(cfg.clone(), clark()).unwrap();
    // Stop between panel steps and between grid points.
    a.advance(0.0737).unwrap();
    let bytes = postcard::to_allocvec(a.state()).unwrap();
    let saved: FlightState = postcard::from_bytes(&bytes).unwrap();
    assert!(&saved == a.state());
    let mut b = FlightSim::new(cfg, clark()).unwrap();
    b.set_state(saved).unwrap();
    for h in [0.01, 0.0213, 0.05] {
        a.advance(h).unwrap();
        b.advance(h).unwrap();
        assert_eq!(a.outputs(), b.outputs());
    }
    assert!(a.state() == b.state());
    // A state of another lattice, or a strip-theory state, is refused by this panel plant.
    let mut other = coarse();
    other.panel.spanwise = 5;
    let other = FlightSim::new(other, clark()).unwrap();
    assert!(b.set_state(other.state().clone()).is_err());
    let strip = FlightSim::new(FlightConfig::trimmed_default(), clark()).unwrap();
    assert!(b.set_state(strip.state().clone()).is_err());
}

/// Roll-rate history (every internal step) of the trimmed coarse plant released with a
/// roll rate `p0`, panel method (with or without the apparent-mass correction) or strip theory.
fn roll_release(p0: f64, model: AeroModel, correction: bool, time: f64) -> Vec<f64> {
    let mut cfg = coarse();
    cfg.aero_model = model;
    cfg.warm_cycles = 6;
    cfg.panel.apparent_mass_correction = correction;
    let mut sim = FlightSim::new(cfg, clark()).unwrap();
    let mut s = sim.state().clone();
    s.body.rates[0] = p0;
    sim.set_state(s).unwrap();
    let mut p = vec![p0];
    let steps = (time / sim.internal_step()).round() as usize;
    for _ in 0..steps {
        sim.advance(sim.internal_step()).expect("finite");
        p.push(sim.outputs().p);
    }
    p
}

/// Total variation Σ|ΔP| over the first `n` samples (rad/s): a coupling oscillation adds to
/// it what a smooth decay does not.
fn variation(p: &[f64], n: usize) -> f64 {
    p[..n].windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

#[test]
fn roll_disturbance_is_damped_like_the_strip_theory_and_the_coupling_is_smooth() {
    // Released with 2 rad/s of roll rate: the wings' roll damping takes it out. The panel
    // plant against the strip-theory plant (second method, its apparent mass solved exactly):
    // the two roll histories agree to a fraction of the initial rate (the models' roll
    // damping differs by their model error) and neither shows an oscillation of the coupling.
    let p0 = 2.0;
    let panel = roll_release(p0, AeroModel::Panel, true, 0.3);
    let strip = roll_release(p0, AeroModel::Strip, true, 0.3);
    let raw = roll_release(p0, AeroModel::Panel, false, 0.3);
    let diff = panel
        .iter()
        .zip(&strip)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let n = panel.len() / 3;
    let (tv_p, tv_s, tv_r) = (
        variation(&panel, n),
        variation(&strip, n),
        variation(&raw, n),
    );
    for k in (0..panel.len()).step_by(10).take(12) {
        println!(
            "t = {:.3} s: P panel {:.3}, strip {:.3}, uncorrected panel {:.3}",
            k as f64 * 5e-4,
            panel[k],
            strip[k],
            raw[k]
        );
    }
    println!(
        "largest |P_panel − P_strip| {diff:.3} rad/s; variation over 0.1 s: panel {tv_p:.2}, \
         strip {tv_s:.2}, uncorrected panel {tv_r:.2} rad/s"
    );
    assert!(diff < 0.3 * p0, "{diff}");
    // Smooth: the corrected coupling varies no more than 1.5× the strip theory's history
    // (which has no coupling lag), i.e. no oscillation beyond the flapping ripple's.
    assert!(tv_p < 1.5 * tv_s, "{tv_p} vs strip {tv_s}");
    // Without the correction the apparent mass acts one panel step late: the release is
    // first met by the bare inertia, then kicked back (module docs); its history oscillates.
    assert!(tv_r > 2.0 * tv_p, "{tv_r} vs {tv_p}");
}

#[test]
fn communication_steps_on_the_grid_do_not_change_the_result() {
    // The panel steps fall on internal grid points whatever the communication step, so steps
    // that are multiples of h0 give the same internal steps: bit-identical; a step off the
    // grid (0.7 ms) is completed on the grid at the next call and agrees to the RK4 error.
    let cfg = coarse();
    let mut a = FlightSim::new(cfg.clone(), clark()).unwrap();
    let mut b = a.clone();
    let mut c = a.clone();
    let h0 = a.internal_step();
    for _ in 0..10 {
        a.advance(0.01).unwrap();
    }
    for _ in 0..(0.1 / h0).round() as usize {
        b.advance(h0).unwrap();
    }
    while c.time() < 0.1 - 1e-12 {
        c.advance((0.1 - c.time()).min(7e-4)).unwrap();
    }
    assert_eq!(a.outputs(), b.outputs());
    // The integrator's error scale: the same run on the four times finer grid T/400 (same
    // panel steps, 20 instead of 5 RK4 steps per panel step).
    let mut fine_cfg = cfg;
    fine_cfg.step_fraction = 1.0 / 400.0;
    let mut d = FlightSim::new(fine_cfg, clark()).unwrap();
    d.advance(0.1).unwrap();
    let (oa, oc, od) = (a.outputs(), c.outputs(), d.outputs());
    println!(
        "at 0.1 s: 0.7 ms vs 10 ms steps ΔV {:.1e}, Δq {:.1e}; T/400 vs T/100 grid ΔV {:.1e}, Δq {:.1e}",
        oa.V - oc.V,
        oa.q - oc.q,
        oa.V - od.V,
        oa.q - od.q
    );
    // Held panel loads plus the inviscid strip predictor make a smooth right-hand side, so
    // both differences are RK4 errors (~1e-10 at 0.1 s); 2× leaves room for their ratio.
    assert!((oa.V - oc.V).abs() <= 2.0 * (oa.V - od.V).abs());
    assert!((oa.q - oc.q).abs() <= 2.0 * (oa.q - od.q).abs());
}

#[test]
fn the_plants_barnes_hut_far_wake_follows_direct_sums() {
    // The plant's solver (default lattice 4 × 12, 80 steps per cycle, 2 cycles of free wake,
    // roots' wakes joined, Barnes–Hut far wake) against the same with direct sums, at the
    // trim's kinematics and airspeed in the wind tunnel, over 4 cycles (the wake full from
    // the third on). Tolerances: every sample within 1 % of the coefficient's range over the
    // history, last-cycle means within 0.2 % (CL) and 0.001 (CD, Cm). The lattice's own
    // discretization error is ten times that: PteraSoftware's histories on 4 × 12 and 6 × 16
    // panels (tests/reference/ptera, 8 m/s) differ by 0.6-1.7 % in mean CL and 0.002-0.004 in
    // mean CD; the trim and the controller use the strip theory, whose difference to the panel
    // method is larger still.
    let cfg = FlightConfig::trimmed_default();
    let settings = animalopter::flight::PanelSettings {
        wake_cycles: 2,
        ..cfg.panel
    };
    let fast = settings.panel_config(&cfg.vehicle);
    assert!(fast.tree_theta > 0.0, "the plant uses the tree");
    let direct = animalopter::aero::panel::PanelConfig {
        tree_theta: 0.0,
        ..fast
    };
    let kin = cfg.vehicle.kinematics_for(&cfg.controls);
    let body = BodyMotion::wind_tunnel(cfg.initial.speed, cfg.initial.alpha);
    let n = fast.steps_per_cycle;
    let history = |c| {
        let mut s = PanelSolver::new(c, kin, 0.0);
        (0..=4 * n)
            .map(|_| {
                let l = s.step(&body);
                s.coefficients(&l.total(), &body)
            })
            .collect::<Vec<_>>()
    };
    let (a, b) = std::thread::scope(|sc| {
        let h = sc.spawn(|| history(direct));
        (history(fast), h.join().unwrap())
    });
    type Coefficient = fn(&Coefficients) -> f64;
    let range = |f: Coefficient| {
        let v: Vec<f64> = b.iter().map(f).collect();
        v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min)
    };
    let worst = |f: Coefficient| {
        a.iter()
            .zip(&b)
            .map(|(x, y)| (f(x) - f(y)).abs())
            .fold(0.0, f64::max)
    };
    let mean =
        |h: &[Coefficients], f: Coefficient| h[3 * n..4 * n].iter().map(f).sum::<f64>() / n as f64;
    let columns: [(&str, Coefficient); 3] = [("CL", |c| c.cl), ("CD", |c| c.cd), ("Cm", |c| c.cm)];
    for (name, f) in columns {
        let (w, r, m_fast, m_direct) = (worst(f), range(f), mean(&a, f), mean(&b, f));
        println!(
            "{name}: largest difference {w:.2e} (range {r:.3}); last-cycle mean {m_fast:.5} vs {m_direct:.5}"
        );
        assert!(w <= 0.01 * r, "{name}: {w:.2e} against the range {r:.3}");
        let mean_tol = if name == "CL" {
            2e-3 * m_direct.abs()
        } else {
            1e-3
        };
        assert!(
            (m_fast - m_direct).abs() <= mean_tol,
            "{name} mean {m_fast} vs {m_direct}"
        );
    }
}

#[test]
fn the_panel_plant_gives_the_same_bits_on_two_threads() {
    // `panel.threads` splits the Biot–Savart sums' points over threads, each point summed as
    // on one: the default lattice with 2 cycles of free wake, from the trim in free flight,
    // 0.15 s (wake grown for a cycle, the tree in use): every output and the body state bit
    // for bit.
    let fly = |threads: usize| {
        let mut cfg = FlightConfig::trimmed_default();
        cfg.aero_model = AeroModel::Panel;
        cfg.panel.wake_cycles = 2;
        cfg.panel.threads = threads;
        let mut sim = FlightSim::new(cfg, clark()).unwrap();
        for _ in 0..150 {
            sim.advance(1e-3).unwrap();
        }
        // Debug prints each f64 in the shortest form that reads back to its bits.
        (
            format!("{:?}", sim.outputs()),
            format!("{:?}", sim.state().body),
        )
    };
    let (one, two) = (fly(1), fly(2));
    assert_eq!(one.0, two.0, "the outputs differ");
    assert_eq!(one.1, two.1, "the body states differ");
}
