//! Strip theory in the wind tunnel: the paper's case (Section 6: V = 8, 12, 14, 16 m/s) and
//! the PteraSoftware reference case (`tests/reference/ptera/`), inviscid and viscous, with
//! PteraSoftware's last-cycle numbers beside them when the reference data are at hand.
//! Rows: the classical model (elliptic wing, Theodorsen-fit lag; the plant's default), the
//! same with DeLaurier's finite-span lag ("Scherer"), and the rectangular model
//! (`StripModel::Rectangular`: Weissinger's planform, DeLaurier's lag, the polar past stall).
//!
//! Run: `cargo run --release --example strip_wind_tunnel`

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{StripModel, StripParams, StripTheory, WindTunnel};
use animalopter::aero::wagner::IndicialLag;
use animalopter::kinematics::WingKinematics;

#[path = "support/ptera.rs"]
mod ptera;

/// CL_mean, CD_mean, CL first-harmonic amplitude, mean actuator power (W).
fn run(kin: WingKinematics<f64>, v0: f64, p: StripParams) -> Result<[f64; 4], String> {
    let wt = WindTunnel {
        theory: StripTheory::new(p)?,
        kin,
        v0,
        alpha0: 0.0,
    };
    let r = wt.run(8, 400);
    Ok([r.cl_mean, r.cd_mean, r.cl_amplitude, r.power_mean])
}

fn main() -> Result<(), String> {
    let ptera_kin = WingKinematics {
        feather_mean: 10f64.to_radians(),
        feather_amplitude: 0.0,
        feather_axis: 0.0,
        ..WingKinematics::paper()
    };
    let cases = [
        (
            "PteraSoftware case (incidence 10 deg about the LE) = paper defaults (gamma_m 10 deg,\n\
             gamma_0 = 0): without feathering motion the axis only moves the wing by millimetres,\n\
             so CL, CD and power agree to the digits shown",
            ptera_kin,
        ),
        (
            "paper with feathering gamma_0 = 10 deg (a control input)",
            WingKinematics {
                feather_amplitude: 10f64.to_radians(),
                ..WingKinematics::paper()
            },
        ),
    ];
    let clark = SectionModel::clark_y()?;
    for (name, kin) in cases {
        println!("{name}");
        println!("   V   model                 CL_mean  CD_mean  CL_amp1  power_W");
        for v0 in [8.0, 12.0, 14.0, 16.0] {
            let mut p = StripParams::new(&kin.wing(), clark.clone());
            let scherer = Some(IndicialLag::scherer(
                p.aspect_ratio.unwrap_or(f64::INFINITY),
            ));
            for (m, viscous, lag, model) in [
                ("inviscid            ", false, None, StripModel::Classical),
                (
                    "inviscid, Scherer   ",
                    false,
                    scherer,
                    StripModel::Classical,
                ),
                ("inviscid, rectang.  ", false, None, StripModel::Rectangular),
                ("viscous             ", true, None, StripModel::Classical),
                ("viscous, Scherer    ", true, scherer, StripModel::Classical),
                ("viscous, rectang.   ", true, None, StripModel::Rectangular),
            ] {
                p.viscous = viscous;
                p.lag = lag;
                p.model = model;
                let [cl, cd, amp, pw] = run(kin, v0, p.clone())?;
                println!("{v0:5.1}  {m}  {cl:7.4}  {cd:7.4}  {amp:7.4}  {pw:7.4}");
            }
        }
    }
    println!("PteraSoftware 5.1.0 (UVLM, inviscid), last cycle:");
    for (v, f) in [
        (8, "hist_V8_pitch0_inc10_clarky_free_c4s12.csv"),
        (8, "hist_V8_pitch0_inc10_clarky_prescribed_c6s16.csv"),
        (16, "hist_V16_pitch0_inc10_clarky_free_c4s12_mwc2.csv"),
        (16, "hist_V16_pitch0_inc10_clarky_prescribed_c4s12.csv"),
    ] {
        if let Some([cl, cd, amp]) = ptera::History::load(f).map(|h| h.last_cycle_stats(0.2)) {
            println!("{v:5}  {f:52} CL_mean {cl:.4}  CD_mean {cd:.4}  CL_amp1 {amp:.4}");
        }
    }
    Ok(())
}
