//! The plant outputs of `docs/interface.md` ([`Outputs`]; SI units, rad; loads in body axes
//! about O) and their evaluation at the current time.

use super::FlightSim;
use crate::dynamics::eom::Wrench;
use crate::dynamics::RigidBodyState;
use serde::{Deserialize, Serialize};

/// Declares [`Outputs`] from one list: each quantity with its doc and where it comes from
/// (`body`: a function of the body state alone, [`Outputs::of_body`]; `loads`: it needs the
/// aerodynamic evaluation, [`FlightSim::outputs`]). The FMU's variable of the same name shows
/// it (`Outputs::NAMES`), so the list is written once for every layer.
macro_rules! outputs {
    ($( $(#[$doc:meta])* $name:ident $(= $fmi:literal)?: $source:ident ),* $(,)?) => {
        /// The plant outputs of `docs/interface.md` (SI units, rad; body axes; moments about
        /// O).
        #[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[allow(non_snake_case)]
        pub struct Outputs {
            $( $(#[$doc])* pub $name: f64, )*
        }

        impl Outputs {
            /// How many quantities there are.
            pub const COUNT: usize = [$(stringify!($name)),*].len();
            /// The quantities' names, in declaration order: the FMU variables' names (the
            /// field names, or the name given where it is no Rust identifier).
            pub const NAMES: [&'static str; Self::COUNT] = [$(outputs!(@name $name $($fmi)?)),*];
            /// Whether each quantity is a function of the body state alone.
            pub const FROM_BODY: [bool; Self::COUNT] = [$(outputs!(@body $source)),*];

            /// All values, in declaration order.
            pub fn values(&self) -> [f64; Self::COUNT] {
                [$(self.$name),*]
            }
        }
    };
    (@name $name:ident) => { stringify!($name) };
    (@name $name:ident $fmi:literal) => { $fmi };
    (@body body) => { true };
    (@body loads) => { false };
}

outputs! {
    /// Time t (s).
    time: body,
    /// Airspeed: the speed of O relative to the air (m/s).
    V: body,
    /// Angle of attack atan2(w_a, u_a) of the velocity relative to the air (rad).
    alpha: body,
    /// Sideslip angle asin(v_a / V) of the velocity relative to the air (rad).
    beta: body,
    /// Velocity of O over the earth, body x, forward (m/s).
    u: body,
    /// Velocity of O over the earth, body y, right (m/s).
    v: body,
    /// Velocity of O over the earth, body z, down (m/s).
    w: body,
    /// Roll rate (rad/s).
    p: body,
    /// Pitch rate (rad/s).
    q: body,
    /// Yaw rate (rad/s).
    r: body,
    /// Roll angle, Euler 3-2-1 (rad).
    phi: body,
    /// Pitch angle, Euler 3-2-1 (rad).
    theta: body,
    /// Yaw angle, Euler 3-2-1 (rad).
    psi: body,
    /// Position north over the flat earth (m).
    x: body,
    /// Position east over the flat earth (m).
    y: body,
    /// Altitude, −z of the north-east-down earth frame (m).
    altitude: body,
    /// Horizontal speed of O over the earth (m/s).
    groundSpeed: body,
    /// Flight-path angle over the earth, atan2(climb rate, ground speed) (rad).
    flightPathAngle: body,
    /// Rate of climb over the earth, −ż (m/s).
    climbRate: body,
    /// Flapping angle δ(t) of the right wing, positive tip up (rad).
    flapAngle: loads,
    /// Feathering angle γ(t) of the right wing, positive leading edge up (rad).
    featherAngle: loads,
    /// Instantaneous lift coefficient of both wings.
    CL: loads,
    /// Instantaneous drag coefficient of both wings (thrust negative).
    CD: loads,
    /// Instantaneous pitching-moment coefficient of both wings about O.
    Cm: loads,
    /// CL averaged over the last complete flapping cycle.
    CL_mean: loads,
    /// CD averaged over the last complete flapping cycle.
    CD_mean: loads,
    /// Total aerodynamic force, body x (N).
    Fx: loads,
    /// Total aerodynamic force, body y (N).
    Fy: loads,
    /// Total aerodynamic force, body z (N).
    Fz: loads,
    /// Total aerodynamic moment about O, body x (N·m).
    Mx: loads,
    /// Total aerodynamic moment about O, body y (N·m).
    My: loads,
    /// Total aerodynamic moment about O, body z (N·m).
    Mz: loads,
    /// Mechanical power the wings' actuators deliver, aerodynamic plus inertial (W).
    power: loads,
    /// Specific force at O, body x: what an accelerometer fixed at O reads, a_O − g (m/s²).
    accel_x = "accel.x": loads,
    /// Specific force at O, body y (m/s²).
    accel_y = "accel.y": loads,
    /// Specific force at O, body z (m/s²).
    accel_z = "accel.z": loads,
}

impl Outputs {
    /// The outputs that are functions of the body state alone (air data, angles, rates,
    /// position, motion over the earth) at time `t` in the wind `wind` (north-east-down, m/s;
    /// [`FlightSim::set_wind`]), those marked `body` in the declaration; the others zero.
    /// `held`: the body is held in the wind tunnel, so it does not move over the earth.
    pub fn of_body(t: f64, body: &RigidBodyState<f64>, wind: &[f64; 3], held: bool) -> Outputs {
        let (speed, alpha, beta) = super::state::relative_to_air(body, wind).air_data();
        let eu = body.euler();
        let over_earth = if held {
            nalgebra::Vector3::zeros()
        } else {
            body.body_to_earth() * body.velocity()
        };
        let ground_speed = over_earth.x.hypot(over_earth.y);
        let climb_rate = -over_earth.z;
        Outputs {
            time: t,
            V: speed,
            alpha,
            beta,
            u: body.velocity[0],
            v: body.velocity[1],
            w: body.velocity[2],
            p: body.rates[0],
            q: body.rates[1],
            r: body.rates[2],
            phi: eu.phi,
            theta: eu.theta,
            psi: eu.psi,
            x: body.position[0],
            y: body.position[1],
            altitude: body.altitude(),
            groundSpeed: ground_speed,
            flightPathAngle: climb_rate.atan2(ground_speed),
            climbRate: climb_rate,
            ..Outputs::default()
        }
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        self.values().iter().all(|x| x.is_finite())
    }
}

impl FlightSim {
    /// The plant outputs at the current time (`docs/interface.md`; flight module docs for Fx … Mz,
    /// power).
    pub fn outputs(&self) -> Outputs {
        let s = &self.state;
        let t = self.time();
        let e = self.evaluate_cached(
            t,
            &s.body,
            &s.lag,
            s.controls,
            self.config.wind_tunnel,
            None,
        );
        let cd_mean = s.means.last[1].to_bits();
        if let Some((bits, o)) = self.cache.borrow().outputs {
            if bits == cd_mean {
                return o;
            }
        }
        let c = self.coefficients(&e.wings);
        let angles = self.config.vehicle.kinematics_for(&s.controls).angles(t);
        let total = Wrench::from(&e.wings) + e.airframe;
        let specific_force = self.specific_force(&s.body, &e.acceleration);
        let o = Outputs {
            flapAngle: angles.flap,
            featherAngle: angles.feather,
            CL: c.cl,
            CD: c.cd,
            Cm: c.cm,
            CL_mean: s.means.last[0],
            CD_mean: s.means.last[1],
            Fx: total.force.x,
            Fy: total.force.y,
            Fz: total.force.z,
            Mx: total.moment.x,
            My: total.moment.y,
            Mz: total.moment.z,
            power: e.wings.power + e.inertial_power,
            accel_x: specific_force.x,
            accel_y: specific_force.y,
            accel_z: specific_force.z,
            ..Outputs::of_body(t, &s.body, &s.wind, self.config.wind_tunnel)
        };
        self.cache.borrow_mut().outputs = Some((cd_mean, o));
        o
    }

    /// The specific force at O in body axes (m/s²), what an accelerometer fixed there reads:
    /// O's acceleration over the earth, `v̇ + ω × v` in body components, less gravity.
    /// `acceleration` is the evaluation's (v̇, ω̇) (zero in the wind tunnel, where the body is
    /// held and reads −g).
    fn specific_force(
        &self,
        body: &RigidBodyState<f64>,
        acceleration: &[f64; 6],
    ) -> nalgebra::Vector3<f64> {
        let v_dot = nalgebra::Vector3::new(acceleration[0], acceleration[1], acceleration[2]);
        let transport = if self.config.wind_tunnel {
            nalgebra::Vector3::zeros()
        } else {
            body.rates().cross(&body.velocity())
        };
        let g = crate::dynamics::eom::gravity_body(&body.quaternion(), self.config.vehicle.gravity);
        v_dot + transport - g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::EulerAngles;
    use nalgebra::Vector3;

    /// [`Outputs::of_body`] fills exactly the quantities declared `body`: at a body state with
    /// every component non-zero, those are non-zero and the others zero.
    #[test]
    fn of_body_fills_the_body_quantities() {
        let euler = EulerAngles {
            phi: 0.1,
            theta: 0.2,
            psi: 0.3,
        };
        let body = RigidBodyState::new(
            Vector3::new(3.0, -2.0, -10.0),
            euler,
            Vector3::new(9.0, 0.5, 1.2),
            Vector3::new(0.1, -0.2, 0.3),
        );
        let o = Outputs::of_body(0.25, &body, &[0.0; 3], false);
        for ((name, x), from_body) in Outputs::NAMES
            .iter()
            .zip(o.values())
            .zip(Outputs::FROM_BODY)
        {
            assert_eq!(x != 0.0, from_body, "{name} = {x}");
        }
    }
}
