#!/usr/bin/env python3
"""A 90 deg heading change: a lateral controller of your own, in Python on fmpy, on top of the NID
longitudinal controller FMU.

The plant (Animalopter.fmu) and the NID controller (NidController.fmu) are coupled as in the Rust master
(crates/test-kit/src/master.rs, Ordered): plant outputs V, alpha, theta, q, altitude -> controller; controller
featherAmplitude, tailDeflection -> plant. The NID controller holds the airspeed and the altitude. This script
adds what it does not do: the lateral-directional loop, on the plant's lateral inputs

- featherDifferential (Delta: the right wing feathers with gamma0 + Delta/2, the left with gamma0 - Delta/2;
  positive rolls left): bank angle phi to a commanded bank;
- rudderDeflection (delta_r, trailing edge left: positive yaws left): against the sideslip,

and an outer heading loop (commanded bank proportional to the heading error, limited). The measurements ripple
at the flapping frequency (the body rolls with every wing beat when Delta is not 0), so the loop works on their
means over the last flapping cycle, as the NID controller does with its own.

Run (after `cargo run --release -p fmu-build`):

    .venv/bin/python examples/heading_change.py [--out out/heading_change] [--t-end 20] [--heading 90]

Writes heading_change.csv (time, the plant's outputs, the four controls, the commands) and heading_change.png
(heading, bank, airspeed, altitude and the lateral controls over time) to --out; prints progress and the result.
"""

import argparse
import csv
import math
import os
import sys
import time
from collections import deque
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

from animalopter_sweep.fmu import Instance  # noqa: E402
from animalopter_sweep.master import CONTROLS, MEASURED, real_starts  # noqa: E402

FMU_DIR = Path(os.environ.get("ANIMALOPTER_FMU_DIR", REPO / "target" / "fmu"))
LATERAL = ["rudderDeflection", "featherDifferential"]
DEG = math.pi / 180.0


class CycleMean:
    """The mean of the last `n` samples (one flapping period)."""

    def __init__(self, n):
        self.window, self.sum = deque(maxlen=n), 0.0

    def __call__(self, x):
        if len(self.window) == self.window.maxlen:
            self.sum -= self.window[0]
        self.window.append(x)
        self.sum += x
        return self.sum / len(self.window)


class Unwrap:
    """An angle made continuous: psi jumps by 2 pi at +-180 deg, this adds the whole turns."""

    def __init__(self):
        self.last, self.turns = None, 0.0

    def __call__(self, x):
        if self.last is not None and abs(x - self.last) > math.pi:
            self.turns -= math.copysign(2 * math.pi, x - self.last)
        self.last = x
        return x + self.turns


class LateralController:
    """Heading -> bank -> differential feathering, and a rudder against sideslip: proportional loops on cycle
    means (rad). The gains were chosen by a small grid over 20 s flights (overshoot, settling); rate feedback on
    the cycle-mean roll and yaw rates, which lag half a period, made the loop ring at the gains tried, and the
    fin's own weathercock stability damps the yaw. Outputs limited well inside the plant's ranges."""

    def __init__(self, samples_per_cycle, k_heading=0.5, bank_max=25 * DEG, k_bank=0.4, k_beta=0.3,
                 differential_max=10 * DEG, rudder_max=15 * DEG):
        self.k_heading, self.bank_max = k_heading, bank_max
        self.k_bank, self.k_beta = k_bank, k_beta
        self.differential_max, self.rudder_max = differential_max, rudder_max
        self.means = {name: CycleMean(samples_per_cycle) for name in ["phi", "psi", "beta"]}
        self.heading = Unwrap()

    def __call__(self, y, heading_ref):
        # The heading made continuous, then every signal's cycle mean.
        psi = self.heading(y["psi"])
        m = {name: f(psi if name == "psi" else y[name]) for name, f in self.means.items()}
        bank_ref = max(-self.bank_max, min(self.bank_max, self.k_heading * (heading_ref - m["psi"])))
        # Positive Delta rolls left (P < 0): a bank error to the right asks for a negative Delta.
        differential = -self.k_bank * (bank_ref - m["phi"])
        # Positive rudder yaws left and slips right (beta > 0): against the sideslip.
        rudder = -self.k_beta * m["beta"]
        clip = lambda x, lim: max(-lim, min(lim, x))
        return {"rudderDeflection": clip(rudder, self.rudder_max),
                "featherDifferential": clip(differential, self.differential_max),
                "bank_ref": bank_ref}


def instance(model_identifier, name):
    from fmpy import extract, read_model_description
    path = FMU_DIR / f"{model_identifier}.fmu"
    if not path.is_file():
        sys.exit(f"{path} not found: build the FMUs with `cargo run --release -p fmu-build`")
    return Instance(extract(str(path)), read_model_description(str(path)), name)


def fly(t_end, h, heading_change, turn_at):
    plant, ctrl = instance("Animalopter", "plant"), instance("NidController", "controller")
    p, c = plant.fmu, ctrl.fmu
    defaults = real_starts(plant.md)
    samples = round(1.0 / defaults["flap.frequency"] / h)
    lateral = LateralController(samples)
    for fmu in (p, c):
        fmu.setupExperiment(startTime=0.0, stopTime=t_end)
    ref_vrs = ctrl.vrs(["V_ref", "altitude_ref"])
    refs = [defaults["V0"], defaults["altitude0"]]
    c.setReal(ref_vrs, refs)
    outputs = [v.name for v in plant.md.modelVariables if v.causality == "output" and v.type == "Real"]
    all_y, y_vrs, u_in = plant.vrs(outputs), plant.vrs(MEASURED), plant.vrs(CONTROLS)
    lat_in, cy_in, cu_out = plant.vrs(LATERAL), ctrl.vrs(MEASURED), ctrl.vrs(CONTROLS)
    p.enterInitializationMode()
    c.enterInitializationMode()
    c.setReal(cy_in, p.getReal(y_vrs))
    p.setReal(u_in, c.getReal(cu_out))
    p.exitInitializationMode()
    c.exitInitializationMode()
    columns = ["time"] + outputs + CONTROLS + LATERAL + ["heading_ref", "bank_ref"]
    rows, n, wall = [], round(t_end / h), time.time()
    for k in range(n + 1):
        t = k * h
        heading_ref = heading_change if t >= turn_at else 0.0
        y = dict(zip(outputs, p.getReal(all_y)))
        c.setReal(cy_in, [y[m] for m in MEASURED])
        u = c.getReal(cu_out)
        p.setReal(u_in, u)
        lat = lateral(y, heading_ref)
        p.setReal(lat_in, [lat[name] for name in LATERAL])
        rows.append([t] + [y[o] for o in outputs] + list(u) + [lat[name] for name in LATERAL]
                    + [heading_ref, lat["bank_ref"]])
        if k == n:
            break
        p.doStep(t, h)
        c.doStep(t, h)
        if (k + 1) % round(1.0 / h) == 0:
            print(f"\rheading change: t = {t + h:5.1f} / {t_end:.1f} s "
                  f"({(t + h) / (time.time() - wall):.2f}x real time)", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    for inst in (plant, ctrl):
        inst.fmu.terminate()
        inst.free()
    return columns, rows, samples


def cycle_means(x, n):
    out, acc = [], CycleMean(n)
    for v in x:
        out.append(acc(v))
    return out


def plot(columns, rows, samples, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    col = {name: [r[i] for r in rows] for i, name in enumerate(columns)}
    t = col["time"]
    psi = [math.degrees(v) for v in unwrap(col["psi"])]
    fig, ax = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    ax[0].plot(t, psi, label="heading psi")
    ax[0].plot(t, [math.degrees(v) for v in col["heading_ref"]], "--", label="heading command")
    ax[0].set_ylabel("heading (deg)")
    ax[1].plot(t, [math.degrees(v) for v in col["phi"]], alpha=0.3, lw=0.5, label="bank phi, raw")
    ax[1].plot(t, [math.degrees(v) for v in cycle_means(col["phi"], samples)], label="bank phi, cycle mean")
    ax[1].plot(t, [math.degrees(v) for v in col["bank_ref"]], "--", label="bank command")
    ax[1].set_ylabel("bank (deg)")
    ax[2].plot(t, cycle_means(col["V"], samples), label="airspeed V, cycle mean")
    ax[2].set_ylabel("V (m/s)")
    ax[3].plot(t, col["altitude"], label="altitude")
    ax[3].set_ylabel("altitude (m)")
    for name, label in [("featherDifferential", "feather differential Delta"), ("rudderDeflection", "rudder delta_r")]:
        ax[4].plot(t, [math.degrees(v) for v in col[name]], label=label)
    ax[4].set_ylabel("lateral controls (deg)")
    ax[4].set_xlabel("time t (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
    fig.suptitle("90 deg heading change: Python lateral controller on the NID longitudinal controller")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def unwrap(x):
    u = Unwrap()
    return [u(v) for v in x]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="out/heading_change")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--heading", type=float, default=90.0, help="heading change, deg (positive: to the right)")
    ap.add_argument("--turn-at", type=float, default=2.0, help="time of the heading command, s")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    columns, rows, samples = fly(a.t_end, a.step, math.radians(a.heading), a.turn_at)
    with open(out / "heading_change.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows(rows)
    col = {name: [r[i] for r in rows] for i, name in enumerate(columns)}
    psi = cycle_means(unwrap(col["psi"]), samples)
    v = cycle_means(col["V"], samples)
    print(f"heading after {a.t_end:g} s: {math.degrees(psi[-1]):.2f} deg (command {a.heading:g}); "
          f"largest bank {max(abs(math.degrees(x)) for x in col['phi']):.1f} deg; airspeed "
          f"{min(v[samples:]):.3f} ... {max(v[samples:]):.3f} m/s; altitude {min(col['altitude']):.3f} ... "
          f"{max(col['altitude']):.3f} m")
    print(f"wrote {out / 'heading_change.csv'}")
    if not a.no_plot:
        plot(columns, rows, samples, out / "heading_change.png")
        print(f"wrote {out / 'heading_change.png'}")


if __name__ == "__main__":
    main()
