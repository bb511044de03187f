//! Outer loop: altitude error → commanded pitch angle.
//!
//! `θ_cmd = θ_ff + k_p e + k_i ∫e dt − k_d ḣ`, e = h_ref − h, limited to [θ_min, θ_max].
//! The climb rate ḣ = V sin(θ − α) is computed from measured quantities (no differentiation).
//!
//! Anti-windup by conditional integration: the integrator stops whenever integrating would
//! push further into a limit the loop cannot get past: the pitch-command limit, or the pitch
//! control (tail) saturated in the direction that integrating would demand. Without it, a long
//! climb at the pitch limit accumulates ∫e and the vehicle overshoots the target altitude.

/// Gains and limits of the altitude loop. Angles in rad, altitude in m.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AltitudeHoldParams {
    /// k_p (rad/m).
    pub kp: f64,
    /// k_i (rad/(m s)).
    pub ki: f64,
    /// k_d (rad/(m/s)), damping on the climb rate.
    pub kd: f64,
    /// Lowest commanded pitch (rad).
    pub theta_min: f64,
    /// Highest commanded pitch (rad).
    pub theta_max: f64,
    /// Conditional integration on (true) or a plain integrator (false, for comparison).
    pub anti_windup: bool,
}

/// What limits the pitch channel, as seen by the altitude loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PitchSaturation {
    /// The pitch control is saturated in the nose-up direction.
    pub nose_up: bool,
    /// The pitch control is saturated in the nose-down direction.
    pub nose_down: bool,
}

/// The altitude loop with its integrator state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AltitudeHold {
    /// Gains and limits.
    pub params: AltitudeHoldParams,
    /// ∫e dt (m s).
    pub integral: f64,
}

impl AltitudeHold {
    /// A loop with an empty integrator.
    pub fn new(params: AltitudeHoldParams) -> Self {
        Self {
            params,
            integral: 0.0,
        }
    }

    /// The pitch command from the present integrator, with the feed-forward `theta_ff` (rad).
    pub fn command(
        &self,
        altitude_ref: f64,
        altitude: f64,
        climb_rate: f64,
        theta_ff: f64,
    ) -> PitchCommand {
        let p = &self.params;
        let error = altitude_ref - altitude;
        let raw = theta_ff + p.kp * error + p.ki * self.integral - p.kd * climb_rate;
        PitchCommand {
            theta: raw.clamp(p.theta_min, p.theta_max),
            raw,
            error,
        }
    }

    /// Advance the integrator over `dt` after `cmd` was applied, unless anti-windup blocks it.
    pub fn integrate(&mut self, cmd: &PitchCommand, dt: f64, pitch: PitchSaturation) {
        let p = &self.params;
        // Integrating e raises θ_cmd if k_i e > 0.
        let push_up = p.ki * cmd.error > 0.0;
        let push_down = p.ki * cmd.error < 0.0;
        let blocked = (cmd.raw >= p.theta_max && push_up)
            || (cmd.raw <= p.theta_min && push_down)
            || (pitch.nose_up && push_up)
            || (pitch.nose_down && push_down);
        if !(p.anti_windup && blocked) {
            self.integral += cmd.error * dt;
        }
    }

    /// [`command`](Self::command) then [`integrate`](Self::integrate): returns (θ_cmd,
    /// whether it is at a limit).
    pub fn update(
        &mut self,
        altitude_ref: f64,
        altitude: f64,
        climb_rate: f64,
        theta_ff: f64,
        dt: f64,
        pitch: PitchSaturation,
    ) -> (f64, bool) {
        let cmd = self.command(altitude_ref, altitude, climb_rate, theta_ff);
        self.integrate(&cmd, dt, pitch);
        (cmd.theta, cmd.is_limited())
    }
}

/// One output of the altitude loop.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PitchCommand {
    /// The limited pitch command θ_cmd (rad).
    pub theta: f64,
    /// The command before limiting (rad).
    pub raw: f64,
    /// The altitude error h_ref − h (m).
    pub error: f64,
}

impl PitchCommand {
    /// True if the pitch limit is active.
    pub fn is_limited(&self) -> bool {
        self.theta != self.raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(anti_windup: bool) -> AltitudeHoldParams {
        AltitudeHoldParams {
            kp: 0.05,
            ki: 0.01,
            kd: 0.0,
            theta_min: -0.2,
            theta_max: 0.2,
            anti_windup,
        }
    }

    /// In the linear range the output is θ_ff + k_p e + k_i ∫e − k_d ḣ with ∫e the rectangle
    /// sum; at the limit the integrator holds with anti-windup and grows without it.
    #[test]
    fn pi_law_and_conditional_integration() {
        let mut lin = AltitudeHold::new(AltitudeHoldParams {
            kd: 0.02,
            ..params(true)
        });
        let (c1, l1) = lin.update(11.0, 10.0, 0.5, 0.05, 0.1, PitchSaturation::default());
        assert!(!l1 && (c1 - (0.05 + 0.05 - 0.01)).abs() < 1e-15);
        let (c2, _) = lin.update(11.0, 10.0, 0.5, 0.05, 0.1, PitchSaturation::default());
        assert!((c2 - (0.05 + 0.05 + 0.01 * 0.1 - 0.01)).abs() < 1e-15);

        let mut aw = AltitudeHold::new(params(true));
        let mut plain = AltitudeHold::new(params(false));
        for _ in 0..100 {
            let (c, l) = aw.update(60.0, 10.0, 0.0, 0.0, 0.1, PitchSaturation::default());
            assert!(l && c == 0.2);
            plain.update(60.0, 10.0, 0.0, 0.0, 0.1, PitchSaturation::default());
        }
        assert_eq!(aw.integral, 0.0);
        assert!((plain.integral - 500.0).abs() < 1e-9);
        // Leaving the limit in the other direction integrates again.
        aw.update(9.0, 10.0, 0.0, 0.0, 0.1, PitchSaturation::default());
        assert!((aw.integral + 0.1).abs() < 1e-12);
        // A nose-up-saturated tail blocks upward integration even inside the θ limits.
        let mut tail = AltitudeHold::new(params(true));
        tail.update(
            11.0,
            10.0,
            0.0,
            0.0,
            0.1,
            PitchSaturation {
                nose_up: true,
                nose_down: false,
            },
        );
        assert_eq!(tail.integral, 0.0);
    }
}
