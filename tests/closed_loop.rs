//! The closed loop through the C ABI: both FMUs loaded from their `.fmu` files by rust-fmi and
//! coupled by the test kit's master (`animalopter_test_kit::master`), the one the
//! closed-loop example flies.
//!
//! The FMUs come from `fmu-build` (`$ANIMALOPTER_FMU_DIR`, default `<workspace>/target/fmu`).
//! The flight requirements (settling, tracking, model mismatch) are checked in
//! `tests/python/test_closed_loop.py`; here: what holds of any flight (finite, stable, the
//! interface honoured).

use animalopter_test_kit::master;

use animalopter::control::autopilot::{Measurement, Reference};
use animalopter::fmi::FmiEnum;
use animalopter::models::controller::{
    load_clark_y, ControllerVar, Design, ModelCache, ModelResolution,
};
use animalopter::models::plant::AeroModel;
use animalopter::models::Controller;
use master::{Coupling, Fmu, Scenario};

fn fmus() -> (Fmu, Fmu) {
    let dir = master::fmu_dir();
    (
        Fmu::load(&dir, "Animalopter").unwrap(),
        Fmu::load(&dir, "NidController").unwrap(),
    )
}

/// The controller FMU in the loop is the NID autopilot of `crates/control` sampled at the
/// communication points: fed the measurements the master recorded and dt = t_k − t_(k−1), the
/// library's autopilot (built here from the same defaults) gives the same controls. Same code,
/// but the FMU is built with the release profile and this test with the test profile, and LLVM
/// may evaluate intrinsics such as `powi` differently per optimization level: rounding-level
/// differences (seen: 3e-16 rad) are allowed, 1e-12 rad; a timing error (a sample early or late)
/// would show as the control's change over one step, ~5e-5 rad here.
#[test]
fn controller_fmu_is_the_sampled_autopilot() {
    let (plant, ctrl) = fmus();
    let sc = Scenario {
        t_end: 2.0,
        v_step: (0.5, 0.5),
        altitude_step: (1.0, 2.0),
        ..Scenario::default()
    };
    let tr = master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap();
    let mut values = Controller::table().start_values();
    let [v_ref0, h_ref0] = master::references(&sc, &plant, 0.0);
    values.set_real(ControllerVar::VRef, v_ref0);
    values.set_real(ControllerVar::AltitudeRef, h_ref0);
    let clark_y = load_clark_y(&animalopter_test_kit::resources::dir::<Controller>()).unwrap();
    let mut models = ModelCache::default();
    let mut ap = Design::from_values(&values, |v| {
        models.get(v, ModelResolution::of(&values), Some(&clark_y))
    })
    .unwrap()
    .build()
    .unwrap();
    let cols = |names: &[&str]| names.iter().map(|n| tr.col(n)).collect::<Vec<_>>();
    let y = cols(&master::MEASURED);
    let r = cols(&["V_ref", "altitude_ref"]);
    let u = cols(&master::CONTROLS);
    let t = tr.col("time");
    let mut worst = 0.0f64;
    for k in 0..t.len() {
        let out = ap.step(
            &Measurement {
                v: y[0][k],
                alpha: y[1][k],
                theta: y[2][k],
                q: y[3][k],
                altitude: y[4][k],
            },
            &Reference {
                airspeed: r[0][k],
                altitude: r[1][k],
            },
            if k == 0 { 0.0 } else { t[k] - t[k - 1] },
        );
        for (mine, fmu) in [
            (out.feather_amplitude, u[0][k]),
            (out.tail_deflection, u[1][k]),
        ] {
            worst = worst.max((mine - fmu).abs());
        }
        assert!(worst <= 1e-12, "t = {}: {worst:e}", t[k]);
    }
    println!("largest control difference FMU vs library autopilot: {worst:e} rad");
}

/// Over the paper's scenario (to 14 s) both couplings keep the controls finite and inside the
/// controller's limits (its parameter start values), and the plant outputs finite.
#[test]
fn controls_stay_finite_and_within_the_limits() {
    let (plant, ctrl) = fmus();
    let (lo_f, hi_f) = (
        ctrl.start("limit.featherAmplitudeMin"),
        ctrl.start("limit.featherAmplitudeMax"),
    );
    let (lo_t, hi_t) = (
        ctrl.start("limit.tailDeflectionMin"),
        ctrl.start("limit.tailDeflectionMax"),
    );
    for coupling in [Coupling::Ordered, Coupling::Jacobi] {
        // Through both command steps (5 s and 12 s) and 2 s beyond.
        let sc = Scenario {
            t_end: 14.0,
            coupling,
            ..Scenario::default()
        };
        let tr = master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap();
        assert_eq!(tr.rows().len(), (sc.t_end / sc.h).round() as usize + 1);
        assert!(tr.rows().flatten().all(|x| x.is_finite()), "{coupling:?}");
        for (name, lo, hi) in [
            ("featherAmplitude", lo_f, hi_f),
            ("tailDeflection", lo_t, hi_t),
        ] {
            let u = tr.col(name);
            let (min, max) = u
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            println!("{coupling:?}: {name} in [{min:.4}, {max:.4}] rad, limits [{lo:.4}, {hi:.4}]");
            assert!(min >= lo && max <= hi, "{coupling:?} {name}");
        }
    }
}

/// The two couplings differ by the coupling's error, at most O(h): the difference of the
/// controls' running integrals (what the plant integrates) falls at least about as fast as h
/// (ratio ≤ 0.6 when h halves; first order gives 0.5; with the placeholder plant it was 0.500,
/// with the flying plant 0.29, faster).
#[test]
fn the_couplings_agree_to_first_order_in_the_step() {
    let (plant, ctrl) = fmus();
    let diff = |h: f64| {
        let run = |coupling| {
            let sc = Scenario {
                t_end: 6.0,
                h,
                v_step: (2.0, 0.5),
                altitude_step: (4.0, 2.0),
                coupling,
                ..Scenario::default()
            };
            master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap()
        };
        let (a, b) = (run(Coupling::Ordered), run(Coupling::Jacobi));
        master::CONTROLS.map(|c| {
            let (mut ia, mut ib, mut d) = (0.0, 0.0, 0.0f64);
            for (x, y) in a.col(c).iter().zip(b.col(c)) {
                ia += x * h;
                ib += y * h;
                d = d.max((ia - ib).abs());
            }
            d
        })
    };
    let (coarse, fine) = (diff(2e-3), diff(1e-3));
    for (j, c) in master::CONTROLS.iter().enumerate() {
        let ratio = fine[j] / coarse[j];
        println!(
            "integral of {c}: ordered vs Jacobi {:.3e} at 2 ms, {:.3e} at 1 ms, ratio {ratio:.3}",
            coarse[j], fine[j]
        );
        assert!(coarse[j] > 0.0 && ratio <= 0.6, "{c}: ratio {ratio}");
    }
}

/// The two-thread master (`Scenario::parallel`) computes what the serial Jacobi master does:
/// the same FMU calls per instance in the same order, only the two instances on two threads.
/// Anything a thread could change (a shared cache, a race, the controller's model built
/// before its first measurements) would show as a difference in some digit: the trajectories
/// must be equal bit for bit, through both commands' steps and every column (plant outputs,
/// the held controls, theta_ref, the commands).
#[test]
fn parallel_master_is_bit_identical_to_the_serial_jacobi_master() {
    let (plant, ctrl) = fmus();
    let run = |parallel| {
        let sc = Scenario {
            t_end: 3.0,
            v_step: (1.0, 0.5),
            altitude_step: (2.0, 2.0),
            coupling: Coupling::Jacobi,
            parallel,
            ..Scenario::default()
        };
        master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap()
    };
    let (serial, parallel) = (run(false), run(true));
    assert_eq!(serial.columns, parallel.columns);
    assert_eq!(serial.rows().len(), 3001);
    assert_eq!(serial.rows().len(), parallel.rows().len());
    for (k, (a, b)) in serial.rows().zip(parallel.rows()).enumerate() {
        for (j, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                x.to_bits() == y.to_bits(),
                "row {k}, {}: serial {x:e}, parallel {y:e}",
                serial.columns[j]
            );
        }
    }
    // Not a trivially equal pair: the loop moved the controls.
    let u = serial.col("tailDeflection");
    assert!(span(&u) > 1e-3, "tail deflection span {}", span(&u));
}

/// A failing plant stops the two-thread master with the plant's error, not a hang or a
/// panic: an absurd parameter value refused at initialization.
#[test]
fn parallel_master_reports_the_plant_s_error() {
    let (plant, ctrl) = fmus();
    let sc = Scenario {
        t_end: 0.1,
        coupling: Coupling::Jacobi,
        parallel: true,
        plant_params: vec![("V0".to_owned(), f64::NAN)],
        ..Scenario::default()
    };
    let err = master::fly(&plant, &ctrl, &sc, &mut |_| {})
        .err()
        .expect("must fail");
    assert!(err.contains("V0"), "{err}");
    // And the ordered coupling, which has no parallelism, is refused with the reason.
    let sc = Scenario {
        coupling: Coupling::Ordered,
        ..sc
    };
    let err = master::fly(&plant, &ctrl, &sc, &mut |_| {})
        .err()
        .expect("must fail");
    assert!(err.contains("Jacobi"), "{err}");
}

/// The span max − min of `x`.
fn span(x: &[f64]) -> f64 {
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    hi - lo
}

/// Largest |x − x0|.
fn max_dev(x: &[f64], x0: f64) -> f64 {
    x.iter().map(|v| (v - x0).abs()).fold(0.0, f64::max)
}

/// The paper's scenario (perturbed start) with `aeroModel = panel` for 2 s is stable
/// and finite. Panel settings: the cheap ones of `docs/flight.md` (2 × 6 panels per wing, 20
/// steps per flapping cycle, wake kept for 2 cycles, free wake).
///
/// The controller's model is cycle-averaged strip theory, and at the strip trim the panel
/// plant is not in trim (`docs/flight.md`, "Panel method"): held at the
/// controller's first controls, the open panel plant pitches down and speeds up. "Stable" is
/// checked against that open loop and against the start:
/// - every step succeeds (an fmi2Discard or error fails `fly`), every output finite, the
///   controls within their limits;
/// - the closed loop's largest pitch deviation from the trim pitch (the plant's default
///   `theta0`) is below half the open loop's, and below 10° (measured: 6.0° closed, 20.8° open);
/// - the airspeed stays within the start's 0.5 m/s deficit plus 0.2 m/s of `V_ref` (the
///   open loop gains 4.3 m/s), α within 5° of its trim (3.0°), altitude within 1 m of
///   `altitude_ref` (0.41 m);
/// - no growing oscillation: pitch and altitude spans over the second second are at most
///   those over the first.
#[test]
fn panel_plant_closed_loop_is_stable_and_finite() {
    let (plant, ctrl) = fmus();
    let sc = Scenario {
        t_end: 2.0,
        plant_integers: [
            ("aeroModel", AeroModel::Panel.as_fmi()),
            ("panel.chordwise", 2),
            ("panel.spanwise", 6),
            ("panel.stepsPerCycle", 20),
            ("panel.wakeCycles", 2),
        ]
        .map(|(n, v)| (n.to_owned(), v))
        .to_vec(),
        ..Scenario::default()
    };
    let tr = master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap();
    assert!(tr.rows().flatten().all(|x| x.is_finite()));
    for (name, lo, hi) in [
        (
            "featherAmplitude",
            "limit.featherAmplitudeMin",
            "limit.featherAmplitudeMax",
        ),
        (
            "tailDeflection",
            "limit.tailDeflectionMin",
            "limit.tailDeflectionMax",
        ),
    ] {
        let u = tr.col(name);
        let (lo, hi) = (ctrl.start(lo), ctrl.start(hi));
        assert!(
            u.iter().all(|&x| x >= lo && x <= hi),
            "{name} outside [{lo}, {hi}]"
        );
    }
    let u0 = [tr.col("featherAmplitude")[0], tr.col("tailDeflection")[0]];
    let open = master::open_loop(&plant, &sc, u0).unwrap();

    let deg = 180.0 / std::f64::consts::PI;
    let (theta_trim, alpha_trim) = (plant.start("theta0"), plant.start("alpha0"));
    let closed_theta = max_dev(&tr.col("theta"), theta_trim);
    let open_theta = max_dev(&open.col("theta"), theta_trim);
    let v_ref = tr.col("V_ref")[0];
    let closed_v = max_dev(&tr.col("V"), v_ref);
    let open_v = max_dev(&open.col("V"), v_ref);
    let alpha = max_dev(&tr.col("alpha"), alpha_trim);
    let altitude = max_dev(&tr.col("altitude"), tr.col("altitude_ref")[0]);
    println!(
        "panel, 2 s: max |theta - theta_trim| {:.2} deg closed loop, {:.2} deg open loop; \
         max |V - V_ref| {closed_v:.3} m/s closed, {open_v:.3} m/s open; \
         max |alpha - alpha_trim| {:.2} deg; max |altitude - altitude_ref| {altitude:.3} m",
        closed_theta * deg,
        open_theta * deg,
        alpha * deg
    );
    assert!(closed_theta < 0.5 * open_theta && closed_theta < 10.0 / deg);
    assert!(closed_v <= -sc.dv0 + 0.2);
    assert!(alpha < 5.0 / deg);
    assert!(altitude < 1.0);
    let half = tr.rows().len() / 2;
    for name in ["theta", "altitude"] {
        let x = tr.col(name);
        let (first, second) = (span(&x[..half]), span(&x[half..]));
        println!("{name}: span {first:.4} over the first second, {second:.4} over the second");
        assert!(second <= first, "{name}: growing");
    }
}

/// The Atmosphere FMU in the loop: calm (its defaults), the closed loop is the two-FMU loop bit
/// for bit in every column they share, in both couplings (a zero wind through a third FMU
/// changes nothing), and its wind columns are zero; in light turbulence (seed 1) the loop
/// flies 5 s with finite values, the wind moves, and the airspeed varies more than in still
/// air.
#[test]
fn the_atmosphere_in_the_loop_changes_nothing_when_calm() {
    let (plant, ctrl) = fmus();
    let air = Fmu::load(&master::fmu_dir(), "Atmosphere").unwrap();
    for coupling in [Coupling::Ordered, Coupling::Jacobi] {
        let sc = Scenario {
            t_end: 2.0,
            v_step: (0.5, 0.5),
            coupling,
            ..Scenario::default()
        };
        let still = master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap();
        let calm = master::Air {
            fmu: &air,
            params: vec![],
        };
        let through = master::fly_in_air(&plant, &ctrl, &calm, &sc, &mut |_| {}).unwrap();
        for name in &still.columns {
            let (a, b) = (still.col(name), through.col(name));
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{coupling:?}: {name} differs with a calm Atmosphere"
            );
        }
        for w in master::WIND {
            assert!(through.col(w).iter().all(|&x| x == 0.0), "{w}");
        }
    }
    let sc = Scenario {
        t_end: 5.0,
        ..Scenario::default()
    };
    let light = master::Air {
        fmu: &air,
        params: vec![("turbulence.severity".into(), 2.0)],
    };
    let windy = master::fly_in_air(&plant, &ctrl, &light, &sc, &mut |_| {}).unwrap();
    let still = master::fly(&plant, &ctrl, &sc, &mut |_| {}).unwrap();
    assert!(windy.rows().all(|r| r.iter().all(|x| x.is_finite())));
    let sd = |x: &[f64]| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    };
    for w in master::WIND {
        assert!(sd(&windy.col(w)) > 0.1, "{w}");
    }
    let (v_windy, v_still) = (sd(&windy.col("V")), sd(&still.col("V")));
    println!("light turbulence, 5 s: std V {v_windy:.4} m/s, still air {v_still:.4}");
    assert!(v_windy > 2.0 * v_still, "{v_windy} vs {v_still}");
}
