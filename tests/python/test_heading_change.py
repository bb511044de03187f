"""examples/heading_change.py: a lateral controller in Python (fmpy) on the plant's lateral inputs, on top of the
NID longitudinal controller FMU, flies a 90 deg heading change.

Checked: the heading settles on the command (within 2 deg from 10 s, and 0.5 deg at 14 s), the NID controller
meanwhile holds the airspeed within 0.1 m/s and the altitude within 0.3 m of the trim, and the turn is the
physics of a banked turn: while the bank is held (cycle means, 3.0-4.2 s, bank near its 25 deg limit) the
heading rate is g tan(phi) / V within 20 % (the level, coordinated turn of any aircraft; the rest is the
sideslip the proportional rudder leaves and the lift's vertical share the altitude loop trims)."""

import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples"))

import heading_change as hc  # noqa: E402


def test_a_90_degree_heading_change_on_top_of_the_nid_controller():
    columns, rows, n = hc.fly(t_end=14.0, h=1e-3, heading_change=math.radians(90.0), turn_at=2.0)
    col = {name: np.array([r[i] for r in rows]) for i, name in enumerate(columns)}
    t = col["time"]
    mean = lambda x: np.array(hc.cycle_means(list(x), n))
    psi, phi, v = mean(hc.unwrap(list(col["psi"]))), mean(col["phi"]), mean(col["V"])
    settled = t >= 10.0
    print(f"heading at 10 s {math.degrees(psi[settled][0]):.2f} deg, at 14 s {math.degrees(psi[-1]):.2f}; "
          f"V {v[n:].min():.3f} ... {v[n:].max():.3f} m/s; altitude {col['altitude'].min():.3f} ... "
          f"{col['altitude'].max():.3f} m")
    assert np.all(np.abs(np.degrees(psi[settled]) - 90.0) < 2.0)
    assert abs(math.degrees(psi[-1]) - 90.0) < 0.5
    v_trim, h_trim = col["V"][0], col["altitude"][0]
    assert np.all(np.abs(v[n:] - 10.0) < 0.1), (v[n:].min(), v[n:].max(), v_trim)
    assert np.all(np.abs(col["altitude"] - h_trim) < 0.3)
    turning = (t >= 3.0) & (t <= 4.2)
    rate = np.gradient(psi, t)[turning]
    from fmpy import read_model_description
    g = hc.real_starts(read_model_description(str(hc.FMU_DIR / "Animalopter.fmu")))["gravity"]
    banked = g * np.tan(phi[turning]) / v[turning]
    ratio = rate.mean() / banked.mean()
    print(f"turn 3.0-4.2 s: heading rate {math.degrees(rate.mean()):.2f} deg/s, g tan(phi)/V "
          f"{math.degrees(banked.mean()):.2f} deg/s ({ratio:.3f})")
    assert abs(ratio - 1.0) < 0.2
