"""The sweep tool (python/animalopter_sweep, docs/sweeps.md) on a dask LocalCluster of 2 worker processes.

- Distribution changes nothing: a 12-point wind-tunnel grid on the cluster gives the same rows, float for
  float (tolerance 0: the FMUs are deterministic and every run starts from fmi2Reset or a fresh instance), as
  the same points run serially in this process. Each worker extracts the FMU once and instantiates it once for
  all its runs (counted by the workers' FmuCache), so runs reuse it by fmi2Reset; the serial run does the
  same, in another order, which is what makes the comparison a check of reset against fresh instances too.
- Failures are data: an out-of-range parameter (the FMU refuses it with fmi2Error), an unknown variable and a
  diverging flight (fmi2Discard: ground impact) are rows with status `failed` and the FMU's own message; the
  other points of the same sweeps complete, equal to their serial runs.
- The scenarios' numbers against independent ones: the wind tunnel's lift and thrust (computed here from Fx, Fz
  in wind axes) against the FMU's own CL_mean, CD_mean with tails and body drag off (same trapezoidal nodes, so
  to rounding: 1e-12 relative); the closed-loop trim at 10 m/s against the plant's start values, which are the
  periodic trim of the Rust shooting (Trim::periodic): 1e-3 rad on both controls, i.e. what a 0.03 m/s speed
  error would shift the feathering amplitude by (about 0.035 rad per m/s near 10 m/s, docs/flight.md), since the
  loop is asked to hold the speed to 0.05 m/s and the shooting's orbit is a cycle-mean 10 m/s; 16 m/s is past
  the envelope (the trim table ends at 14 m/s) and must come out untrimmed.
- What cannot work is refused before any point runs, in one line with exit status 2: a misspelt name (with the
  closest valid ones), an output, a variable the scenario sets itself, workers that cannot import the package
  (a LocalCluster whose workers' sys.path lacks python/). A sweep whose every point failed exits 1 with its
  most common error.
- The closed-loop scenario's last-cycle errors against the trapezoidal mean of the same flight's samples
  (same nodes: 1e-12), and its plot in the three shapes (map, line, no factor).
"""

import math
import os
import subprocess
import sys

import pytest

from conftest import FMU_DIR, REPO
from animalopter_sweep import Refused, design, master, results, runner, scenarios
from animalopter_sweep.__main__ import PROG, main
from animalopter_sweep.fmu import FmuCache
from animalopter_sweep.master import real_starts

DEG = math.pi / 180.0
# Coarse strips where the physics is not what is tested: the tests compare runs with runs.
WIND_TUNNEL = {"flap.amplitude": 20 * DEG, "alpha0": 0.05, "strip.count": 6}


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    for mid in runner.MODEL_IDENTIFIERS:
        if not (FMU_DIR / f"{mid}.fmu").is_file():
            pytest.fail(f"{FMU_DIR / mid}.fmu not found: build the FMUs with `cargo run --release -p fmu-build`")
    with runner.local_cluster(2) as cluster, distributed.Client(cluster) as c:
        runner.install(c, FMU_DIR)
        yield c


def plant_starts():
    from fmpy import read_model_description
    return real_starts(read_model_description(str(FMU_DIR / "Animalopter.fmu")))


def fresh_caches(client):
    """A new FmuCache on every worker (re-registering the plugin replaces it), so its counters start at 0."""
    runner.install(client, FMU_DIR)
    assert all(s == {"extractions": 0, "instantiations": 0} for s in runner.worker_stats(client).values())


def wind_tunnel_grid():
    return design.grid({"V0": [6.0, 10.0, 14.0], "flap.frequency": [4.0, 6.0], "featherAmplitude": [0.0, 0.2]},
                       WIND_TUNNEL)


def test_cluster_sweep_equals_serial_run_bitwise_and_extracts_once_per_worker(client):
    points = wind_tunnel_grid()
    assert len(points) == 12
    scenario = scenarios.WindTunnel(cycles=2)
    serial, serial_stats = runner.run_serial(points, scenario, FMU_DIR)
    fresh_caches(client)
    distributed = runner.run_dask(points, scenario, client, progress=False)
    stats = runner.worker_stats(client)

    assert [r["status"] for r in serial] == ["ok"] * 12, [r["error"] for r in serial]
    for a, b in zip(serial, distributed):
        assert a["index"] == b["index"] and a["values"] == b["values"]
        assert a["outputs"] == b["outputs"], (a["values"], a["outputs"], b["outputs"])  # bitwise: == on floats
    # The outputs depend on the point (so equality is not that of constants).
    assert len({r["outputs"]["thrust"] for r in serial}) == 12
    workers = {r["worker"] for r in distributed}
    print(f"points per worker: { {w: sum(r['worker'] == w for r in distributed) for w in workers} }; "
          f"caches {stats}; serial {serial_stats}")
    assert len(workers) == 2, "both worker processes ran points"
    # One unzip and one fmi2Instantiate per worker for all its runs; the other runs reused it by fmi2Reset.
    assert sorted(stats.values(), key=str) == [{"extractions": 1, "instantiations": 1}] * 2
    assert serial_stats == {"extractions": 1, "instantiations": 1}


def test_failed_points_are_recorded_with_the_fmus_message_and_the_others_complete(client, tmp_path):
    good = wind_tunnel_grid()[:3]
    points = [good[0], {**good[1], "V0": 100.0}, good[1], {**good[2], "no.such": 1.0}, good[2],
              {**good[0], "strip.count": 0}]
    scenario = scenarios.WindTunnel(cycles=2)
    rows = runner.run_dask(points, scenario, client, progress=False)
    status = [r["status"] for r in rows]
    assert status == ["ok", "failed", "ok", "failed", "ok", "failed"], [r["error"] for r in rows]
    assert "outside [0.1, 60]" in rows[1]["error"] and "V0" in rows[1]["error"]
    assert "no variable 'no.such'" in rows[3]["error"]
    assert "strip.count" in rows[5]["error"]
    for r in rows:
        print(r["status"], r["values"].get("V0"), r["error"])
    # What completed is what it would have been without the failures around it.
    serial, _ = runner.run_serial(good, scenario, FMU_DIR)
    assert [r["outputs"] for r in rows if r["status"] == "ok"] == [r["outputs"] for r in serial]

    # The table keeps them: a failed row has its message and empty outputs; floats read back to the same bits.
    table = results.write_csv(rows, scenarios.WindTunnel.OUTPUTS, tmp_path / "results.csv")
    back = results.read_csv(table)
    assert [b["status"] for b in back] == status
    assert back[1]["error"] == rows[1]["error"] and back[1]["thrust"] == ""
    assert back[0]["thrust"] == rows[0]["outputs"]["thrust"]
    png = results.thrust_lift_map(rows, tmp_path / "map.png", "V0", "flap.frequency")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


class CrashingWindTunnel(scenarios.WindTunnel):
    """The wind tunnel, except that a point with `crash` ends its worker process as a crashing FMU would."""

    def run(self, cache, values):
        if values.get("crash"):
            os._exit(3)
        return super().run(cache, values)


def test_a_point_that_kills_its_worker_is_failed_and_the_sweep_goes_on(client):
    good = wind_tunnel_grid()[:3]
    points = [good[0], {"crash": True}, good[1], good[2]]
    rows = runner.run_dask(points, CrashingWindTunnel(cycles=2), client, progress=False)
    print([(r["status"], r["error"][:120]) for r in rows])
    assert [r["status"] for r in rows] == ["ok", "failed", "ok", "ok"]
    assert "KilledWorker" in rows[1]["error"]
    serial, _ = runner.run_serial(good, scenarios.WindTunnel(cycles=2), FMU_DIR)
    assert [r["outputs"] for r in rows if r["status"] == "ok"] == [r["outputs"] for r in serial]
    # The nanny restarted the worker, with the FMU cache plugin: the cluster still has two working workers.
    client.wait_for_workers(2, timeout=60)
    again = runner.run_dask(good, scenarios.WindTunnel(cycles=2), client, progress=False)
    assert [r["outputs"] for r in again] == [r["outputs"] for r in serial]


def test_trim_sweep_matches_the_rust_trim_and_reports_a_diverging_flight(client, tmp_path):
    points = [{"V_ref": 10.0}, {"V_ref": 16.0}, {"V_ref": 10.0, "plant.body.mass": 0.3}]
    rows = runner.run_dask(points, scenarios.Trim(settle=6.0), client, progress=False)
    for r in rows:
        print(r["values"], r["status"], r["error"], r["outputs"])
    at10, at16, heavy = rows
    # A plant 5x heavier than the controller's model cannot hold altitude: it sinks and hits the ground, the FMU
    # discards the step and says so; the other points complete.
    assert heavy["status"] == "failed"
    assert "discard" in heavy["error"] and "ground impact" in heavy["error"]
    assert at10["status"] == at16["status"] == "ok"
    # The closed loop's trim at 10 m/s is the periodic trim of the Rust shooting (the plant's start values).
    trim = plant_starts()
    out = at10["outputs"]
    assert out["trimmed"] is True and out["saturated_fraction"] == 0.0
    assert abs(out["V_mean"] - 10.0) < 0.05 and abs(out["climb_rate"]) < 0.05
    for control in ["featherAmplitude", "tailDeflection"]:
        error = out[f"{control}_mean"] - trim[control]
        print(f"{control}: closed-loop trim {out[f'{control}_mean']:.6f}, shooting {trim[control]:.6f}, "
              f"difference {error:.2e} rad")
        assert abs(error) < 1e-3
    # 16 m/s is beyond the envelope: the loop saturates and does not hold the speed.
    assert at16["outputs"]["trimmed"] is False and at16["outputs"]["saturated_fraction"] > 0.5
    png = results.trim_envelope(rows, tmp_path / "trim.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_wind_tunnel_lift_and_thrust_are_the_fmus_coefficients_without_tails():
    """Lift and thrust from Fx, Fz rotated into wind axes (at a nonzero incidence, so the rotation matters)
    against CL_mean, CD_mean of the FMU times q S, with everything but the wings off."""
    values = {**WIND_TUNNEL, "strip.count": 10, "alpha0": 0.1, "V0": 8.0, "flap.frequency": 5.0,
              "featherAmplitude": 0.1, "tail.area": 0.0, "fin.area": 0.0, "body.dragArea": 0.0}
    rows, _ = runner.run_serial([values], scenarios.WindTunnel(cycles=3), FMU_DIR)
    out = rows[0]["outputs"]
    p = plant_starts()
    q_s = 0.5 * p["air.density"] * values["V0"] ** 2 * 2 * p["wing.span"] * p["wing.chord"]
    print(out, q_s)
    assert out["lift"] == pytest.approx(out["CL_mean"] * q_s, rel=1e-12)
    assert out["thrust"] == pytest.approx(-out["CD_mean"] * q_s, rel=1e-12)
    assert abs(out["CL_mean_change"]) < 1e-3 * abs(out["CL_mean"])  # periodic after the warm-up


def test_designs():
    g = design.build("grid", ["V0=8:16:5", "flap.frequency=4,6"], ["windTunnel=true"])
    assert len(g) == 10 and g[0] == {"windTunnel": True, "V0": 8.0, "flap.frequency": 4}
    assert [p["V0"] for p in g[::2]] == [8.0, 10.0, 12.0, 14.0, 16.0]
    n = 16
    lhs = design.build("lhs", ["V0=4:20", "flap.amplitude=0.1:0.5"], samples=n, seed=3)
    assert lhs == design.build("lhs", ["V0=4:20", "flap.amplitude=0.1:0.5"], samples=n, seed=3)
    assert lhs != design.build("lhs", ["V0=4:20", "flap.amplitude=0.1:0.5"], samples=n, seed=4)
    for name, (lo, hi) in {"V0": (4, 20), "flap.amplitude": (0.1, 0.5)}.items():
        strata = sorted(int((p[name] - lo) / (hi - lo) * n) for p in lhs)
        assert strata == list(range(n)), f"{name}: one point in each of the {n} strata"
    u = design.build("uniform", ["V0=4:20"], samples=50, seed=1)
    assert all(4 <= p["V0"] < 20 for p in u) and len({p["V0"] for p in u}) == 50
    with pytest.raises(ValueError):
        design.build("lhs", ["V0=4:20"])
    with pytest.raises(ValueError, match="both varied and fixed: V0"):
        design.build("grid", ["V0=4,8"], ["V0=6"])


def test_command_line_serial_run_writes_the_table_and_the_map(tmp_path):
    cmd = [sys.executable, "-m", "animalopter_sweep", "--fmu-dir", str(FMU_DIR), "run", "--serial",
           "--vary", "V0=8,12", "--vary", "flap.frequency=4,6", "--set", "strip.count=4",
           "--setting", "cycles=2", "--out", str(tmp_path)]
    run = subprocess.run(cmd, cwd=REPO / "python", capture_output=True, text=True, timeout=300)
    print(run.stdout, run.stderr)
    assert run.returncode == 0
    assert "4 ok, 0 failed" in run.stdout and "extractions" in run.stdout
    rows = results.read_csv(tmp_path / "results.csv")
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    assert (tmp_path / "thrust_lift_map.png").read_bytes()[:4] == b"\x89PNG"


def sweep(*args, timeout=300):
    """The command line in a subprocess, on the FMUs under test."""
    cmd = [sys.executable, "-m", "animalopter_sweep", "--fmu-dir", str(FMU_DIR), "run", *args]
    run = subprocess.run(cmd, cwd=REPO / "python", capture_output=True, text=True, timeout=timeout)
    print(run.returncode, run.stdout, run.stderr)
    return run


def refusal(run):
    """The one line of a refused sweep (exit status 2, no point run)."""
    assert run.returncode == 2
    assert "Traceback" not in run.stderr and "points (" not in run.stderr, "refused before any point runs"
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{PROG} run: ")
    return lines[0]


def model_descriptions():
    from fmpy import read_model_description
    return {mid: read_model_description(str(FMU_DIR / f"{mid}.fmu")) for mid in runner.MODEL_IDENTIFIERS}


def test_a_misspelt_variable_is_refused_with_the_closest_names_before_any_point_runs(tmp_path):
    line = refusal(sweep("--serial", "--vary", "flap.frequncy=4:8:3", "--out", str(tmp_path)))
    assert "no variable 'flap.frequncy'" in line and "flap.frequency" in line
    line = refusal(sweep("--serial", "--vary", "V0=8,12", "--set", "strip.cont=4", "--set", "CL_mean=1",
                         "--out", str(tmp_path)))
    assert "no variable 'strip.cont' (closest: strip.count" in line
    assert "CL_mean is an output of Animalopter" in line
    assert not (tmp_path / "results.csv").exists()
    # As the scenarios route names: the wind tunnel runs the plant alone (no prefixes); the loops take
    # plant./controller. prefixes and unprefixed names of either FMU.
    mds = model_descriptions()
    with pytest.raises(Refused, match=r"Animalopter has no variable 'plant.V0' \(closest: V0\)"):
        scenarios.check_names("wind-tunnel", ["plant.V0"], mds)
    with pytest.raises(Refused, match=r"no variable 'plant.body.mas' \(closest: plant.body.mass"):
        scenarios.check_names("closed-loop", ["plant.body.mas"], mds)
    with pytest.raises(Refused, match="no variable 'controller.V0'"):  # V0 is the plant's
        scenarios.check_names("closed-loop", ["controller.V0"], mds)
    scenarios.check_names("wind-tunnel", ["V0", "flap.frequency", "featherAmplitude", "strip.count"], mds)
    for name in ["closed-loop", "trim"]:
        scenarios.check_names(name, ["plant.body.mass", "body.xcg", "controller.nid.P0_V", "V0", "altitude0"], mds)
    scenarios.check_names("trim", ["V_ref"], mds)  # the trim's own factor, the commanded speed


def test_a_variable_the_scenario_sets_is_refused(tmp_path):
    line = refusal(sweep("--serial", "--vary", "V0=8,12", "--set", "windTunnel=false", "--out", str(tmp_path)))
    assert "the wind-tunnel scenario sets windTunnel itself" in line
    assert not (tmp_path / "results.csv").exists()
    line = refusal(sweep("--scenario", "closed-loop", "--serial", "--vary", "V_ref=9,11", "--out", str(tmp_path)))
    assert "the closed-loop scenario sets V_ref itself" in line and "v_step" in line
    mds = model_descriptions()
    sets = {"closed-loop": ["featherAmplitude", "plant.tailDeflection", "controller.V", "altitude",
                            "controller.V_ref", "altitude_ref"],
            "trim": ["featherAmplitude", "controller.theta", "altitude_ref"]}
    for scenario, names in sets.items():
        for name in names:
            with pytest.raises(Refused, match=f"the {scenario} scenario sets {name} itself"):
                scenarios.check_names(scenario, [name], mds)


def test_a_sweep_whose_every_point_failed_exits_1_with_the_most_common_error(tmp_path):
    fixed = ["--set", "strip.count=4", "--setting", "cycles=1", "--quiet", "--out", str(tmp_path)]
    run = sweep("--serial", "--vary", "V0=100,200", *fixed)
    assert run.returncode == 1
    last = run.stderr.strip().splitlines()[-1]
    # The two messages differ in the value only: one error, both points.
    assert last.startswith(f"{PROG} run: every point failed; the most common error (2 of 2 points): ")
    assert "refused `V0` = 100 (parameter): outside [0.1, 60]" in last
    assert [r["status"] for r in results.read_csv(tmp_path / "results.csv")] == ["failed", "failed"]
    # Some points failed: status 0, unless --strict.
    assert sweep("--serial", "--vary", "V0=8,100", *fixed).returncode == 0
    assert sweep("--serial", "--strict", "--vary", "V0=8,100", *fixed).returncode == 1


# Run as a worker preload: the package is no longer importable in that worker (as on a machine without it).
HIDE_PACKAGE = """
import os, sys
sys.path[:] = [p for p in sys.path if not os.path.isdir(os.path.join(p or os.getcwd(), 'animalopter_sweep'))]
for m in [m for m in sys.modules if m.split('.')[0] == 'animalopter_sweep']:
    del sys.modules[m]
"""


def test_workers_that_cannot_import_the_package_get_the_set_up_hint(tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    import logging
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  silence_logs=logging.CRITICAL, preload=[HIDE_PACKAGE]) as cluster:
        status = main(["--fmu-dir", str(FMU_DIR), "run", "--scheduler", cluster.scheduler_address, "--quiet",
                       "--vary", "V0=8,12", "--setting", "cycles=1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    print(err)
    assert status == 2 and "Traceback" not in err
    assert [line for line in err.splitlines() if line.startswith(PROG)] == [f"{PROG} run: {runner.WORKER_SETUP_HINT}"]
    assert "PYTHONPATH=<repo>/python" in runner.WORKER_SETUP_HINT
    # The forms the client sees: a plain Exception with the worker's error as text, or the error itself.
    assert runner.missing_package(Exception('ModuleNotFoundError("No module named \'animalopter_sweep\'")'))
    assert runner.missing_package(ModuleNotFoundError("x", name="animalopter_sweep.runner"))
    assert not runner.missing_package(ModuleNotFoundError("No module named 'fmpy'", name="fmpy"))


def test_closed_loop_last_cycle_errors_and_plot(tmp_path):
    scenario = scenarios.ClosedLoop(t_end=1.0)
    rows, _ = runner.run_serial([{}], scenario, FMU_DIR)
    out = rows[0]["outputs"]
    # The same flight, its samples averaged here over the last flapping cycle (trapezoidal, same nodes).
    cache = FmuCache(FMU_DIR)
    try:
        with cache.borrow("Animalopter") as plant, cache.borrow("NidController") as ctrl:
            columns, data = master.fly_ordered(plant, ctrl, scenario.base)
        period = 1.0 / real_starts(cache.model_description("Animalopter"))["flap.frequency"]
    finally:
        cache.close()
    import numpy as np
    col = {c: np.array([r[j] for r in data]) for j, c in enumerate(columns)}
    last = col["time"] >= col["time"][-1] - period - 1e-9
    for name, (a, b) in {"V_error_last_cycle": ("V", "V_ref"),
                         "altitude_error_last_cycle": ("altitude", "altitude_ref")}.items():
        e = (col[a] - col[b])[last]
        expected = np.trapezoid(e, col["time"][last]) / period
        print(name, out[name], expected, e[-1])
        assert out[name] == pytest.approx(expected, rel=1e-12, abs=1e-15)
        assert out[name] != e[-1]  # a mean, not the last sample

    run = sweep("--scenario", "closed-loop", "--serial", "--quiet", "--vary", "plant.body.mass=0.045,0.07",
                "--vary", "body.xcg=-0.03,-0.02", "--setting", "t_end=1", "--out", str(tmp_path))
    assert run.returncode == 0 and "4 ok, 0 failed" in run.stdout
    assert (tmp_path / "closed_loop_errors.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    table = results.read_csv(tmp_path / "results.csv")
    assert all(isinstance(r["V_error_last_cycle"], float) for r in table)
    # One factor, none, and a failed point: the plot still comes out.
    failed = {"index": 2, "values": {"plant.body.mass": 0.3}, "outputs": {}, "status": "failed", "error": "x"}
    ok = [{"index": i, "values": {"plant.body.mass": m}, "outputs": rows[0]["outputs"], "status": "ok"}
          for i, m in enumerate([0.05, 0.06])]
    for axes in [("plant.body.mass",), ()]:
        png = results.closed_loop_errors(ok + [failed], tmp_path / f"errors{len(axes)}.png", *axes)
        assert png.read_bytes()[:4] == b"\x89PNG"
