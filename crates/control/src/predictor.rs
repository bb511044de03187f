//! Compensation of the cycle average's delay.
//!
//! The moving average over one flapping period T removes the ripple but returns, for slow
//! signals, the state of T/2 ago: `x̄(t) = x(t − T/2) + O(T² ẍ / 24)`. The NID law cancels
//! the vehicle's own fast pitch dynamics (the short period of a light MAV is close to the
//! flapping frequency), and a delay of T/2 in that cancellation destabilizes the loop. Since
//! the controller knows the controls it applied, it predicts the present state by integrating
//! its model over the last T/2 from x̄ with that control history (a Smith-type predictor).

use super::affine::{rk4_step, ControlAffine};
use super::ring::Ring;
use super::ripple_filter::{inline_sample, MAX_CHANNELS};
use nalgebra::SVector;

/// The controls applied over the recent past, newest first, as (duration, control).
#[derive(Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControlHistory {
    samples: Ring<(f64, [f64; MAX_CHANNELS])>,
}

impl Clone for ControlHistory {
    fn clone(&self) -> Self {
        Self {
            samples: self.samples.clone(),
        }
    }

    /// Into the buffer of `self` (no allocation once it is large enough).
    fn clone_from(&mut self, source: &Self) {
        self.samples.clone_from(&source.samples);
    }
}

impl ControlHistory {
    /// Record that `u` was applied for the last `duration` seconds, keeping `horizon` seconds.
    pub fn push(&mut self, duration: f64, u: &[f64], horizon: f64) {
        if duration > 0.0 {
            // A held control (the autopilot's zero-order hold between updates) extends its
            // sample: the history then has one entry per control update, not per call.
            match self.samples.front_mut() {
                Some(front) if front.1[..u.len()] == *u => front.0 += duration,
                _ => self.samples.push_front(inline_sample(duration, u)),
            }
        }
        let mut total: f64 = self.samples.iter().map(|s| s.0).sum();
        while let Some(oldest) = self.samples.back() {
            if total - oldest.0 >= horizon {
                total -= oldest.0;
                self.samples.pop_back();
            } else {
                break;
            }
        }
    }

    /// Forget the past.
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// Integrate `system` from `x_past`, the state `horizon` seconds ago, to now with the
    /// recorded controls (RK4, steps no longer than `max_step`). Where the history is shorter
    /// than the horizon (start-up) only the recorded part is integrated.
    pub fn predict<S, const N: usize, const M: usize, const P: usize>(
        &self,
        system: &S,
        x_past: &SVector<f64, N>,
        horizon: f64,
        max_step: f64,
    ) -> SVector<f64, N>
    where
        S: ControlAffine<N, M, P>,
    {
        let mut x = *x_past;
        let mut remaining = horizon;
        // Oldest part of the window first: skip what lies before `now − horizon`.
        let total: f64 = self.samples.iter().map(|s| s.0).sum();
        let mut skip = (total - horizon).max(0.0);
        // Samples shorter than `max_step` are merged into chunks with their duration-weighted
        // mean control (the model is affine in u, so this is the chunk's mean forcing, exact
        // to O(max_step²)); this bounds the cost at horizon/max_step RK4 steps whatever the
        // communication step.
        let mut chunk_t = 0.0;
        let mut chunk_u = SVector::<f64, M>::zeros();
        let flush = |x: &mut SVector<f64, N>, t: &mut f64, u: &mut SVector<f64, M>| {
            if *t > 0.0 {
                let mean = *u / *t;
                let n = (*t / max_step * (1.0 - 1e-12)).ceil().max(1.0) as usize;
                for _ in 0..n {
                    *x = rk4_step(system, x, &mean, *t / n as f64);
                }
            }
            *t = 0.0;
            *u = SVector::zeros();
        };
        for (duration, u) in self.samples.iter().rev() {
            let mut d = *duration;
            if skip > 0.0 {
                let cut = skip.min(d);
                d -= cut;
                skip -= cut;
            }
            let d = d.min(remaining);
            if d <= 0.0 {
                continue;
            }
            remaining -= d;
            if chunk_t + d > max_step * (1.0 + 1e-12) {
                flush(&mut x, &mut chunk_t, &mut chunk_u);
            }
            chunk_t += d;
            chunk_u += SVector::<f64, M>::from_fn(|j, _| u[j]) * d;
        }
        flush(&mut x, &mut chunk_t, &mut chunk_u);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::super::longitudinal::LongitudinalModel;
    use super::*;

    /// Replaying the recorded controls from the state `horizon` ago reproduces the present
    /// state of the same model (same RK4 steps: to rounding), also when the history holds
    /// more than the horizon and the horizon cuts a sample.
    #[test]
    fn prediction_replays_the_recorded_controls() {
        let m = LongitudinalModel::placeholder();
        let (x_trim, u_trim) = m.trim(8.0, 10.0).unwrap();
        let mut x = x_trim;
        x[3] = 0.2;
        let mut hist = ControlHistory::default();
        let dt = 0.01;
        let mut states = vec![x];
        for k in 0..40 {
            let u = u_trim
                + SVector::from([0.02 * (k as f64 * 0.3).sin(), 0.01 * (k as f64 * 0.5).cos()]);
            x = rk4_step(&m, &x, &u, dt);
            states.push(x);
            hist.push(dt, u.as_slice(), 0.1);
        }
        // 10 samples of 0.01 s in the horizon 0.1 s: replay from the state 10 steps back.
        let pred = hist.predict::<_, 5, 2, 2>(&m, &states[30], 0.1, 0.01);
        assert!((pred - x).amax() < 1e-12, "{}", pred - x);
    }

    /// The prediction's step against a fine one (0.1 ms RK4, exact zero-order hold) over the
    /// autopilot's horizon (half a 10 Hz cycle) with controls held for 5 ms each, from a state
    /// off the trim with the placeholder's fast pitch dynamics (short period ≈ 22 rad/s, pitch
    /// damping ≈ 40 1/s): the error of the prediction step, relative to the state's change over
    /// the horizon (what the prediction adds to x̄), printed for 5 and 10 ms. The autopilot's
    /// 5 ms must stay below 1 %; 10 ms, which would halve the cost, merges two held controls
    /// into their mean and is off by more than the change itself, so it is printed, not
    /// asserted.
    #[test]
    fn prediction_step_error() {
        let m = LongitudinalModel::placeholder();
        let (x_trim, u_trim) = m.trim(8.0, 10.0).unwrap();
        let mut x0 = x_trim;
        x0[3] = 0.3;
        x0[1] += 0.02;
        let mut hist = ControlHistory::default();
        for k in 0..10 {
            let u = u_trim
                + SVector::from([0.03 * (k as f64 * 0.7).sin(), 0.02 * (k as f64 * 0.9).cos()]);
            hist.push(0.005, u.as_slice(), 0.05);
        }
        let fine = hist.predict::<_, 5, 2, 2>(&m, &x0, 0.05, 1e-4);
        let change = (fine - x0).abs();
        for step in [0.005, 0.01] {
            let p = hist.predict::<_, 5, 2, 2>(&m, &x0, 0.05, step);
            let rel = (p - fine).abs().component_div(&change).max();
            println!("prediction step {step} s: largest error / change {rel:.2e}");
            if step == 0.005 {
                assert!(rel < 1e-2, "{step}: {rel}");
            }
        }
    }
}
