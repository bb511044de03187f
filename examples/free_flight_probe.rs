//! Probe: free flight from the default trim, cycle means of the first cycles and every second.
use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut cfg = FlightConfig::trimmed_default();
    if let Ok(w) = std::env::var("WARM") {
        cfg.warm_cycles = w.parse()?;
    }
    if let Ok(w) = std::env::var("DV") {
        cfg.initial.speed += w.parse::<f64>()?;
    }
    let mut sim = FlightSim::new(cfg, SectionModel::clark_y()?)?;
    let n = sim.steps_per_cycle();
    let mut out = String::new();
    for c in 0..100 {
        let mut m = [0.0; 5];
        for _ in 0..n {
            sim.advance(sim.internal_step())?;
            let b = sim.state().body;
            let (v, a, _) = b.air_data();
            for (x, y) in m
                .iter_mut()
                .zip([v, a, b.euler().theta, b.rates[1], b.altitude()])
            {
                *x += y / n as f64;
            }
        }
        out += &format!("{} {}\n", (c as f64 + 0.5) * 0.1, m[0]);
        if c < 8 || c % 10 == 9 {
            let b = sim.state().body;
            println!("cycle {c:3}: mean V {:.5} α {:.5} θ {:.5} q {:.5} h {:.4} | end u {:.5} w {:.5} q {:.5} θ {:.5}", m[0], m[1], m[2], m[3], m[4], b.velocity[0], b.velocity[2], b.rates[1], b.euler().theta);
        }
    }
    std::fs::write("/tmp/vmean.txt", out)?;
    Ok(())
}
