//! The lateral controls of the plant (`rudderDeflection`, `featherDifferential`) through its FMI
//! entry points, from the default trim:
//!
//! - with both at zero, symmetric flight stays exactly symmetric (no sideslip, roll or yaw,
//!   bit for bit zero);
//! - a rudder step, trailing edge left, pushes the fin to the right, and the fin sits behind O:
//!   the nose yaws left (R < 0, heading falls), as the fin's own sign convention says
//!   (`VerticalTail::loads`);
//! - a differential feathering step gives the right wing the larger feathering amplitude. Which
//!   way that rolls follows from the wing pair alone: the test measures, in the wind tunnel at
//!   the trim's speed and incidence, how the wings' cycle-mean lift changes with the feathering
//!   amplitude; the wing whose amplitude grows lifts more if it rises (the vehicle rolls away
//!   from it), less if it falls;
//! - each response reverses with the input (the vehicle is mirror-symmetric): to the bit for the
//!   rudder; to 1e-9 for the differential, whose two wings' sums then run in the other order.

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2Status::*;
use animalopter::models::Plant;
use fmi_calls::{file_uri, Master};

const H: f64 = 1e-3;
/// One flapping cycle of the default vehicle (10 Hz) in communication steps.
const CYCLE: usize = 100;

fn plant(setup: &[(&str, f64)]) -> Master<Plant> {
    let dir = animalopter_test_kit::resources::dir::<Plant>();
    let mut m = Master::<Plant>::new(Some(&file_uri(&dir))).expect("instantiate");
    for (name, x) in setup {
        assert_eq!(m.set_real(name, *x), fmi2OK, "{name}");
    }
    assert_eq!(m.init(), fmi2OK);
    m
}

/// Flies `steps` steps with `input` = `x` from the trim; returns the cycle means of P and R
/// over the first cycle and the final bank and heading.
fn respond(input: &str, x: f64, steps: usize) -> ([f64; 2], [f64; 2]) {
    let mut m = plant(&[(input, x)]);
    let (mut p, mut r) = (0.0, 0.0);
    for k in 0..steps {
        assert_eq!(m.step(H), fmi2OK);
        if k < CYCLE {
            p += m.real("p") / CYCLE as f64;
            r += m.real("r") / CYCLE as f64;
        }
    }
    ([p, r], [m.real("phi"), m.real("psi")])
}

#[test]
fn with_the_lateral_controls_at_zero_the_flight_stays_symmetric() {
    let mut m = plant(&[("rudderDeflection", 0.0), ("featherDifferential", 0.0)]);
    for _ in 0..1000 {
        assert_eq!(m.step(H), fmi2OK);
        for name in [
            "beta", "p", "r", "phi", "psi", "y", "Fy", "Mx", "Mz", "accel.y",
        ] {
            assert_eq!(m.real(name), 0.0, "{name} at t = {}", m.t);
        }
    }
}

#[test]
fn rudder_trailing_edge_left_yaws_the_nose_left() {
    let d = 5f64.to_radians();
    let ([_, r], [_, psi]) = respond("rudderDeflection", d, 300);
    let ([_, r_back], [_, psi_back]) = respond("rudderDeflection", -d, 300);
    println!(
        "rudder +5 deg: first-cycle mean R {r:+.4} rad/s, heading after 0.3 s {:+.2} deg",
        psi.to_degrees()
    );
    assert!(r < 0.0 && psi < 0.0, "R {r}, heading {psi}");
    assert_eq!((r_back, psi_back), (-r, -psi), "the mirror response");
}

#[test]
fn differential_feathering_rolls_away_from_the_wing_that_lifts_more() {
    // The wings' cycle-mean lift against the feathering amplitude, held in the wind tunnel at
    // the trim's speed and incidence: the sign of dCL/dγ0.
    let cl_mean = |gamma0: f64| {
        let mut m = Master::<Plant>::new(Some(&file_uri(&animalopter_test_kit::resources::dir::<
            Plant,
        >())))
        .expect("instantiate");
        // V0 and alpha0 keep their start values, the trim's.
        assert_eq!(m.set_boolean("windTunnel", true), fmi2OK);
        assert_eq!(m.set_real("featherAmplitude", gamma0), fmi2OK);
        assert_eq!(m.init(), fmi2OK);
        for _ in 0..3 * CYCLE {
            assert_eq!(m.step(H), fmi2OK);
        }
        m.real("CL_mean")
    };
    let gamma0 = plant(&[]).real("featherAmplitude");
    let d = 2f64.to_radians();
    let slope = (cl_mean(gamma0 + d / 2.0) - cl_mean(gamma0 - d / 2.0)) / d;
    // More lift on the right wing (slope > 0) rolls the vehicle left (P < 0).
    let expected = -slope.signum();
    let ([p, _], [phi, _]) = respond("featherDifferential", d, 500);
    let ([p_back, _], [phi_back, _]) = respond("featherDifferential", -d, 500);
    println!(
        "dCL_mean/dgamma0 = {slope:+.4} /rad in the tunnel at the trim; differential +2 deg: \
         first-cycle mean P {p:+.4} rad/s, bank after 0.5 s {:+.2} deg",
        phi.to_degrees()
    );
    assert!(
        slope.abs() > 0.01,
        "the feathering amplitude moves the mean lift: {slope}"
    );
    assert_eq!(p.signum(), expected, "P {p}");
    assert_eq!(phi.signum(), expected, "bank {phi}");
    for (back, there) in [(p_back, p), (phi_back, phi)] {
        assert!(
            (back + there).abs() < 1e-9 * there.abs(),
            "the mirror response: {back} vs {there}"
        );
    }
}
