"""A flight that ends, ends cleanly: fmpy's simulate_fmu on the plant at the paper's flapping (5 Hz, +-20 deg) in
free flight, with fmpy's default logging (debug logging off, messages printed to stdout).

The default vehicle does not fly at that flapping: it reaches the ground at about 3.26 s. The step it reaches the
ground in returns fmi2Discard with fmi2Terminated true and fmi2LastSuccessfulTime at the step's start; fmpy then
records the outputs there and stops, so simulate_fmu returns the trajectory up to the last communication point
before the impact instead of raising. The reason is logged although debug logging is off.
"""

import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import FMU_DIR

PLANT = FMU_DIR / "Animalopter.fmu"
DEG = math.pi / 180.0
PAPER_FREE_FLIGHT = {"flap.frequency": 5.0, "flap.amplitude": 20 * DEG}
H = 1e-3  # the default experiment's communication step (s)
DISCARD = re.compile(r"\[DISCARD\] fmi2DoStep from t = (\S+) s with h = (\S+) s discarded, the simulation has "
                     r"ended: ground impact \(altitude < 0\) at t = (\S+) s; the state stays at t = (\S+) s "
                     r"\(fmi2LastSuccessfulTime\), fmi2Terminated is true")

# Run as a user runs it: a fresh Python process with fmpy's default logger printing to stdout. (In this process
# fmpy's native logger proxy may hold another test's logger: it keeps one per process, the last installed.)
SCRIPT = """
import json, sys
from fmpy import simulate_fmu
r = simulate_fmu(sys.argv[1], start_values=json.loads(sys.argv[2]), stop_time=5.0, step_size=float(sys.argv[3]),
                 output_interval=float(sys.argv[3]), output=["V", "altitude", "theta"])
print("RESULT " + json.dumps({name: r[name].tolist() for name in r.dtype.names}))
"""


def test_the_papers_flapping_in_free_flight_returns_the_trajectory_up_to_the_ground():
    if not PLANT.is_file():
        pytest.fail(f"{PLANT} not found: build the FMUs with `cargo run --release -p fmu-build`")
    run = subprocess.run([sys.executable, "-c", SCRIPT, str(PLANT), json.dumps(PAPER_FREE_FLIGHT), str(H)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    lines = run.stdout.splitlines()
    log = "\n".join(line for line in lines if not line.startswith("RESULT "))
    print(log)
    r = {k: np.array(v) for k, v in json.loads(lines[-1][len("RESULT "):]).items()}
    t = r["time"]
    # The trajectory stops at the ground, well before the stop time.
    assert 3.0 < t[-1] < 3.5, t[-1]
    assert np.all(np.diff(t) >= 0)
    for name in ["V", "altitude", "theta"]:
        assert np.all(np.isfinite(r[name])), name
    # One discard message, no error: the reason and the times, without float noise (fmpy's h is
    # 0.0009999999999998899 and the like; the message says 0.001).
    assert "[ERROR]" not in log, log
    found = DISCARD.findall(log)
    assert len(found) == 1, log
    start, h, impact, stays = (float(x) for x in found[0])
    assert h == 0.001
    assert start == stays
    # The recorded end is fmi2LastSuccessfulTime (the message rounds to 7 digits: 1e-9 s at ~3 s).
    assert abs(t[-1] - start) < 1e-9, (t[-1], start)
    # The impact lies inside the discarded step, at one of the internal steps (0.5 ms apart).
    assert t[-1] < impact <= t[-1] + H + 1e-9, (t[-1], impact)
    # The state is the one at the step's start: above the ground, by less than one step of descent (the vehicle
    # sinks no faster than its airspeed; 10 % for the change of V within the step).
    assert 0.0 <= r["altitude"][-1] <= 1.1 * r["V"][-1] * H, (r["altitude"][-1], r["V"][-1])
