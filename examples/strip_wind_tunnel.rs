//! Strip theory in the wind tunnel: the paper's case (Section 6: V = 8, 12, 14, 16 m/s) and
//! the PteraSoftware reference case (`shared/reference/ptera/`), inviscid and viscous.
//!
//! Run: `cargo run --release --example strip_wind_tunnel`

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{StripParams, StripTheory, WindTunnel};
use animalopter::kinematics::WingKinematics;

fn run(kin: WingKinematics<f64>, v0: f64, viscous: bool) -> Result<(f64, f64, f64, f64), String> {
    let mut p = StripParams::new(&kin, SectionModel::clark_y()?);
    p.viscous = viscous;
    let wt = WindTunnel {
        theory: StripTheory::new(p, kin.span)?,
        kin,
        v0,
        alpha0: 0.0,
    };
    let r = wt.run(6, 400);
    Ok((r.cl_mean, r.cd_mean, r.cl_amplitude, r.power_mean))
}

fn main() -> Result<(), String> {
    let cases = [
        (
            "paper (gamma_m 10 deg, gamma_0 0, axis c/4)",
            WingKinematics::paper(),
        ),
        (
            "PteraSoftware (incidence 10 deg about the LE)",
            WingKinematics {
                feather_mean: 10f64.to_radians(),
                feather_amplitude: 0.0,
                feather_axis: 0.0,
                ..WingKinematics::paper()
            },
        ),
    ];
    for (name, kin) in cases {
        println!("{name}");
        println!("   V   model      CL_mean  CD_mean  CL_amp1  power_W");
        for v0 in [8.0, 12.0, 14.0, 16.0] {
            for viscous in [false, true] {
                let (cl, cd, amp, pw) = run(kin, v0, viscous)?;
                let m = if viscous { "viscous " } else { "inviscid" };
                println!("{v0:5.1}  {m}  {cl:7.4}  {cd:7.4}  {amp:7.4}  {pw:7.4}");
            }
        }
    }
    Ok(())
}
