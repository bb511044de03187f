"""The sweep's table (CSV, one row per point) and its plots (matplotlib, Agg).

Columns: `index`; every FMI variable a point sets (in order of first appearance); the scenario's outputs;
`status` (ok/failed), `error`, `wall_time_s`, `worker`. Floats are written with repr, so they read back to
the same bits. A failed point's outputs are empty.
"""

import csv
import math
from pathlib import Path

import numpy as np


def columns(rows, outputs):
    names = []
    for row in rows:
        names += [n for n in row["values"] if n not in names]
    return names, list(outputs)


def cell(value):
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    return "" if value is None else str(value)


def write_csv(rows, outputs, path):
    inputs, outputs = columns(rows, outputs)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["index"] + inputs + outputs + ["status", "error", "wall_time_s", "worker"])
        for r in rows:
            w.writerow([r["index"]] + [cell(r["values"].get(n)) for n in inputs]
                       + [cell(r["outputs"].get(n)) for n in outputs]
                       + [r["status"], r["error"], cell(r["wall_time_s"]), r["worker"]])
    return path


def read_csv(path):
    """The table back as a list of dicts (numbers as float where they parse)."""
    def parse(x):
        try:
            return float(x)
        except ValueError:
            return x
    with open(path, newline="") as f:
        return [{k: parse(v) for k, v in r.items()} for r in csv.DictReader(f)]


def _axes_values(rows, name):
    return np.array([float(r["values"].get(name, math.nan)) for r in rows])


def _map(ax, fig, x, y, z, ok, label, zero_contour=False):
    """z over (x, y): filled contours through the points that ran (a triangulation, so grids and random
    designs alike), the points themselves, failed ones as red crosses."""
    good = ok & np.isfinite(z)
    filled = False
    if good.sum() >= 3 and np.ptp(x[good]) > 0 and np.ptp(y[good]) > 0:
        try:
            cs = ax.tricontourf(x[good], y[good], z[good], levels=14, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=label)
            filled = True
            if zero_contour and z[good].min() < 0 < z[good].max():
                ax.tricontour(x[good], y[good], z[good], levels=[0.0], colors="w", linewidths=2)
        except (ValueError, RuntimeError):  # degenerate triangulation (collinear points): points only
            pass
    sc = ax.scatter(x[good], y[good], c=z[good], cmap="viridis", edgecolors="k", s=18)
    if not filled:
        fig.colorbar(sc, ax=ax, label=label)
    if (~ok).any():
        ax.scatter(x[~ok], y[~ok], marker="x", c="r", s=40, label="failed")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_title(label)


def axis_label(name, units):
    unit = (units or {}).get(name)
    return f"{name} ({unit})" if unit and unit != "1" else name


def thrust_lift_map(rows, path, x="V0", y="flap.frequency", units=None):
    """Cycle-mean thrust and lift (wind tunnel) over x × y, default speed × flapping frequency."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    xs, ys = _axes_values(rows, x), _axes_values(rows, y)
    ok = np.array([r["status"] == "ok" for r in rows])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for ax, name, label in [(axes[0], "thrust", "cycle-mean thrust (N)"), (axes[1], "lift", "cycle-mean lift (N)")]:
        z = np.array([r["outputs"].get(name, math.nan) for r in rows], dtype=float)
        _map(ax, fig, xs, ys, z, ok, label, zero_contour=(name == "thrust"))
        ax.set_xlabel(axis_label(x, units)), ax.set_ylabel(axis_label(y, units))
    fig.suptitle("Wind tunnel: last-cycle means (white line: zero thrust)")
    fig.savefig(path)
    plt.close(fig)
    return path


def trim_envelope(rows, path, x="V_ref", y=None, units=None):
    """The trim scenario's envelope. Over V_ref alone: the trim's cycle-mean alpha, featherAmplitude (gamma0) and
    tailDeflection (delta_H) against V_ref, trimmed points joined, points that did not trim (saturated, off the
    commanded speed or climbing) hollow, failed ones (stall, dive: the step was discarded) as red crosses. With a
    second factor y: the map over x × y of the trim's gamma0, with the same markers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def output(name):
        return np.array([float(r["outputs"].get(name, math.nan)) for r in rows])

    if x == "V_ref":  # the commanded speed: the point's, or the default the scenario used (failed rows: the point's)
        xs = np.array([float(r["values"].get("V_ref", r["values"].get("controller.V_ref",
                                                                     r["outputs"].get("V_target", math.nan))))
                       for r in rows])
    else:
        xs = _axes_values(rows, x)
    ok = np.array([r["status"] == "ok" for r in rows])
    trimmed = np.array([bool(r["outputs"].get("trimmed", False)) for r in rows])
    if y is None:
        fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
        order = np.argsort(xs)
        for ax, name, label in [(axes[0], "alpha_mean", "alpha (deg)"),
                                (axes[1], "featherAmplitude_mean", "featherAmplitude gamma0 (deg)"),
                                (axes[2], "tailDeflection_mean", "tailDeflection delta_H (deg)")]:
            z = np.degrees(output(name))
            good = order[trimmed[order]]
            ax.plot(xs[good], z[good], "o-", label="trimmed")
            off = ok & ~trimmed
            ax.plot(xs[off], z[off], "o", mfc="none", c="grey", label="not trimmed")
            for xf in xs[~ok]:
                ax.axvline(xf, c="r", ls=":", lw=1)
            if (~ok).any():
                ax.plot([], [], "r:", label="failed")
            ax.set_xlabel(axis_label(x, {"V_ref": "m/s", **(units or {})})), ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
    else:
        ys = _axes_values(rows, y)
        fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
        z = np.degrees(output("featherAmplitude_mean"))
        _map(ax, fig, xs, ys, np.where(trimmed, z, math.nan), ok, "trim featherAmplitude gamma0 (deg)")
        off = ok & ~trimmed
        ax.scatter(xs[off], ys[off], facecolors="none", edgecolors="grey", s=30, label="not trimmed")
        ax.legend(loc="upper right", fontsize=8)
        ax.set_xlabel(axis_label(x, {"V_ref": "m/s", **(units or {})})), ax.set_ylabel(axis_label(y, units))
    fig.suptitle("Trim envelope: level flight held by the closed loop")
    fig.savefig(path)
    plt.close(fig)
    return path


def closed_loop_errors(rows, path, x=None, y=None, units=None):
    """The closed-loop scenario's tracking at the end of the flight: the mean V error and altitude error over the
    last flapping cycle (V_error_last_cycle, altitude_error_last_cycle). Over x × y: maps of both (white line:
    zero error), failed points as red crosses; over x alone: both against x; with no factor, against the point
    index."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = np.array([r["status"] == "ok" for r in rows])
    panels = [("V_error_last_cycle", "V error, last-cycle mean (m/s)"),
              ("altitude_error_last_cycle", "altitude error, last-cycle mean (m)")]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    xs = _axes_values(rows, x) if x else np.array([float(r["index"]) for r in rows])
    xlabel = axis_label(x, units) if x else "point"
    for ax, (name, label) in zip(axes, panels):
        z = np.array([float(r["outputs"].get(name, math.nan)) for r in rows])
        if y:
            _map(ax, fig, xs, _axes_values(rows, y), z, ok, label, zero_contour=True)
            ax.set_ylabel(axis_label(y, units))
        else:
            good = ok & np.isfinite(z)
            order = np.argsort(xs[good], kind="stable")
            ax.plot(xs[good][order], z[good][order], "o-")
            ax.axhline(0.0, c="k", lw=0.8)
            for xf in xs[~ok]:
                ax.axvline(xf, c="r", ls=":", lw=1)
            if (~ok).any():
                ax.plot([], [], "r:", label="failed")
                ax.legend(fontsize=8)
            ax.set_ylabel(label), ax.grid(alpha=0.3)
        ax.set_xlabel(xlabel)
    fig.suptitle("Closed loop: tracking error over the last flapping cycle of the flight")
    fig.savefig(path)
    plt.close(fig)
    return path
