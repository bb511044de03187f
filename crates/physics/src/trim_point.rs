//! The level-flight trim point and the committed default one, shared by the flight simulation
//! (its start values, `FlightConfig::trimmed_default`) and the trim search (`crate::trim`,
//! which computes trim points and re-exports these). Plain data: no dependency on the rest of
//! the crate.

use crate::dynamics::Controls;

use serde::{Deserialize, Serialize};

/// A level-flight trim point (SI, rad): the plant's initial state at t = 0 (flapping phase 0)
/// and the input start values. For the cycle-averaged trim the initial state is the mean
/// state (θ = α, Q = 0); for the periodic trim it is the point of the periodic orbit at t = 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrimPoint {
    /// Cycle-mean airspeed (m/s): the trim speed.
    pub speed: f64,
    /// Initial airspeed `V0` (m/s).
    pub initial_speed: f64,
    /// Initial angle of attack `alpha0` (rad).
    pub alpha: f64,
    /// Initial pitch angle `theta0` (rad).
    pub theta: f64,
    /// Initial pitch rate `q0` (rad/s).
    pub pitch_rate: f64,
    /// γ0, featherAmplitude (rad).
    pub feather_amplitude: f64,
    /// δ_H, tailDeflection (rad).
    pub tail_deflection: f64,
}

impl TrimPoint {
    /// The trim's controls (γ0, δ_H).
    pub fn controls(&self) -> Controls<f64> {
        Controls::new(self.feather_amplitude, self.tail_deflection)
    }
}

/// The committed start values of the default plant: its periodic trim at 10 m/s, which the
/// plant FMU takes as the start values of `V0`, `alpha0`, `theta0`, `q0`, `featherAmplitude`
/// and `tailDeflection`. `examples/trim_table.rs` prints them from a fresh shooting;
/// `tests/flight.rs` checks them against a fresh `trim::Trim::at`.
pub const DEFAULT_TRIM: TrimPoint = TrimPoint {
    speed: 10.0,
    initial_speed: 9.977_252_3,
    alpha: -0.159_222_1,
    theta: -0.149_205_6,
    pitch_rate: 0.002_642_4,
    feather_amplitude: 0.282_702_4,
    tail_deflection: 0.064_262_8,
};
