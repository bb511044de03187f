//! Does the default free-flight vehicle make enough thrust? Strip theory in the wind tunnel at
//! the trim incidence of the stand-in design check (`docs/vehicle.md`), for flapping
//! frequencies and feathering amplitudes γ0, printing CL_mean and CD_mean (CD < 0: net thrust
//! of the wings). Compare with the thrust the airframe needs (CT needed ≈ CD of the tails and
//! body ≈ 0.02 plus the wings' own CD, which the strip theory includes).
//!
//! Run: `cargo run --release --example free_flight_thrust`

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{StripParams, StripTheory, WindTunnel};
use animalopter::dynamics::VehicleParams;

fn main() -> Result<(), String> {
    let p = VehicleParams::default();
    let clark = SectionModel::clark_y()?;
    println!(" V    alpha   f(Hz) d0(deg) g0(deg)  CL_mean  CD_mean  power_W");
    for (v0, alpha) in [(7.0, -4.5f64), (8.0, -6.1)] {
        for (f, d0) in [
            (5.0, 20.0),
            (8.0, 30.0),
            (10.0, 30.0),
            (12.0, 30.0),
            (14.0, 35.0),
        ] {
            for g0 in [0.0, 5.0, 10.0, 20.0] {
                let wing = animalopter::kinematics::Wing {
                    frequency: f,
                    flap_amplitude: f64::to_radians(d0),
                    ..p.wing
                };
                let kin = wing.kinematics(f64::to_radians(g0));
                let wt = WindTunnel {
                    theory: StripTheory::new(StripParams::new(&wing, clark.clone()))?,
                    kin,
                    v0,
                    alpha0: alpha.to_radians(),
                };
                let r = wt.run(6, 400);
                println!(
                    "{v0:4.1} {alpha:6.1} {f:6.1} {d0:6.1} {g0:6.1}   {:7.4}  {:7.4}  {:7.4}",
                    r.cl_mean, r.cd_mean, r.power_mean
                );
            }
        }
    }
    Ok(())
}
