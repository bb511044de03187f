//! Cost of the strip theory: one force evaluation (`StripTheory::evaluate`, both wings, 20
//! strips each) and one wind-tunnel cycle (`WindTunnel::run`, RK4 at the figures' steps per
//! cycle), with two baselines measured in the same run:
//!
//! - the same evaluation with 40 strips: the ratio t(40)/t(20) near 2 says the cost is the
//!   strip loop, with little fixed overhead per call (kinematics of the two wing poses);
//! - 4·steps + 1 single evaluations, the force calls one RK4 cycle makes: the ratio
//!   t(cycle) / ((4·steps + 1)·t(eval)) above 1 is the integrator's own overhead (state
//!   updates, storing loads and coefficients, allocation of the result).
//!
//! Each figure is the median over many samples after a warm-up; the spread is the
//! interquartile range and the min–max, relative to the median. Run on a quiet machine: the
//! medians resist background load, the max does not.
//!
//! Run: `cargo run --release --example bench_strip`

#[path = "support/case.rs"]
mod case;

use animalopter::aero::polar::SectionModel;
use animalopter::aero::strip::{StripParams, StripTheory, WindTunnel};
use animalopter::aero::BodyMotion;
use animalopter::kinematics::WingKinematics;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Samples per measurement (odd, for a plain median).
const SAMPLES: usize = 41;
/// Warm-up before sampling (caches, branch predictors, CPU clock).
const WARM_UP: Duration = Duration::from_millis(300);
/// Target duration of one sample: long against the clock's resolution.
const SAMPLE_TIME: Duration = Duration::from_millis(10);

/// Median and spread of the time per call of `f` (ns).
struct Timing {
    median: f64,
    q1: f64,
    q3: f64,
    min: f64,
    max: f64,
}

impl Timing {
    fn spread(&self) -> String {
        let rel = |x: f64| 100.0 * (x / self.median - 1.0);
        format!(
            "IQR {:+.1}..{:+.1} %, min..max {:+.1}..{:+.1} %",
            rel(self.q1),
            rel(self.q3),
            rel(self.min),
            rel(self.max)
        )
    }
}

/// Times each of `fs` per call: warm-up, then samples of about [`SAMPLE_TIME`] each, taken
/// in turn (round-robin) so that background load on this shared machine hits every variant
/// alike and the ratios stay fair.
fn time_interleaved(fs: &mut [&mut dyn FnMut()]) -> Vec<Timing> {
    let batches: Vec<u64> = fs
        .iter_mut()
        .map(|f| {
            let start = Instant::now();
            let mut calls = 0u64;
            while start.elapsed() < WARM_UP {
                f();
                calls += 1;
            }
            let per_call = WARM_UP.as_secs_f64() / calls as f64;
            ((SAMPLE_TIME.as_secs_f64() / per_call) as u64).max(1)
        })
        .collect();
    let mut ns = vec![Vec::with_capacity(SAMPLES); fs.len()];
    for _ in 0..SAMPLES {
        for ((f, &batch), ns) in fs.iter_mut().zip(&batches).zip(&mut ns) {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            ns.push(t.elapsed().as_nanos() as f64 / batch as f64);
        }
    }
    ns.into_iter()
        .map(|mut ns| {
            ns.sort_by(f64::total_cmp);
            let q = |p: f64| ns[((SAMPLES - 1) as f64 * p).round() as usize];
            Timing {
                median: q(0.5),
                q1: q(0.25),
                q3: q(0.75),
                min: ns[0],
                max: ns[SAMPLES - 1],
            }
        })
        .collect()
}

/// A closure calling `StripTheory::evaluate` with `strips` strips per wing, viscous Clark Y,
/// at 8 m/s, walking through the cycle so the timing averages over the stroke (stall or not).
fn evaluation(kin: WingKinematics<f64>, strips: usize) -> Result<impl FnMut(), String> {
    let mut p = StripParams::new(&kin.wing(), SectionModel::clark_y()?);
    p.count = strips;
    let theory = StripTheory::new(p)?;
    let body = BodyMotion::wind_tunnel(8.0, 0.0);
    let states = theory.initial_states(0.0, &kin, &body);
    let mut dstates = vec![0.0; theory.n_states()];
    let period = kin.period();
    let mut k = 0u32;
    Ok(move || {
        k = (k + 1) % 97;
        let t = black_box(period * k as f64 / 97.0);
        let loads = theory.evaluate(t, black_box(&kin), &body, black_box(&states), &mut dstates);
        black_box((loads, &mut dstates));
    })
}

fn main() -> Result<(), String> {
    let kin = WingKinematics {
        feather_amplitude: 10f64.to_radians(),
        ..WingKinematics::paper()
    };
    println!("strip theory, viscous Clark Y, 8 m/s, feathering 10 deg; {SAMPLES} samples each");
    let wt = WindTunnel {
        theory: StripTheory::new(StripParams::new(&kin.wing(), SectionModel::clark_y()?))?,
        kin,
        v0: 8.0,
        alpha0: 0.0,
    };
    let steps = case::STEPS_PER_CYCLE;
    let mut cycle = || {
        black_box(black_box(&wt).run(1, steps));
    };
    let (mut e20, mut e40) = (evaluation(kin, 20)?, evaluation(kin, 40)?);
    let t = time_interleaved(&mut [&mut e20, &mut e40, &mut cycle]);
    let (e20, e40, cyc) = (&t[0], &t[1], &t[2]);

    println!(
        "evaluate, 20 strips/wing:  {:9.0} ns/eval   ({})",
        e20.median,
        e20.spread()
    );
    println!(
        "evaluate, 40 strips/wing:  {:9.0} ns/eval   ({})",
        e40.median,
        e40.spread()
    );
    println!(
        "  ratio 40/20 strips = {:.2} (min/min {:.2}; 2 = all cost in the strip loop); \
         {:.0} ns per strip incl. fixed cost",
        e40.median / e20.median,
        e40.min / e20.min,
        e20.median / 40.0
    );
    println!(
        "wind-tunnel cycle, RK4, {steps} steps: {:9.1} µs/cycle ({})",
        cyc.median / 1e3,
        cyc.spread()
    );
    let calls = (4 * steps + 1) as f64;
    println!(
        "  ratio cycle / ({} evaluations) = {:.2} (min/min {:.2}; 1 = integrator overhead \
         negligible); {:.0} cycles per second = {:.0}x real time at 5 Hz",
        4 * steps + 1,
        cyc.median / (calls * e20.median),
        cyc.min / (calls * e20.min),
        1e9 / cyc.median,
        1e9 / cyc.median / kin.frequency
    );
    Ok(())
}
