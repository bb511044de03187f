//! The unsteady vortex-lattice solver against independent results: PteraSoftware 5.1.0
//! histories of the same lattice (read from `tests/reference/ptera` at test time),
//! Theodorsen's exact 2-D theory, Kelvin's theorem and mirror symmetry.

use animalopter::aero::panel::{Camber, PanelConfig, PanelSolver, TREE_THETA};
use animalopter::aero::BodyMotion;
use animalopter::kinematics::{Side, WingKinematics};
use nalgebra::Vector3;
use std::f64::consts::PI;

use animalopter_test_kit::reference::Table;

/// A CSV file of `tests/reference/` as a header and rows of strings.
fn read_csv(rel: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let t = Table::read(rel);
    (t.head, t.rows)
}

fn column(head: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = head.iter().position(|h| h == name).expect(name);
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

/// The paper's wing as PteraSoftware set it up: feathering (incidence) axis at the
/// leading edge, root gap `gap`.
fn ptera_wing(gap: f64, flap_deg: f64, incidence_deg: f64) -> WingKinematics<f64> {
    WingKinematics {
        feather_axis: 0.0,
        root_offset: gap,
        flap_amplitude: flap_deg.to_radians(),
        feather_mean: incidence_deg.to_radians(),
        ..WingKinematics::paper()
    }
}

/// PteraSoftware's default step: a wake row as long as a chordwise panel.
fn steps_per_cycle(kin: &WingKinematics<f64>, cfg: &PanelConfig, v: f64) -> usize {
    (kin.period() * v * cfg.chordwise as f64 / kin.chord).round() as usize
}

/// CL and CD histories at steps 0..n.
fn run(cfg: PanelConfig, kin: WingKinematics<f64>, v: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let body = BodyMotion::wind_tunnel(v, 0.0);
    let mut s = PanelSolver::new(cfg, kin, 0.0);
    let (mut cl, mut cd) = (vec![], vec![]);
    for _ in 0..n {
        let l = s.step(&body);
        let c = s.coefficients(&l.total(), &body);
        cl.push(c.cl);
        cd.push(c.cd);
    }
    (cl, cd)
}

/// 5-point running median with zero padding (scipy.signal.medfilt, as the reference
/// README prescribes for CD).
fn medfilt5(a: &[f64]) -> Vec<f64> {
    (0..a.len())
        .map(|i| {
            let mut w: Vec<f64> = (0..5)
                .map(|k| {
                    let j = i as isize + k - 2;
                    if j < 0 || j as usize >= a.len() {
                        0.0
                    } else {
                        a[j as usize]
                    }
                })
                .collect();
            w.sort_by(f64::total_cmp);
            w[2]
        })
        .collect()
}

/// Last-cycle statistics as `analyze_ptera.py` computes them: mean CL (trapezoid over the
/// last n + 1 samples), first-harmonic amplitude of CL (n samples, t = k·dt), mean of the
/// median-filtered CD.
fn cycle_stats(cl: &[f64], cd: &[f64], n: usize) -> (f64, f64, f64) {
    let m = cl.len();
    let last = m - n - 1;
    let trap = |y: &[f64]| {
        (0..n)
            .map(|i| 0.5 * (y[last + i] + y[last + i + 1]))
            .sum::<f64>()
            / n as f64
    };
    let (mut a, mut b) = (0.0, 0.0);
    for i in 0..n {
        let ph = 2.0 * PI * ((last + i) % n) as f64 / n as f64;
        a += 2.0 * cl[last + i] * ph.sin() / n as f64;
        b += 2.0 * cl[last + i] * ph.cos() / n as f64;
    }
    (trap(cl), a.hypot(b), trap(&medfilt5(cd)))
}

/// Compare with a PteraSoftware history within these tolerances: mean CL within 2 %,
/// CL first harmonic within 3 %, median-filtered mean CD within ±0.005. These are the
/// agreement one expects between two implementations of the same discrete model that
/// differ in second-order details (core handling, the order of convection).
fn compare_with_ptera(file: &str, cfg: PanelConfig, kin: WingKinematics<f64>, v: f64) {
    let (head, rows) = read_csv(&format!("ptera/{file}"));
    let (rcl, rcd) = (column(&head, &rows, "CL"), column(&head, &rows, "CD"));
    let t = column(&head, &rows, "t_s");
    let n_ref = (kin.period() / (t[1] - t[0])).round() as usize;
    let n = cfg.steps_per_cycle;
    assert_eq!(n, n_ref, "time step must match the reference");
    let (cl, cd) = run(cfg, kin, v, rcl.len());
    let (m0, a0, d0) = cycle_stats(&rcl, &rcd, n);
    let (m1, a1, d1) = cycle_stats(&cl, &cd, n);
    println!("{file}: CL mean {m1:.4} (ref {m0:.4}), CL h1 {a1:.4} (ref {a0:.4}), CD {d1:.4} (ref {d0:.4})");
    assert!((m1 / m0 - 1.0).abs() < 0.02, "mean CL {m1} vs {m0}");
    assert!((a1 / a0 - 1.0).abs() < 0.03, "CL amplitude {a1} vs {a0}");
    assert!((d1 - d0).abs() < 0.005, "mean CD {d1} vs {d0}");
}

fn flapping_case(
    v: f64,
    gap: f64,
    free: bool,
    wake_cycles: usize,
) -> (PanelConfig, WingKinematics<f64>) {
    let kin = ptera_wing(gap, 20.0, 10.0);
    let mut cfg = PanelConfig::reference();
    cfg.free_wake = free;
    cfg.wake_cycles = wake_cycles;
    cfg.steps_per_cycle = steps_per_cycle(&kin, &cfg, v);
    (cfg, kin)
}

#[test]
fn steady_wing_matches_ptera_steady_solver() {
    // Not flapping, wake convected with the stream for 30 chords (converged): the steady
    // ring VLM's answer. Zero bound core, as the steady solver has.
    let (head, rows) = read_csv("ptera/steady_ref.csv");
    let (gap, nc, ns, inc, cl) = (
        column(&head, &rows, "root_gap_m"),
        column(&head, &rows, "n_chord"),
        column(&head, &rows, "n_span"),
        column(&head, &rows, "incidence_deg"),
        column(&head, &rows, "CL"),
    );
    let af = head.iter().position(|h| h == "airfoil").unwrap();
    let mut checked = 0;
    for i in 0..rows.len() {
        if rows[i][af] != "clarky" || nc[i] != 4.0 || ns[i] != 12.0 || inc[i] == 0.0 {
            continue;
        }
        let kin = ptera_wing(gap[i], 0.0, inc[i]);
        let mut cfg = PanelConfig::reference();
        cfg.free_wake = false;
        cfg.bound_core = 0.0;
        cfg.steps_per_cycle = steps_per_cycle(&kin, &cfg, 8.0);
        let (c, _) = run(cfg, kin, 8.0, 120);
        let c = c[c.len() - 1];
        println!(
            "gap {} inc {}: CL {c:.4} (steady ref {:.4})",
            gap[i], inc[i], cl[i]
        );
        assert!((c / cl[i] - 1.0).abs() < 0.02, "CL {c} vs {}", cl[i]);
        checked += 1;
    }
    assert_eq!(checked, 4);
}

#[test]
fn static_wing_matches_ptera_unsteady_solver() {
    let (head, rows) = read_csv("ptera/static_unsteady.csv");
    let (v, cl, steps) = (
        column(&head, &rows, "V"),
        column(&head, &rows, "CL_final"),
        column(&head, &rows, "num_steps"),
    );
    let gap = column(&head, &rows, "root_gap_m");
    let wake = head.iter().position(|h| h == "wake").unwrap();
    let af = head.iter().position(|h| h == "airfoil").unwrap();
    for i in 0..rows.len() {
        if rows[i][af] != "clarky" {
            continue;
        }
        let kin = ptera_wing(gap[i], 0.0, 10.0);
        let mut cfg = PanelConfig::reference();
        cfg.free_wake = rows[i][wake] == "free";
        cfg.steps_per_cycle = steps_per_cycle(&kin, &cfg, v[i]);
        let (c, _) = run(cfg, kin, v[i], steps[i] as usize);
        let c = c[c.len() - 1];
        println!(
            "V {} gap {} {}: CL {c:.4} (PteraSoftware unsteady {:.4})",
            v[i], gap[i], rows[i][wake], cl[i]
        );
        assert!((c / cl[i] - 1.0).abs() < 0.02);
    }
}

#[test]
fn flapping_prescribed_wake_matches_ptera_5mm_root_gap() {
    let (cfg, kin) = flapping_case(8.0, 5e-3, false, 0);
    compare_with_ptera(
        "hist_V8_pitch0_inc10_clarky_prescribed_c4s12_gap5e-3.csv",
        cfg,
        kin,
        8.0,
    );
}

// The reference geometry, 1 mm root gap: the wing roots, pitched 10 deg about the leading
// edge and flapped about the root leading edge, swing through the plane of symmetry near
// the trailing edge at the bottom of the stroke (root TE at y = 1 mm − 3.75 mm), so the
// wing and its mirror image interpenetrate there, in PteraSoftware as here (its
// "Reflected wing" has the same panel corners). With PteraSoftware's bound-ring core
// (2.4 mm = 0.03 × chord, as its wake's) and its ring-by-ring wake cores the
// prescribed-wake histories agree to four digits.
#[test]
fn flapping_prescribed_wake_matches_ptera_1mm_root_gap() {
    let (cfg, kin) = flapping_case(8.0, 1e-3, false, 0);
    compare_with_ptera(
        "hist_V8_pitch0_inc10_clarky_prescribed_c4s12_gap1e-3.csv",
        cfg,
        kin,
        8.0,
    );
}

#[test]
fn flapping_16ms_prescribed_wake_matches_ptera_1mm_root_gap() {
    let (cfg, kin) = flapping_case(16.0, 1e-3, false, 0);
    compare_with_ptera(
        "hist_V16_pitch0_inc10_clarky_prescribed_c4s12.csv",
        cfg,
        kin,
        16.0,
    );
}

/// Last-cycle statistics (as [`cycle_stats`]) of an ensemble of `members` runs whose free
/// stream differs by k·10⁻¹² relative (k = 0 … members − 1), the members on up to two
/// threads; returns each run's (mean CL, CL first harmonic, mean CD).
fn ensemble(
    cfg: PanelConfig,
    kin: WingKinematics<f64>,
    v: f64,
    steps: usize,
    members: usize,
) -> Vec<(f64, f64, f64)> {
    let member = |k: usize| {
        let body = BodyMotion::wind_tunnel(v * (1.0 + k as f64 * 1e-12), 0.0);
        let nominal = BodyMotion::wind_tunnel(v, 0.0);
        let mut s = PanelSolver::new(cfg, kin, 0.0);
        let (mut cl, mut cd) = (vec![], vec![]);
        for _ in 0..steps {
            let l = s.step(&body).total();
            let c = s.coefficients(&l, &nominal);
            cl.push(c.cl);
            cd.push(c.cd);
        }
        cycle_stats(&cl, &cd, cfg.steps_per_cycle)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    std::thread::scope(|sc| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let member = &member;
                sc.spawn(move || {
                    (t..members)
                        .step_by(threads)
                        .map(|k| (k, member(k)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<_> = handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect();
        all.sort_by_key(|(k, _)| *k);
        all.into_iter().map(|(_, s)| s).collect()
    })
}

/// Mean and sample standard deviation.
fn mean_sd(x: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = x.clone().count() as f64;
    let m = x.clone().sum::<f64>() / n;
    let v = x.map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

/// The free-wake comparison: the ensemble mean of `members` runs (see [`ensemble`])
/// against PteraSoftware's history within the tolerances of [`compare_with_ptera`], with the
/// spread printed.
fn compare_free_wake_with_ptera(
    file: &str,
    cfg: PanelConfig,
    kin: WingKinematics<f64>,
    v: f64,
    members: usize,
) {
    let (head, rows) = read_csv(&format!("ptera/{file}"));
    let (rcl, rcd) = (column(&head, &rows, "CL"), column(&head, &rows, "CD"));
    let t = column(&head, &rows, "t_s");
    let n = cfg.steps_per_cycle;
    assert_eq!(n, (kin.period() / (t[1] - t[0])).round() as usize);
    let (m0, a0, d0) = cycle_stats(&rcl, &rcd, n);
    let runs = ensemble(cfg, kin, v, rcl.len(), members);
    let (m1, sm) = mean_sd(runs.iter().map(|r| r.0));
    let (a1, sa) = mean_sd(runs.iter().map(|r| r.1));
    let (d1, sd) = mean_sd(runs.iter().map(|r| r.2));
    for (k, r) in runs.iter().enumerate() {
        println!(
            "{file} member {k}: CL mean {:.4}, CL h1 {:.4}, CD {:.4}",
            r.0, r.1, r.2
        );
    }
    println!(
        "{file}: ensemble of {members}: CL mean {m1:.4} ± {sm:.4} (ref {m0:.4}), \
         CL h1 {a1:.4} ± {sa:.4} (ref {a0:.4}), CD {d1:.4} ± {sd:.4} (ref {d0:.4})"
    );
    assert!((m1 / m0 - 1.0).abs() < 0.02, "mean CL {m1} vs {m0}");
    assert!((a1 / a0 - 1.0).abs() < 0.03, "CL amplitude {a1} vs {a0}");
    assert!((d1 - d0).abs() < 0.005, "mean CD {d1} vs {d0}");
}

// Free wake, 1 mm root gap: a chaotic flow, compared as one. The wing roots interpenetrate
// at the bottom of the stroke (above) and the root wake vertices of the wing and of its
// mirror image pass within a core radius of the other wing's root filaments; there any
// difference at round-off level grows tenfold every two or three steps. PteraSoftware
// itself, rerun with the free stream changed by 1e-12 relative (`run_ptera.py
// 8.000000000008 --dt 0.0025 --max_wake_cycles 2`, 5 runs, docs/panel-method.md), departs
// from its reference history by 1e-10 in CL at step 26, 1e-4 at step 47 and 1e-2 at step
// 51, and its last-cycle mean CL moves by up to 1.6 %, its mean CD by 0.0027. A history,
// or one run's last-cycle statistics, can agree with another implementation's only by
// chance; what the model determines is their distribution over round-off, and the mean of
// an ensemble of runs perturbed at round-off level estimates it.
//
// The flow also breaks the mirror symmetry: PteraSoftware's reference history (its wing and
// "Reflected wing" are two wings solved together) has a side force |CY| up to 0.11 from
// step 47 on (1e-15 with the prescribed wake). The mirrored half-solve
// (`PanelConfig::mirror`) is confined to the symmetric flow, whose statistics differ (first
// harmonic 0.427 ± 0.012 over 10 runs, against 0.449 ± 0.003 over PteraSoftware's 5), so
// these comparisons solve both wings, as PteraSoftware does.
//
// Tolerances: those of `compare_with_ptera`, on the ensemble mean of M members against the reference, itself
// a single draw. Its scatter (standard deviation over PteraSoftware's 5 runs: 0.7 % of mean
// CL, 0.7 % of the first harmonic, 0.0011 in CD) and that of our mean (our runs' spread /
// √M; 2-cycle case, 8 members: 1.8 %, 1.7 %, 0.0026 → 0.6 %, 0.6 %, 0.0009) add to about
// 0.9 %, 0.9 %, 0.0014: the tolerances are 2.2, 3.3 and 3.5 of these standard deviations,
// so a faithful model passes, and one off by a tolerance fails about every other time. The
// members are fixed (k = 0 … M − 1), so the test is deterministic for a build; a change in
// the order of any sum draws a new ensemble, which moves our mean by about σ/√M against
// the margins from the present means. The whole-wake case is the weak one: its draws
// have given first harmonics 1.2 % and 2.8 % low, and mean CL 2.0 % low when one of its
// 4 members made a large asymmetric excursion (θ = 0.45, not adopted), so a new draw fails
// it now and then: docs/panel-method.md.
//
// Cost: a member with direct sums takes 10–30 s, so the tests use the Barnes–Hut far wake
// (θ = TREE_THETA = 0.4 with the second-moment expansion: it moves the prescribed-wake
// loads by 0.01 %, far below the spread over round-off; 8× faster); the direct-sum ensemble
// is the ignored `..._direct_sums` test,
// which passes too (docs/panel-method.md).
fn free_wake_case(v: f64, wake_cycles: usize, theta: f64) -> (PanelConfig, WingKinematics<f64>) {
    let (mut cfg, kin) = flapping_case(v, 1e-3, true, wake_cycles);
    cfg.mirror = false;
    cfg.tree_theta = theta;
    (cfg, kin)
}

const MWC2: &str = "hist_V8_pitch0_inc10_clarky_free_c4s12_mwc2.csv";

#[test]
fn flapping_free_wake_2_cycles_matches_ptera_1mm_root_gap() {
    let (cfg, kin) = free_wake_case(8.0, 2, TREE_THETA);
    compare_free_wake_with_ptera(MWC2, cfg, kin, 8.0, 8);
}

#[test]
#[ignore = "minutes: the same ensemble with direct sums"]
fn flapping_free_wake_2_cycles_matches_ptera_1mm_root_gap_direct_sums() {
    let (cfg, kin) = free_wake_case(8.0, 2, 0.0);
    compare_free_wake_with_ptera(MWC2, cfg, kin, 8.0, 6);
}

#[test]
fn flapping_free_wake_1_cycle_matches_ptera_1mm_root_gap() {
    let (cfg, kin) = free_wake_case(8.0, 1, TREE_THETA);
    let file = "hist_V8_pitch0_inc10_clarky_free_c4s12_mwc1.csv";
    compare_free_wake_with_ptera(file, cfg, kin, 8.0, 6);
}

#[test]
fn flapping_free_wake_whole_matches_ptera_1mm_root_gap() {
    let (cfg, kin) = free_wake_case(8.0, 0, TREE_THETA);
    let file = "hist_V8_pitch0_inc10_clarky_free_c4s12.csv";
    compare_free_wake_with_ptera(file, cfg, kin, 8.0, 4);
}

#[test]
#[ignore = "minutes: 16 m/s free wake (480 steps)"]
fn flapping_16ms_free_wake_matches_ptera_1mm_root_gap() {
    let (cfg, kin) = free_wake_case(16.0, 2, TREE_THETA);
    let file = "hist_V16_pitch0_inc10_clarky_free_c4s12_mwc2.csv";
    compare_free_wake_with_ptera(file, cfg, kin, 16.0, 4);
}

#[test]
#[ignore = "minutes: 6 x 16 lattice, free wake"]
fn flapping_free_wake_6x16_matches_ptera_1mm_root_gap() {
    let kin = ptera_wing(1e-3, 20.0, 10.0);
    let mut cfg = PanelConfig {
        chordwise: 6,
        spanwise: 16,
        wake_cycles: 2,
        mirror: false,
        tree_theta: TREE_THETA,
        ..PanelConfig::reference()
    };
    cfg.steps_per_cycle = steps_per_cycle(&kin, &cfg, 8.0);
    let file = "hist_V8_pitch0_inc10_clarky_free_c6s16_mwc2.csv";
    compare_free_wake_with_ptera(file, cfg, kin, 8.0, 4);
}

#[test]
fn kelvin_total_circulation_is_conserved() {
    // Free wake, whole wake kept, flapping with feathering: strongly varying Γ. The
    // circulation about any contour enclosing a section of wing and wake stays zero, and
    // the filaments handed to Biot–Savart form closed loops (Σ Γ (b − a) = 0).
    let mut kin = ptera_wing(5e-3, 20.0, 10.0);
    kin.feather_amplitude = 15f64.to_radians();
    let mut cfg = PanelConfig::reference();
    cfg.steps_per_cycle = 40;
    let body = BodyMotion::wind_tunnel(8.0, 0.05);
    let mut s = PanelSolver::new(cfg, kin, 0.0);
    let mut gmax: f64 = 0.0;
    for k in 0..60 {
        s.step(&body);
        gmax = s
            .circulation(Side::Right)
            .iter()
            .fold(gmax, |m, g| m.max(g.abs()));
        if k % 10 == 9 {
            let (strips, moment) = s.kelvin_residuals();
            let worst = strips.iter().fold(0.0f64, |m, r| m.max(r.abs()));
            let span = kin.span + kin.root_offset;
            let mnorm = (moment[0].powi(2) + moment[1].powi(2) + moment[2].powi(2)).sqrt();
            println!(
                "step {k}: strip residual {worst:.2e}, loop residual {mnorm:.2e} (Γmax {gmax:.3})"
            );
            // Round-off of a sum of ~2·60 terms of size Γmax.
            assert!(worst < 1e-13 * gmax * 200.0);
            assert!(mnorm < 1e-12 * gmax * span * 200.0);
        }
    }
}

/// Two-wing solve against the mirrored one in symmetric motion (climbing, pitching body,
/// flapping and feathering): side force, rolling and yawing moments vanish and both agree,
/// to `tol` relative.
fn check_symmetry(free_wake: bool, steps: usize, tol: f64) {
    let cfg = PanelConfig {
        steps_per_cycle: 40,
        free_wake,
        ..PanelConfig::reference()
    };
    check_symmetry_of(cfg, 5e-3, steps, tol);
}

/// [`check_symmetry`] for the configuration `cfg` and root gap `gap` (m).
fn check_symmetry_of(cfg: PanelConfig, gap: f64, steps: usize, tol: f64) {
    let mut kin = ptera_wing(gap, 20.0, 10.0);
    kin.feather_amplitude = 10f64.to_radians();
    let mut full_cfg = cfg;
    full_cfg.mirror = false;
    let body = BodyMotion {
        velocity: Vector3::new(8.0, 0.0, 0.5),
        rates: Vector3::new(0.0, 0.3, 0.0),
    };
    let mut half = PanelSolver::new(cfg, kin, 0.0);
    let mut full = PanelSolver::new(full_cfg, kin, 0.0);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        let (h, f) = (half.step(&body).total(), full.step(&body));
        let ft = f.total();
        let scale = ft.force.norm();
        let mscale = ft.moment.norm().max(scale * kin.span);
        let errs = [
            ft.force.y.abs() / scale,
            ft.moment.x.abs() / mscale,
            ft.moment.z.abs() / mscale,
            (f.wings[0].force.z - f.wings[1].force.z).abs() / scale,
            (h.force - ft.force).norm() / scale,
            (h.moment - ft.moment).norm() / mscale,
        ];
        worst = errs.iter().fold(worst, |m, e| m.max(*e));
    }
    println!(
        "free wake {}, root wakes joined {}: worst relative asymmetry {worst:.2e}",
        cfg.free_wake, cfg.joined_root_wake
    );
    assert!(worst < tol, "{worst:.2e}");
    assert!(half.is_mirrored());
    // A sideslip step turns the mirror off and produces a side force.
    let slip = BodyMotion {
        velocity: Vector3::new(8.0, 0.5, 0.0),
        rates: Vector3::zeros(),
    };
    let l = half.step(&slip).total();
    assert!(!half.is_mirrored());
    assert!(l.force.y.abs() > 1e-6 * l.force.norm());
}

#[test]
fn symmetric_motion_has_no_side_force_or_roll_and_mirror_is_exact() {
    // Prescribed wake: round-off of the 96 × 96 LU only, over 50 steps.
    check_symmetry(false, 50, 1e-12);
    // Free wake: the inviscid vortex sheet is chaotic: once wake filaments pass close to
    // the wing (here after ~25 steps) round-off differences grow by orders of magnitude per
    // step, so the exact-symmetry check covers the first 20 steps.
    check_symmetry(true, 20, 1e-12);
}

// Free wake with the two roots' wakes joined (`PanelConfig::joined_root_wake`, the plant's
// setting; docs/panel-method.md, "Root wake"). With them apart, the roots' trailing vortices
// (opposite in sense, a few millimetres apart, the roots crossing the plane of symmetry at
// the bottom of the stroke) drive each other at about the stream's speed, onto the wing:
// the root circulation jumps from step to step and the lift spikes, the more the shorter
// the step (dΓ/dt). Joined, the flow repeats from cycle to cycle.

/// CL range (max − min) of each complete cycle of n steps (n + 1 samples, both ends).
fn cycle_ranges(cl: &[f64], n: usize) -> Vec<f64> {
    (0..(cl.len() - 1) / n)
        .map(|c| {
            let w = &cl[c * n..=(c + 1) * n];
            let max = w.iter().copied().fold(f64::MIN, f64::max);
            max - w.iter().copied().fold(f64::MAX, f64::min)
        })
        .collect()
}

/// The plant's solver set-up (`PanelSettings::panel_config`) on the reference kinematics at
/// `v`: flat plate, 160 steps per cycle, 2 cycles of wake, 6 cycles; the per-cycle CL ranges.
fn plant_free_wake_ranges(v: f64, joined: bool) -> Vec<f64> {
    use animalopter::dynamics::VehicleParams;
    use animalopter::flight::PanelSettings;
    let plant = PanelSettings::default().panel_config(&VehicleParams::default());
    assert!(plant.joined_root_wake, "the plant joins the root wakes");
    let cfg = PanelConfig {
        camber: Camber::Flat,
        steps_per_cycle: 160,
        wake_cycles: 2,
        // The Barnes–Hut far wake for cost (8x faster; it moves loads by 1e-4, see below).
        tree_theta: TREE_THETA,
        joined_root_wake: joined,
        ..plant
    };
    let (cl, _) = run(cfg, ptera_wing(1e-3, 20.0, 10.0), v, 6 * 160 + 1);
    cycle_ranges(&cl, 160)
}

#[test]
fn joined_root_wake_flies_every_cycle_alike() {
    // Every cycle's CL range within 1.5x of the median cycle's: with the roots' wakes apart
    // single cycles range over 2.3-5x the others at 16 m/s and tens of times at 8 m/s (CL
    // spikes to 65; printed). 1.5x leaves room for the first cycle's start-up (it ranges
    // over 1.07-1.21x the periodic cycles: the impulsive start at t = 0).
    let cases = [(8.0, true), (12.0, true), (16.0, true), (8.0, false)];
    // One thread per case (the two cores share four runs of about the same cost).
    let results: Vec<Vec<f64>> = std::thread::scope(|sc| {
        let handles: Vec<_> = cases
            .iter()
            .map(|&(v, joined)| sc.spawn(move || plant_free_wake_ranges(v, joined)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (&(v, joined), ranges) in cases.iter().zip(&results) {
        let mut sorted = ranges.clone();
        sorted.sort_by(f64::total_cmp);
        let median = 0.5 * (sorted[2] + sorted[3]);
        let worst = ranges
            .iter()
            .map(|r| (r / median).max(median / r))
            .fold(0.0, f64::max);
        let shown: Vec<String> = ranges.iter().map(|r| format!("{r:.3}")).collect();
        println!(
            "{v} m/s, root wakes {}: CL range per cycle [{}], worst / median {worst:.2}",
            if joined { "joined" } else { "apart" },
            shown.join(", ")
        );
        if joined {
            assert!(
                worst <= 1.5,
                "{v} m/s: a cycle's CL range {worst:.2}x the median"
            );
        }
    }
}

#[test]
fn joined_root_wake_agrees_with_ptera_in_the_mirrored_half_solve() {
    // PteraSoftware keeps the roots' wakes apart (its reference histories are chaotic, and
    // break the mirror symmetry: the two-wing comparisons above). Joined, the mirrored
    // half-solve is periodic and its single run agrees with PteraSoftware's history within
    // the tolerances of `compare_with_ptera`: the spikes are removed without moving the
    // statistics.
    for (file, v) in [
        (MWC2, 8.0),
        ("hist_V16_pitch0_inc10_clarky_free_c4s12_mwc2.csv", 16.0),
    ] {
        let (mut cfg, kin) = flapping_case(v, 1e-3, true, 2);
        cfg.joined_root_wake = true;
        cfg.tree_theta = TREE_THETA;
        assert!(cfg.mirror);
        compare_with_ptera(file, cfg, kin, v);
    }
}

#[test]
fn joined_root_wake_keeps_the_two_wing_solve_symmetric() {
    // The joined two-wing solve (each root wake vertex and its partner at their midpoint)
    // stays symmetric and equal to the mirrored one through three cycles of free wake with
    // the 1 mm root gap (climbing, pitching, feathering). Worst relative asymmetry: 1.5e-15
    // over 20 steps, 2.3e-13 over 40, 6.3e-6 over 80 and still 6.3e-6 over 160 (one
    // amplification of round-off between steps 40 and 80 that does not go on). With the
    // roots' wakes apart: 1.1e-4, 0.20, 0.41, 0.45. 1e-4 separates the two by far.
    let cfg = PanelConfig {
        steps_per_cycle: 40,
        joined_root_wake: true,
        ..PanelConfig::reference()
    };
    check_symmetry_of(cfg, 1e-3, 120, 1e-4);
}

/// Bessel functions J_n, Y_n (n = 0, 1) of positive argument from their integral
/// representations (Watson; DLMF 10.9.6, 10.9.7), by composite Simpson quadrature.
fn bessel(n: i32, x: f64) -> (f64, f64) {
    let simpson = |f: &dyn Fn(f64) -> f64, a: f64, b: f64, m: usize| {
        let h = (b - a) / m as f64;
        let mut s = f(a) + f(b);
        for i in 1..m {
            s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    };
    let nf = n as f64;
    let j = simpson(&|t: f64| (nf * t - x * t.sin()).cos(), 0.0, PI, 2000) / PI;
    let y1 = simpson(&|t: f64| (x * t.sin() - nf * t).sin(), 0.0, PI, 2000) / PI;
    let sgn = if n % 2 == 0 { 1.0 } else { -1.0 };
    let tmax = (60.0 / x).asinh() + 1.0;
    let y2 = simpson(
        &|t: f64| ((nf * t).exp() + sgn * (-nf * t).exp()) * (-x * t.sinh()).exp(),
        0.0,
        tmax,
        200_000,
    ) / PI;
    (j, y1 - y2)
}

/// Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)), H = H⁽²⁾ = J − iY, as (F, G).
fn theodorsen(k: f64) -> (f64, f64) {
    let (j0, y0) = bessel(0, k);
    let (j1, y1) = bessel(1, k);
    // H1 = j1 − i y1; H1 + i H0 = (j1 + y0) + i (j0 − y1).
    let (nr, ni) = (j1, -y1);
    let (dr, di) = (j1 + y0, j0 - y1);
    let d = dr * dr + di * di;
    ((nr * dr + ni * di) / d, (ni * dr - nr * di) / d)
}

#[test]
fn theodorsen_function_matches_reference_table() {
    // The Bessel quadrature against scipy's values as tabulated by the reference script.
    let (head, rows) = read_csv("theodorsen/theodorsen_garrick_summary.csv");
    let (k, f, g) = (
        column(&head, &rows, "k"),
        column(&head, &rows, "F"),
        column(&head, &rows, "G"),
    );
    for i in 0..k.len() {
        let (ff, gg) = theodorsen(k[i]);
        assert!(
            (ff - f[i]).abs() < 2e-5 && (gg - g[i]).abs() < 2e-5,
            "k {}: {ff} {gg} vs {} {}",
            k[i],
            f[i],
            g[i]
        );
    }
}

/// Mid-span (plane of symmetry) section lift of a flat rectangular wing pair in small
/// harmonic plunge, first harmonic relative to Theodorsen's
/// L = πρb²ḧ + 2πρUbC(k)ḣ (h down, L up); returns (|L|/|L_th|, phase error in rad).
fn plunge_vs_theodorsen(semi_span_chords: f64) -> (f64, f64) {
    let (u, c, nc) = (8.0, 0.08, 4);
    let steps = 24;
    // A wake row per chordwise panel: dt = c / (nc U), T = steps·dt.
    let period = steps as f64 * c / (nc as f64 * u);
    let ns = (semi_span_chords * 4.0).round() as usize;
    let kin = WingKinematics {
        flap_amplitude: 0.0,
        frequency: 1.0 / period,
        feather_mean: 0.0,
        feather_amplitude: 0.0,
        feather_differential: 0.0,
        feather_phase: 0.0,
        feather_axis: 0.25,
        root_offset: 0.0,
        span: semi_span_chords * c,
        chord: c,
    };
    let cfg = PanelConfig {
        chordwise: nc,
        spanwise: ns,
        camber: Camber::Flat,
        steps_per_cycle: steps,
        free_wake: false,
        wake_cycles: 0,
        bound_core: 0.0,
        ..PanelConfig::reference()
    };
    let mut cfg = cfg;
    cfg.core.initial_radius = 0.0;
    let rho = cfg.rho;
    let w = 2.0 * PI / period;
    let h0 = 0.02 * c;
    let mut s = PanelSolver::new(cfg, kin, 0.0);
    let cycles = 5;
    let (mut a, mut b) = (0.0, 0.0);
    for k in 0..cycles * steps {
        let t = s.time();
        let body = BodyMotion {
            velocity: Vector3::new(u, 0.0, h0 * w * (w * t).cos()),
            rates: Vector3::zeros(),
        };
        s.step(&body);
        // The loads of a step hold (Γ − Γ_prev)/Δt and the wake shed over the step: they are
        // centred half a step back, where the comparison is made.
        let t = t - 0.5 * s.dt();
        if k >= (cycles - 1) * steps {
            let f = s.panel_forces(Side::Right);
            let dy = kin.span / ns as f64;
            let lift = -(0..nc).map(|r| f[r * ns].z).sum::<f64>() / dy;
            a += 2.0 * lift * (w * t).sin() / steps as f64;
            b += 2.0 * lift * (w * t).cos() / steps as f64;
        }
    }
    // h = h0 sin ωt = Im(h0 e^{iωt}): L = Im(L̂ e^{iωt}) with L̂ = h0(−πρb²ω² + 2πρUb C iω).
    let bh = 0.5 * c;
    let kk = w * bh / u;
    let (f, g) = theodorsen(kk);
    let re = -PI * rho * bh * bh * w * w * h0 - 2.0 * PI * rho * u * bh * g * w * h0;
    let im = 2.0 * PI * rho * u * bh * f * w * h0;
    // Our first harmonic: lift = a sin + b cos = Im((a + i b) e^{iωt}).
    let (mag, mag_th) = (a.hypot(b), re.hypot(im));
    let dphi = b.atan2(a) - im.atan2(re);
    println!(
        "semi-span {semi_span_chords} c, k = {kk:.3}: |L| ratio {:.4}, phase error {:.2} deg",
        mag / mag_th,
        dphi.to_degrees()
    );
    (mag / mag_th, dphi)
}

#[test]
fn high_aspect_ratio_plunge_approaches_theodorsen() {
    // Finite span lowers the circulatory lift by roughly AR/(AR + 2) in the mean; at the
    // plane of symmetry of an aspect-ratio-40 pair the loss is about a per cent, the
    // discretisation (4 chordwise panels, 24 steps per cycle) adds about as much: 3 % in
    // magnitude and 3 deg in phase are the tolerance. At aspect ratio 3 the 3-D loss is
    // several times larger.
    let (r_low, p_low) = plunge_vs_theodorsen(1.5);
    let (r_high, p_high) = plunge_vs_theodorsen(20.0);
    assert!(
        (r_high - 1.0).abs() < 0.03 && p_high.abs() < 3f64.to_radians(),
        "{r_high} {p_high}"
    );
    // Approach: the error of the AR-40 pair is well below that of the AR-3 pair.
    assert!(
        (r_high - 1.0).abs() < 0.5 * (r_low - 1.0).abs(),
        "{r_high} vs {r_low}"
    );
    let _ = p_low;
}

#[test]
fn barnes_hut_far_wake_changes_loads_by_less_than_0_2_percent() {
    // Prescribed wake (deterministic, not chaotic), 3 cycles: the tree is used at every
    // step once the wake exceeds 2000 filaments; θ as in the free-wake tests and the
    // benchmark (second-moment expansion).
    let (cfg, kin) = flapping_case(8.0, 5e-3, false, 0);
    let n = 3 * cfg.steps_per_cycle + 1;
    let (cl0, cd0) = run(cfg, kin, 8.0, n);
    let mut tree = cfg;
    tree.tree_theta = TREE_THETA;
    let (cl1, cd1) = run(tree, kin, 8.0, n);
    let (m0, a0, d0) = cycle_stats(&cl0, &cd0, cfg.steps_per_cycle);
    let (m1, a1, d1) = cycle_stats(&cl1, &cd1, cfg.steps_per_cycle);
    println!("direct: CL {m0:.5} h1 {a0:.5} CD {d0:.5}; tree: CL {m1:.5} h1 {a1:.5} CD {d1:.5}");
    assert!((m1 / m0 - 1.0).abs() < 2e-3 && (a1 / a0 - 1.0).abs() < 2e-3);
    assert!((d1 - d0).abs() < 2e-3 * m0);
}
