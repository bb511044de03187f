//! The longitudinal NID autopilot of the `NidController` FMU (paper, Section 7):
//! measurements → ripple filter → altitude loop (θ_ref) → NID law (Eqs. 6-9) on the
//! cycle-averaged model (Eq. 4) → (γ0, δ_H) with limits.
//!
//! The FMU owns one [`LongitudinalAutopilot`], calls [`LongitudinalAutopilot::step`] once per
//! communication step with the plant's outputs, and logs [`AutopilotOutput::inversion`] when
//! it is a warning. [`AutopilotState`] is the complete mutable state (serde) for the FMU-state
//! calls.

use super::altitude_hold::{AltitudeHold, AltitudeHoldParams, PitchCommand, PitchSaturation};
use super::lie::RelativeDegreeError;
use super::longitudinal::{
    FusedLongitudinalModel, LongitudinalModel, ALPHA, ALTITUDE, FEATHER, TAIL, THETA, V,
};
use super::nid::{
    first_order_gains, second_order_gains, ControlLimits, Inversion, NidLaw, SingularityGuard,
};
use super::predictor::ControlHistory;
use super::ripple_filter::{RippleFilter, RippleFilterKind};
use nalgebra::SVector;

/// `e` minus its dead zone ± `margin`: 0 inside, continuous outside.
fn dead_zone(e: f64, margin: f64) -> f64 {
    e - e.clamp(-margin, margin)
}

/// Largest RK4 step of the delay prediction (s): 1/100 of the short-period time scale.
const PREDICTION_STEP: f64 = 0.005;

/// The controller's parameters (the FMU's parameters other than the internal model).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AutopilotParams {
    /// Airspeed error time constant τ_V (s): ė_V = −e_V/τ_V (Eq. 8, r = 1).
    pub airspeed_time_constant: f64,
    /// Integral gain k_I (1/s²) on the airspeed error, beyond Eq. 8: it removes the steady
    /// error a mismatch between the cycle-averaged model and the plant leaves (Eq. 8 is
    /// proportional). The airspeed error then obeys ë + ė/τ_V + k_I e = 0 on the model. 0 turns
    /// it off.
    pub airspeed_integral_gain: f64,
    /// Pitch error natural frequency ω_θ (rad/s) (Eq. 8, r = 2).
    pub pitch_frequency: f64,
    /// Pitch error damping ratio ζ_θ.
    pub pitch_damping: f64,
    /// Integral gain k_Iθ (1/s³) on the pitch error, beyond Eq. 8: a pitching-moment
    /// mismatch ΔCm leaves a pitch error ΔCm q̄Sc/(I_yy ω²) under Eq. 8 alone, large for a
    /// light vehicle (q̄Sc/I_yy ≈ 1000 rad/s² for the placeholder). On the model the pitch
    /// error then obeys e''' + 2ζω ë + ω² ė + k_Iθ e = 0 (stable for k_Iθ < 2ζω³). 0 turns it
    /// off.
    pub pitch_integral_gain: f64,
    /// Outer altitude loop.
    pub altitude: AltitudeHoldParams,
    /// Speed protection: pitch command bias k_v·dz(V − V_ref) (rad per m/s) with a dead
    /// zone of ± `speed_margin`, so that a climb (descent) that needs more thrust than the
    /// feathering has (or less than zero) trades altitude rate for airspeed instead of
    /// stalling (overspeeding). 0 turns it off.
    pub speed_protection_gain: f64,
    /// Dead zone of the speed protection (m/s).
    pub speed_margin: f64,
    /// Control limits (γ0, δ_H), rad; pitch has priority when one saturates.
    pub limits: ControlLimits<2>,
    /// Measurement filter against the flapping ripple.
    pub filter: RippleFilterKind,
    /// Predict the present state from the cycle average with the model and the recent
    /// controls ([`super::predictor`]), compensating the average's half-period delay.
    pub predict_filter_delay: bool,
    /// Near-singularity threshold for D.
    pub guard: SingularityGuard,
    /// Threshold of the relative-degree test at initialization.
    pub relative_degree_threshold: f64,
    /// Control update period T_s (s); 0 updates at every call. The ripple filter and the
    /// integrators (with their anti-windup decisions) take every sample; the control (the
    /// prediction, the NID law of Eqs. 6-8, the altitude loop's command) is updated at the
    /// first call at or after each instant k·T_s from the first call and held in between
    /// (zero-order hold): see [`LongitudinalAutopilot::step`].
    pub sample_period: f64,
}

impl AutopilotParams {
    /// Defaults for flapping at `flap_frequency` (Hz): error dynamics well inside the
    /// bandwidth the cycle average leaves (its lag is half a period, 0.1 s at 5 Hz), an
    /// altitude loop a decade slower than pitch, γ0 in [0, 25] deg and δ_H in ±15 deg.
    pub fn defaults(flap_frequency: f64) -> Self {
        Self {
            // Chosen on the flying plant through the FMUs (docs/nid-controller.md, "Default
            // gains"): airspeed error poles s² + 3 s + 2.25 = (s + 1.5)² (P_0 = 3 of Eq. 8 and
            // the integral gain), fast enough to remove the cycle-averaged model's bias in γ0
            // within about 3 s of a step.
            airspeed_time_constant: 1.0 / 3.0,
            airspeed_integral_gain: 2.25,
            pitch_frequency: 6.0,
            pitch_damping: 0.8,
            pitch_integral_gain: 20.0,
            altitude: AltitudeHoldParams {
                // For the placeholder vehicle; the NID controller FMU's defaults (outer.*) are
                // chosen for the flying one (docs/nid-controller.md, "Default gains") and
                // oscillate here.
                kp: 0.05,
                ki: 0.005,
                kd: 0.0,
                theta_min: -12f64.to_radians(),
                theta_max: 12f64.to_radians(),
                anti_windup: true,
            },
            speed_protection_gain: 0.2,
            speed_margin: 0.3,
            limits: ControlLimits {
                min: [0.0, -15f64.to_radians()],
                max: [25f64.to_radians(), 15f64.to_radians()],
                priority: [1, 0],
            },
            filter: RippleFilterKind::CycleAverage {
                period: 1.0 / flap_frequency,
            },
            predict_filter_delay: true,
            guard: SingularityGuard::default(),
            relative_degree_threshold: 1e-9,
            sample_period: DEFAULT_SAMPLE_PERIOD,
        }
    }
}

/// Default control update period (s): 5 ms, 200 Hz, a digital flight controller's rate far
/// above the loops it closes (pitch 6 rad/s, short period ≈ 22 rad/s; Nyquist 630 rad/s) and
/// 1/20 of a flapping period; the hold adds 2.5 ms of mean delay to the 50 ms the prediction
/// removes. At 1 ms communication steps the prediction and the NID law run at one step in
/// five (`docs/nid-controller.md`, "Sampling"). 0 updates at every call.
pub const DEFAULT_SAMPLE_PERIOD: f64 = 0.005;

/// Relative tolerance on the sample instants: a call within `SAMPLE_TOLERANCE · T_s` before an
/// instant counts as at it, so that communication points computed as k·h (rounded) hit the
/// instants they should (the clock is a running sum of the dt's: its rounding after 10⁶
/// calls is ~1e-10 of the time, far below this).
const SAMPLE_TOLERANCE: f64 = 1e-6;

/// Relative size of a command change that is rounding, not a new setpoint: a master that
/// interpolates its command table (fmpy's `w0·v0 + w1·v1` with v0 = v1) delivers a held command
/// an ulp or two off from step to step, which must not count as a command change (an update
/// off the T_s grid; `docs/nid-controller.md`, "Sampling").
const COMMAND_TOLERANCE: f64 = 1e-12;

/// Whether the command `b` is the held command `a` (equal up to [`COMMAND_TOLERANCE`]).
fn same_command(a: f64, b: f64) -> bool {
    (a - b).abs() <= COMMAND_TOLERANCE * a.abs().max(b.abs())
}

/// The measured plant outputs (SI, rad), named as the FMU inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Airspeed V (m/s).
    pub v: f64,
    /// Angle of attack α (rad).
    pub alpha: f64,
    /// Pitch angle θ (rad).
    pub theta: f64,
    /// Pitch rate q (rad/s).
    pub q: f64,
    /// Altitude (m).
    pub altitude: f64,
}

/// The commands: `V_ref` (m/s) and `altitude_ref` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// Commanded airspeed (m/s).
    pub airspeed: f64,
    /// Commanded altitude (m).
    pub altitude: f64,
}

/// One step's result.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AutopilotOutput {
    /// γ0 (rad), the FMU output `featherAmplitude`.
    pub feather_amplitude: f64,
    /// δ_H (rad), the FMU output `tailDeflection`.
    pub tail_deflection: f64,
    /// Pitch command of the altitude loop and speed protection (rad).
    pub theta_ref: f64,
    /// How D was inverted; a warning to log unless `Exact`. With `NonFinite` the previous
    /// control is held.
    pub inversion: Inversion,
    /// Controls at their limits (γ0, δ_H).
    pub saturated: [bool; 2],
    /// The pitch command is at its limit.
    pub pitch_limited: bool,
}

/// The autopilot's mutable state (serde, for FMU get/set/serialize state).
#[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AutopilotState {
    /// Measurement filter.
    pub filter: RippleFilter,
    /// Altitude loop with its integrator.
    pub altitude: AltitudeHold,
    /// ∫(V_ref − V) dt (m).
    pub airspeed_integral: f64,
    /// ∫(θ_ref − θ) dt (rad s).
    pub pitch_integral: f64,
    /// Last applied control (γ0, δ_H).
    pub last_control: [f64; 2],
    /// Controls applied over the filter's delay, for the prediction.
    pub history: ControlHistory,
    /// Time since the first call (s): the sum of the dt's.
    pub clock: f64,
    /// Clock of the last control update (s).
    pub last_update: f64,
    /// Clock of the next control update (s), a multiple of the sample period.
    pub next_update: f64,
    /// The output of the last control update, held until the next (`None` before the first).
    pub held: Option<AutopilotOutput>,
    /// The commands (V_ref, altitude_ref) of the last control update.
    pub held_reference: [f64; 2],
}

impl Clone for AutopilotState {
    fn clone(&self) -> Self {
        Self {
            filter: self.filter.clone(),
            altitude: self.altitude,
            airspeed_integral: self.airspeed_integral,
            pitch_integral: self.pitch_integral,
            last_control: self.last_control,
            history: self.history.clone(),
            clock: self.clock,
            last_update: self.last_update,
            next_update: self.next_update,
            held: self.held,
            held_reference: self.held_reference,
        }
    }

    /// Into the buffers of `self` (the controller copies the committed state at every output
    /// calculation).
    fn clone_from(&mut self, source: &Self) {
        let Self {
            filter,
            altitude,
            airspeed_integral,
            pitch_integral,
            last_control,
            history,
            clock,
            last_update,
            next_update,
            held,
            held_reference,
        } = source;
        self.filter.clone_from(filter);
        self.altitude = *altitude;
        self.airspeed_integral = *airspeed_integral;
        self.pitch_integral = *pitch_integral;
        self.last_control = *last_control;
        self.history.clone_from(history);
        self.clock = *clock;
        self.last_update = *last_update;
        self.next_update = *next_update;
        self.held = *held;
        self.held_reference = *held_reference;
    }
}

/// Why the autopilot could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum AutopilotError {
    /// The internal model has no level trim at the requested speed.
    NoTrim {
        /// Requested airspeed (m/s).
        airspeed: f64,
    },
    /// The relative degrees are not (1, 2) at the trim.
    RelativeDegree(RelativeDegreeError),
}

impl std::fmt::Display for AutopilotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoTrim { airspeed } => {
                write!(f, "no level trim of the controller model at {airspeed} m/s")
            }
            Self::RelativeDegree(e) => write!(f, "relative degree: {e}"),
        }
    }
}

impl std::error::Error for AutopilotError {}

/// The longitudinal NID autopilot.
#[derive(Clone, Debug)]
pub struct LongitudinalAutopilot {
    law: NidLaw<LongitudinalModel, 5, 2>,
    /// The law's model with its coefficients fused (bit-identical, cheaper): the delay
    /// prediction's; `None` if the coefficients are on different airspeed grids.
    fused: Option<FusedLongitudinalModel>,
    params: AutopilotParams,
    /// Pitch of the level trim at the design speed: the altitude loop's feed-forward (rad).
    theta_trim: f64,
    /// +1 if increasing δ_H pitches nose up (sign of D_θ,δH at the trim), −1 otherwise.
    tail_nose_up_sign: f64,
    /// +1 if increasing γ0 accelerates (sign of D_V,γ0 at the trim), −1 otherwise.
    feather_thrust_sign: f64,
    state: AutopilotState,
}

impl LongitudinalAutopilot {
    /// Build the autopilot around `model`, trimmed in level flight at `trim_airspeed` (m/s):
    /// the relative degrees are detected there and must be (1, 2) (airspeed, pitch).
    pub fn new(
        model: LongitudinalModel,
        params: AutopilotParams,
        trim_airspeed: f64,
    ) -> Result<Self, AutopilotError> {
        let (x_trim, u_trim) = model
            .trim(trim_airspeed, 0.0)
            .ok_or(AutopilotError::NoTrim {
                airspeed: trim_airspeed,
            })?;
        let gains = [
            first_order_gains(params.airspeed_time_constant),
            second_order_gains(params.pitch_frequency, params.pitch_damping),
        ];
        let fused = FusedLongitudinalModel::new(&model);
        let mut law = NidLaw::new(
            model,
            &x_trim,
            gains,
            Some([1, 2]),
            params.relative_degree_threshold,
        )
        .map_err(AutopilotError::RelativeDegree)?;
        law.guard = params.guard;
        let d = law.linearize(&x_trim).d;
        let state = AutopilotState {
            filter: RippleFilter::new(params.filter, 5),
            altitude: AltitudeHold::new(params.altitude),
            airspeed_integral: 0.0,
            pitch_integral: 0.0,
            last_control: [u_trim[FEATHER], u_trim[TAIL]],
            history: ControlHistory::default(),
            clock: 0.0,
            last_update: 0.0,
            next_update: 0.0,
            held: None,
            held_reference: [f64::NAN; 2],
        };
        Ok(Self {
            law,
            fused,
            params,
            theta_trim: x_trim[THETA],
            tail_nose_up_sign: d[(1, TAIL)].signum(),
            feather_thrust_sign: d[(0, FEATHER)].signum(),
            state,
        })
    }

    /// The NID law and its internal model.
    pub fn law(&self) -> &NidLaw<LongitudinalModel, 5, 2> {
        &self.law
    }

    /// The parameters.
    pub fn params(&self) -> &AutopilotParams {
        &self.params
    }

    /// The mutable state (for FMU get-state).
    pub fn state(&self) -> &AutopilotState {
        &self.state
    }

    /// Restore a state (FMU set-state).
    pub fn set_state(&mut self, state: AutopilotState) {
        self.state = state;
    }

    /// Put `state` in and return the one it replaces, without copying (for a master-side
    /// trial step: step, then swap the committed state back).
    pub fn replace_state(&mut self, state: AutopilotState) -> AutopilotState {
        std::mem::replace(&mut self.state, state)
    }

    /// One sample: the measurement `m` that holds for the `dt` seconds since the previous call
    /// (0 at the first). The ripple filter and the integrators (rectangle rule over `dt`, with
    /// the anti-windup decisions of this sample) take every sample. The control is updated at
    /// the first call and then at the first call at or after each sample instant k·T_s of the
    /// clock (the sum of the dt's; T_s = [`AutopilotParams::sample_period`], 0: every call),
    /// and held in between: the output of the last update is returned. A change of the commands
    /// `r` updates at once, and so does the call after an update without a control
    /// ([`Inversion::NonFinite`]); the instants stay on the grid. So a caller sampling faster
    /// than T_s gets the control of a T_s-sampled controller (updates at the calls that fall on
    /// or first pass the instants), and one sampling at T_s or slower updates at every call.
    /// A non-finite measurement leaves the state untouched and holds the previous control
    /// (reported as [`Inversion::NonFinite`]).
    pub fn step(&mut self, m: &Measurement, r: &Reference, dt: f64) -> AutopilotOutput {
        let raw = [m.v, m.alpha, m.theta, m.q, m.altitude];
        if !raw
            .iter()
            .chain([r.airspeed, r.altitude, dt].iter())
            .all(|v| v.is_finite())
        {
            let u = self.state.last_control;
            return AutopilotOutput {
                feather_amplitude: u[FEATHER],
                tail_deflection: u[TAIL],
                theta_ref: f64::NAN,
                inversion: Inversion::NonFinite,
                saturated: [false; 2],
                pitch_limited: false,
            };
        }
        let x_avg = self.filter(raw, dt);
        self.state.clock += dt;
        let ts = self.params.sample_period;
        if let Some(held) = self.state.held {
            // Held unless an instant is due, the commands changed (a new setpoint is an event,
            // not held back by up to T_s: so the response to a command step does not depend on
            // where in the period the master delivers it), or the held update had no control
            // (a non-finite model, e.g. a master's zero first sample: retried at once).
            let same_commands = same_command(self.state.held_reference[0], r.airspeed)
                && same_command(self.state.held_reference[1], r.altitude);
            if ts > 0.0
                && self.state.clock < self.state.next_update - SAMPLE_TOLERANCE * ts
                && same_commands
                && held.inversion != Inversion::NonFinite
            {
                self.integrate(&x_avg, r, dt, &held);
                return held;
            }
        }
        if ts > 0.0 {
            // The first instant after this one.
            self.state.next_update =
                ((self.state.clock / ts + SAMPLE_TOLERANCE).floor() + 1.0) * ts;
        }
        let out = self.update(x_avg, r);
        self.integrate(&x_avg, r, dt, &out);
        self.state.last_update = self.state.clock;
        self.state.held = Some(out);
        self.state.held_reference = [r.airspeed, r.altitude];
        out
    }

    /// The outer loop on x̄: the altitude loop's command, the speed protection's bias and the
    /// limited pitch command θ_ref, from the integrator as it is.
    fn pitch_command(&self, x_avg: &SVector<f64, 5>, r: &Reference) -> (PitchCommand, f64, f64) {
        // The speed protection acts on the limited command, so that it overrides a saturated
        // altitude loop.
        let climb_rate = x_avg[V] * (x_avg[THETA] - x_avg[ALPHA]).sin();
        let speed_bias = self.params.speed_protection_gain
            * dead_zone(x_avg[V] - r.airspeed, self.params.speed_margin);
        let pitch_cmd =
            self.state
                .altitude
                .command(r.altitude, x_avg[ALTITUDE], climb_rate, self.theta_trim);
        let alt = &self.params.altitude;
        let theta_ref = (pitch_cmd.theta + speed_bias).clamp(alt.theta_min, alt.theta_max);
        (pitch_cmd, speed_bias, theta_ref)
    }

    /// The control update at a sample instant with the filtered state `x_avg` (the integrators
    /// as they are before this sample's integration).
    fn update(&mut self, x_avg: SVector<f64, 5>, r: &Reference) -> AutopilotOutput {
        let x = self.predict(&x_avg);
        let (pitch_cmd, _, theta_ref) = self.pitch_command(&x_avg, r);

        // Integral action enters as setpoint shifts: P_0 (y_ref + k_I/P_0 ∫e − y).
        let p = &self.params;
        let v_d = r.airspeed
            + p.airspeed_integral_gain * p.airspeed_time_constant * self.state.airspeed_integral;
        let theta_d = theta_ref
            + p.pitch_integral_gain / p.pitch_frequency.powi(2) * self.state.pitch_integral;
        let cmd = self
            .law
            .control(&x, &SVector::from([v_d, theta_d]), Some(&p.limits));
        let u = if cmd.inversion == Inversion::NonFinite {
            self.state.last_control
        } else {
            [cmd.u[FEATHER], cmd.u[TAIL]]
        };
        self.state.last_control = u;
        AutopilotOutput {
            feather_amplitude: u[FEATHER],
            tail_deflection: u[TAIL],
            theta_ref,
            inversion: cmd.inversion,
            saturated: cmd.saturated,
            pitch_limited: pitch_cmd.is_limited(),
        }
    }

    /// The integrators over the `dt` of this sample (rectangle rule with the errors of the
    /// filtered `x_avg`), with conditional integration against the limits of the control
    /// `out` in force. At every sample, not only at the control updates: the anti-windup
    /// decisions are switches, and one taken on the T_s grid turns an O(h) difference of the
    /// trajectory (another master, another step) into a whole period's e·T_s of integral
    /// whenever it flips a decision (`docs/nid-controller.md`, "Sampling").
    fn integrate(
        &mut self,
        x_avg: &SVector<f64, 5>,
        r: &Reference,
        dt: f64,
        out: &AutopilotOutput,
    ) {
        let (pitch_cmd, speed_bias, theta_ref) = self.pitch_command(x_avg, r);
        let u = [out.feather_amplitude, out.tail_deflection];
        // Conditional integration: no integrator pushes into the limit its actuator sits at.
        let (tail_up, tail_down) = self.at_limits(&out.saturated, &u, TAIL, self.tail_nose_up_sign);
        let (more_thrust, less_thrust) =
            self.at_limits(&out.saturated, &u, FEATHER, self.feather_thrust_sign);
        let pitch = PitchSaturation {
            // The speed protection overriding the altitude loop counts as a limit too.
            nose_up: tail_up || speed_bias < 0.0,
            nose_down: tail_down || speed_bias > 0.0,
        };
        self.state.altitude.integrate(&pitch_cmd, dt, pitch);
        let e_theta = theta_ref - x_avg[THETA];
        if !((e_theta > 0.0 && tail_up) || (e_theta < 0.0 && tail_down)) {
            self.state.pitch_integral += e_theta * dt;
        }
        let e_v = r.airspeed - x_avg[V];
        if !((e_v > 0.0 && more_thrust) || (e_v < 0.0 && less_thrust)) {
            self.state.airspeed_integral += e_v * dt;
        }
    }

    /// The filtered state x̄ after the sample `raw` that held for `dt`; records the control
    /// applied over that `dt` for the prediction.
    fn filter(&mut self, mut raw: [f64; 5], dt: f64) -> SVector<f64, 5> {
        self.state.filter.update(&mut raw, dt);
        if self.params.predict_filter_delay {
            let delay = self.state.filter.delay();
            let last = self.state.last_control;
            self.state.history.push(dt, &last, delay);
        }
        SVector::<f64, 5>::from(raw)
    }

    /// The prediction x of the present state from the filtered x̄.
    ///
    /// The slow loops (altitude, speed protection, integrators) use x̄: delayed by T/2,
    /// which they do not notice, but unbiased in steady state. The NID law, which cancels fast
    /// dynamics, uses x (biased by the model error over T/2, which the integrators then see
    /// through x̄ and remove).
    fn predict(&self, x_avg: &SVector<f64, 5>) -> SVector<f64, 5> {
        let delay = self.state.filter.delay();
        if !self.params.predict_filter_delay || delay <= 0.0 {
            return *x_avg;
        }
        let history = &self.state.history;
        match &self.fused {
            Some(m) => history.predict::<_, 5, 2, 2>(m, x_avg, delay, PREDICTION_STEP),
            None => history.predict::<_, 5, 2, 2>(self.law.system(), x_avg, delay, PREDICTION_STEP),
        }
    }

    /// Whether control `j` sits at the limit that raises its output (`sign` > 0: the upper
    /// one) and at the one that lowers it.
    fn at_limits(&self, saturated: &[bool; 2], u: &[f64; 2], j: usize, sign: f64) -> (bool, bool) {
        let lim = &self.params.limits;
        let at_max = saturated[j] && u[j] >= lim.max[j];
        let at_min = saturated[j] && u[j] <= lim.min[j];
        if sign > 0.0 {
            (at_max, at_min)
        } else {
            (at_min, at_max)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::affine::rk4_step;
    use super::super::spline::Spline;
    use super::*;
    use std::f64::consts::PI;

    /// Additive flapping ripple on the measurements: (amplitudes of V, α, θ), frequency (Hz).
    #[derive(Clone, Copy)]
    struct Ripple {
        amplitude: [f64; 3],
        frequency: f64,
    }

    /// The measurement ripple of the closed-loop tests.
    const RIPPLE: Ripple = Ripple {
        amplitude: [0.3, 2.0 * PI / 180.0, PI / 180.0],
        frequency: 5.0,
    };

    struct Run {
        t: Vec<f64>,
        x: Vec<SVector<f64, 5>>,
        out: Vec<AutopilotOutput>,
    }

    /// The closed loop with `plant` (default: the controller's own model) integrated by RK4 in
    /// 1 ms steps and the controller sampled every `dt_ctrl` (zero-order hold).
    fn fly(
        ap: &mut LongitudinalAutopilot,
        plant: Option<&LongitudinalModel>,
        x0: SVector<f64, 5>,
        r: Reference,
        t_end: f64,
        dt_ctrl: f64,
        ripple: Option<Ripple>,
    ) -> Run {
        let plant = plant.cloned().unwrap_or_else(|| ap.law().system().clone());
        let substeps = (dt_ctrl / 1e-3).round() as usize;
        let h = dt_ctrl / substeps as f64;
        let mut run = Run {
            t: vec![],
            x: vec![],
            out: vec![],
        };
        let mut x = x0;
        let n = (t_end / dt_ctrl).round() as usize;
        for k in 0..=n {
            let t = k as f64 * dt_ctrl;
            let mut m = Measurement {
                v: x[V],
                alpha: x[ALPHA],
                theta: x[THETA],
                q: x[3],
                altitude: x[ALTITUDE],
            };
            if let Some(rp) = ripple {
                let w = 2.0 * PI * rp.frequency;
                m.v += rp.amplitude[0] * (w * t + 0.3).sin();
                m.alpha += rp.amplitude[1] * (w * t + 1.1).sin();
                m.theta += rp.amplitude[2] * (w * t).sin();
                m.q += rp.amplitude[2] * w * (w * t).cos();
            }
            let out = ap.step(&m, &r, if k == 0 { 0.0 } else { dt_ctrl });
            run.t.push(t);
            run.x.push(x);
            run.out.push(out);
            let u = SVector::from([out.feather_amplitude, out.tail_deflection]);
            for _ in 0..substeps {
                x = rk4_step(&plant, &x, &u, h);
            }
        }
        run
    }

    fn autopilot(
        anti_windup: bool,
        filter: RippleFilterKind,
    ) -> (LongitudinalAutopilot, SVector<f64, 5>) {
        autopilot_with(anti_windup, filter, true)
    }

    fn autopilot_with(
        anti_windup: bool,
        filter: RippleFilterKind,
        predict: bool,
    ) -> (LongitudinalAutopilot, SVector<f64, 5>) {
        let model = LongitudinalModel::placeholder();
        let (x_trim, _) = model.trim(8.0, 10.0).unwrap();
        let mut params = AutopilotParams::defaults(5.0);
        params.altitude.anti_windup = anti_windup;
        params.filter = filter;
        params.predict_filter_delay = predict;
        (
            LongitudinalAutopilot::new(model, params, 8.0).unwrap(),
            x_trim,
        )
    }

    /// A measurement near the trim.
    const SAMPLE: Measurement = Measurement {
        v: 8.1,
        alpha: 0.05,
        theta: 0.07,
        q: 0.01,
        altitude: 10.5,
    };

    /// The default autopilot with the cycle average and prediction, and a nearby command.
    fn averaging_autopilot() -> (LongitudinalAutopilot, SVector<f64, 5>, Reference) {
        let (ap, x0) = autopilot(true, RippleFilterKind::CycleAverage { period: 0.2 });
        (
            ap,
            x0,
            Reference {
                airspeed: 8.3,
                altitude: 14.0,
            },
        )
    }

    /// A 40 m climb command is beyond the authority of the altitude loop: its pitch command
    /// sits at the 12 deg limit for most of the climb. With conditional integration the
    /// altitude overshoot stays below 2 % of the step (the PI loop's own overshoot from the
    /// linear range); a plain integrator winds up during the climb and overshoots by more than
    /// five times as much, saturating the feathering on the way back (both printed).
    #[test]
    fn altitude_step_beyond_authority_recovers_without_windup() {
        let r = Reference {
            airspeed: 8.0,
            altitude: 50.0,
        };
        let mut peak = [0.0; 2];
        for (i, aw) in [true, false].into_iter().enumerate() {
            let (mut ap, x0) = autopilot(aw, RippleFilterKind::None);
            let run = fly(&mut ap, None, x0, r, 150.0, 0.01, None);
            let pitch_limited = run.out.iter().filter(|o| o.pitch_limited).count();
            let feather_sat = run.out.iter().filter(|o| o.saturated[FEATHER]).count();
            let h_max = run.x.iter().map(|x| x[ALTITUDE]).fold(f64::MIN, f64::max);
            let last = run.x.last().unwrap();
            peak[i] = h_max - r.altitude;
            println!(
                "anti-windup {aw}: overshoot {:.2} m of 40, pitch limited {:.1} s, feathering saturated {:.1} s, final h = {:.2} m, V = {:.2} m/s",
                peak[i], pitch_limited as f64 * 0.01, feather_sat as f64 * 0.01, last[ALTITUDE], last[V]
            );
            assert!(pitch_limited > 500, "the step must exceed the authority");
            assert!(run.out.iter().all(|o| !o.inversion.is_warning()));
            let v_min = run.x.iter().map(|x| x[V]).fold(f64::MAX, f64::min);
            println!("  lowest airspeed in the climb {v_min:.2} m/s");
            if aw {
                assert!(
                    (last[ALTITUDE] - r.altitude).abs() < 0.1
                        && (last[V] - r.airspeed).abs() < 0.01
                );
            }
        }
        assert!(peak[0] < 0.02 * 40.0, "with anti-windup: {}", peak[0]);
        assert!(
            peak[1] > 5.0 * peak[0].max(0.05),
            "without: {} vs {}",
            peak[1],
            peak[0]
        );
    }

    /// Measurements carrying a 5 Hz ripple (±0.3 m/s, ±2 deg in α, ±1 deg in θ and the
    /// matching ±0.55 rad/s in q) sampled 20 times per period, on the model as the plant.
    /// * Unfiltered, the ripple goes straight into the tail (peak to peak printed) and biases
    ///   the airspeed.
    /// * The one-period average removes the ripple exactly (the samples of every harmonic
    ///   below the 20th sum to zero over a period), and with the delay prediction the loop
    ///   settles on the commands: tail ripple < 1/100 of the unfiltered one,
    ///   |ΔV| < 0.01 m/s, |Δh| < 0.05 m after 80 s.
    /// * Without the prediction the average's 0.1 s delay in the cancellation of the fast
    ///   pitch dynamics sustains an oscillation (> 1 deg peak to peak): why the predictor exists.
    #[test]
    fn cycle_average_removes_the_ripple_from_the_controls() {
        let r = Reference {
            airspeed: 8.5,
            altitude: 12.0,
        };
        let average = RippleFilterKind::CycleAverage { period: 0.2 };
        let mut spread = [0.0; 3];
        let cases = [
            (average, true),
            (RippleFilterKind::None, false),
            (average, false),
        ];
        for (i, (filter, predict)) in cases.into_iter().enumerate() {
            let (mut ap, x0) = autopilot_with(true, filter, predict);
            let run = fly(&mut ap, None, x0, r, 80.0, 0.01, Some(RIPPLE));
            let tail = run
                .out
                .iter()
                .zip(&run.t)
                .filter(|(_, t)| **t > 60.0)
                .map(|(o, _)| o.tail_deflection);
            let (lo, hi) = tail.fold((f64::MAX, f64::MIN), |(a, b), d| (a.min(d), b.max(d)));
            spread[i] = hi - lo;
            let last = run.x.last().unwrap();
            println!(
                "{filter:?}, prediction {predict}: δH peak-to-peak {:.4} deg, final V = {:.4} m/s, h = {:.4} m",
                spread[i].to_degrees(), last[V], last[ALTITUDE]
            );
            if i == 0 {
                assert!(
                    (last[V] - r.airspeed).abs() < 0.01
                        && (last[ALTITUDE] - r.altitude).abs() < 0.05
                );
            }
        }
        assert!(spread[0] < spread[1] / 100.0, "{spread:?}");
        assert!(spread[2] > 1f64.to_radians(), "{spread:?}");
    }

    /// A climb that needs more thrust than the feathering has (limited to 18 deg here, 4 deg
    /// above trim): with the speed protection the vehicle trades climb rate for airspeed,
    /// never falls more than 1 m/s below the dead zone, and arrives (|Δh| < 0.1 m,
    /// |ΔV| < 0.01 m/s after 200 s); with it off, pitch priority holds the nose up while the
    /// speed decays below 5 m/s and the vehicle sinks instead of climbing.
    #[test]
    fn thrust_limited_climb_trades_climb_rate_for_airspeed() {
        let r = Reference {
            airspeed: 8.0,
            altitude: 40.0,
        };
        for gain in [0.2, 0.0] {
            let model = LongitudinalModel::placeholder();
            let (x0, _) = model.trim(8.0, 10.0).unwrap();
            let mut params = AutopilotParams::defaults(5.0);
            params.filter = RippleFilterKind::None;
            params.limits.max[FEATHER] = 18f64.to_radians();
            params.speed_protection_gain = gain;
            let mut ap = LongitudinalAutopilot::new(model, params, 8.0).unwrap();
            let run = fly(&mut ap, None, x0, r, 200.0, 0.01, None);
            let v_min = run.x.iter().map(|x| x[V]).fold(f64::MAX, f64::min);
            let sat = run.out.iter().filter(|o| o.saturated[FEATHER]).count();
            let last = run.x.last().unwrap();
            println!(
                "speed protection {gain}: lowest V {v_min:.2} m/s, feathering saturated {:.1} s, final h = {:.2} m, V = {:.2} m/s",
                sat as f64 * 0.01, last[ALTITUDE], last[V]
            );
            if gain > 0.0 {
                assert!(sat > 1000, "the climb must be thrust-limited");
                assert!(v_min > r.airspeed - params.speed_margin - 1.0);
                assert!(
                    (last[ALTITUDE] - r.altitude).abs() < 0.1
                        && (last[V] - r.airspeed).abs() < 0.01
                );
            } else {
                assert!(v_min < 5.0 && last[ALTITUDE] < x0[ALTITUDE]);
            }
        }
    }

    /// The plant differs from the controller's model (20 % more profile drag, 10 % less
    /// thrust per feathering angle, 20 % less static stability, a Cm0 offset of 0.005), and
    /// its measurements carry the flapping ripple; the controller runs as by default (cycle
    /// average with delay prediction). Eq. 8 alone is proportional: without the airspeed
    /// integrator a steady airspeed error (> 0.1 m/s) remains; without the pitch integrator
    /// the pitch settles off its command (> 0.02 rad; the Cm0 error alone would give
    /// 0.005·q̄Sc/(I_yy ω²) ≈ 0.14 rad without prediction). With both the vehicle settles on
    /// the commands (|ΔV| < 0.01 m/s, |θ_ref − θ| < 1e-3, |Δh| < 0.05 m after 120 s) and the
    /// tail stays free of ripple (< 0.01 deg peak to peak). The 20 % error in Cmα is what
    /// makes the pitch bandwidth matter: the law cancels Cmα q̄Sc/I_yy ≈ 500 rad/s², so a 20 %
    /// error is an unmodelled 100 rad/s² per rad, far beyond ω² = 9 at ω = 3 rad/s but
    /// tolerated at the default 6 rad/s.
    #[test]
    fn integral_action_removes_the_model_mismatch_error() {
        let mut plant = LongitudinalModel::placeholder();
        let a = &mut plant.aero;
        a.cd0 = Spline::constant(a.cd0.eval(0.0) * 1.2);
        a.ct_gamma0 = Spline::constant(a.ct_gamma0.eval(0.0) * 0.9);
        a.cm_alpha = Spline::constant(a.cm_alpha.eval(0.0) * 0.8);
        a.cm0 = Spline::constant(a.cm0.eval(0.0) + 0.005);
        let r = Reference {
            airspeed: 8.0,
            altitude: 15.0,
        };
        let (_, u_plant) = plant.trim(r.airspeed, 0.0).unwrap();
        println!(
            "plant trim: γ0 = {:.2} deg, δH = {:.2} deg",
            u_plant[0].to_degrees(),
            u_plant[1].to_degrees()
        );
        assert!(
            u_plant[0] < 22f64.to_radians(),
            "the mismatched plant must be flyable with margin"
        );
        for (k_v, k_theta) in [(0.2, 20.0), (0.0, 20.0), (0.2, 0.0)] {
            let model = LongitudinalModel::placeholder();
            let (x0, _) = model.trim(8.0, 10.0).unwrap();
            let mut params = AutopilotParams::defaults(5.0);
            params.airspeed_integral_gain = k_v;
            params.pitch_integral_gain = k_theta;
            let mut ap = LongitudinalAutopilot::new(model, params, 8.0).unwrap();
            let run = fly(&mut ap, Some(&plant), x0, r, 120.0, 0.01, Some(RIPPLE));
            let tail = run.out.iter().zip(&run.t).filter(|(_, t)| **t > 100.0);
            let (lo, hi) = tail.fold((f64::MAX, f64::MIN), |(a, b), (o, _)| {
                (a.min(o.tail_deflection), b.max(o.tail_deflection))
            });
            let last = run.x.last().unwrap();
            let out = run.out.last().unwrap();
            let pitch_error = out.theta_ref - last[THETA];
            println!(
                "model mismatch, k_IV = {k_v}, k_Iθ = {k_theta}: final V = {:.4} m/s, h = {:.4} m, θ_ref − θ = {:.4} rad, γ0 = {:.2} deg, δH p-p {:.4} deg",
                last[V], last[ALTITUDE], pitch_error, out.feather_amplitude.to_degrees(), (hi - lo).to_degrees()
            );
            if k_v > 0.0 && k_theta > 0.0 {
                assert!((last[ALTITUDE] - r.altitude).abs() < 0.05);
                assert!((last[V] - r.airspeed).abs() < 0.01 && pitch_error.abs() < 1e-3);
                assert!(hi - lo < 0.01f64.to_radians());
            } else if k_v == 0.0 {
                assert!((last[V] - r.airspeed).abs() > 0.1);
            } else {
                assert!(pitch_error.abs() > 0.02);
            }
        }
    }

    /// A NaN from the plant neither reaches the control nor poisons the filter: the previous
    /// control is held, flagged, and the next finite measurement gives what it would have.
    #[test]
    fn non_finite_measurement_holds_the_control() {
        let (mut ap, x0, r) = averaging_autopilot();
        fly(&mut ap, None, x0, r, 1.0, 0.01, None);
        let mut twin = ap.clone();
        let m = SAMPLE;
        let held = ap.step(&Measurement { q: f64::NAN, ..m }, &r, 0.01);
        assert_eq!(held.inversion, Inversion::NonFinite);
        assert_eq!(
            [held.feather_amplitude, held.tail_deflection],
            twin.state().last_control
        );
        assert_eq!(ap.step(&m, &r, 0.01), twin.step(&m, &r, 0.01));
    }

    /// With the sample period T_s = 5 ms and calls every h, the control changes only at the
    /// first call at or after each instant k·T_s (h = 1 ms: every fifth call, whose clock is a
    /// rounded running sum; h = 0.7 ms, which does not divide T_s: at the calls that first
    /// pass an instant), and between updates the output is the held one, bit for bit. With
    /// T_s = 0 every call updates. A change of the commands updates at the next call; commands
    /// an ulp off (every other call here) do not count as a change.
    #[test]
    fn control_updates_at_the_sample_instants_and_holds_between() {
        for (h, ts) in [(1e-3, 5e-3), (7e-4, 5e-3), (1e-3, 0.0)] {
            let (mut ap, x0, r) = averaging_autopilot();
            ap.params.sample_period = ts;
            let mut prev: Option<AutopilotOutput> = None;
            let mut expected_updates = 0;
            let mut updates = 0;
            for k in 0..400 {
                let t = k as f64 * h;
                let m = Measurement {
                    q: 0.02 * (30.0 * t).sin(),
                    v: x0[V] + 0.1 * t,
                    ..SAMPLE
                };
                let before = ap.state().last_update;
                // The commands an ulp off at every other call (a master interpolating its
                // command table): rounding, not a command change.
                let jitter = |x: f64| f64::from_bits(x.to_bits() + (k % 2) as u64);
                let rk = Reference {
                    airspeed: jitter(r.airspeed),
                    altitude: jitter(r.altitude),
                };
                let out = ap.step(&m, &rk, if k == 0 { 0.0 } else { h });
                let updated = k == 0 || ap.state().last_update != before;
                // An update is due at the first call at or after an instant in (t − h, t].
                let due =
                    k == 0 || ts == 0.0 || (t / ts + 1e-9).floor() > ((t - h) / ts + 1e-9).floor();
                assert_eq!(updated, due, "h = {h}, T_s = {ts}, k = {k}");
                if updated {
                    updates += 1;
                } else {
                    assert_eq!(Some(out), prev, "held between updates");
                }
                expected_updates += due as usize;
                prev = Some(out);
            }
            assert_eq!(updates, expected_updates);
            println!("h = {h} s, T_s = {ts} s: {updates} updates in 400 calls");
            // A new command updates at once, between the instants too.
            let before = ap.state().last_update;
            let stepped = Reference {
                airspeed: r.airspeed + 0.5,
                ..r
            };
            ap.step(&SAMPLE, &stepped, h);
            assert_ne!(ap.state().last_update, before, "command change");
            assert_eq!(
                ap.state().held_reference,
                [stepped.airspeed, stepped.altitude]
            );
        }
    }

    /// The integrators and their anti-windup decisions run at every sample, not only at the
    /// control updates: fed the same measurements (1 ms apart), a controller with T_s = 5 ms
    /// has, after every call, the integrator states of one with T_s = 0, bit for bit, while
    /// the conditional integration switches between the update instants (the speed
    /// protection's dead zone is left at a call that is not an update, and the altitude loop's
    /// pitch command leaves its limit). With the integrators on the T_s grid, a decision taken
    /// at an instant instead of at the call where it changed would differ by a period's e·T_s,
    /// and two masters whose trajectories differ by O(h) would differ by O(T_s)
    /// (`docs/nid-controller.md`, "Sampling"). The controls stay off their limits (checked),
    /// so both see the same saturation flags.
    #[test]
    fn integrators_see_every_sample_whatever_the_sample_period() {
        let h = 1e-3;
        let mut runs = vec![];
        for ts in [0.0, 5e-3] {
            let (mut ap, _, r) = averaging_autopilot();
            ap.params.sample_period = ts;
            let mut states = vec![];
            for k in 0..1500 {
                let t = k as f64 * h;
                // V from 7.9 to 8.2 m/s through V_ref − margin = 8.0 at t ≈ 0.5 s; altitude
                // from 10 to 13.7 m, the altitude error from 4 to 0.3 m (the command leaves
                // its 12 deg limit on the way).
                let m = Measurement {
                    v: 7.9 + 0.2 * t,
                    altitude: 10.0 + 2.5 * t,
                    q: 0.02 * (30.0 * t).sin(),
                    ..SAMPLE
                };
                let out = ap.step(&m, &r, if k == 0 { 0.0 } else { h });
                assert_eq!(out.saturated, [false; 2], "T_s = {ts}, k = {k}");
                let s = ap.state();
                states.push((
                    out.pitch_limited,
                    [s.airspeed_integral, s.pitch_integral, s.altitude.integral],
                ));
            }
            runs.push(states);
        }
        let limited = runs[0].iter().filter(|(l, _)| *l).count();
        assert!(
            limited > 100 && limited < 1400,
            "the pitch limit must engage and release: {limited}"
        );
        let integrals = |run: &Vec<(bool, [f64; 3])>| run.iter().map(|s| s.1).collect::<Vec<_>>();
        assert_eq!(integrals(&runs[0]), integrals(&runs[1]));
        let last = runs[0].last().unwrap().1;
        println!("integrators after 1.5 s (T_s = 0 and 5 ms alike): {last:?}; pitch limited at {limited} of 1500 calls");
    }

    /// The complete state round-trips through postcard: a restored copy continues exactly.
    #[test]
    fn state_round_trip_continues_identically() {
        let (mut ap, x0, r) = averaging_autopilot();
        fly(&mut ap, None, x0, r, 3.0, 0.01, None);
        let bytes = postcard::to_allocvec(ap.state()).unwrap();
        let mut copy = ap.clone();
        copy.set_state(AutopilotState {
            last_control: [0.0; 2],
            ..ap.state().clone()
        });
        copy.set_state(postcard::from_bytes(&bytes).unwrap());
        let m = SAMPLE;
        for _ in 0..50 {
            assert_eq!(ap.step(&m, &r, 0.01), copy.step(&m, &r, 0.01));
        }
    }

    /// One control update (filter + altitude loop + NID with its Lie derivatives and SVD) must
    /// take microseconds. The bound, 100 µs, leaves a wide margin for a loaded shared machine;
    /// the printed time is the measurement.
    #[test]
    fn control_update_takes_microseconds() {
        let (mut ap, x0, r) = averaging_autopilot();
        let m = Measurement {
            v: x0[V],
            alpha: x0[ALPHA],
            theta: x0[THETA],
            q: 0.0,
            altitude: x0[ALTITUDE],
        };
        let n = 20_000;
        let start = std::time::Instant::now();
        let mut sink = 0.0;
        for k in 0..n {
            let mk = Measurement {
                q: 1e-4 * (k % 7) as f64,
                ..m
            };
            sink += ap.step(&mk, &r, 1e-3).tail_deflection;
        }
        let per = start.elapsed().as_secs_f64() / n as f64;
        // The NID law alone (Lie derivatives to second order, D, SVD, limits).
        let x = SVector::from([m.v, m.alpha, m.theta, 0.01, m.altitude]);
        let y_d = SVector::from([8.3, 0.05]);
        let start = std::time::Instant::now();
        for _ in 0..n {
            sink += ap.law().control(&x, &y_d, Some(&ap.params().limits)).u[1];
        }
        let law = start.elapsed().as_secs_f64() / n as f64;
        println!(
            "one control update: {:.2} µs, of which the NID law {:.2} µs (checksum {sink:.3e})",
            per * 1e6,
            law * 1e6
        );
        assert!(per < 100e-6);
    }
}
