//! The NID controller's internal model ([`LongitudinalModel`]) filled from the plant's
//! cycle-averaged strip-theory model ([`FlightSim::cycle_average`]), once at initialization.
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
//! Cost: 5 cycle averages per airspeed, each `WARM_CYCLES` = 3 warm cycles from the lag
//! states' equilibrium and one sampled cycle, at T/`STEPS_PER_CYCLE` = T/100 (the plant runs at
//! T/200). Coarser steps were measured (`docs/nid-controller.md`, "Cost of the internal
//! model"): T/50 passes the trim test of `tests/flight.rs` and the Rust closed-loop tests but
//! makes the fmpy SSP master's agreement with the Rust master fail its first-order test
//! (altitude, ∫γ0), so the default stays T/100.

use crate::control::longitudinal::{AeroCoefficients, LongitudinalModel};
use crate::control::spline::Spline;
use crate::dynamics::{RigidBodyState, SystemMass};
use crate::flight::FlightSim;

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

/// Builds the controller model from `plant` on the airspeed grid `speeds` (m/s, increasing):
/// cheaper model plant (module docs), base points from [`base_point`].
pub fn controller_model(plant: &FlightSim, speeds: &[f64]) -> Result<LongitudinalModel, String> {
    controller_model_at(plant, speeds, STEPS_PER_CYCLE)
}

/// [`controller_model`] with `steps_per_cycle` RK4 steps per cycle in the cycle averages
/// (the strips are the plant's). Fails if a coefficient is not finite (a step the lag states
/// are unstable on at the grid's higher airspeeds).
pub fn controller_model_at(
    plant: &FlightSim,
    speeds: &[f64],
    steps_per_cycle: usize,
) -> Result<LongitudinalModel, String> {
    controller_model_with(plant, speeds, steps_per_cycle, WARM_CYCLES)
}

/// Warm cycles of every cycle average (module docs).
pub const WARM_CYCLES: usize = 3;

/// [`controller_model_at`] with `warm_cycles` warm cycles before each cycle average.
pub fn controller_model_with(
    plant: &FlightSim,
    speeds: &[f64],
    steps_per_cycle: usize,
    warm_cycles: usize,
) -> Result<LongitudinalModel, String> {
    let mut cfg = plant.config().clone();
    cfg.step_fraction = 1.0 / steps_per_cycle.max(1) as f64;
    cfg.warm_cycles = 0;
    cfg.wind_tunnel = true;
    // Every cycle average sets its own state and warms it up `warm_cycles` cycles: the
    // construction's warm-up would be discarded.
    let sim = FlightSim::new(cfg.clone(), plant.theory().params().section.clone())
        .map_err(|e| own_step_names(&e, steps_per_cycle))?
        .with_warm_cycles(warm_cycles);
    let p = &cfg.vehicle;
    let s_ref = 2.0 * p.wing.span * p.wing.chord;
    let c = p.wing.chord;
    let rest = SystemMass::of(&p.mass_model().parts(&p.kinematics(0.0).poses(0.0)));
    let mut cols: Vec<[f64; 12]> = Vec::with_capacity(speeds.len());
    for &v in speeds {
        let [a_b, g_b, d_b] = base_point(v);
        let qs = 0.5 * p.air_density * v * v * s_ref;
        // (CL, CD, Cm) of the held vehicle at (α, Q, γ0, δ_H).
        let coeff = |alpha: f64, q: f64, g0: f64, dh: f64| {
            let mut b = RigidBodyState::symmetric_flight(10.0, v, alpha, alpha);
            b.rates[1] = q;
            let m = sim.cycle_average(&b, [g0, dh]);
            let (sa, ca) = alpha.sin_cos();
            [
                (m.force.x * sa - m.force.z * ca) / qs,
                -(m.force.x * ca + m.force.z * sa) / qs,
                m.moment_cg.y / (qs * c),
            ]
        };
        let (da, dq, dg, dd) = (
            0.5f64.to_radians(),
            0.2,
            0.5f64.to_radians(),
            0.5f64.to_radians(),
        );
        let b = coeff(a_b, 0.0, g_b, d_b);
        let slope = |x: [f64; 3], h: f64| [(x[0] - b[0]) / h, (x[1] - b[1]) / h, (x[2] - b[2]) / h];
        let s_a = slope(coeff(a_b + da, 0.0, g_b, d_b), da);
        let qhat = dq * c / (2.0 * v);
        let s_q = slope(coeff(a_b, dq, g_b, d_b), qhat);
        let s_g = slope(coeff(a_b, 0.0, g_b + dg, d_b), dg);
        let s_d = slope(coeff(a_b, 0.0, g_b, d_b + dd), dd);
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
