//! One flapping cycle of the paper's wing pair in the wind tunnel (8 m/s) with the
//! force-free wake, written as VTK PolyData for ParaView (the paper's Fig. 5).
//!
//! usage: cargo run --release --example panel_wake -- [out.vtp]

use animalopter::aero::panel::{vtk, PanelConfig, PanelSolver};
use animalopter::aero::BodyMotion;
use animalopter::kinematics::WingKinematics;

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "panel_wake.vtp".into());
    let kin = WingKinematics::paper();
    let cfg = PanelConfig::reference();
    let body = BodyMotion::wind_tunnel(8.0, 0.0);
    let mut s = PanelSolver::new(cfg, kin, 0.0);
    for _ in 0..=cfg.steps_per_cycle {
        let l = s.step(&body);
        let c = s.coefficients(&l.total(), &body);
        println!("t = {:.4} s  CL = {:.4}  CD = {:.4}", l.time, c.cl, c.cd);
    }
    vtk::write_vtp(&s, std::path::Path::new(&out))?;
    println!("wrote {out}: {} wake rows per wing", s.wake_rows());
    Ok(())
}
