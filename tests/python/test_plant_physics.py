"""The plant's physics through the FMU, as a user of fmpy would run it.

- Wind tunnel: the paper's case (5 Hz, +-20 deg flapping, 10 deg mean feathering) at 8, 12, 14
  and 16 m/s runs to the end with finite outputs, and CL_mean (the mean over the last complete flapping
  cycle) has become periodic: its change from one cycle to the next is below 0.5 % after the first
  cycles. The strip theory's lag states start in equilibrium with the flow (FlightSim's warm-up), so
  what is left is the decay of the slowest lag state; the criterion is 0.5 %.
- Free flight: the default experiment (the trimmed default vehicle) gives finite outputs that
  oscillate with the flapping frequency around a steady mean (periodic-looking: the cycle means of V and
  theta move by less than 1 % over the run), and the results do not depend on the communication step
  beyond the integrator's tolerance: 1 ms and 10 ms steps both land on the 0.5 ms internal grid, so the
  states at the common points agree to rounding (1e-9 relative is asked; FlightSim's docs explain why
  they are in fact bit-identical).
"""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import FMU_DIR

PLANT = FMU_DIR / "Animalopter.fmu"
DEG = math.pi / 180.0
PAPER = {"windTunnel": True, "flap.frequency": 5.0, "flap.amplitude": 20 * DEG, "alpha0": 0.0,
         "featherAmplitude": 0.0}
OUTPUTS = ["V", "alpha", "theta", "q", "altitude", "CL", "CD", "Cm", "CL_mean", "CD_mean", "Fx", "Fz", "My",
           "power", "flapAngle", "featherAngle"]


def plant():
    if not PLANT.is_file():
        pytest.fail(f"{PLANT} not found: build the FMUs with `cargo run --release -p fmu-build`")
    return str(PLANT)


@pytest.mark.parametrize("speed", [8.0, 12.0, 14.0, 16.0])
def test_wind_tunnel_runs_are_finite_and_periodic(speed):
    f = PAPER["flap.frequency"]
    cycles, h = 6, 1e-3
    r = simulate_fmu(plant(), start_values={**PAPER, "V0": speed}, stop_time=cycles / f, output_interval=h,
                     step_size=h, output=OUTPUTS)
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), f"{name} not finite at V = {speed}"
    # The body is held: V is the stream speed throughout.
    assert np.allclose(r["V"], speed, rtol=0, atol=1e-12)
    # CL_mean just after the ends of cycles 4, 5 and 6 (it is the mean of the last complete cycle).
    t = r["time"]
    means = [r["CL_mean"][np.searchsorted(t, k / f + 0.5 * h)] for k in (4, 5)] + [r["CL_mean"][-1]]
    change = [abs(b - a) / abs(b) for a, b in zip(means, means[1:])]
    print(f"V = {speed}: CL_mean of cycles 4-6 {means}, cycle-to-cycle change {change}")
    assert max(change) < 5e-3
    # CL really oscillates over a cycle (the flapping is in the loads).
    last = t >= (cycles - 1) / f
    assert np.ptp(r["CL"][last]) > 0.1


def free_flight(h):
    return simulate_fmu(plant(), stop_time=2.0, output_interval=h, step_size=h, output=OUTPUTS)


def test_free_flight_default_experiment_is_finite_periodic_and_step_independent():
    fine, coarse = free_flight(1e-3), free_flight(1e-2)
    for name in OUTPUTS:
        assert np.all(np.isfinite(fine[name])), name
    # Periodic-looking: the flapping shows in q (10 Hz), while cycle means stay put.
    f = 10.0
    per_cycle = int(round(1 / (f * 1e-3)))
    for name in ["V", "theta"]:
        x = fine[name][1:]
        means = x[: len(x) // per_cycle * per_cycle].reshape(-1, per_cycle).mean(axis=1)
        drift = np.ptp(means) / abs(np.mean(means))
        print(f"{name}: cycle means {means.min():.5f}..{means.max():.5f}, relative spread {drift:.2e}")
        assert drift < 1e-2, name
    assert np.ptp(fine["q"]) > 1e-3
    # Communication-step independence at the common points (every 10 ms).
    index = np.rint(coarse["time"] / 1e-3).astype(int)
    assert np.allclose(fine["time"][index], coarse["time"], atol=1e-9)
    for name in ["V", "alpha", "theta", "q", "altitude"]:
        a, b = fine[name][index], coarse[name]
        scale = 1.0 + np.max(np.abs(a))
        assert np.max(np.abs(a - b)) <= 1e-9 * scale, f"{name}: {np.max(np.abs(a - b))}"
