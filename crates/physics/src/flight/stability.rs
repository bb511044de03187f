//! The RK4 stability limit of the internal step for the strip theory's lag states: their
//! eigenvalues −(2U/c)·bᵢ are real and stiff, so a step above [`RK4_REAL_STABILITY`] over the
//! fastest rate makes them grow. Time in s, rates in 1/s.

use crate::aero::strip::StripTheory;
use crate::aero::BodyMotion;
use crate::kinematics::WingKinematics;

/// Real stability limit of classic RK4, rounded inwards: |R(z)| ≤ 1 on the negative real
/// axis for z ∈ [−2.78529…, 0] (R(z) = 1 + z + z²/2 + z³/6 + z⁴/24).
pub const RK4_REAL_STABILITY: f64 = 2.785;

/// Refuses an internal step `h0` on which RK4 is unstable for the strip theory's lag states
/// (eigenvalues −(2U/c)·bᵢ, real; `StripTheory::n_states` on their stiffness) at the initial
/// motion: the fastest rate over one flapping cycle, sampled at the grid points and midpoints
/// where RK4 evaluates. Without this the warm-up's 20 cycles amplify the lag states by
/// |R(z)| > 1 per step until they overflow. [`FlightSim::new`] shortens the step to the limit
/// or refuses the parameters with the fix named ([`FlightConfig::limit_step_to_stability`]).
/// Along the flight the speed may grow past the limit; `advance`'s per-step checks discard
/// such a step.
///
/// [`FlightSim::new`]: super::FlightSim::new
/// [`FlightConfig::limit_step_to_stability`]: super::FlightConfig::limit_step_to_stability
pub(super) fn check_lag_stability(
    theory: &StripTheory,
    kin: &WingKinematics<f64>,
    motion: &BodyMotion,
    h0: f64,
    step_fraction: f64,
    speed: f64,
) -> Result<(), UnstableStep> {
    let period = 1.0 / kin.frequency;
    let samples = 2 * (period / h0).round().max(1.0) as usize;
    let fastest = (0..samples)
        .map(|k| theory.fastest_lag_rate(k as f64 * period / samples as f64, kin, motion))
        .fold(0.0_f64, f64::max);
    let limit = RK4_REAL_STABILITY / fastest;
    if h0 <= limit {
        return Ok(());
    }
    Err(UnstableStep {
        limit,
        message: format!(
            "integrator.maxStepFraction = {step_fraction} gives an internal step of {h0:.4e} s, \
             above the stability limit {limit:.4e} s of the aerodynamic lag states at V0 = \
             {speed} m/s (their fastest decay rate over the flapping cycle is {fastest:.1} 1/s, \
             2U/c times the lag's largest b, U the local air speed of the fastest strip, c = \
             wing.chord); lower integrator.maxStepFraction below {:.4} (the limit times \
             flap.frequency)",
            limit / period
        ),
    })
}

/// An internal step above the lag states' stability limit ([`check_lag_stability`]).
pub(super) struct UnstableStep {
    /// The stability limit (s).
    pub(super) limit: f64,
    /// The refusal, with the limit and the largest fraction that works.
    pub(super) message: String,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::polar::SectionModel;
    use crate::flight::{FlightConfig, FlightSim};

    /// With `limit_step_to_stability` the default configuration keeps its grid and warm-up bit
    /// for bit (no note); an unstable fraction (T/4, 25 ms at 10 Hz, against a limit of
    /// 12.9 ms) gets the fewest steps per cycle that are stable, with a note, and one step per
    /// cycle fewer is refused; without the flag T/4 is refused with the limit.
    #[test]
    fn an_unstable_step_is_shortened_when_asked_and_the_default_grid_is_kept() {
        let section = SectionModel::clark_y().unwrap();
        let base = FlightConfig::trimmed_default();
        let limited = |c: &FlightConfig| FlightConfig {
            limit_step_to_stability: true,
            ..c.clone()
        };
        let default = FlightSim::new(base.clone(), section.clone()).unwrap();
        let same = FlightSim::new(limited(&base), section.clone()).unwrap();
        assert_eq!(same.steps_per_cycle(), 100);
        assert_eq!(
            same.internal_step().to_bits(),
            default.internal_step().to_bits()
        );
        assert!(same.step_note().is_none());
        assert_eq!(same.state(), default.state());

        let coarse = FlightConfig {
            step_fraction: 0.25,
            ..base
        };
        let err = FlightSim::new(coarse.clone(), section.clone()).unwrap_err();
        assert!(err.contains("stability limit"), "{err}");
        let sim = FlightSim::new(limited(&coarse), section.clone()).unwrap();
        let n = sim.steps_per_cycle();
        let note = sim.step_note().expect("a note");
        assert!(n > 4, "{n}");
        assert!(
            note.contains("integrator.maxStepFraction = 0.25")
                && note.contains(&format!("{n} per")),
            "{note}"
        );
        assert!(sim.state().lag.iter().all(|x| x.is_finite()));
        // 1/f just above n - 1, so ceil(1/f) = n - 1.
        let fewer = FlightConfig {
            step_fraction: (1.0 + 1e-12) / (n - 1) as f64,
            ..coarse
        };
        let err = FlightSim::new(fewer, section).unwrap_err();
        assert!(err.contains("stability limit"), "{err}");
    }

    /// The limit against RK4's amplification factor for dy/dt = λy (what `grid_step` does to
    /// a lag state, λ = −rate): one grid step at h·rate just inside the limit does not grow
    /// a lag state, 1e-3 beyond it does.
    #[test]
    fn rk4_real_stability_limit_is_the_amplification_factors() {
        let r = |z: f64| 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        assert!(r(-RK4_REAL_STABILITY).abs() <= 1.0);
        assert!(r(-RK4_REAL_STABILITY - 1e-3).abs() > 1.0);
    }
}
