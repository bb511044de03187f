//! Cycle-averaged level-flight trim and the cycle-averaged linearization of the plant.
//!
//! The flapping wing never reaches an equilibrium; what stays constant in trimmed flight is
//! the state averaged over a flapping cycle. The *cycle-averaged model* is
//! `f̄(x, u) = ⟨ẋ⟩` with the body held at x for one periodic cycle
//! ([`FlightSim::cycle_average`]: lag states run to periodicity, the free vehicle's
//! accelerations with apparent mass and the wings' inertia averaged over the cycle). It
//! neglects the body's own ripple during the cycle (second order in the ripple amplitude).
//!
//! **Trim** at airspeed V: unknowns α (= θ, level flight), γ0 and δ_H with ⟨u̇⟩ = ⟨ẇ⟩ = ⟨Q̇⟩ = 0
//! — in level flight at θ = α the body-axis means vanish exactly when the means along and
//! normal to the path do, and ⟨Q̇⟩ = 0 is the mean pitching moment about the CG. Newton with a
//! central-difference Jacobian, then Broyden updates.
//!
//! **Linearization**: central differences of f̄ in the longitudinal states (u, w, q, θ).

use crate::aero::polar::SectionModel;
use crate::dynamics::{Controls, EulerAngles, RigidBodyState};
use crate::flight::{FlightConfig, FlightSim};
pub use crate::trim_point::{TrimPoint, DEFAULT_TRIM};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

/// Limits of the controls within which a trim is accepted, leaving the controller room to
/// move about it: |δ_H| ≤ 15°, 0 ≤ γ0 ≤ 25°. Limit of |δ_H| (rad).
pub const TAIL_LIMIT: f64 = 15.0 * std::f64::consts::PI / 180.0;
/// Upper limit of γ0 (rad).
pub const FEATHER_LIMIT: f64 = 25.0 * std::f64::consts::PI / 180.0;

/// A converged trim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim {
    /// The trim point.
    pub point: TrimPoint,
    /// Cycle-mean angle of attack (rad).
    pub mean_alpha: f64,
    /// Cycle-mean pitch angle (rad).
    pub mean_theta: f64,
    /// Residual: cycle-averaged trim, mean accelerations (u̇, ẇ in m/s², Q̇ in rad/s²);
    /// periodic trim, the largest periodicity error and |mean V − V| (m/s) and mean climb rate
    /// (m/s).
    pub residual: [f64; 3],
    /// Wings' CL, CD, Cm (about O) means at trim.
    pub wing_coefficients: [f64; 3],
    /// Mean actuator power, aerodynamic + inertial (W).
    pub power: f64,
    /// Newton/Broyden iterations used.
    pub iterations: usize,
}

/// Why there is no trim.
#[derive(Clone, Debug, PartialEq)]
pub enum TrimError {
    /// The iteration did not converge and the last iterate still decelerates along the path:
    /// the flapping cannot make enough thrust at this speed.
    ThrustInsufficient {
        /// Airspeed (m/s).
        speed: f64,
        /// Mean deceleration along the path at the last iterate (m/s²).
        deceleration: f64,
    },
    /// Converged, but with a control outside its limits.
    ControlOutOfLimits {
        /// The out-of-limit trim.
        point: TrimPoint,
    },
    /// No convergence for another reason.
    NotConverged {
        /// Airspeed (m/s).
        speed: f64,
        /// Residual at the last iterate.
        residual: [f64; 3],
        /// Periodicity errors (Δu, Δw, ΔQ, Δθ) of the periodic trim (zero for the averaged).
        periodicity: [f64; 4],
    },
    /// The plant could not be built.
    Config(String),
}

impl std::fmt::Display for TrimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ThrustInsufficient {
                speed,
                deceleration,
            } => write!(
                f,
                "no trim at {speed} m/s: thrust insufficient (the best iterate still decelerates \
                 at {deceleration:.3} m/s² along the path)"
            ),
            Self::ControlOutOfLimits { point } => write!(
                f,
                "no trim at {} m/s within the control limits: γ0 = {:.2}°, δ_H = {:.2}°",
                point.speed,
                point.feather_amplitude.to_degrees(),
                point.tail_deflection.to_degrees()
            ),
            Self::NotConverged {
                speed,
                residual,
                periodicity,
            } => write!(
                f,
                "trim at {speed} m/s did not converge, residual {residual:?}, periodicity \
                 {periodicity:?}"
            ),
            Self::Config(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for TrimError {}

/// Level flight at altitude 10 m, heading north: body state for speed V, α = θ.
fn level(speed: f64, alpha: f64) -> RigidBodyState<f64> {
    RigidBodyState::symmetric_flight(10.0, speed, alpha, alpha)
}

/// Mean accelerations (u̇, ẇ, Q̇) at level flight.
fn residual(sim: &FlightSim, speed: f64, z: &Vector3<f64>) -> Vector3<f64> {
    let a = sim
        .cycle_average(&level(speed, z[0]), Controls::new(z[1], z[2]))
        .acceleration;
    Vector3::new(a[0], a[2], a[4])
}

/// Converged when the mean accelerations are below 2e-4 m/s² (2e-5 g) and 2e-3 rad/s²
/// (8e-7 N·m about the CG): the cycle means are only piecewise smooth in the unknowns (strips
/// entering and leaving the stall band, the polar interpolated linearly in Re), which bounds
/// how far Newton can reduce them.
const TOL: [f64; 3] = [2e-4, 2e-4, 2e-3];

impl Trim {
    /// Trim of the default vehicle (strip theory, Clark Y) at `speed`: the plant's initial
    /// state and input start values for `V0 = speed`.
    pub fn at(speed: f64) -> Result<Trim, TrimError> {
        let section = SectionModel::clark_y().map_err(TrimError::Config)?;
        let sim =
            FlightSim::new(FlightConfig::trimmed_default(), section).map_err(TrimError::Config)?;
        Self::periodic(&sim, speed, &DEFAULT_TRIM)
    }

    /// Cycle-averaged trim of the plant `sim` (its vehicle, aerodynamics and step) at
    /// `speed` (module docs), from the start guess `guess` (its speeds are ignored).
    pub fn averaged(sim: &FlightSim, speed: f64, guess: &TrimPoint) -> Result<Trim, TrimError> {
        let mut z = Vector3::new(guess.alpha, guess.feather_amplitude, guess.tail_deflection);
        let mut r = residual(sim, speed, &z);
        let converged = |r: &Vector3<f64>| (0..3).all(|i| r[i].abs() < TOL[i]);
        let h = 1e-3;
        let mut jac = Matrix3::zeros();
        let fresh_jacobian = |z: &Vector3<f64>, jac: &mut Matrix3<f64>| {
            for k in 0..3 {
                let (mut zp, mut zm) = (*z, *z);
                zp[k] += h;
                zm[k] -= h;
                jac.set_column(
                    k,
                    &((residual(sim, speed, &zp) - residual(sim, speed, &zm)) / (2.0 * h)),
                );
            }
        };
        fresh_jacobian(&z, &mut jac);
        let mut iterations = 0;
        while !converged(&r) && iterations < 12 {
            iterations += 1;
            let Some(inv) = jac.try_inverse() else { break };
            let mut dz = -(inv * r);
            // Keep each step within ~3 degrees: the means are only piecewise smooth.
            let n = dz.amax();
            if n > 0.05 {
                dz *= 0.05 / n;
            }
            let z_new = z + dz;
            let r_new = residual(sim, speed, &z_new);
            // Broyden's rank-one update; a fresh Jacobian if the step did not reduce |r|.
            if r_new.norm() < r.norm() {
                jac += (r_new - r - jac * dz) * dz.transpose() / dz.norm_squared();
            } else {
                fresh_jacobian(&z_new, &mut jac);
            }
            z = z_new;
            r = r_new;
        }
        let point = TrimPoint {
            speed,
            initial_speed: speed,
            alpha: z[0],
            theta: z[0],
            pitch_rate: 0.0,
            feather_amplitude: z[1],
            tail_deflection: z[2],
        };
        if !converged(&r) {
            // Along-path deceleration at θ = α: −(u̇ cos α + ẇ sin α).
            let deceleration = -(r[0] * z[0].cos() + r[1] * z[0].sin());
            return Err(if deceleration > 0.0 {
                TrimError::ThrustInsufficient {
                    speed,
                    deceleration,
                }
            } else {
                TrimError::NotConverged {
                    speed,
                    residual: r.into(),
                    periodicity: [0.0; 4],
                }
            });
        }
        if point.tail_deflection.abs() > TAIL_LIMIT
            || !(0.0..=FEATHER_LIMIT).contains(&point.feather_amplitude)
        {
            return Err(TrimError::ControlOutOfLimits { point });
        }
        let avg = sim.cycle_average(&level(speed, z[0]), point.controls());
        Ok(Trim {
            point,
            mean_alpha: point.alpha,
            mean_theta: point.alpha,
            residual: r.into(),
            wing_coefficients: avg.wing_coefficients,
            power: avg.power,
            iterations,
        })
    }

    /// `base` with the initial state (V0, α0 = θ0 = α) and the controls of this trim.
    pub fn config(&self, base: &FlightConfig) -> FlightConfig {
        let mut c = base.clone();
        c.initial.speed = self.point.initial_speed;
        c.initial.alpha = self.point.alpha;
        c.initial.theta = self.point.theta;
        c.initial.pitch_rate = self.point.pitch_rate;
        c.controls = self.point.controls();
        c
    }
}

/// One free-flight cycle of the shooting: end state, the residual and the slow states.
struct Shot {
    residual: Vector6<f64>,
    lag: Vec<f64>,
    means: [f64; 3],
    mean_alpha: f64,
    mean_theta: f64,
}

/// Body state at t = 0 from z = (u, w, q, θ, ·, ·).
fn body_of(z: &Vector6<f64>) -> RigidBodyState<f64> {
    RigidBodyState::new(
        Vector3::new(0.0, 0.0, -10.0),
        EulerAngles {
            phi: 0.0,
            theta: z[3],
            psi: 0.0,
        },
        Vector3::new(z[0], 0.0, z[1]),
        Vector3::new(0.0, z[2], 0.0),
    )
}

/// Runs one cycle of free flight from z with the slow states (lag, last-cycle means):
/// residual (Δu, Δw, ΔQ, Δθ over the cycle, mean V − V, climb Δh/T).
fn shoot(sim: &FlightSim, speed: f64, z: &Vector6<f64>, lag: &[f64], means: [f64; 3]) -> Shot {
    let mut s = sim.clone();
    let b0 = body_of(z);
    s.restart_from(b0, Controls::new(z[4], z[5]), lag.to_vec(), means)
        .expect("lag layout of the same plant");
    let n = s.steps_per_cycle();
    let (mut v_sum, mut a_sum, mut t_sum) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        // A divergence within one cycle leaves the state finite; the residual shows it.
        let _ = s.advance(s.internal_step());
        let (v, a, _) = s.state().body.air_data();
        v_sum += v;
        a_sum += a;
        t_sum += s.state().body.euler().theta;
    }
    let b1 = s.state().body;
    let m = n as f64;
    let period = s.internal_step() * m;
    let residual = Vector6::new(
        b1.velocity[0] - b0.velocity[0],
        b1.velocity[2] - b0.velocity[2],
        b1.rates[1] - b0.rates[1],
        b1.euler().theta - z[3],
        v_sum / m - speed,
        (b1.altitude() - b0.altitude()) / period,
    );
    Shot {
        residual,
        lag: s.state().lag.clone(),
        means: s.state().means.last,
        mean_alpha: a_sum / m,
        mean_theta: t_sum / m,
    }
}

/// Cycles the lag states are relaxed at each new iterate of the periodic trim.
const RELAX_CYCLES: usize = 4;

/// Periodic trim tolerance: periodicity 1e-4 m/s, 1e-3 rad/s, 1e-5 rad per cycle (the stable
/// modes damp such a mismatch; it is 1e-5 of V), mean speed 1e-4 m/s, climb rate 1e-4 m/s (1 mm
/// in 10 s). The cycle map is only piecewise smooth (as the means of [`TOL`]), which bounds
/// how far Newton can reduce the residual.
const PERIODIC_TOL: [f64; 6] = [1e-4, 1e-4, 1e-3, 1e-5, 1e-4, 1e-4];

impl Trim {
    /// Periodic-orbit trim of the plant `sim` at cycle-mean airspeed `speed`: unknowns the
    /// state at flapping phase 0 (u, w, Q, θ) and the controls (γ0, δ_H); conditions: the
    /// free-flight state returns after one cycle, the cycle-mean airspeed is `speed` and the
    /// cycle's net climb is zero (level flight). Shooting over one cycle with Newton
    /// (central-difference Jacobian) and Broyden updates; the lag states and the tail's
    /// downwash mean are carried from one iterate's end to the next (they relax within about
    /// a cycle). Starts from the cycle-averaged trim near `guess` unless `guess` is already a
    /// periodic point (θ ≠ α). This is the trim the free plant holds: the cycle-averaged one
    /// neglects the body's own ripple, so the free plant started there does not fly level.
    pub fn periodic(sim: &FlightSim, speed: f64, guess: &TrimPoint) -> Result<Trim, TrimError> {
        let start = if guess.theta == guess.alpha {
            Self::averaged(sim, speed, guess)?.point
        } else {
            *guess
        };
        let v0 = if guess.theta == guess.alpha {
            speed
        } else {
            start.initial_speed * speed / start.speed
        };
        let mut z = Vector6::new(
            v0 * start.alpha.cos(),
            v0 * start.alpha.sin(),
            start.pitch_rate,
            start.theta,
            start.feather_amplitude,
            start.tail_deflection,
        );
        // Slow states: relax them at the start point with the body frozen.
        let held = {
            let mut c = sim.config().clone();
            c.initial.speed = v0;
            c.initial.alpha = start.alpha;
            c.initial.theta = start.theta;
            c.initial.pitch_rate = start.pitch_rate;
            c.controls = Controls::new(z[4], z[5]);
            FlightSim::new(c, sim.theory().params().section.clone()).map_err(TrimError::Config)?
        };
        let (mut lag, mut means) = (held.state().lag.clone(), held.state().means.last);
        let converged = |r: &Vector6<f64>| (0..6).all(|i| r[i].abs() < PERIODIC_TOL[i]);
        let steps = [1e-2, 1e-2, 1e-2, 1e-3, 1e-3, 1e-3];
        let jacobian = |z: &Vector6<f64>, lag: &[f64], means: [f64; 3]| {
            let mut j = Matrix6::zeros();
            for k in 0..6 {
                let (mut zp, mut zm) = (*z, *z);
                zp[k] += steps[k];
                zm[k] -= steps[k];
                let d = shoot(sim, speed, &zp, lag, means).residual
                    - shoot(sim, speed, &zm, lag, means).residual;
                j.set_column(k, &(d / (2.0 * steps[k])));
            }
            j
        };
        let mut shot = shoot(sim, speed, &z, &lag, means);
        let mut jac = jacobian(&z, &lag, means);
        let mut iterations = 0;
        while !converged(&shot.residual) && iterations < 30 {
            iterations += 1;
            let Some(dz) = jac.lu().solve(&(-shot.residual)) else {
                break;
            };
            // Relax the slow states at the new point first: the slowest lag term decays by
            // only ~0.84 per cycle at 10 m/s, so carrying them one cycle per iteration would
            // leave Newton chasing a moving target.
            lag = shot.lag.clone();
            means = shot.means;
            for _ in 0..RELAX_CYCLES {
                let r = shoot(sim, speed, &(z + dz), &lag, means);
                lag = r.lag;
                means = r.means;
            }
            // Backtrack on the full step if it does not reduce the residual.
            let mut lambda = 1.0;
            let mut next = shoot(sim, speed, &(z + dz), &lag, means);
            while next.residual.norm() > shot.residual.norm() && lambda > 0.1 {
                lambda *= 0.5;
                next = shoot(sim, speed, &(z + dz * lambda), &lag, means);
            }
            let step = dz * lambda;
            z += step;
            // Broyden's rank-one update while it works; a fresh Jacobian every 4th iteration.
            if iterations % 4 == 0 {
                jac = jacobian(&z, &lag, means);
            } else {
                jac += (next.residual - shot.residual - jac * step) * step.transpose()
                    / step.norm_squared();
            }
            shot = next;
        }
        let r = shot.residual;
        if !converged(&r) {
            // Say why if the cycle-averaged model can: no averaged trim near the guess either
            // (thrust insufficient, control out of limits) is the likely reason.
            return Err(match Self::averaged(sim, speed, &start) {
                Err(
                    e @ (TrimError::ThrustInsufficient { .. }
                    | TrimError::ControlOutOfLimits { .. }),
                ) => e,
                _ => TrimError::NotConverged {
                    speed,
                    residual: [r.rows(0, 4).amax(), r[4].abs(), r[5]],
                    periodicity: [r[0], r[1], r[2], r[3]],
                },
            });
        }
        // Mean actuator power over the converged cycle (outputs at every internal step).
        let power = {
            let mut s = sim.clone();
            s.restart_from(body_of(&z), Controls::new(z[4], z[5]), lag.clone(), means)
                .map_err(TrimError::Config)?;
            let n = s.steps_per_cycle();
            let mut p = 0.0;
            for _ in 0..n {
                let _ = s.advance(s.internal_step());
                p += s.outputs().power / n as f64;
            }
            p
        };
        let initial_speed = (z[0] * z[0] + z[1] * z[1]).sqrt();
        let point = TrimPoint {
            speed,
            initial_speed,
            alpha: z[1].atan2(z[0]),
            theta: z[3],
            pitch_rate: z[2],
            feather_amplitude: z[4],
            tail_deflection: z[5],
        };
        if point.tail_deflection.abs() > TAIL_LIMIT
            || !(0.0..=FEATHER_LIMIT).contains(&point.feather_amplitude)
        {
            return Err(TrimError::ControlOutOfLimits { point });
        }
        Ok(Trim {
            point,
            mean_alpha: shot.mean_alpha,
            mean_theta: shot.mean_theta,
            residual: [r.rows(0, 4).amax(), r[4].abs(), r[5]],
            wing_coefficients: shot.means,
            power,
            iterations,
        })
    }
}

/// Longitudinal state of the linearization: (u, w, q, θ).
pub const LONGITUDINAL: [&str; 4] = ["u", "w", "q", "theta"];

/// Cycle-averaged linearization `A = ∂f̄/∂x` at the trim, x = (u, w, q, θ) (SI, rad), f̄ =
/// (⟨u̇⟩, ⟨ẇ⟩, ⟨Q̇⟩, q) with the controls fixed; central differences of 0.05 m/s, 0.05 rad/s
/// and 0.005 rad (large enough to step over the stall-switching kinks, small against the
/// nonlinearity: the trim's α is 0.15 rad).
pub fn longitudinal_jacobian(sim: &FlightSim, trim: &TrimPoint) -> Matrix4<f64> {
    let (sa, ca) = trim.alpha.sin_cos();
    let x0 = [trim.speed * ca, trim.speed * sa, 0.0, trim.alpha];
    let f = |x: &[f64; 4]| {
        let b = RigidBodyState::new(
            Vector3::new(0.0, 0.0, -10.0),
            EulerAngles {
                phi: 0.0,
                theta: x[3],
                psi: 0.0,
            },
            Vector3::new(x[0], 0.0, x[1]),
            Vector3::new(0.0, x[2], 0.0),
        );
        let a = sim.cycle_average(&b, trim.controls()).acceleration;
        nalgebra::Vector4::new(a[0], a[2], a[4], x[2])
    };
    let steps = [0.05, 0.05, 0.05, 0.005];
    let mut jac = Matrix4::zeros();
    for k in 0..4 {
        let (mut xp, mut xm) = (x0, x0);
        xp[k] += steps[k];
        xm[k] -= steps[k];
        jac.set_column(k, &((f(&xp) - f(&xm)) / (2.0 * steps[k])));
    }
    jac
}

/// The phugoid's decay rate σ (1/s) and damped frequency ω (rad/s) measured in free flight:
/// `sim` (controls fixed, started off its trim) flies `cycles` flapping cycles; from the
/// deviation of each cycle's mean airspeed from `speed` (the trim's mean), σ follows from the
/// first and last extremum after cycle 5 (the short period has decayed by then) and ω from
/// the mean spacing of the zero crossings (interpolated linearly). `None` without two
/// extrema and two zero crossings.
pub fn measured_phugoid(mut sim: FlightSim, speed: f64, cycles: usize) -> Option<(f64, f64)> {
    let n = sim.steps_per_cycle() as usize;
    let period = sim.internal_step() * n as f64;
    let mut dev = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let mut m = 0.0;
        for _ in 0..n {
            sim.advance(sim.internal_step()).ok()?;
            m += sim.state().body.air_data().0 / n as f64;
        }
        dev.push(m - speed);
    }
    let t = |i: usize| (i as f64 + 0.5) * period;
    let zeros: Vec<f64> = (5..dev.len().saturating_sub(1))
        .filter(|&i| dev[i] * dev[i + 1] < 0.0)
        .map(|i| t(i) + period * dev[i] / (dev[i] - dev[i + 1]))
        .collect();
    let extrema: Vec<(f64, f64)> = (5..dev.len().saturating_sub(1))
        .filter(|&i| dev[i].abs() > dev[i - 1].abs() && dev[i].abs() >= dev[i + 1].abs())
        .map(|i| (t(i), dev[i].abs()))
        .collect();
    if zeros.len() < 2 || extrema.len() < 2 {
        return None;
    }
    let half = (zeros[zeros.len() - 1] - zeros[0]) / (zeros.len() - 1) as f64;
    let (first, last) = (extrema[0], extrema[extrema.len() - 1]);
    let sigma = (last.1 / first.1).ln() / (last.0 - first.0);
    Some((sigma, std::f64::consts::PI / half))
}

/// Floquet exponents λ of the periodic orbit through `trim` (controls fixed): eigenvalues of
/// the one-cycle map's Jacobian Φ in (u, w, Q, θ) at flapping phase 0, λ = ln(μ)/T. Central
/// differences of the free-flight cycle (the same shooting as [`Trim::periodic`], lag states
/// relaxed at the trim and carried unperturbed: they follow the body within a cycle). Unlike
/// [`longitudinal_jacobian`] this keeps the body's ripple; the two differ by the ripple's
/// effect on the slow dynamics.
pub fn floquet_exponents(
    sim: &FlightSim,
    trim: &TrimPoint,
) -> Result<Vec<nalgebra::Complex<f64>>, TrimError> {
    let mut c = sim.config().clone();
    c.initial.speed = trim.initial_speed;
    c.initial.alpha = trim.alpha;
    c.initial.theta = trim.theta;
    c.initial.pitch_rate = trim.pitch_rate;
    c.controls = trim.controls();
    c.wind_tunnel = false;
    let relaxed =
        FlightSim::new(c, sim.theory().params().section.clone()).map_err(TrimError::Config)?;
    let (lag, means) = (relaxed.state().lag.clone(), relaxed.state().means.last);
    let z0 = Vector6::new(
        trim.initial_speed * trim.alpha.cos(),
        trim.initial_speed * trim.alpha.sin(),
        trim.pitch_rate,
        trim.theta,
        trim.feather_amplitude,
        trim.tail_deflection,
    );
    let steps = [1e-3, 1e-3, 1e-3, 1e-4];
    let mut phi = Matrix4::zeros();
    for k in 0..4 {
        let (mut zp, mut zm) = (z0, z0);
        zp[k] += steps[k];
        zm[k] -= steps[k];
        let d = shoot(sim, trim.speed, &zp, &lag, means).residual
            - shoot(sim, trim.speed, &zm, &lag, means).residual;
        // Residual rows 0..4 are x(T) − x(0): their derivative is Φ − I.
        for i in 0..4 {
            phi[(i, k)] = d[i] / (2.0 * steps[k]) + if i == k { 1.0 } else { 0.0 };
        }
    }
    let period = sim.internal_step() * sim.steps_per_cycle() as f64;
    Ok(phi
        .complex_eigenvalues()
        .iter()
        .map(|mu| mu.ln() / period)
        .collect())
}
