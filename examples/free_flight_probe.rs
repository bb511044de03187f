//! Probe: 10 s of free flight from the default trim, cycle means printed every second.
use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut sim = FlightSim::new(FlightConfig::trimmed_default(), SectionModel::clark_y()?)?;
    let t0 = std::time::Instant::now();
    let period = 0.1;
    let n = sim.steps_per_cycle();
    for c in 0..100 {
        // cycle mean of the state: sample at internal steps
        let mut m = [0.0; 5];
        for _ in 0..n {
            let o = sim.outputs();
            for (a, b) in m.iter_mut().zip([o.V, o.alpha, o.theta, o.q, o.altitude]) {
                *a += b / n as f64;
            }
            if let Err(e) = sim.advance(period / n as f64) {
                println!("{e}");
                return Ok(());
            }
        }
        if c % 5 == 4 {
            println!(
                "t {:5.2}  V {:.4} alpha {:.3} theta {:.3} q {:.4} h {:.3}  lat {:e}",
                sim.time(),
                m[0],
                m[1].to_degrees(),
                m[2].to_degrees(),
                m[3],
                m[4],
                sim.outputs().p.abs().max(sim.outputs().v.abs())
            );
        }
    }
    println!("wall {:.2} s", t0.elapsed().as_secs_f64());
    Ok(())
}
