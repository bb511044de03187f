//! Tests of the modified strip theory against independent results: exact Theodorsen lift and
//! Garrick thrust (reference data read at test time), lifting-line theory, Wagner's function,
//! and the model's own symmetry and convergence.

use animalopter::aero::lifting_line::rectangular_lift_slope;
use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{
    first_harmonic, simulate, simulate_from, BodyAcceleration, StripModel, StripParams,
    StripTheory, WindTunnel,
};
use animalopter::aero::wagner::IndicialLag;
use animalopter::aero::{BodyMotion, Loads};
use animalopter::kinematics::WingKinematics;
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::f64::consts::PI;

use animalopter_test_kit::reference::Table;

/// Rows of a CSV file of `tests/reference/` as column → text maps.
fn read_csv(rel: &str) -> Vec<HashMap<String, String>> {
    let t = Table::read(rel);
    t.rows
        .iter()
        .map(|r| t.head.iter().cloned().zip(r.iter().cloned()).collect())
        .collect()
}

fn num(r: &HashMap<String, String>, k: &str) -> f64 {
    r[k].parse()
        .unwrap_or_else(|_| panic!("column {k}: '{}'", r[k]))
}

/// Constants of `theodorsen_garrick.py` that define its kinematics (its docstring): flap
/// amplitude φ0 = 20 deg, f = 5 Hz, c = 0.08 m, semi-span s = 0.2 m, pitch phase ψ = 90 deg.
const PHI0_DEG: f64 = 20.0;
const FREQ: f64 = 5.0;
const CHORD: f64 = 0.08;
const SEMISPAN: f64 = 0.2;

/// The 2-D limit: inviscid flat plate, no finite-span correction (Theodorsen fit lag).
fn two_d_theory(count: usize) -> StripTheory {
    let kin = WingKinematics::paper();
    let mut p = StripParams::new(&kin.wing(), SectionModel::flat_plate());
    p.viscous = false;
    p.aspect_ratio = None;
    p.count = count;
    StripTheory::new(p).unwrap()
}

struct Harmonic {
    cl_amp: f64,
    cl_phase_deg: f64,
    ct_mean: f64,
}

/// A rigid 2-D section (every strip alike: no flapping) in the reference's motion, scaled by
/// `eps`: heave up z = ε y φ0 sin ωt as a body plunge, pitch ε θ1 sin(ωt + 90°) by feathering
/// about the reference's axis a (semichords aft of mid-chord → feather axis (1 + a)/2), zero
/// mean pitch. Theodorsen is linear, so amplitudes are compared per ε and thrust per ε²; the
/// mean pitch θ0 of the reference does not enter its oscillating lift nor its mean thrust.
fn section_response(u: f64, y: f64, theta1: f64, a: f64, eps: f64) -> Harmonic {
    let theory = two_d_theory(2);
    let w = 2.0 * PI * FREQ;
    let kin = WingKinematics {
        flap_amplitude: 0.0,
        frequency: FREQ,
        feather_mean: 0.0,
        feather_amplitude: eps * theta1,
        feather_phase: PI / 2.0,
        feather_axis: 0.5 * (1.0 + a),
        chord: CHORD,
        ..WingKinematics::paper()
    };
    let h0 = eps * y * PHI0_DEG.to_radians();
    // Body velocity relative to the air, z down: v_z = −ż.
    let motion = move |t: f64| {
        let body = BodyMotion {
            velocity: Vector3::new(u, 0.0, -h0 * w * (w * t).cos()),
            rates: Vector3::zeros(),
        };
        let acc = BodyAcceleration {
            linear: Vector3::new(0.0, 0.0, h0 * w * w * (w * t).sin()),
            angular: Vector3::zeros(),
        };
        (body, acc)
    };
    // The slowest lag term decays by e^{−b s}, s = 2U/c per second: run 24 cycles so that the
    // start transient is below 1e-3 of the response; 400 steps per cycle.
    let (cycles, n) = (24, 400);
    let (t, loads) = simulate(&theory, &kin, &motion, 1.0 / FREQ / n as f64, cycles * n);
    let q_s = 0.5 * 1.225 * u * u * 2.0 * kin.span * kin.chord;
    let from = cycles * n + 1 - n;
    let tot: Vec<Loads> = loads[from..].iter().map(|[r, l]| *r + *l).collect();
    let cl: Vec<f64> = tot.iter().map(|l| -l.force.z / q_s).collect();
    let ct: Vec<f64> = tot.iter().map(|l| l.force.x / q_s).collect();
    let (_, (re, im)) = first_harmonic(&t[from..], &cl, w);
    let (ct_mean, _) = first_harmonic(&t[from..], &ct, w);
    // Phase of CL against sin ωt, whose complex amplitude is −i: arg(c1 / −i) = arg(i c1).
    Harmonic {
        cl_amp: (re * re + im * im).sqrt() / eps,
        cl_phase_deg: (re).atan2(-im).to_degrees(),
        ct_mean: ct_mean / (eps * eps),
    }
}

fn wrap_deg(d: f64) -> f64 {
    (d + 180.0).rem_euclid(360.0) - 180.0
}

#[test]
fn two_d_limit_reproduces_theodorsen_lift_and_garrick_thrust() {
    // Tolerances: lift amplitude 2 %, phase 2 deg, pure-plunge mean thrust 3 %, well above
    // what the model's approximations cost: the lag fit is good to 0.16 % in C(k); the rest
    // is the O(ε²) nonlinearity of the model at ε = 0.1 and the RK4 step.
    let eps = 0.1;
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut n = 0;
    for r in read_csv("theodorsen/theodorsen_garrick_summary.csv") {
        let station = &r["station"];
        let Some(eta) = station.strip_prefix("y/s=") else {
            continue;
        };
        let y = eta.parse::<f64>().unwrap() * SEMISPAN;
        let (u, theta1, a) = (
            num(&r, "V"),
            num(&r, "pitch_amp_deg").to_radians(),
            num(&r, "pitch_axis_a"),
        );
        let h = section_response(u, y, theta1, a, eps);
        let (amp, ph) = (num(&r, "CL_amp"), num(&r, "CL_phase_deg_vs_flap"));
        let e_amp = (h.cl_amp - amp) / amp;
        let e_ph = wrap_deg(h.cl_phase_deg - ph);
        println!(
            "V {u:4} theta1 {:4.1} a {a:4.1} y/s {eta:4}: CL amp {:.5} (exact {amp:.5}, {:+.3} %), \
             phase {:7.2} (exact {ph:7.2}, {e_ph:+.3} deg), CT {:.6} (Garrick {:.6})",
            theta1.to_degrees(),
            h.cl_amp,
            100.0 * e_amp,
            h.cl_phase_deg,
            h.ct_mean,
            num(&r, "CT_mean_garrick")
        );
        assert!(e_amp.abs() < 0.02, "lift amplitude off by {e_amp}");
        assert!(e_ph.abs() < 2.0, "lift phase off by {e_ph} deg");
        worst.0 = worst.0.max(e_amp.abs());
        worst.1 = worst.1.max(e_ph.abs());
        // Mean thrust: 3 % of Garrick for pure plunge, and the same
        // tolerance for plunge with pitch, where the suction includes the −¼cθ̇ term.
        let ct = num(&r, "CT_mean_garrick");
        let e = (h.ct_mean - ct) / ct;
        assert!(e.abs() < 0.03, "mean thrust off by {e}");
        if theta1 == 0.0 {
            worst.2 = worst.2.max(e.abs());
        }
        n += 1;
    }
    assert_eq!(n, 48, "all reference stations compared");
    println!(
        "worst: amplitude {:.3} %, phase {:.3} deg, plunge thrust {:.3} %",
        100.0 * worst.0,
        worst.1,
        100.0 * worst.2
    );
}

#[test]
fn steady_wing_matches_lifting_line() {
    // No flapping, fixed incidence: CL = a_w (α − α_L0), AR = b²/S = 5, within 1 %: for the
    // classical model a_w = 2π AR/(2+AR) of lifting-line theory (elliptic loading), the
    // strip theory's κ; for the rectangular model Weissinger's lift slope of the rectangular
    // wing (`rectangular_lift_slope`, itself checked against steady vortex lattices in
    // `tests/strip_vs_panel.rs`), which its ηa, κ and loading shares make up. The resolution
    // of the forces (cos α, induced tilt) differs from the linear formula by < 0.3 % up to
    // 10 deg. Both keep Prandtl's induced drag CL²/(πAR), which the steady lattices of this
    // wing give to 1 % (span efficiency 1.00-1.01).
    let kin0 = WingKinematics {
        flap_amplitude: 0.0,
        feather_amplitude: 0.0,
        ..WingKinematics::paper()
    };
    let ar = 2.0 * kin0.span / kin0.chord;
    // Lifting-line theory is linear: compare up to 10 deg above zero lift (flat plate to
    // 10 deg, Clark Y, α_L0 = −3.4 deg, to 5 deg); beyond, the model's sin α (exact
    // flat-plate circulation) departs from the linear formula by α²/6.
    for (model, (section, angles)) in [StripModel::Classical, StripModel::Rectangular]
        .into_iter()
        .flat_map(|m| {
            [
                (SectionModel::flat_plate(), [2.0f64, 5.0, 10.0]),
                (SectionModel::clark_y().unwrap(), [0.0, 2.0, 5.0]),
            ]
            .map(|c| (m, c))
        })
    {
        let slope = match model {
            StripModel::Classical => 2.0 * PI * ar / (2.0 + ar),
            StripModel::Rectangular => rectangular_lift_slope(ar),
        };
        let (alpha_l0, cm_ac) = (section.inviscid().zero_lift_angle, section.inviscid().cm_ac);
        for deg in angles {
            let kin = WingKinematics {
                feather_mean: deg.to_radians(),
                ..kin0
            };
            let mut p = StripParams::new(&kin.wing(), section.clone());
            p.viscous = false;
            p.model = model;
            let wt = WindTunnel {
                theory: StripTheory::new(p).unwrap(),
                kin,
                v0: 10.0,
                alpha0: 0.0,
            };
            let r = wt.run(1, 20);
            let ll = slope * (deg.to_radians() - alpha_l0);
            let cdi = ll * ll / (PI * ar);
            println!(
                "{model:?}, alpha {deg}: CL {:.5}, lifting line {ll:.5} ({:+.3} %); CD {:.5}, CL²/πAR {cdi:.5}",
                r.cl_mean,
                100.0 * (r.cl_mean / ll - 1.0),
                r.cd_mean
            );
            assert!((r.cl_mean / ll - 1.0).abs() < 0.01);
            // Induced drag of the elliptic wing: DeLaurier's suction deficit gives it; 3 %.
            assert!((r.cd_mean / cdi - 1.0).abs() < 0.03);
            // Thin-airfoil theory: lift at the quarter chord, which here lies on the feathering
            // axis through O's y-axis, plus the mean line's Cm_ac: Cm_O = Cm_ac − CL/4. The
            // couple scales with U·V¼ instead of U², hence 1 % of CL/4.
            let cm = cm_ac - r.cl_mean / 4.0;
            println!("   Cm {:.5}, thin airfoil {cm:.5}", r.cm_mean);
            assert!((r.cm_mean - cm).abs() < 0.01 * r.cl_mean.abs() / 4.0 + 1e-12);
        }
    }
}

fn paper_tunnel(count: usize, viscous: bool, v0: f64) -> WindTunnel {
    let kin = WingKinematics {
        feather_amplitude: 10f64.to_radians(),
        ..WingKinematics::paper()
    };
    let mut p = StripParams::new(&kin.wing(), SectionModel::clark_y().unwrap());
    p.count = count;
    p.viscous = viscous;
    WindTunnel {
        theory: StripTheory::new(p).unwrap(),
        kin,
        v0,
        alpha0: 2f64.to_radians(),
    }
}

#[test]
fn doubling_strip_count_changes_means_by_less_than_half_a_percent() {
    for viscous in [false, true] {
        for v0 in [8.0, 16.0] {
            let a = paper_tunnel(20, viscous, v0).run(4, 200);
            let b = paper_tunnel(40, viscous, v0).run(4, 200);
            let dl = (b.cl_mean - a.cl_mean) / b.cl_mean;
            let dd = (b.cd_mean - a.cd_mean) / b.cd_mean;
            println!(
                "viscous {viscous} V {v0}: CL {:.5} → {:.5} ({:+.3} %), CD {:.5} → {:.5} ({:+.3} %)",
                a.cl_mean,
                b.cl_mean,
                100.0 * dl,
                a.cd_mean,
                b.cd_mean,
                100.0 * dd
            );
            assert!(dl.abs() < 0.005 && dd.abs() < 0.005);
        }
    }
}

#[test]
fn symmetric_motion_gives_symmetric_loads() {
    // Mirror in the x-z plane: forces (x, −y, z), moments (−x, y, −z) (pseudo-vector).
    let wt = paper_tunnel(20, true, 12.0);
    let body = BodyMotion::wind_tunnel(12.0, wt.alpha0);
    let th = &wt.theory;
    let x = th.initial_states(0.0, &wt.kin, &body);
    let mut d = vec![0.0; th.n_states()];
    let mf = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let mm = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0));
    for i in 0..16 {
        let t = i as f64 * 0.0131;
        let [r, l] = th.evaluate(t, &wt.kin, &body, &x, &mut d);
        let scale = r.force.norm() + r.moment.norm() / wt.kin.chord;
        assert!(
            (mf * r.force - l.force).norm() < 1e-12 * scale,
            "{r:?} {l:?}"
        );
        assert!((mm * r.moment - l.moment).norm() < 1e-12 * scale * wt.kin.chord);
        assert!((r.power - l.power).abs() < 1e-12 * r.power.abs().max(1e-3));
        let n = th.n_states() / 2;
        for k in 0..n {
            assert!((d[k] - d[n + k]).abs() <= 1e-12 * d[k].abs().max(1e-9));
        }
    }
    let res = wt.run(2, 100);
    for l in &res.loads {
        let s = l.force.norm();
        assert!(l.force.y.abs() < 1e-12 * s && l.moment.x.abs() < 1e-12 * s * 0.2);
        assert!(l.moment.z.abs() < 1e-12 * s * 0.2);
    }
}

/// Lift (−Fz) history of both wings after a step in feathering angle at t = 0, body at zero
/// incidence in a stream of speed `u`, inviscid; returns (s = 2Ut/c, (L − L₀)/(L∞ − L₀)).
fn feather_step(mut p: StripParams, u: f64, step: f64) -> Vec<(f64, f64)> {
    let kin0 = WingKinematics {
        flap_amplitude: 0.0,
        feather_amplitude: 0.0,
        feather_mean: 0.0,
        ..WingKinematics::paper()
    };
    let kin = WingKinematics {
        feather_mean: step,
        ..kin0
    };
    p.viscous = false;
    let th = StripTheory::new(p).unwrap();
    let body = BodyMotion::wind_tunnel(u, 0.0);
    let mut d = vec![0.0; th.n_states()];
    let lift = |k: &WingKinematics<f64>, x: &[f64], d: &mut [f64]| {
        let [r, l] = th.evaluate(0.0, k, &body, x, d);
        -(r + l).force.z
    };
    // States in equilibrium with the flow before the step; the final lift is that of the
    // states in equilibrium with the flow after it.
    let x0 = th.initial_states(0.0, &kin0, &body);
    let before = lift(&kin0, &x0, &mut d);
    let after = lift(&kin, &th.initial_states(0.0, &kin, &body), &mut d);
    let ds = 0.05;
    let h = ds * kin.chord / (2.0 * u);
    let still = |_t: f64| (body, BodyAcceleration::default());
    let (t, loads) = simulate_from(&th, &kin, &still, x0, h, 400);
    t.iter()
        .zip(&loads)
        .map(|(t, [r, l])| {
            let s = 2.0 * u * t / kin.chord;
            (s, (-(*r + *l).force.z - before) / (after - before))
        })
        .collect()
}

#[test]
fn feathering_step_builds_lift_up_like_wagner() {
    // 2-D limit: the circulatory lift after a small step in angle follows Wagner's φ(s).
    // Independent comparison: R.T. Jones's classic approximation of φ, which is itself good
    // to about 0.005-0.01; tolerance 0.012 in φ.
    let kin = WingKinematics::paper();
    let mut p = StripParams::new(&kin.wing(), SectionModel::flat_plate());
    p.aspect_ratio = None;
    let jones = IndicialLag::rt_jones();
    let hist = feather_step(p.clone(), 10.0, 0.5f64.to_radians());
    for &(s, r) in hist.iter().step_by(20) {
        println!("2-D: s {s:5.2}  L/L∞ {r:.4}  Jones φ {:.4}", jones.phi(s));
        assert!((r - jones.phi(s)).abs() < 0.012, "s = {s}");
    }
    // Starts at half the final lift, not at the final lift (no instantaneous circulation).
    assert!((hist[0].1 - 0.5).abs() < 0.01);
    // Finite wing (AR = 5): κ scales the lift, not the shape of its build-up (default lag).
    p.aspect_ratio = Some(5.0);
    let hist = feather_step(p.clone(), 10.0, 0.5f64.to_radians());
    assert!(hist.iter().all(|&(s, r)| (r - jones.phi(s)).abs() < 0.012));
    // DeLaurier's finite-span lag (Scherer's fit): a faster build-up from 1 − C1, monotonic,
    // complete (> 99 %) within 20 half-chords.
    p.lag = Some(IndicialLag::scherer(5.0));
    let hist = feather_step(p, 10.0, 0.5f64.to_radians());
    println!(
        "AR 5, Scherer lag: L/L∞ at s = 0: {:.4}, s = 5: {:.4}",
        hist[0].1, hist[100].1
    );
    assert!(hist[0].1 < 0.75);
    assert!(hist.windows(2).all(|w| w[1].1 >= w[0].1 - 1e-12));
    assert!(hist.last().unwrap().1 > 0.99);
}

#[test]
fn flapping_power_gives_garricks_plunge_efficiency() {
    // 2-D limit, small flapping (ε = 0.05 of 20 deg), no feathering: every strip plunges with
    // heave ∝ y at the same k, so the wing's propulsive efficiency T·U/P equals the section's,
    // Garrick's (F² + G²)/F for pure plunge, with F, G = C(k) read from the reference summary.
    // This checks the actuator power (−ω_rel·M_A) against the thrust by an energy argument.
    // Tolerance 1 %: the lag fit is good to 0.16 % in C(k).
    let th = two_d_theory(10);
    let eps = 0.05;
    for r in read_csv("theodorsen/theodorsen_garrick_summary.csv") {
        if r["station"] != "strip_integral_0..s" || num(&r, "pitch_amp_deg") != 0.0 {
            continue;
        }
        let (u, f, g) = (num(&r, "V"), num(&r, "F"), num(&r, "G"));
        let kin = WingKinematics {
            flap_amplitude: eps * PHI0_DEG.to_radians(),
            feather_mean: 0.0,
            feather_amplitude: 0.0,
            ..WingKinematics::paper()
        };
        let wt = WindTunnel {
            theory: th.clone(),
            kin,
            v0: u,
            alpha0: 0.0,
        };
        let res = wt.run(24, 400);
        let eta =
            -res.cd_mean * 0.5 * 1.225 * u.powi(3) * 2.0 * kin.span * kin.chord / res.power_mean;
        let garrick = (f * f + g * g) / f;
        // The flapping wing's thrust and lift amplitude against the reference's strip
        // integral of Theodorsen-Garrick over the span (per ε², per ε): 3 % and 2 %.
        let (ct, amp) = (num(&r, "CT_mean_garrick"), num(&r, "CL_amp"));
        let (ct_w, amp_w) = (-res.cd_mean / (eps * eps), res.cl_amplitude / eps);
        println!(
            "V {u}: efficiency {eta:.5}, Garrick (F²+G²)/F {garrick:.5}; CT {ct_w:.6} \
             (strip-integrated Garrick {ct:.6}); CL amp {amp_w:.5} (Theodorsen {amp:.5})"
        );
        assert!(res.power_mean > 0.0);
        assert!((eta / garrick - 1.0).abs() < 0.01);
        assert!((ct_w / ct - 1.0).abs() < 0.03);
        assert!((amp_w / amp - 1.0).abs() < 0.02);
    }
}

#[test]
fn a_wing_held_still_takes_no_power() {
    let kin = WingKinematics {
        flap_amplitude: 0.0,
        feather_amplitude: 0.0,
        ..WingKinematics::paper()
    };
    let p = StripParams::new(&kin.wing(), SectionModel::clark_y().unwrap());
    let th = StripTheory::new(p).unwrap();
    let body = BodyMotion::wind_tunnel(10.0, 0.1);
    let x = th.initial_states(0.0, &kin, &body);
    let mut d = vec![0.0; x.len()];
    let [r, l] = th.evaluate(0.0, &kin, &body, &x, &mut d);
    assert!(r.power == 0.0 && l.power == 0.0 && r.force.norm() > 0.1);
    // In equilibrium with a steady flow, the lag states do not move.
    assert!(d.iter().all(|v| v.abs() < 1e-9));
}

#[test]
fn steady_two_d_section_reproduces_its_polar_and_separates_past_stall() {
    // 2-D limit, viscous Clark Y, held at an angle in a stream with Re = 6e4 (a tabulated Re).
    // Below stall the strip theory's CL is the polar's linear fit a (α − α_L0); the low-Re
    // table is curved, and departs from its fit by up to 0.04 at 0-6 deg: that is the
    // tolerance. The model's profile drag is the bucket minimum CD_min plus (1 − ηs) of the
    // suction, so its CD lies below the table's and, at 0-6 deg, within 20 % of it (the
    // table's drag at 2 deg is 20 % above its minimum; DeLaurier's constant friction
    // coefficient has no drag rise with angle). Past stall the separated branch gives
    // DeLaurier's cross-flow normal force 1.98 sin α: CL = 1.98 sin α cos α, CD = 1.98 sin² α.
    let table = animalopter::aero::polar::PolarTable::clark_y().unwrap();
    let kin0 = WingKinematics {
        flap_amplitude: 0.0,
        feather_amplitude: 0.0,
        ..WingKinematics::paper()
    };
    let mut p = StripParams::new(&kin0.wing(), SectionModel::clark_y().unwrap());
    p.aspect_ratio = None;
    // The section held at `deg` in a stream of Reynolds number `re`: the run's means and the
    // table's coefficients there.
    let held = |p: &StripParams, re: f64, deg: f64| {
        let kin = WingKinematics {
            feather_mean: deg.to_radians(),
            ..kin0
        };
        let wt = WindTunnel {
            theory: StripTheory::new(p.clone()).unwrap(),
            kin,
            v0: re * p.viscosity / (p.density * kin0.chord),
            alpha0: 0.0,
        };
        let r = wt.run(1, 10);
        let polar = table.coefficients(deg.to_radians(), re);
        println!(
            "{:?}, Re {re:.0} alpha {deg}: CL {:.4} (table {:.4}), CD {:.4} (table {:.4})",
            p.model, r.cl_mean, polar.cl, r.cd_mean, polar.cd
        );
        (r, polar)
    };
    for deg in [0.0f64, 2.0, 4.0, 6.0, 20.0] {
        let (r, polar) = held(&p, 6e4, deg);
        let a = deg.to_radians();
        if deg < 10.0 {
            assert!((r.cl_mean - polar.cl).abs() < 0.04);
            assert!(r.cd_mean <= polar.cd && r.cd_mean > 0.8 * polar.cd);
        } else {
            assert!((r.cl_mean - 1.98 * a.sin() * a.cos()).abs() < 1e-9);
            assert!((r.cd_mean - 1.98 * a.sin().powi(2)).abs() < 1e-9);
            // Independent: the cross-flow drag of a plate is close to the table's CD there.
            assert!((r.cd_mean / polar.cd - 1.0).abs() < 0.05);
        }
    }
    // The rectangular model's separated strips take the polar's own forces, so past stall
    // (12° at Re 6e4, 8° at 4e4) the steady section reproduces the table (the effective angle
    // enters as the sine of the angle, as the attached flow's exact flat-plate circulation
    // does, and asin recovers it): CL and CD within 0.01.
    p.model = StripModel::Rectangular;
    for (re, deg) in [(6e4, 14.0f64), (6e4, 20.0), (4e4, 10.0), (4e4, 14.0)] {
        let (r, polar) = held(&p, re, deg);
        assert!((r.cl_mean - polar.cl).abs() < 0.01);
        assert!((r.cd_mean - polar.cd).abs() < 0.01);
    }
}

#[test]
fn two_d_pure_pitch_matches_theodorsen_formula() {
    // Pure pitch θ = θ1 sin(ωt + 90°) about a ∈ {−1, −½, 0} (no heave): Theodorsen's lift
    // L = πρb²(Uθ̇ − baθ̈) + 2πρUb C(k) [Uθ + b(½ − a)θ̇], evaluated here with C(k) = F + iG
    // read from the reference summary at each speed. Tolerances as for plunge: 2 %, 2 deg.
    let eps = 0.1;
    let theta1 = 10f64.to_radians();
    let w = 2.0 * PI * FREQ;
    let b = CHORD / 2.0;
    for r in read_csv("theodorsen/theodorsen_garrick_summary.csv") {
        if r["station"] != "strip_integral_0..s" || num(&r, "pitch_amp_deg") != 0.0 {
            continue;
        }
        let (u, f, g) = (num(&r, "V"), num(&r, "F"), num(&r, "G"));
        for a in [-1.0, -0.5, 0.0] {
            // Complex amplitude of θ: θ1 sin(ωt + π/2) = Re(θ1 e^{iωt}), so A = θ1.
            let (ar, ai) = (theta1, 0.0);
            // θ̇ = iωA, θ̈ = −ω²A.
            let (dr, di) = (-w * ai, w * ar);
            let (ddr, ddi) = (-w * w * ar, -w * w * ai);
            let nc = (
                PI * 1.225 * b * b * (u * dr - b * a * ddr),
                PI * 1.225 * b * b * (u * di - b * a * ddi),
            );
            let (qr, qi) = (u * ar + b * (0.5 - a) * dr, u * ai + b * (0.5 - a) * di);
            let k2 = 2.0 * PI * 1.225 * u * b;
            let circ = (k2 * (f * qr - g * qi), k2 * (f * qi + g * qr));
            let q = 0.5 * 1.225 * u * u * CHORD;
            let (lr, li) = ((nc.0 + circ.0) / q, (nc.1 + circ.1) / q);
            let amp = (lr * lr + li * li).sqrt();
            // Phase against sin ωt (complex amplitude −i): arg(L1 · i).
            let ph = (lr).atan2(-li).to_degrees();
            let h = section_response(u, 0.0, theta1, a, eps);
            let e_ph = wrap_deg(h.cl_phase_deg - ph);
            println!(
                "V {u:4} a {a:4.1}: CL amp {:.5} (Theodorsen {amp:.5}), phase {:7.2} ({ph:7.2})",
                h.cl_amp, h.cl_phase_deg
            );
            assert!((h.cl_amp / amp - 1.0).abs() < 0.02);
            assert!(e_ph.abs() < 2.0);
        }
    }
}
