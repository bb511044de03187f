//! Removing the flapping-frequency ripple from the measurements.
//!
//! The plant's outputs oscillate at the flapping frequency f and its harmonics, while the
//! controller's model is cycle-averaged. Two filters:
//! * **cycle average**: the moving average over one flapping period T = 1/f. Its transfer
//!   function has zeros at f, 2f, 3f, … so it removes the ripple completely for periodic
//!   flapping; its lag is T/2 (a pure delay for slow signals);
//! * **first order**: `τ ẏ = x − y`, discretized exactly for inputs held over each step,
//!   attenuating the ripple by ≈ 1/(2π f τ) at a lag τ.
//!
//! Both accept a variable step, since an FMU master may change the communication step.

use super::ring::Ring;

/// Which filter, with its time constant.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum RippleFilterKind {
    /// Pass the measurements through.
    None,
    /// First-order low pass with time constant τ (s).
    FirstOrder {
        /// τ (s).
        time_constant: f64,
    },
    /// Moving average over the last `period` seconds (set it to one flapping period 1/f).
    CycleAverage {
        /// Averaging window (s).
        period: f64,
    },
}

/// Most channels a [`RippleFilter`] or a [`super::predictor::ControlHistory`] carries. Samples
/// are stored inline in fixed arrays of this length, not in a `Vec` each: the controller FMU
/// copies the autopilot's state at every output calculation (its trial sample), and a heap
/// allocation per stored sample would dominate that copy. Five: the autopilot's measurements
/// (its control history has two), and no padding to copy.
pub const MAX_CHANNELS: usize = 5;

/// One stored sample: its duration (s) and its values (first `channels` entries used).
pub(crate) fn inline_sample(duration: f64, x: &[f64]) -> (f64, [f64; MAX_CHANNELS]) {
    let mut s = [0.0; MAX_CHANNELS];
    s[..x.len()].copy_from_slice(x);
    (duration, s)
}

/// A filter over a fixed number of channels; its state is serializable (FMU state).
#[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RippleFilter {
    kind: RippleFilterKind,
    /// First order: the output. Cycle average: unused.
    output: Vec<f64>,
    /// Cycle average: (duration, values) of the samples in the window, newest first.
    window: Ring<(f64, [f64; MAX_CHANNELS])>,
    /// Cycle average: Σ duration · values and Σ duration over `window`, kept as running sums
    /// (O(1) per sample instead of O(window)) and recomputed exactly once per window length
    /// of samples, so that their rounding cannot accumulate.
    sum: [f64; MAX_CHANNELS],
    total: f64,
    /// Samples since the exact recomputation.
    since_exact: usize,
    initialized: bool,
}

impl Clone for RippleFilter {
    fn clone(&self) -> Self {
        Self {
            kind: self.kind,
            output: self.output.clone(),
            window: self.window.clone(),
            sum: self.sum,
            total: self.total,
            since_exact: self.since_exact,
            initialized: self.initialized,
        }
    }

    /// Into the buffers of `self` (no allocation once they are large enough).
    fn clone_from(&mut self, source: &Self) {
        let Self {
            kind,
            output,
            window,
            sum,
            total,
            since_exact,
            initialized,
        } = source;
        self.kind = *kind;
        self.output.clone_from(output);
        self.window.clone_from(window);
        self.sum = *sum;
        self.total = *total;
        self.since_exact = *since_exact;
        self.initialized = *initialized;
    }
}

impl RippleFilter {
    /// A filter of `kind` over `channels` (at most [`MAX_CHANNELS`]) signals.
    pub fn new(kind: RippleFilterKind, channels: usize) -> Self {
        assert!(
            channels <= MAX_CHANNELS,
            "ripple filter: more than {MAX_CHANNELS} channels"
        );
        Self {
            kind,
            output: vec![0.0; channels],
            window: Ring::default(),
            sum: [0.0; MAX_CHANNELS],
            total: 0.0,
            since_exact: 0,
            initialized: false,
        }
    }

    /// The filter's kind.
    pub fn kind(&self) -> RippleFilterKind {
        self.kind
    }

    /// The delay the filter adds to slow signals (s): half the filled window for the cycle
    /// average (exact for ramps), 0 for the others (the first-order lag is not a delay).
    pub fn delay(&self) -> f64 {
        match self.kind {
            RippleFilterKind::CycleAverage { period } => 0.5 * self.total.min(period),
            _ => 0.0,
        }
    }

    /// Forget the past: the next sample initializes the filter (no start-up transient).
    pub fn reset(&mut self) {
        self.window.clear();
        self.resum();
        self.initialized = false;
    }

    /// The window's sums recomputed from its samples.
    fn resum(&mut self) {
        self.sum = [0.0; MAX_CHANNELS];
        self.total = 0.0;
        for (w, v) in self.window.iter() {
            self.total += w;
            for (a, b) in self.sum.iter_mut().zip(v) {
                *a += w * b;
            }
        }
        self.since_exact = 0;
    }

    /// Feed the sample `x` that holds for the `dt` seconds up to now; returns the filtered
    /// signals in `x`.
    pub fn update(&mut self, x: &mut [f64], dt: f64) {
        assert_eq!(
            x.len(),
            self.output.len(),
            "ripple filter: wrong channel count"
        );
        match self.kind {
            RippleFilterKind::None => {}
            RippleFilterKind::FirstOrder { time_constant } => {
                if !self.initialized {
                    self.output.copy_from_slice(x);
                    self.initialized = true;
                } else {
                    let a = 1.0 - (-dt / time_constant).exp();
                    for (y, xi) in self.output.iter_mut().zip(x.iter_mut()) {
                        *y += a * (*xi - *y);
                        *xi = *y;
                    }
                }
            }
            RippleFilterKind::CycleAverage { period } => {
                if !self.initialized {
                    self.initialized = true;
                    self.window.clear();
                    self.resum();
                }
                let n = x.len();
                let sample = inline_sample(dt.max(0.0), x);
                self.total += sample.0;
                for (a, b) in self.sum[..n].iter_mut().zip(&sample.1) {
                    *a += sample.0 * b;
                }
                self.window.push_front(sample);
                while let Some(&(w, v)) = self.window.back() {
                    if self.window.len() > 1 && self.total - w >= period {
                        self.total -= w;
                        for (a, b) in self.sum[..n].iter_mut().zip(&v) {
                            *a -= w * b;
                        }
                        self.window.pop_back();
                    } else {
                        break;
                    }
                }
                self.since_exact += 1;
                if self.since_exact >= self.window.len() {
                    self.resum();
                }
                let total = self.total;
                if total <= 0.0 {
                    return; // only zero-length samples: nothing to average yet
                }
                // The oldest sample counts only for the part inside the window.
                let span = total.min(period);
                let excess = total - span;
                let oldest = self.window.back().expect("a sample was pushed").1;
                for ((xi, si), oi) in x.iter_mut().zip(&self.sum).zip(&oldest) {
                    *xi = (si - excess * oi) / span;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A constant plus a 5 Hz ripple and its second harmonic, sampled 40 times per period:
    /// the one-period average of equally spaced samples of a harmonic of order < 40 is zero,
    /// so after the first period the output is the constant to rounding (1e-12).
    #[test]
    fn cycle_average_removes_the_flapping_ripple() {
        let f = 5.0;
        let dt = 1.0 / (40.0 * f);
        let mut filt = RippleFilter::new(RippleFilterKind::CycleAverage { period: 1.0 / f }, 2);
        for k in 0..400 {
            let t = k as f64 * dt;
            let ripple = 0.3 * (2.0 * PI * f * t + 0.4).sin() + 0.1 * (4.0 * PI * f * t).cos();
            let mut x = [2.0 + ripple, -1.0 + 2.0 * ripple];
            filt.update(&mut x, dt);
            if k >= 40 {
                assert!(
                    (x[0] - 2.0).abs() < 1e-12 && (x[1] + 1.0).abs() < 1e-12,
                    "{k}: {x:?}"
                );
            }
        }
    }

    /// A slow ramp through the average comes out delayed by half the window (exact for the
    /// rectangle rule on a ramp: the average of samples t−T+dt … t is the ramp at t − (T−dt)/2),
    /// also with steps that do not divide the window.
    #[test]
    fn cycle_average_delays_a_ramp_by_half_a_period() {
        let period = 0.2;
        let dt = 0.013;
        let mut filt = RippleFilter::new(RippleFilterKind::CycleAverage { period }, 1);
        for k in 1..200 {
            let t = k as f64 * dt;
            let mut x = [3.0 * t];
            filt.update(&mut x, dt);
            if t > period + dt {
                // Each sample stands for its interval (t_k − dt, t_k]; the window is (t − T, t].
                // Exact value: (1/T) Σ w_k · 3 t_k over the window.
                let mut expect = 0.0;
                let mut remaining = period;
                let mut j = k;
                while remaining > 1e-15 {
                    let w = remaining.min(dt);
                    expect += w * 3.0 * (j as f64 * dt) / period;
                    remaining -= w;
                    j -= 1;
                }
                assert!((x[0] - expect).abs() < 1e-12, "{t}: {} vs {expect}", x[0]);
                // and it is close to a half-period delay
                assert!((x[0] - 3.0 * (t - period / 2.0)).abs() < 3.0 * dt);
            }
        }
    }

    /// First order: step response 1 − exp(−t/τ) exactly at the samples, for variable steps.
    #[test]
    fn first_order_step_response() {
        let tau = 0.05;
        let mut filt = RippleFilter::new(RippleFilterKind::FirstOrder { time_constant: tau }, 1);
        let mut x = [0.0];
        filt.update(&mut x, 0.0);
        let mut t = 0.0;
        for k in 0..300 {
            let dt = if k % 2 == 0 { 1e-3 } else { 2.5e-3 };
            t += dt;
            let mut x = [1.0];
            filt.update(&mut x, dt);
            assert!((x[0] - (1.0 - (-t / tau).exp())).abs() < 1e-13);
        }
    }
}
