"""The closed loop (plant + NID controller) in four masters, and the closed-loop requirements.

Masters: the Rust master (examples/closed_loop.rs, rust-fmi), fmpy's FMU2Slave with the same
coupling, fmpy's SSP simulator on examples/ssp/SystemStructure.ssd, and a container FMU made by
fmu_manipulation_toolbox's fmucontainer, simulated by fmpy.

Tolerances:
- fmpy FMU2Slave vs Rust: the same calls in the same order on the same binaries; the FMUs are deterministic,
  so the trajectories must be bitwise equal (tolerance 0).
- SSP and container vs Rust: those masters couple by Jacobi steps (each FMU gets the other's outputs of the
  previous communication point; fmpy's SSP connectors also start at 0 and pass the commands one step late; the
  SSP run's plant starts at the controller's first controls through the parameter set, closed_loop.py:
  ssp_parameters, without which its initial state differs by O(1), docs/closed-loop.md "The SSP run"),
  the Rust master exchanges in feedthrough order. All are first-order consistent in the communication step h,
  so they differ by the coupling's O(h) error, in the plant states pointwise and in the controls' running
  integral (pointwise, a one-step shift of a control's jump at a command step is O(1)). The tests check that
  error for what it is: halving h about halves it (ratio <= 0.6; first order gives 0.5), and for the
  controls' integrals it is at most 5 one-step shifts of a full-size control. Differences at rounding level
  (1e-9 of scale) pass as equal. The Rust master's own ordered-vs-Jacobi difference is printed for scale.
- Container vs the Rust master's Jacobi coupling: the same coupling and, with the plant re-initialized at
  t = 0 (closed_loop.py: container_description), the same initialization: equal to rounding (1e-12 of scale).
"""

import math

import numpy as np
import pytest

import closed_loop as cl

# 8 s, V_ref step at 3 s, altitude step at 5 s, at communication steps of 2 ms and (HALF) 1 ms. Both are
# whole multiples of the plant's internal step (T/100 = 1 ms at 10 Hz flapping), so the plant integrates on
# the same grid in both runs and what changes from one to the other is the coupling's error alone, which must
# then halve. At 1 ms and 0.5 ms (the plant's grid steps split in two at 0.5 ms) all channels but one halve
# (ratios 0.33-0.50) and the integral of featherAmplitude does not (6.3e-4 -> 7.7e-4, 1.23), with the plant
# alone changing by 2e-7 relative between the two grids (tests/flight.rs, communication steps): docs/closed-loop.md.
SCENARIO = cl.Scenario(h=0.002)
CHANNELS = ["V", "alpha", "theta", "q", "altitude", "featherAmplitude", "tailDeflection"]


HALF = cl.Scenario(h=SCENARIO.h / 2)


def as_columns(columns, rows):
    data = np.array(rows)
    return {c: data[:, j] for j, c in enumerate(columns)}


@pytest.fixture(scope="module")
def rust(tmp_path_factory):
    """The Rust master on SCENARIO and on HALF (step h/2), couplings ordered and Jacobi."""
    return {
        "ordered": as_columns(*cl.run_rust(SCENARIO, tmp_path_factory.mktemp("ordered"), "ordered")),
        "jacobi": as_columns(*cl.run_rust(SCENARIO, tmp_path_factory.mktemp("jacobi"), "jacobi")),
        "half": as_columns(*cl.run_rust(HALF, tmp_path_factory.mktemp("half"), "ordered")),
        "jacobi_half": as_columns(*cl.run_rust(HALF, tmp_path_factory.mktemp("jacobi_half"), "jacobi")),
    }


def measure(run, channel, h, index=None):
    """What is compared: the plant's states pointwise; the controls by their running integral (rad s),
    because a control is discontinuous at the command steps, where a one-step shift of a jump is O(1)
    pointwise, while what the plant integrates, the integral, differs by O(h)."""
    x = run[channel] if index is None else run[channel][index]
    return np.cumsum(x) * h if channel in cl.CONTROLS else x


def differences(reference, other, other_time, h):
    """max |other − reference| per channel, `reference` (a Rust run at step h) sampled at `other_time`."""
    index = np.rint(other_time / h).astype(int)
    assert np.all(np.abs(reference["time"][index] - other_time) < 1e-9 * (1 + other_time)), "time grids differ"
    return {ch: np.max(np.abs(measure(other, ch, h) - measure(reference, ch, h, index))) for ch in CHANNELS}


def assert_first_order(label, rust, coarse, fine):
    """`coarse`, `fine`: differences to the Rust master at h and h/2. Both masters are first-order consistent
    in h, so their difference is the coupling error c·h + O(h²): halving h must (about) halve it. A channel
    whose difference is at rounding level (1e-9 of its scale, e.g. a plant that does not move) passes as
    equal. For a control's integral, the coarse difference must also be what a few one-step shifts of a
    full-size control make: at most 5·h·(max |u| + range of u) (the other master's start-up and the two
    commands arrive a step apart from the Rust master's)."""
    lines, failed = [], []
    for ch in CHANNELS:
        scale = 1.0 + np.max(np.abs(measure(rust["ordered"], ch, SCENARIO.h)))
        floor = 1e-9 * scale
        own = np.max(np.abs(measure(rust["ordered"], ch, SCENARIO.h) - measure(rust["jacobi"], ch, SCENARIO.h)))
        u = rust["ordered"][ch]
        bound = 5 * SCENARIO.h * (np.max(np.abs(u)) + np.ptp(u)) if ch in cl.CONTROLS else np.inf
        ok = coarse[ch] <= floor or (fine[ch] <= 0.6 * coarse[ch] + floor and coarse[ch] <= bound)
        what = f"integral of {ch}" if ch in cl.CONTROLS else ch
        lines.append(f"{what}: diff {coarse[ch]:.3e} at h, {fine[ch]:.3e} at h/2 "
                     f"(ratio {fine[ch] / coarse[ch] if coarse[ch] > 0 else float('nan'):.3f}); "
                     f"Rust ordered vs Jacobi {own:.3e}")
        if not ok:
            failed.append(what)
    print(f"{label} vs Rust master:\n  " + "\n  ".join(lines))
    assert not failed, f"{label}: {failed}\n" + "\n".join(lines)


def test_fmpy_master_reproduces_the_rust_master_bitwise(rust):
    columns, rows = cl.fly_fmpy(SCENARIO)
    mine = np.array(rows)
    for j, c in enumerate(columns):
        theirs = rust["ordered"][c]
        assert mine.shape[0] == theirs.shape[0]
        mismatch = np.flatnonzero(mine[:, j] != theirs)
        assert mismatch.size == 0, f"{c}: first difference at t = {mine[mismatch[0], 0]}"


def ssp_run(sc, ssp):
    result = cl.fly_ssp(sc, ssp)
    # fmpy records after each step: the row labelled t holds the values at t + h.
    t = result["time"] + sc.h
    keep = t <= sc.t_end + 1e-9
    other = {ch: result[("plant." if ch in cl.MEASURED else "controller.") + ch][keep] for ch in CHANNELS}
    return other, t[keep]


def test_ssp_runs_in_fmpy_and_matches_the_rust_master(rust, tmp_path):
    ssp = cl.build_ssp(tmp_path / "ClosedLoop.ssp", commands=True)
    coarse = differences(rust["ordered"], *ssp_run(SCENARIO, ssp), SCENARIO.h)
    fine = differences(rust["half"], *ssp_run(HALF, ssp), HALF.h)
    assert_first_order("SSP (fmpy.ssp.simulate_ssp)", rust, coarse, fine)


def test_ssp_run_is_the_jacobi_master_with_three_start_up_quirks(rust, tmp_path):
    """What the SSP comparison stands on: fmpy's simulate_ssp is, to the bit, the loop `cl.emulate_ssp`
    (0.5 s), and that loop without its quirks (connectors starting at 0, commands one step late, a running-sum
    clock: one-step events, O(h) each) is, to the bit, the Rust master's Jacobi coupling (8 s). Same binaries,
    same calls: tolerance 0. If a new fmpy changes its loop, the first part fails and docs/closed-loop.md
    ("The SSP run") must be revisited."""
    short = cl.Scenario(t_end=0.5)
    ssp, t = ssp_run(short, cl.build_ssp(tmp_path / "ClosedLoop.ssp", commands=True))
    emulated, te = cl.emulate_ssp(short)
    assert np.array_equal(t, np.array(te)[:len(t)])
    for ch in CHANNELS:
        assert np.array_equal(ssp[ch], np.array(emulated[ch])[:len(t)]), f"SSP vs emulation: {ch}"
    jacobi, tj = cl.emulate_ssp(SCENARIO, quirks=())
    index = np.rint(np.array(tj) / SCENARIO.h).astype(int)
    for ch in CHANNELS:
        mismatch = np.flatnonzero(np.array(jacobi[ch]) != rust["jacobi"][ch][index])
        assert mismatch.size == 0, f"emulation without quirks vs Rust Jacobi: {ch} first differs at {tj[mismatch[0]]}"


def test_shipped_ssp_flies_level_with_no_inputs(tmp_path):
    """The shipped SSD (`python tests/python/closed_loop.py ssp`) flown as it is by simulate_ssp for 5 s, no
    inputs, no parameter set: the commands hold their start values, the trim (V_ref = V0, altitude_ref =
    altitude0), so the loop holds level flight. With the commands at 0 (connected, no input: build_ssp(commands=True))
    the cycle-mean V falls by 7.0 m/s and the altitude by 2.3 m in these 5 s.

    At h = 1 ms (the FMUs' default step) the cycle means must stay within 0.1 m/s and 0.05 m of the commands
    from 0.1 s on (the first cycle mean). V_ref = V0 is the periodic trim's airspeed at t = 0, 0.023 m/s below
    its cycle mean (10 m/s), so the loop first moves the mean by that much; with the SSP's zero connectors over
    the first step the largest error seen is 0.054 m/s, and 0.013 m in altitude (the closed-loop requirements
    are 0.05 m/s after settling and 0.1 m). At simulate_ssp's default step (stop_time/100 = 50 ms: two samples
    per flapping period, aliasing the 10 Hz ripple, the control held 50 ms, Jacobi delay 50 ms) level flight
    holds only coarsely: 0.2 m/s and 1 m (seen: 0.09 m/s, 0.67 m), against 6.8 m/s and 2.4 m with the
    commands at 0."""
    from fmpy.ssp.simulation import simulate_ssp
    ssp = cl.build_ssp(tmp_path / "ClosedLoop.ssp")
    defaults = cl.plant_defaults()
    f = flap_frequency()
    for step, bound_v, bound_h in [(1e-3, 0.1, 0.05), (None, 0.2, 1.0)]:
        result = simulate_ssp(str(ssp), stop_time=5.0, step_size=step)
        run = {"time": result["time"], "V": result["plant.V"], "altitude": result["plant.altitude"]}
        t = run["time"] + (run["time"][1] - run["time"][0])  # values after the step at `time`
        window = t >= 1.0 / f
        ev = np.max(np.abs(cycle_mean(run, "V", f)[window] - defaults["V0"]))
        eh = np.max(np.abs(cycle_mean(run, "altitude", f)[window] - defaults["altitude0"]))
        print(f"shipped SSP, no inputs, step {step or 'default'}: cycle-mean errors V {ev:.4f} m/s, "
              f"altitude {eh:.4f} m")
        assert ev <= bound_v and eh <= bound_h, (step, ev, eh)


def test_turbulence_ssp_flies_the_three_fmus(tmp_path):
    """Turbulence.ssd (`python tests/python/closed_loop.py turbulence`) in fmpy's simulate_ssp for 3 s at 1 ms,
    light turbulence: the plant takes the Atmosphere's wind and the Atmosphere the plant's track. Everything
    stays finite; the wind varies (its standard deviation above 0.1 m/s in each component), and the airspeed's
    standard deviation is over 3 times the still-air loop's (the shipped SSP, same steps); the same seed gives
    the same flight, another seed another."""
    from fmpy.ssp.simulation import simulate_ssp
    ssp = cl.build_turbulence_ssp(tmp_path / "ClosedLoopTurbulence.ssp")
    run = lambda seed: simulate_ssp(str(ssp), stop_time=3.0, step_size=1e-3,
                                    parameter_set=cl.turbulence_parameters("light", seed))
    windy, again, other = run(1), run(1), run(2)
    still = simulate_ssp(str(cl.build_ssp(tmp_path / "ClosedLoop.ssp")), stop_time=3.0, step_size=1e-3)
    for name in windy.dtype.names:
        assert np.all(np.isfinite(windy[name])), name
    for c in ["north", "east", "down"]:
        assert np.std(windy[f"atmosphere.wind.{c}"]) > 0.1, c
        assert np.std(windy[f"plant.wind.{c}"]) > 0.1, c
    ratio = np.std(windy["plant.V"]) / np.std(still["plant.V"])
    print(f"turbulence SSP: std V {np.std(windy['plant.V']):.4f} m/s against {np.std(still['plant.V']):.4f} "
          f"in still air ({ratio:.1f}x)")
    assert ratio > 3.0
    assert np.array_equal(windy["plant.V"], again["plant.V"])
    assert not np.array_equal(windy["plant.V"], other["plant.V"])


def container_run(sc, workdir):
    container, _ = cl.build_container(sc, workdir)
    result = cl.fly_container(sc, container)
    other = {ch: result[("plant." if ch in cl.MEASURED else "controller.") + ch] for ch in CHANNELS}
    return other, result["time"]


@pytest.fixture(scope="module")
def container(tmp_path_factory):
    """The container FMU's runs on SCENARIO and HALF, as (channels, time)."""
    return {"h": container_run(SCENARIO, tmp_path_factory.mktemp("container_h")),
            "h2": container_run(HALF, tmp_path_factory.mktemp("container_h2"))}


def test_container_fmu_reproduces_the_rust_jacobi_master(rust, container):
    """The container couples by Jacobi steps and, with the plant re-initialized at t = 0 (closed_loop.py:
    container_description), initializes as the Rust master does: it must give the Rust master's Jacobi
    trajectories. Same binaries and the same calls, but not bit for bit: the container computes its own
    communication points and fmpy interpolates the command inputs, so rounding may differ (seen: <= 9e-15
    absolute, from t = 2.4 s on); 1e-12 of a channel's scale is rounding, while the first step of a
    different initialization shows up at 1e-4 (V 1.2e-3 m/s after 1 ms with the plant initialized at zero
    controls)."""
    for label, key, h in [("h", "jacobi", SCENARIO.h), ("h2", "jacobi_half", HALF.h)]:
        other, time = container[label]
        index = np.rint(time / h).astype(int)
        assert np.all(np.abs(rust[key]["time"][index] - time) < 1e-9 * (1 + time)), "time grids differ"
        for ch in CHANNELS:
            theirs = rust[key][ch][index]
            diff = np.max(np.abs(other[ch] - theirs))
            print(f"container vs Rust Jacobi at {label}: {ch} max diff {diff:.2e}")
            assert diff <= 1e-12 * (1 + np.max(np.abs(theirs))), f"{ch} at {label}: {diff:.3e}"


def test_container_fmu_runs_in_fmpy_and_matches_the_rust_master(rust, container):
    coarse = differences(rust["ordered"], *container["h"], SCENARIO.h)
    fine = differences(rust["half"], *container["h2"], HALF.h)
    assert_first_order("container FMU (fmucontainer)", rust, coarse, fine)


# --- closed-loop requirements on the real plant -----------------------------------------------------------

def flight_physics_or_skip(run):
    """Skips (visibly) if the Animalopter FMU holds its state: the requirements below are about flight, and a
    plant that does not move would make them meaningless."""
    v, h = run["V"], run["altitude"]
    if np.all(v == v[0]) and np.all(h == h[0]):
        pytest.skip("the Animalopter FMU is still the placeholder without flight physics (state held)")


def cycle_mean(run, channel, frequency):
    """Moving mean of `channel` over one flapping period (the cycle mean the requirements speak of)."""
    n = max(1, round(1.0 / (frequency * (run["time"][1] - run["time"][0]))))
    x = run[channel]
    c = np.cumsum(np.insert(x, 0, 0.0))
    mean = np.full_like(x, np.nan)
    mean[n - 1:] = (c[n:] - c[:-n]) / n
    return mean


def flap_frequency():
    from fmpy import read_model_description
    md = read_model_description(str(cl.fmu_path("Animalopter")))
    return float(next(v.start for v in md.modelVariables if v.name == "flap.frequency"))


def controller_limits():
    from fmpy import read_model_description
    md = read_model_description(str(cl.fmu_path("NidController")))
    s = {v.name: float(v.start) for v in md.modelVariables if v.type == "Real" and v.start is not None}
    return (s["limit.featherAmplitudeMin"], s["limit.featherAmplitudeMax"],
            s["limit.tailDeflectionMin"], s["limit.tailDeflectionMax"])


PAPER = cl.Scenario(t_end=25.0, v_step=(5.0, 0.5), altitude_step=(12.0, 2.0))


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    columns, rows = cl.run_rust(PAPER, tmp_path_factory.mktemp("paper"))
    data = np.array(rows)
    return {c: data[:, j] for j, c in enumerate(columns)}


def test_controls_stay_within_the_limits(paper_run):
    lo_f, hi_f, lo_t, hi_t = controller_limits()
    f, d = paper_run["featherAmplitude"], paper_run["tailDeflection"]
    assert np.all(np.isfinite(f)) and np.all(np.isfinite(d))
    assert f.min() >= lo_f and f.max() <= hi_f, (f.min(), f.max())
    assert d.min() >= lo_t and d.max() <= hi_t, (d.min(), d.max())


def test_settles_to_level_flight_from_the_perturbed_start(paper_run):
    flight_physics_or_skip(paper_run)
    f = flap_frequency()
    t, v = paper_run["time"], cycle_mean(paper_run, "V", f)
    before_step = (t > PAPER.v_step[0] - 1.0) & (t < PAPER.v_step[0])
    err = np.max(np.abs(v[before_step] - paper_run["V_ref"][before_step]))
    print(f"cycle-mean airspeed error in the second before the V_ref step: {err:.4f} m/s")
    assert err < 0.05


def test_airspeed_step_is_tracked_within_3_s(paper_run):
    flight_physics_or_skip(paper_run)
    f = flap_frequency()
    t, v = paper_run["time"], cycle_mean(paper_run, "V", f)
    after = (t >= PAPER.v_step[0] + 3.0) & (t < PAPER.altitude_step[0])
    err = np.max(np.abs(v[after] - paper_run["V_ref"][after]))
    print(f"cycle-mean airspeed error from 3 s after the +0.5 m/s step: {err:.4f} m/s")
    assert err <= 0.05


def test_altitude_is_held_within_0_1_m_over_20_s():
    sc = cl.Scenario(t_end=24.0, dv0=0.0, dalpha0=0.0, v_step=(1e9, 0.0), altitude_step=(1e9, 0.0))
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        columns, rows = cl.run_rust(sc, d)
    data = np.array(rows)
    run = {c: data[:, j] for j, c in enumerate(columns)}
    flight_physics_or_skip(run)
    f = flap_frequency()
    t, h = run["time"], cycle_mean(run, "altitude", f)
    window = t >= 4.0  # 20 s after a 4 s start-up from the trim
    err = np.max(np.abs(h[window] - run["altitude_ref"][window]))
    print(f"cycle-mean altitude error over the last 20 s: {err:.4f} m")
    assert err <= 0.1


def test_converges_with_a_plant_20_percent_heavier_than_the_controller_model(tmp_path):
    from fmpy import read_model_description
    md = read_model_description(str(cl.fmu_path("Animalopter")))
    mass = float(next(v.start for v in md.modelVariables if v.name == "body.mass"))
    sc = cl.Scenario(t_end=25.0, v_step=(5.0, 0.5), altitude_step=(12.0, 2.0),
                     plant_params={"body.mass": 1.2 * mass})
    columns, rows = cl.run_rust(sc, tmp_path)
    data = np.array(rows)
    run = {c: data[:, j] for j, c in enumerate(columns)}
    flight_physics_or_skip(run)
    f = flap_frequency()
    t = run["time"]
    v, h = cycle_mean(run, "V", f), cycle_mean(run, "altitude", f)
    end = t >= sc.t_end - 3.0
    ev = np.max(np.abs(v[end] - run["V_ref"][end]))
    eh = np.max(np.abs(h[end] - run["altitude_ref"][end]))
    print(f"plant body.mass +20 %: cycle-mean errors over the last 3 s: V {ev:.4f} m/s, altitude {eh:.4f} m")
    assert ev <= 0.05 and eh <= 0.1
