//! Caches of the right-hand side's evaluation, keyed by the bit patterns of their inputs so
//! that a hit is bit-identical to computing afresh: the last evaluation at a step start
//! ([`EvaluationCache`]) and the wings' poses and mass properties at the last two time points
//! ([`TimePoints`]).

use super::rhs::Evaluation;
use super::{FlightSim, Outputs};
use crate::dynamics::eom::mass_matrix;
use crate::dynamics::{Controls, PartMotion, RigidBodyState, SystemMass};
use crate::kinematics::{WingKinematics, WingPose};
use nalgebra::Matrix6;

/// The last right-hand side evaluated at the start of an internal step, for the outputs or for
/// the cycle means, with everything it was computed from (time, body, lag states, controls,
/// wind, wind tunnel or free, the tail's downwash mean, the panel step count; the configuration is
/// fixed). At a grid point the same evaluation is wanted up to three times — the cycle-mean
/// sample closing a grid step, the outputs a master reads, the first RK4 stage of the next
/// step — and a hit returns the identical computation's result: arguments are compared by
/// their bit patterns (so 0.0 and −0.0 differ, and NaN never hits), results stay
/// bit-identical.
#[derive(Clone, Debug, Default)]
pub(super) struct EvaluationCache {
    /// t, the downwash mean CL, the four controls, the wind, then the body state vector.
    scalars: [u64; SCALARS],
    /// Wind tunnel; panel step count (u64::MAX with the strip theory).
    flags: (bool, u64),
    lag: Vec<u64>,
    evaluation: Option<Evaluation>,
    /// The evaluation's lag-state derivatives.
    dlag: Vec<f64>,
    /// The outputs derived from `evaluation` and the state it was keyed by, with the bit
    /// pattern of the one input of theirs outside the key (the last cycle's mean CD): a master
    /// reads them more than once per communication point.
    pub(super) outputs: Option<(u64, Outputs)>,
}

impl EvaluationCache {
    /// Whether the stored evaluation was computed from these arguments, by bit patterns.
    fn holds(&self, scalars: &[u64; SCALARS], flags: (bool, u64), lag: &[f64]) -> bool {
        self.evaluation.is_some()
            && self.scalars == *scalars
            && self.flags == flags
            && self.lag.len() == lag.len()
            // No early exit: a hit compares everything anyway, and this vectorizes.
            && self
                .lag
                .iter()
                .zip(lag)
                .fold(true, |same, (a, b)| same & (*a == b.to_bits()))
    }

    /// Records the key of the evaluation about to be written into `evaluation`, `dlag`.
    fn key(&mut self, scalars: [u64; SCALARS], flags: (bool, u64), lag: &[f64]) {
        self.scalars = scalars;
        self.flags = flags;
        self.lag.clear();
        self.lag.extend(lag.iter().map(|x| x.to_bits()));
        self.dlag.resize(lag.len(), 0.0);
        self.outputs = None;
    }
}

/// The scalars of an [`EvaluationCache`] key: 9 and the body state's.
const SCALARS: usize = 9 + crate::dynamics::state::STATE_LEN;

/// What depends on the time and the feathering amplitude γ0 only — the wings' poses (their
/// sines and cosines) and the mass properties of the moving wings (paper, Eq. 1: `J_S`, `J_B`
/// and their wing parts) — computed once per time point and shared by every evaluation there:
/// RK4's second and third stages share t + h/2, its fourth stage and the grid point's
/// cycle-mean sample share t + h. Keyed by the bit patterns of (t, γ0) (the configuration is
/// fixed), so results are bit-identical to computing them afresh.
#[derive(Clone, Debug)]
pub(super) struct TimePoint {
    key: [u64; 3],
    pub(super) kin: WingKinematics<f64>,
    pub(super) poses: [WingPose<f64>; 2],
    /// The mass properties, computed when first needed (the held body needs none).
    pub(super) mass: Option<TimeMass>,
}

/// The mass properties of a [`TimePoint`].
#[derive(Clone, Copy, Debug)]
pub(super) struct TimeMass {
    pub(super) parts: [PartMotion<f64>; 3],
    pub(super) sys: SystemMass<f64>,
    /// [`crate::dynamics::eom::mass_matrix`] `sys`.
    pub(super) mass_matrix: Matrix6<f64>,
}

/// The last two [`TimePoint`]s (an RK4 step visits t, t + h/2 twice, t + h twice).
#[derive(Clone, Debug, Default)]
pub(super) struct TimePoints {
    slots: [Option<TimePoint>; 2],
    /// Slot the next new time point replaces (the older one).
    next: usize,
}

impl FlightSim {
    /// [`Self::evaluate`] through the [`EvaluationCache`]: the stored result if it was computed
    /// from bit-identical arguments and state, else a fresh one, stored; the lag-state
    /// derivatives copied to `dlag` if given.
    pub(super) fn evaluate_cached(
        &self,
        t: f64,
        body: &RigidBodyState<f64>,
        lag: &[f64],
        controls: Controls<f64>,
        held: bool,
        dlag: Option<&mut [f64]>,
    ) -> Evaluation {
        let b = body.to_vector();
        let mut scalars = [0u64; SCALARS];
        let [wn, we, wd] = self.state.wind;
        let head = [
            t,
            self.state.means.last[0],
            controls.feather_amplitude,
            controls.tail_deflection,
            controls.rudder_deflection,
            controls.feather_differential,
            wn,
            we,
            wd,
        ];
        for (k, x) in scalars.iter_mut().zip(head.iter().chain(b.iter())) {
            *k = x.to_bits();
        }
        let flags = (
            held,
            self.state.panel.as_ref().map_or(u64::MAX, |p| p.steps),
        );
        let mut cache = self.cache.borrow_mut();
        if !cache.holds(&scalars, flags, lag) {
            cache.key(scalars, flags, lag);
            let e = self.evaluate(t, body, lag, controls, held, &mut cache.dlag);
            cache.evaluation = Some(e);
        }
        if let Some(d) = dlag {
            d.copy_from_slice(&cache.dlag);
        }
        cache.evaluation.expect("stored above")
    }

    /// The [`TimePoint`] at time `t` under the wing controls of `controls` (γ0 and the
    /// differential Δ), from the last two or computed (replacing the older); with its mass
    /// properties if `mass`.
    pub(super) fn time_point(
        &self,
        t: f64,
        controls: &Controls<f64>,
        mass: bool,
    ) -> std::cell::Ref<'_, TimePoint> {
        let key = [
            t.to_bits(),
            controls.feather_amplitude.to_bits(),
            controls.feather_differential.to_bits(),
        ];
        let find = |c: &TimePoints| {
            c.slots
                .iter()
                .position(|s| s.as_ref().is_some_and(|s| s.key == key))
        };
        let slot = {
            let mut c = self.times.borrow_mut();
            let slot = match find(&c) {
                Some(i) => i,
                None => {
                    let kin: WingKinematics<f64> = self.config.vehicle.kinematics_for(controls);
                    let poses = kin.poses(t);
                    let i = c.next;
                    c.slots[i] = Some(TimePoint {
                        key,
                        kin,
                        poses,
                        mass: None,
                    });
                    c.next = 1 - i;
                    i
                }
            };
            let tp = c.slots[slot].as_mut().expect("filled above");
            if mass && tp.mass.is_none() {
                let parts = self.config.vehicle.mass_model().parts(&tp.poses);
                let sys = SystemMass::of(&parts);
                tp.mass = Some(TimeMass {
                    parts,
                    sys,
                    mass_matrix: mass_matrix(&sys),
                });
            }
            slot
        };
        std::cell::Ref::map(self.times.borrow(), |c| {
            c.slots[slot].as_ref().expect("filled above")
        })
    }
}
