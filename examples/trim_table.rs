//! Cycle-averaged level-flight trim of the default plant (strip theory, Clark Y) for 6..14 m/s
//! (`animalopter::trim`), continued from 10 m/s outwards, and the start values of the plant
//! at 10 m/s in a form to paste into `DEFAULT_TRIM` and the FMU's start values.
//!
//! Run: `cargo run --release --example trim_table`

use animalopter::aero::polar::SectionModel;
use animalopter::flight::{FlightConfig, FlightSim};
use animalopter::trim::{Trim, TrimPoint, DEFAULT_TRIM};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sim = FlightSim::new(FlightConfig::trimmed_default(), SectionModel::clark_y()?)?;
    println!(
        "internal step T/{}; residual tolerance 2e-4 m/s², 2e-3 rad/s²",
        sim.steps_per_cycle()
    );
    println!("periodic-orbit trim (level, cycle-mean airspeed V); angles are cycle means, alpha0/theta0/q0 the orbit at t = 0");
    println!("  V (m/s)  alpha (deg)  theta (deg)  gamma0 (deg)  delta_H (deg)  CL_w    CD_w     power (W)  alpha0 (deg)  theta0 (deg)  q0 (rad/s)  V0 (m/s)  iters  time (s)");
    let mut rows = Vec::new();
    // Continue from the committed 10 m/s trim downwards, then upwards.
    for speeds in [vec![10.0, 9.0, 8.0, 7.0, 6.0], vec![11.0, 12.0, 13.0, 14.0]] {
        let mut guess: TrimPoint = DEFAULT_TRIM;
        for v in speeds {
            let t0 = std::time::Instant::now();
            match Trim::periodic(&sim, v, &guess) {
                Ok(t) => {
                    let p = t.point;
                    rows.push((v, format!(
                        "  {v:5.1}    {:8.3}     {:8.3}      {:8.3}      {:8.3}      {:6.4}  {:7.4}  {:7.3}    {:9.3}     {:9.3}     {:9.5}  {:8.4}   {:3}   {:.2}",
                        t.mean_alpha.to_degrees(),
                        t.mean_theta.to_degrees(),
                        p.feather_amplitude.to_degrees(),
                        p.tail_deflection.to_degrees(),
                        t.wing_coefficients[0],
                        t.wing_coefficients[1],
                        t.power,
                        p.alpha.to_degrees(),
                        p.theta.to_degrees(),
                        p.pitch_rate,
                        p.initial_speed,
                        t.iterations,
                        t0.elapsed().as_secs_f64()
                    )));
                    guess = p;
                }
                Err(e) => rows.push((v, format!("  {v:5.1}    {e}"))),
            }
        }
    }
    rows.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    for (_, r) in &rows {
        println!("{r}");
    }
    let t = Trim::periodic(&sim, 10.0, &DEFAULT_TRIM)?;
    let p = t.point;
    println!("\nDEFAULT_TRIM (crates/physics/src/trim_point.rs):");
    println!("{p:#?}");
    println!("FMU start values: V0 = {:.7}, alpha0 = {:.7} rad ({:.3} deg), theta0 = {:.7} rad ({:.3} deg), q0 = {:.7} rad/s, featherAmplitude = {:.7} rad ({:.3} deg), tailDeflection = {:.7} rad ({:.3} deg), altitude0 = 10",
        p.initial_speed, p.alpha, p.alpha.to_degrees(), p.theta, p.theta.to_degrees(), p.pitch_rate, p.feather_amplitude, p.feather_amplitude.to_degrees(), p.tail_deflection, p.tail_deflection.to_degrees());
    let t0 = std::time::Instant::now();
    let speeds = [8.0, 9.5, 11.0, 12.5, 14.0];
    let model = animalopter::control::cycle_model::build(&sim, &speeds)?;
    println!(
        "\ncontroller model (LongitudinalModel) on V = {speeds:?} built in {:.3} s",
        t0.elapsed().as_secs_f64()
    );
    for v in [9.0, 10.0, 11.0, 12.0, 13.0] {
        match model.trim(v, 10.0) {
            Some((x, u)) => println!(
                "  model trim {v:4.1} m/s: alpha {:.3} deg, gamma0 {:.3} deg, delta_H {:.3} deg",
                x[1].to_degrees(),
                u[0].to_degrees(),
                u[1].to_degrees()
            ),
            None => println!("  model trim {v:4.1} m/s: none"),
        }
    }
    let a = animalopter::trim::longitudinal_jacobian(&sim, &DEFAULT_TRIM);
    println!(
        "cycle-averaged linearization at 10 m/s, eigenvalues {:.4}",
        a.complex_eigenvalues()
    );
    println!(
        "Floquet exponents at 10 m/s {:.4?}",
        animalopter::trim::floquet_exponents(&sim, &DEFAULT_TRIM)?
    );
    Ok(())
}
