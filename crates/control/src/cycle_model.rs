//! The NID controller's internal model ([`LongitudinalModel`], the F and G of the paper's
//! Eq. 4) filled from the plant's cycle-averaged strip-theory model, once at initialization.
//!
//! At every airspeed V of the grid the body is held in level flight at a base point
//! (α_b, γ0_b, δ_b) near the trim and one flapping cycle (after the lag states reach
//! periodicity) gives the mean total aerodynamic force (wings, tails, body drag) and the mean
//! moment about the instantaneous system CG (the model's Cm is about the CG:
//! `control::longitudinal`). Forward differences in α, γ0, δ_H and Q give the slopes; the
//! intercepts make the model exact at the base point:
//!
//! ```text
//! CL = (Fx sin α − Fz cos α)/(q̄S),  CD = −(Fx cos α + Fz sin α)/(q̄S),  Cm = M_cg,y/(q̄Sc)
//! CLα, CL_γ0, CL_δH, Cmα, Cmq (per q c/2V), Cm_γ0, Cm_δH: difference quotients
//! CT_γ0 = −∂CD/∂γ0;  k = (∂CD/∂α)/(2 CLw CLα) with CLw = CL − CL_γ0 γ0_b − CL_δH δ_b
//! CL0 = CLw − CLα α_b,  CD0 = CD − k CLw² + CT_γ0 γ0_b,  Cm0 = Cm − Cmα α_b − Cm_γ0 γ0_b − Cm_δH δ_b
//! ```
//!
//! The cycle averages are on the lag states' periodic orbit ([`LagOrbit`]): each state's
//! right-hand side is affine in itself alone, so one cycle of both wings (the left one started
//! off the right one's states) gives every state's one-cycle map and its fixed point exactly,
//! where warm cycles from the lag states' equilibrium approach it by only ≈ 0.85 per cycle at
//! the slowest state. The perturbed points in α, Q, γ0 start one cycle from the base point's
//! orbit and are made periodic with its one-cycle maps (an error second order in the
//! perturbation); the δ_H point shares the base point's orbit and wing loads (the wings do not
//! see the tail), so only its airframe is evaluated. Per airspeed: one cycle of both wings,
//! three of the mirrored pair, and the free vehicle's derivative at the 4 × N grid points, at
//! T/[`STEPS_PER_CYCLE`] = T/100 (`docs/nid-controller.md`, "Internal model").

use crate::longitudinal::{AeroCoefficients, LongitudinalModel};
use crate::spline::Spline;
use animalopter_physics::aero::BodyMotion;
use animalopter_physics::dynamics::{RigidBodyState, SystemMass};
use animalopter_physics::flight::{CycleAverage, FlightSim};

/// Base point of the coefficient fit at airspeed `v`: a straight-line fit of the default
/// vehicle's periodic trims at 9–13 m/s (`examples/trim_table.rs`), close enough for slopes.
pub fn base_point(v: f64) -> [f64; 3] {
    let d = v - 10.0;
    [
        (-8.52 - 0.86 * d).to_radians(),
        (16.2 - 1.95 * d).to_radians(),
        (3.68 + 0.51 * d).to_radians(),
    ]
}

/// Internal steps per flapping cycle of the model plant (module docs).
pub const STEPS_PER_CYCLE: usize = 100;

/// The plant's refusal of an internal step, `e`, in the controller's terms: the step is
/// `1/model.stepsPerCycle` of the period, not the plant's `integrator.maxStepFraction` (which
/// the controller does not have). Other errors pass unchanged.
fn own_step_names(e: &str, steps_per_cycle: usize) -> String {
    const PLANT: &str = "integrator.maxStepFraction";
    if !e.contains(PLANT) {
        return e.to_owned();
    }
    // "<PLANT> = f gives <why>; lower <PLANT> below x (...)" (FlightSim's stability check).
    let why = e.split_once(" gives ").map_or(e, |(_, rest)| {
        rest.split(&format!("; lower {PLANT}"))
            .next()
            .unwrap_or(rest)
    });
    let needed = e
        .split_once(&format!("{PLANT} below "))
        .and_then(|(_, rest)| rest.split_whitespace().next()?.parse::<f64>().ok())
        .filter(|x| *x > 0.0)
        .map_or(String::new(), |x| {
            format!(" to at least {}", (1.0 / x).ceil())
        });
    format!(
        "the controller's internal model: model.stepsPerCycle = {steps_per_cycle} gives {}; raise \
         model.stepsPerCycle{needed}",
        why.replace(PLANT, "1/model.stepsPerCycle")
    )
}

/// Builds the controller's [`LongitudinalModel`] from `plant` on the airspeed grid `speeds` (m/s, increasing):
/// cheaper model plant (module docs), base points from [`base_point`].
pub fn build(plant: &FlightSim, speeds: &[f64]) -> Result<LongitudinalModel, String> {
    build_at(plant, speeds, STEPS_PER_CYCLE)
}

/// [`build`] with `steps_per_cycle` RK4 steps per cycle in the cycle averages
/// (the strips are the plant's), on the periodic orbits of the lag states solved for
/// ([`LagOrbit`]). Fails if a coefficient is not finite or the lag states are unstable on the
/// step (at the grid's higher airspeeds).
pub fn build_at(
    plant: &FlightSim,
    speeds: &[f64],
    steps_per_cycle: usize,
) -> Result<LongitudinalModel, String> {
    fit(plant, speeds, steps_per_cycle, |sim, p| {
        let [base, alpha, q, gamma0, _] = p.map(|p| p.body);
        let orbit = LagOrbit::solve(sim, &base, p[0].gamma0)?;
        // The wings do not see δ_H: its point shares the base point's orbit and wing loads.
        let bd =
            sim.cycle_averages_along(&base, p[0].gamma0, &orbit.states, &[p[0].delta, p[4].delta])?;
        let near = |body: &RigidBodyState<f64>, g0: f64| -> Result<CycleAverage, String> {
            let lags = orbit.nearby(sim, body, g0)?;
            Ok(sim.cycle_averages_along(body, g0, &lags, &[p[0].delta])?[0])
        };
        Ok([
            bd[0],
            near(&alpha, p[1].gamma0)?,
            near(&q, p[2].gamma0)?,
            near(&gamma0, p[3].gamma0)?,
            bd[1],
        ])
    })
}

/// The model's 12 coefficients at airspeed `v` (m/s) in the fit's order (module docs): CL0,
/// CLα, CL_γ0, CL_δH, CD0, k, CT_γ0, Cm0, Cmα, Cmq, Cm_γ0, Cm_δH.
pub fn coefficient_columns(m: &LongitudinalModel, v: f64) -> [f64; 12] {
    m.aero.splines().map(|s| s.eval(v))
}

/// One held state of the fit: the body (level, at α, with pitch rate Q) and the controls.
#[derive(Clone, Copy, Debug)]
struct Point {
    body: RigidBodyState<f64>,
    /// Angle of attack of `body` (rad).
    alpha: f64,
    gamma0: f64,
    delta: f64,
}

/// Forward-difference steps in α, Q, γ0, δ_H (rad, rad/s, rad, rad).
const STEPS: [f64; 4] = [
    0.5 * std::f64::consts::PI / 180.0,
    0.2,
    0.5 * std::f64::consts::PI / 180.0,
    0.5 * std::f64::consts::PI / 180.0,
];

/// The model fitted (module docs) to the cycle averages `averages` gives at the five points of
/// every airspeed of `speeds` (base, α, Q, γ0, δ_H perturbed), the model plant at
/// T/`steps_per_cycle` in the wind tunnel.
fn fit(
    plant: &FlightSim,
    speeds: &[f64],
    steps_per_cycle: usize,
    mut averages: impl FnMut(&FlightSim, [Point; 5]) -> Result<[CycleAverage; 5], String>,
) -> Result<LongitudinalModel, String> {
    let mut cfg = plant.config().clone();
    cfg.step_fraction = 1.0 / steps_per_cycle.max(1) as f64;
    // No warm-up: every cycle average starts from the lag states it is given, so the
    // construction's would be discarded.
    cfg.warm_cycles = 0;
    cfg.wind_tunnel = true;
    let sim = FlightSim::new(cfg.clone(), plant.theory().params().section.clone())
        .map_err(|e| own_step_names(&e, steps_per_cycle))?;
    let p = &cfg.vehicle;
    let s_ref = 2.0 * p.wing.span * p.wing.chord;
    let c = p.wing.chord;
    let rest = SystemMass::of(&p.mass_model().parts(&p.kinematics(0.0).poses(0.0)));
    let mut cols: Vec<[f64; 12]> = Vec::with_capacity(speeds.len());
    for &v in speeds {
        let [a_b, g_b, d_b] = base_point(v);
        let qs = 0.5 * p.air_density * v * v * s_ref;
        let [da, dq, dg, dd] = STEPS;
        let point = |alpha: f64, q: f64, gamma0: f64, delta: f64| {
            let mut body = RigidBodyState::symmetric_flight(10.0, v, alpha, alpha);
            body.rates[1] = q;
            Point {
                body,
                alpha,
                gamma0,
                delta,
            }
        };
        let points = [
            point(a_b, 0.0, g_b, d_b),
            point(a_b + da, 0.0, g_b, d_b),
            point(a_b, dq, g_b, d_b),
            point(a_b, 0.0, g_b + dg, d_b),
            point(a_b, 0.0, g_b, d_b + dd),
        ];
        let avg = averages(&sim, points).map_err(|e| {
            format!(
                "the controller's internal model at V = {v} m/s: {e}; raise model.stepsPerCycle"
            )
        })?;
        // (CL, CD, Cm) of the held vehicle at a point.
        let coeff = |k: usize| {
            let m = &avg[k];
            let (sa, ca) = points[k].alpha.sin_cos();
            [
                (m.force.x * sa - m.force.z * ca) / qs,
                -(m.force.x * ca + m.force.z * sa) / qs,
                m.moment_cg.y / (qs * c),
            ]
        };
        let b = coeff(0);
        let slope = |k: usize, h: f64| {
            let x = coeff(k);
            [(x[0] - b[0]) / h, (x[1] - b[1]) / h, (x[2] - b[2]) / h]
        };
        let s_a = slope(1, da);
        let qhat = dq * c / (2.0 * v);
        let s_q = slope(2, qhat);
        let s_g = slope(3, dg);
        let s_d = slope(4, dd);
        let clw = b[0] - s_g[0] * g_b - s_d[0] * d_b;
        let k = s_a[1] / (2.0 * clw * s_a[0]);
        let ct_g = -s_g[1];
        let col = [
            clw - s_a[0] * a_b,
            s_a[0],
            s_g[0],
            s_d[0],
            b[1] - k * clw * clw + ct_g * g_b,
            k,
            ct_g,
            b[2] - s_a[2] * a_b - s_g[2] * g_b - s_d[2] * d_b,
            s_a[2],
            s_q[2],
            s_g[2],
            s_d[2],
        ];
        if col.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "the controller's internal model is not finite at V = {v} m/s: its cycle averages \
                 diverged with {steps_per_cycle} steps per flapping cycle; raise model.stepsPerCycle"
            ));
        }
        cols.push(col);
    }
    let spline = |i: usize| {
        if speeds.len() == 1 {
            Spline::constant(cols[0][i])
        } else {
            Spline::natural(speeds, &cols.iter().map(|c| c[i]).collect::<Vec<_>>())
        }
    };
    Ok(LongitudinalModel {
        mass: rest.mass,
        iyy: rest.inertia_cg[(1, 1)],
        s_ref,
        chord: c,
        rho: p.air_density,
        gravity: p.gravity,
        aero: AeroCoefficients {
            cl0: spline(0),
            cl_alpha: spline(1),
            cl_gamma0: spline(2),
            cl_delta_h: spline(3),
            cd0: spline(4),
            k_induced: spline(5),
            ct_gamma0: spline(6),
            cm0: spline(7),
            cm_alpha: spline(8),
            cm_q: spline(9),
            cm_gamma0: spline(10),
            cm_delta_h: spline(11),
        },
    })
}

/// The periodic orbit of the lag states with the body held at one point, from one flapping
/// cycle: each state's right-hand side is affine in that state alone
/// ([`FlightSim::held_lag_cycle`]), so its value at grid point n is
/// `x(tₙ) = Φₙ x(0) + cₙ`, and one cycle `x(T) = P x(0) + c` (P = Φ_N) has the fixed point
/// `x* = (x(T) − P x(0))/(1 − P)`. Φₙ comes from the same cycle: in symmetric flight the left
/// wing's strips see the flow of the right wing's (the mirror image, bit for bit:
/// [`animalopter_physics::aero::strip`]), so the left wing started [`SEPARATION`] away from the right runs
/// the same affine maps from another start, and `Φₙ = (x_left(tₙ) − x_right(tₙ))/SEPARATION`.
/// The orbit is then `x*(tₙ) = x_right(tₙ) + Φₙ (x* − x_right(0))`: the warm cycles'
/// geometric approach (ratio P ≈ 0.85 per cycle for the slowest state at 8 m/s) skipped.
#[derive(Clone, Debug)]
pub struct LagOrbit {
    /// x*(tₙ) of both wings at the grid points n = 0 … N − 1 (the left half equal to the
    /// right, so that evaluations on it are mirrored).
    pub states: Vec<Vec<f64>>,
    /// Φₙ of the right wing's states, n = 0 … N.
    phi: Vec<Vec<f64>>,
}

/// Difference of the left wing's lag states from the right's at the start of
/// [`LagOrbit::solve`]'s cycle (rad, the lag states' unit): of the order of the states
/// themselves (Aᵢ times angles of tenths of a radian), so that Φ has full precision.
pub const SEPARATION: f64 = 0.1;

impl LagOrbit {
    /// The orbit at `body` held with feathering amplitude `gamma0`, by one cycle of both
    /// wings from the lag states' equilibrium at t = 0 (the right wing) and SEPARATION
    /// above it (the left). Fails if a state does not contract over the cycle (|P| ≥ 1: a
    /// step RK4 is unstable on, where the warm cycles diverge).
    pub fn solve(sim: &FlightSim, body: &RigidBodyState<f64>, gamma0: f64) -> Result<Self, String> {
        let (v, w) = (body.velocity(), body.rates());
        if v.y != 0.0 || w.x != 0.0 || w.z != 0.0 {
            return Err(
                "the lag orbit needs symmetric flight (the wings mirror each other)".into(),
            );
        }
        let kin = sim.config().vehicle.kinematics(gamma0);
        let motion = BodyMotion {
            velocity: v,
            rates: w,
        };
        let mut start = sim.theory().initial_states(0.0, &kin, &motion);
        let half = start.len() / 2;
        for j in 0..half {
            start[half + j] = start[j] + SEPARATION;
        }
        let run = sim.held_lag_cycle(body, gamma0, start)?;
        let phi: Vec<Vec<f64>> = run
            .iter()
            .map(|x| {
                (0..half)
                    .map(|j| (x[half + j] - x[j]) / SEPARATION)
                    .collect()
            })
            .collect();
        let orbit = Self {
            states: Vec::new(),
            phi,
        };
        let right: Vec<Vec<f64>> = run.iter().map(|x| x[..half].to_vec()).collect();
        let states = orbit.periodic(&right)?;
        Ok(Self { states, ..orbit })
    }

    /// The orbit at a point near this one's (`body`, `gamma0`: the base point's perturbed),
    /// by one cycle from this orbit's start, made periodic with this orbit's Φ. Φ of the near
    /// point differs by the perturbation's relative change of the strips' flow speed (of
    /// order 1e-3), the start from its orbit by the perturbation: the orbit's error is their
    /// product, second order in the perturbation.
    pub fn nearby(
        &self,
        sim: &FlightSim,
        body: &RigidBodyState<f64>,
        gamma0: f64,
    ) -> Result<Vec<Vec<f64>>, String> {
        let half = self.phi[0].len();
        let run = sim.held_lag_cycle(body, gamma0, self.states[0].clone())?;
        let right: Vec<Vec<f64>> = run.iter().map(|x| x[..half].to_vec()).collect();
        self.periodic(&right)
    }

    /// The periodic orbit through the right wing's cycle `run` (n = 0 … N) under Φ, both
    /// wings, n = 0 … N − 1.
    fn periodic(&self, run: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        let p = self.phi.last().expect("a cycle has grid points");
        let (x0, x_end) = (&run[0], run.last().expect("a cycle has grid points"));
        if let Some(j) = (0..p.len()).find(|&j| p[j].abs() >= 1.0 || p[j].is_nan()) {
            return Err(format!(
                "lag state {j} grows over a flapping cycle (factor {:.3}): the step is \
                 beyond its stability",
                p[j]
            ));
        }
        // The fixed point's offset from the cycle's start, per state.
        let shift: Vec<f64> = (0..p.len())
            .map(|j| (x_end[j] - p[j] * x0[j]) / (1.0 - p[j]) - x0[j])
            .collect();
        Ok(run[..run.len() - 1]
            .iter()
            .zip(&self.phi)
            .map(|(x, phi)| {
                let right = x.iter().zip(phi).zip(&shift).map(|((x, f), s)| x + f * s);
                right.clone().chain(right).collect()
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use animalopter_physics::aero::polar::SectionModel;
    use animalopter_physics::dynamics::Controls;
    use animalopter_physics::flight::FlightConfig;

    /// The default vehicle's plant at T/100 in the wind tunnel, as the fit builds it.
    fn model_plant() -> FlightSim {
        let mut cfg = FlightConfig::trimmed_default();
        cfg.warm_cycles = 0;
        FlightSim::new(cfg, SectionModel::clark_y().unwrap()).unwrap()
    }

    /// The orbit solved for is the one the warm-up converges to, checked two independent
    /// ways at the slowest airspeed of the grid (8 m/s: the slowest lag state contracts
    /// least per cycle there): one plain cycle from the orbit's start returns to it, and the
    /// cycle average on the orbit is the direct one's after 150 warm cycles.
    #[test]
    fn lag_orbit_is_the_warm_ups_limit() {
        let plant = model_plant();
        let mut cfg = plant.config().clone();
        cfg.step_fraction = 1.0 / STEPS_PER_CYCLE as f64;
        cfg.wind_tunnel = true;
        let sim = FlightSim::new(cfg, plant.theory().params().section.clone())
            .unwrap()
            .with_warm_cycles(150);
        let v = 8.0;
        let [a, g, d] = base_point(v);
        let body = RigidBodyState::symmetric_flight(10.0, v, a, a);
        let orbit = LagOrbit::solve(&sim, &body, g).unwrap();
        // Periodicity: the state returns to itself to rounding of the states (≈ 0.05 rad:
        // 1e-12 absolute is a few thousand ulps of the cycle's 400 right-hand sides).
        let cycle = sim
            .held_lag_cycle(&body, g, orbit.states[0].clone())
            .unwrap();
        let end = cycle.last().unwrap();
        let worst = end
            .iter()
            .zip(&orbit.states[0])
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        println!("|x(T) − x*(0)| ≤ {worst:.2e}");
        assert!(worst < 1e-12, "{worst:e}");
        // The warm-up's residual after 150 cycles is below 1e-10 relative (it falls by a
        // factor ≈ 0.85 per cycle): 1e-9 of the force.
        let direct = sim.cycle_average(&body, Controls::new(g, d));
        let along = sim
            .cycle_averages_along(&body, g, &orbit.states, &[d])
            .unwrap()[0];
        let scale = direct.force.norm();
        let df = (along.force - direct.force).norm() / scale;
        let dm = (along.moment_cg - direct.moment_cg).norm() / (scale * 0.08);
        let dc = (0..3)
            .map(|i| (along.wing_coefficients[i] - direct.wing_coefficients[i]).abs())
            .fold(0.0, f64::max);
        println!(
            "orbit vs 150 warm cycles: force {df:.1e}, moment {dm:.1e}, wing coefficients {dc:.1e}"
        );
        assert!(df < 1e-9 && dm < 1e-9 && dc < 1e-9, "{df:e} {dm:e} {dc:e}");
    }
}
