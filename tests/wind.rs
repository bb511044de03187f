//! The plant in moving air, through its FMI entry points (`wind.north`, `wind.east`,
//! `wind.down`) at the default vehicle and trim, against results that do not need the model:
//!
//! - a steady wind is a change of inertial frame (Galilean invariance): the flight relative
//!   to the air is the still-air flight, and the ground track moves by the wind times the time;
//! - a sharp-edged vertical gust changes the angle of attack at once by Δw/V (the body's
//!   velocity over the earth cannot jump), and the vehicle first heaves with it: the specific
//!   force turns upward, in the quasi-steady estimate's proportion;
//! - an accelerometer at O in periodic level flight reads, over a cycle, the body-axis image
//!   of −g.

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2Status::*;
use animalopter::models::Plant;
use fmi_calls::{file_uri, Master};

/// 1 ms communication steps: the plant's default internal step, so the grid is the same.
const H: f64 = 1e-3;

fn plant(wind: [f64; 3]) -> Master<Plant> {
    plant_with(wind, &[])
}

/// The plant with the Integer or Enumeration parameters `integers` set, in the wind `wind`.
fn plant_with(wind: [f64; 3], integers: &[(&str, i32)]) -> Master<Plant> {
    let dir = animalopter_test_kit::resources::dir::<Plant>();
    let mut m = Master::<Plant>::new(Some(&file_uri(&dir))).expect("instantiate");
    for (name, n) in integers {
        assert_eq!(m.set_integer(name, *n), fmi2OK, "{name}");
    }
    for (name, w) in ["wind.north", "wind.east", "wind.down"].iter().zip(wind) {
        assert_eq!(m.set_real(name, w), fmi2OK, "{name}");
    }
    assert_eq!(m.init(), fmi2OK);
    m
}

/// From the default trim, a steady 2 m/s headwind (the vehicle heads north, the air moves
/// south) shortens the 3 s ground track by 6 m, and the flight relative to the air is the
/// still-air flight. The airspeed, angle of attack, attitude and altitude agree at every step
/// to 1e-9 (round-off of the wind's subtraction, 1e-15 relative, grown by the flight's
/// instability over 3 s), the track to 1e-9 m of the 6 m.
#[test]
fn a_steady_headwind_moves_the_ground_track_only() {
    let (mut still, mut windy) = (plant([0.0; 3]), plant([-2.0, 0.0, 0.0]));
    assert_eq!(
        still.real("V"),
        windy.real("V"),
        "the airspeed at the start"
    );
    let slower = still.real("groundSpeed") - windy.real("groundSpeed");
    assert!(
        (slower - 2.0).abs() < 1e-12,
        "the ground speed at the start: {slower}"
    );
    let (shorter, worst) = side_by_side(&mut still, &mut windy, 3000);
    println!(
        "after 3 s: ground track {:.6} m in still air, {:.6} m in the headwind (shorter by \
         {shorter:.9} m); largest difference of the air-relative flight {worst:.2e}",
        still.real("x"),
        windy.real("x")
    );
    assert!((shorter - 6.0).abs() < 1e-9, "shorter by {shorter} m");
    assert!(
        worst < 1e-9,
        "the flight relative to the air differs by {worst}"
    );
    assert!(windy.real("y").abs() < 1e-12, "no drift across a headwind");
}

/// Flies `still` and `windy` `steps` steps side by side; returns how much shorter the windy
/// ground track north is and the largest difference of the flight relative to the air (V, α,
/// θ, q, altitude, CL) at any step.
fn side_by_side(still: &mut Master<Plant>, windy: &mut Master<Plant>, steps: usize) -> (f64, f64) {
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        assert_eq!(still.step(H), fmi2OK);
        assert_eq!(windy.step(H), fmi2OK);
        for name in ["V", "alpha", "theta", "q", "altitude", "CL"] {
            worst = worst.max((still.real(name) - windy.real(name)).abs());
        }
    }
    (still.real("x") - windy.real("x"), worst)
}

/// A sharp-edged updraft of Δw = 0.5 m/s (wind.down = −0.5) from the trim, against the same
/// flight in still air:
/// - the angle of attack rises at once by Δw cos γ / V, γ the flight-path angle over the
///   earth (the body keeps its velocity over the earth; exact but for the atan's second
///   order, (Δw/V)² ≈ 3e-3 of Δα: checked to 1e-3 of it);
/// - the specific force along body z turns upward at once by Wagner's fraction φ(s) of the
///   quasi-steady gust increment ρ V Δw S_w a_w / (2 m) (s = 2Vt/c half-chords travelled in
///   the first millisecond; R. T. Jones's approximation of φ; the wing pair's lift slope
///   2πAR/(AR + 2)): within 15 %, the share of the tail's lift and of the flapping wing's
///   changing incidence, which the estimate leaves out;
/// - the vehicle then pitches into the gust (Q falls) and the angle-of-attack increment is
///   gone within a flapping cycle: below 15 % of the jump after 100 ms.
#[test]
fn a_vertical_gust_raises_the_angle_of_attack_at_once() {
    // Two identical flights to t = 0.5 s; one meets the gust there.
    let (mut gusty, mut still) = (plant([0.0; 3]), plant([0.0; 3]));
    for _ in 0..500 {
        assert_eq!(gusty.step(H), fmi2OK);
        assert_eq!(still.step(H), fmi2OK);
    }
    let (v, alpha, gamma) = (
        gusty.real("V"),
        gusty.real("alpha"),
        gusty.real("flightPathAngle"),
    );
    let dw = 0.5;
    assert_eq!(gusty.set_real("wind.down", -dw), fmi2OK);
    let jump = gusty.real("alpha") - alpha;
    let expected = dw * gamma.cos() / v;
    println!(
        "updraft {dw} m/s at V = {v:.4} m/s: alpha +{jump:.6} rad, Δw cos γ / V = {expected:.6}"
    );
    assert!(
        (jump - expected).abs() < 1e-3 * expected,
        "{jump} vs {expected}"
    );
    assert_eq!(
        gusty.real("beta"),
        0.0,
        "a vertical gust brings no sideslip"
    );

    let rho = gusty.real("air.density");
    let (span, chord) = (gusty.real("wing.span"), gusty.real("wing.chord"));
    let mass = gusty.real("body.mass") + 2.0 * gusty.real("wing.mass");
    let aspect = 2.0 * span / chord;
    let slope = 2.0 * std::f64::consts::PI * aspect / (aspect + 2.0);
    let quasi_steady = rho * v * dw * 2.0 * span * chord * slope / (2.0 * mass);
    let half_chords = 2.0 * v * H / chord;
    let wagner = 1.0 - 0.165 * (-0.0455 * half_chords).exp() - 0.335 * (-0.3 * half_chords).exp();
    let mut first = None;
    let (mut dq20, mut dalpha100) = (0.0, 0.0);
    for k in 1..=100 {
        assert_eq!(gusty.step(H), fmi2OK);
        assert_eq!(still.step(H), fmi2OK);
        let d = |name: &str| gusty.real(name) - still.real(name);
        first.get_or_insert(-d("accel.z"));
        if k == 20 {
            dq20 = d("q");
        }
        dalpha100 = d("alpha");
    }
    let first = first.expect("stepped");
    println!(
        "specific force upward by {first:.4} m/s² after 1 ms: quasi-steady {quasi_steady:.4}, \
         Wagner φ({half_chords:.3}) = {wagner:.4} of it: {:.4} ({:+.1} %); ΔQ after 20 ms \
         {dq20:.4} rad/s, Δα after 100 ms {dalpha100:.5} rad",
        wagner * quasi_steady,
        100.0 * (first / (wagner * quasi_steady) - 1.0)
    );
    assert!(
        (first / (wagner * quasi_steady) - 1.0).abs() < 0.15,
        "{first} vs {}",
        wagner * quasi_steady
    );
    assert!(dq20 < 0.0, "the vehicle pitches into the gust: ΔQ = {dq20}");
    assert!(
        dalpha100.abs() < 0.15 * jump,
        "Δα after 100 ms: {dalpha100}"
    );
}

/// In periodic level flight (the default trim, still air) the accelerometer at O reads, over
/// a flapping cycle, the body-axis image of −g: (g sin θ, 0, −g cos θ) averaged over the
/// cycle's attitudes. The trim is periodic to its shooting tolerance, so the body's mean
/// acceleration vanishes to that tolerance: 1 % of g leaves room for it and for the attitude's
/// ripple within the cycle (measured: 0.006 m/s², printed).
#[test]
fn an_accelerometer_in_level_trim_reads_minus_g() {
    let mut m = plant([0.0; 3]);
    let g = m.real("gravity");
    let (mut read, mut image) = ([0.0; 3], [0.0; 3]);
    let n = 100;
    for _ in 0..n {
        assert_eq!(m.step(H), fmi2OK);
        let (theta, phi) = (m.real("theta"), m.real("phi"));
        let minus_g = [
            g * theta.sin(),
            -g * theta.cos() * phi.sin(),
            -g * theta.cos() * phi.cos(),
        ];
        for k in 0..3 {
            read[k] += m.real(["accel.x", "accel.y", "accel.z"][k]) / n as f64;
            image[k] += minus_g[k] / n as f64;
        }
    }
    let err = (0..3)
        .map(|k| (read[k] - image[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    println!("cycle mean of accel {read:.4?} m/s², image of -g {image:.4?}: off by {err:.4} m/s²");
    assert!(err < 0.01 * g, "{err}");
}

/// The panel method in the same headwind: its wake is convected with the air, so the flight
/// relative to the air is again the still-air flight (a wake left behind over the ground would
/// induce other loads) and the track moves by the wind. Cheap lattice (2 × 6 panels, 20 steps
/// per cycle, `tests/flight_panel.rs`), 0.3 s; the same tolerances as the strip theory's.
#[test]
fn the_panel_wake_is_convected_with_the_air() {
    let panel = [
        ("aeroModel", 2),
        ("panel.chordwise", 2),
        ("panel.spanwise", 6),
        ("panel.stepsPerCycle", 20),
        ("panel.wakeCycles", 2),
    ];
    let (mut still, mut windy) = (
        plant_with([0.0; 3], &panel),
        plant_with([-2.0, 0.0, 0.0], &panel),
    );
    let (shorter, worst) = side_by_side(&mut still, &mut windy, 300);
    println!("panel method, 0.3 s: track shorter by {shorter:.9} m, air-relative flight within {worst:.2e}");
    assert!((shorter - 0.6).abs() < 1e-9, "shorter by {shorter} m");
    assert!(
        worst < 1e-9,
        "the flight relative to the air differs by {worst}"
    );
}

/// The FMU states carry the new inputs and the turbulence: the plant flying in a side wind with
/// both lateral controls deflected, and the Atmosphere in moderate turbulence, each serialized
/// after 0.1 s, flown 0.1 s further, deserialized back and flown again: the same outputs to the
/// bit.
#[test]
fn fmu_states_carry_the_wind_the_lateral_controls_and_the_turbulence() {
    use animalopter::fmi::types::fmi2FMUstate;
    use animalopter::fmi::FmuModel;
    use animalopter::models::Atmosphere;
    use std::ptr::null_mut;

    fn round_trip<M: FmuModel>(m: &mut Master<M>) {
        for _ in 0..100 {
            assert_eq!(m.step(H), fmi2OK);
        }
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(m.get_state(&mut s), fmi2OK);
        let bytes = m.serialize(s);
        let t0 = m.t;
        let fly = |m: &mut Master<M>| {
            (0..100)
                .map(|_| {
                    assert_eq!(m.step(H), fmi2OK);
                    m.outputs()
                        .into_iter()
                        .map(|(_, x)| x.to_bits())
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>()
        };
        let first = fly(m);
        let mut d: fmi2FMUstate = null_mut();
        assert_eq!(m.deserialize(&bytes, &mut d), fmi2OK);
        assert_eq!(m.set_state(d), fmi2OK);
        m.t = t0;
        assert_eq!(fly(m), first, "{}", M::MODEL_IDENTIFIER);
        assert_eq!(m.free_state(&mut s), fmi2OK);
        assert_eq!(m.free_state(&mut d), fmi2OK);
    }
    let mut p = plant([1.0, -0.5, 0.2]);
    assert_eq!(p.set_real("wind.east", 1.5), fmi2OK);
    assert_eq!(p.set_real("rudderDeflection", 0.05), fmi2OK);
    assert_eq!(p.set_real("featherDifferential", -0.03), fmi2OK);
    round_trip(&mut p);
    let dir = animalopter_test_kit::resources::dir::<Atmosphere>();
    let mut a = Master::<Atmosphere>::new(Some(&file_uri(&dir))).expect("instantiate");
    assert_eq!(a.set_integer("turbulence.severity", 3), fmi2OK);
    assert_eq!(a.init(), fmi2OK);
    assert_eq!(a.set_real("V", 10.0), fmi2OK);
    round_trip(&mut a);
}
