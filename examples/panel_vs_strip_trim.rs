//! Wind-tunnel cycle means at the default trim: strip theory against the panel method on a
//! few lattices (how far the panel plant is from the strip trim).
use animalopter::aero::polar::SectionModel;
use animalopter::flight::{AeroModel, FlightConfig, FlightSim};
fn main() {
    let clark = SectionModel::clark_y().unwrap();
    let mut cfg = FlightConfig::trimmed_default();
    cfg.wind_tunnel = true;
    let s = FlightSim::new(cfg.clone(), clark.clone()).unwrap();
    let o = s.outputs();
    println!(
        "strip: CL_mean {:.4} CD_mean {:.4} Cm_mean {:.4}",
        o.CL_mean,
        o.CD_mean,
        s.cm_mean()
    );
    for (nc, ns, n, camber) in [
        (2, 6, 20, true),
        (4, 12, 40, true),
        (4, 12, 80, true),
        (4, 12, 40, false),
    ] {
        let mut c = cfg.clone();
        c.aero_model = AeroModel::Panel;
        c.panel.chordwise = nc;
        c.panel.spanwise = ns;
        c.panel.steps_per_cycle = n;
        c.panel.wake_cycles = 2;
        c.panel.warm_cycles = 2;
        if !camber {
            c.panel.camber = animalopter::aero::panel::Camber::Flat;
        }
        let t = std::time::Instant::now();
        let p = FlightSim::new(c, clark.clone()).unwrap();
        let o = p.outputs();
        println!(
            "panel {nc}x{ns} {n} steps clarkY={camber}: CL_mean {:.4} CD_mean {:.4} Cm_mean {:.4} ({:.1} s)",
            o.CL_mean, o.CD_mean, p.cm_mean(), t.elapsed().as_secs_f64()
        );
    }
}
