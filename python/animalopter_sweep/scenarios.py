"""What one sweep point runs: a scenario on cached FMU instances, from the point's FMI variable values.

A point is a dict {FMI variable name: value} in SI as the modelDescription declares it (rad, m/s, Hz, ...).
Every scenario returns a dict of scalar outputs (its `OUTPUTS`, in that order); a failure raises, and the
runner records the exception with the FMU's log.

- `wind_tunnel`: the plant with `windTunnel = true` (body held at incidence alpha0 in a stream V0); after
  `cycles` flapping cycles (the plant's own warm-up comes first) the means over the last complete cycle:
  the FMU's CL_mean and CD_mean (wings), and lift, thrust (−drag) and power of the whole vehicle (wings,
  tails, body drag) from Fx, Fz in wind axes by the trapezoidal rule over the cycle's communication points
  (by default the FMU's internal grid; with tails and body drag off, lift and thrust are then CL_mean and
  −CD_mean times q S to rounding: tests/python/test_sweep.py).
- `trim`: level-flight trim at the point's `V_ref` by the closed loop (plant + NidController holding V_ref
  and the altitude); the cycle-mean controls and attitude once settled, and whether it trimmed. The FMU has
  no trim solver of its own (the shooting `Trim::periodic` is in the Rust library only, docs/flight.md); the
  controller's integrators do the trimming, and the result is checked against the Rust trim table
  (tests/python/test_sweep.py).
- `closed_loop`: plant + NidController, the fmpy master of `master.fly_ordered` (perturbed start, V_ref and
  altitude_ref steps); tracking errors. Names prefixed `plant.` or `controller.` go to that FMU only; an
  unprefixed name goes to every FMU that has it (the vehicle parameters: plant and controller model agree).

Every scenario declares the FMUs it runs (`FMUS`) and the variables it writes itself (`SETS`); `check_names`
refuses, before any point runs, a name no FMU of the scenario has, one that is not a parameter or an input, and
one the scenario sets (a point's value would be overwritten, yet written to the table).
"""

import difflib
import math

import numpy as np

from . import Refused, master

PLANT, CONTROLLER = "Animalopter", "NidController"
PREFIXES = {"plant.": PLANT, "controller.": CONTROLLER}
# What the coupled loop writes at every communication point: {model identifier: {variable: why}}.
LOOP_SETS = {PLANT: {c: "the controller's output, at every step" for c in master.CONTROLS},
             CONTROLLER: {m: "the plant's output, at every step" for m in master.MEASURED}}


def cycle_mean(t, x, t0, t1):
    """Trapezoidal mean of samples x(t) over [t0, t1] (both on the sample grid)."""
    i0, i1 = np.searchsorted(t, t0 - 1e-9), np.searchsorted(t, t1 + 1e-9)
    return float(np.trapezoid(x[i0:i1], t[i0:i1]) / (t[i1 - 1] - t[i0]))


def simulate(instance, values, t_end, h, outputs):
    """A plain co-simulation run of one instantiated FMU: parameters `values`, communication step h, outputs
    sampled at every communication point (time 0 included). Returns (times, {name: array})."""
    fmu = instance.fmu
    fmu.setupExperiment(startTime=0.0, stopTime=t_end)
    instance.set(values)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    vrs = instance.vrs(outputs)
    n = round(t_end / h)
    data = np.empty((n + 1, len(outputs)))
    data[0] = fmu.getReal(vrs)
    for k in range(n):
        fmu.doStep(k * h, h)
        data[k + 1] = fmu.getReal(vrs)
    return np.arange(n + 1) * h, {name: data[:, j] for j, name in enumerate(outputs)}


def value_of(cache, model_identifier, values, name):
    """The value a run uses: the point's, else the FMU's start value."""
    if name in values:
        return values[name]
    v = next(v for v in cache.model_description(model_identifier).modelVariables if v.name == name)
    return float(v.start)


class WindTunnel:
    OUTPUTS = ["CL_mean", "CD_mean", "lift", "thrust", "power", "CL_mean_change"]
    FMUS = (PLANT,)
    SETS = {PLANT: {"windTunnel": "true: the body held in the stream"}}

    def __init__(self, cycles=3, samples_per_cycle=None):
        self.cycles = int(cycles)
        self.samples = None if samples_per_cycle is None else int(samples_per_cycle)

    def run(self, cache, values):
        f = value_of(cache, PLANT, values, "flap.frequency")
        period = 1.0 / f
        # By default one communication point per internal grid point (T · integrator.maxStepFraction), so the
        # trapezoidal means of Fx, Fz use the same nodes as the FMU's own CL_mean, CD_mean.
        samples = self.samples or round(1.0 / value_of(cache, PLANT, values, "integrator.maxStepFraction"))
        h = period / samples
        with cache.borrow(PLANT) as plant:
            t, y = simulate(plant, {**values, "windTunnel": True}, self.cycles * period, h,
                            ["CL_mean", "CD_mean", "Fx", "Fz", "power", "alpha"])
        # Wind axes of the held body: the stream comes at incidence alpha (constant in the tunnel).
        a = y["alpha"][-1]
        t0, t1 = (self.cycles - 1) * period, self.cycles * period
        fx, fz = cycle_mean(t, y["Fx"], t0, t1), cycle_mean(t, y["Fz"], t0, t1)
        previous = y["CL_mean"][np.searchsorted(t, t0 + 0.5 * h)]  # the mean of the cycle before the last
        return {"CL_mean": float(y["CL_mean"][-1]), "CD_mean": float(y["CD_mean"][-1]),
                "lift": fx * math.sin(a) - fz * math.cos(a), "thrust": fx * math.cos(a) + fz * math.sin(a),
                "power": cycle_mean(t, y["power"], t0, t1),
                "CL_mean_change": float(y["CL_mean"][-1] - previous)}


class Trim:
    """Level-flight trim at airspeed V_ref, found by the closed loop: the NID controller (integral action on
    airspeed and pitch, altitude hold) holds V_ref and the altitude, so once the loop has settled the cycle
    means of the controls and the attitude are the plant's trim at V_ref. The plant starts at its own trim
    (the start values: the periodic trim at 10 m/s) and V_ref ramps from the plant's default V0 to the point's
    value at `ramp` m/s² (a continuation, as the Rust trim table continues its shooting from 10 m/s), then
    `settle` seconds more; the means are over the last `window` seconds.

    `trimmed`: the loop holds V_ref (|V_mean − V_ref| < v_tol) in level flight (|climb_rate| < climb_tol) with
    both controls inside the controller's limits over the whole window (saturated_fraction = 0). A speed
    without trim ends saturated, or stalls or dives (a failed point). Over V_ref (× any other factor) the
    trimmed points are the trim envelope (results.trim_envelope)."""

    OUTPUTS = ["V_target", "V_mean", "alpha_mean", "theta_mean", "featherAmplitude_mean", "tailDeflection_mean",
               "climb_rate", "saturated_fraction", "trimmed"]
    LIMITS = {"featherAmplitude": ("limit.featherAmplitudeMin", "limit.featherAmplitudeMax"),
              "tailDeflection": ("limit.tailDeflectionMin", "limit.tailDeflectionMax")}
    FMUS = (PLANT, CONTROLLER)
    # V_ref is the point's own (the commanded speed); the altitude reference is held at altitude0.
    SETS = {PLANT: LOOP_SETS[PLANT], CONTROLLER: {**LOOP_SETS[CONTROLLER], "altitude_ref": "the point's altitude0"}}

    def __init__(self, ramp=0.5, settle=6.0, window=2.0, h=1e-3, v_tol=0.05, climb_tol=0.05):
        self.ramp, self.settle, self.window, self.h = float(ramp), float(settle), float(window), float(h)
        self.v_tol, self.climb_tol = float(v_tol), float(climb_tol)

    def run(self, cache, values):
        values = dict(values)
        v_ref = values.pop("V_ref", values.pop("controller.V_ref", None))
        plant_values, ctrl_values = split_values(cache, values)
        defaults = master.real_starts(cache.model_description(PLANT))
        v_ref = defaults["V0"] if v_ref is None else float(v_ref)
        dv = v_ref - defaults["V0"]
        # Whole seconds: the FMUs refuse a last step past stopTime, and n·h is exact for whole seconds.
        t_end = float(math.ceil(abs(dv) / self.ramp + self.settle))
        altitude = float(plant_values.get("altitude0", defaults["altitude0"]))
        sc = master.Scenario(t_end=t_end, h=self.h, dv0=0.0, dalpha0=0.0, v_step=(0.0, dv), v_ramp=self.ramp,
                             altitude_step=(0.0, altitude - defaults["altitude0"]),
                             plant_params=plant_values, controller_params=ctrl_values)
        with cache.borrow(PLANT) as plant, cache.borrow(CONTROLLER) as ctrl:
            columns, rows = master.fly_ordered(plant, ctrl, sc)
        data = np.array(rows)
        col = {c: data[:, j] for j, c in enumerate(columns)}
        last = col["time"] >= t_end - self.window - 1e-9
        mean = {name: float(np.mean(col[name][last])) for name in
                ["V", "alpha", "theta", "featherAmplitude", "tailDeflection"]}
        climb = float((col["altitude"][-1] - col["altitude"][last][0]) / (col["time"][-1] - col["time"][last][0]))
        ctrl_defaults = master.real_starts(cache.model_description(CONTROLLER))
        at_limit = np.zeros(int(last.sum()), dtype=bool)
        for control, (lo, hi) in self.LIMITS.items():
            u = col[control][last]
            lo, hi = ctrl_values.get(lo, ctrl_defaults[lo]), ctrl_values.get(hi, ctrl_defaults[hi])
            at_limit |= (u <= lo + 1e-12) | (u >= hi - 1e-12)
        saturated = float(np.mean(at_limit))
        trimmed = abs(mean["V"] - v_ref) < self.v_tol and abs(climb) < self.climb_tol and saturated == 0.0
        return {"V_target": v_ref, "V_mean": mean["V"], "alpha_mean": mean["alpha"], "theta_mean": mean["theta"],
                "featherAmplitude_mean": mean["featherAmplitude"], "tailDeflection_mean": mean["tailDeflection"],
                "climb_rate": climb, "saturated_fraction": saturated, "trimmed": trimmed}


def split_values(cache, values):
    """The point's values per FMU: prefixed names (`plant.`, `controller.`) to that FMU, unprefixed ones to each
    FMU that has them (the vehicle parameters: plant and controller model then agree)."""
    names = {mid: {v.name for v in cache.model_description(mid).modelVariables} for mid in (PLANT, CONTROLLER)}
    plant, ctrl = {}, {}
    for name, value in values.items():
        if name.startswith("plant."):
            plant[name[len("plant."):]] = value
        elif name.startswith("controller."):
            ctrl[name[len("controller."):]] = value
        else:
            if name not in names[PLANT] and name not in names[CONTROLLER]:
                raise KeyError(f"neither FMU has a variable {name!r}")
            if name in names[PLANT]:
                plant[name] = value
            if name in names[CONTROLLER]:
                ctrl[name] = value
    return plant, ctrl


class ClosedLoop:
    """`V_error_last_cycle`, `altitude_error_last_cycle`: the tracking errors' means over the last flapping
    cycle (the plant's flap.frequency), where `*_end` is the last sample, flapping ripple included."""

    OUTPUTS = ["V_error_rms", "altitude_error_rms", "V_error_end", "altitude_error_end", "V_error_last_cycle",
               "altitude_error_last_cycle", "theta_max", "featherAmplitude_end", "tailDeflection_end"]
    FMUS = (PLANT, CONTROLLER)
    SETS = {PLANT: LOOP_SETS[PLANT],
            CONTROLLER: {**LOOP_SETS[CONTROLLER], "V_ref": "the default V0 plus the v_step setting",
                         "altitude_ref": "the default altitude0 plus the altitude_step setting"}}

    def __init__(self, t_end=8.0, h=1e-3, dv0=-0.5, dalpha0=math.radians(2.0), v_step=(3.0, 0.5),
                 altitude_step=(5.0, 2.0)):
        self.base = master.Scenario(t_end=float(t_end), h=float(h), dv0=float(dv0), dalpha0=float(dalpha0),
                                    v_step=tuple(v_step), altitude_step=tuple(altitude_step))

    def run(self, cache, values):
        plant_values, ctrl_values = split_values(cache, values)
        sc = master.Scenario(**{**self.base.__dict__, "plant_params": plant_values,
                                "controller_params": ctrl_values})
        with cache.borrow(PLANT) as plant, cache.borrow(CONTROLLER) as ctrl:
            columns, rows = master.fly_ordered(plant, ctrl, sc)
        data = np.array(rows)
        col = {c: data[:, j] for j, c in enumerate(columns)}
        e_v, e_h = col["V"] - col["V_ref"], col["altitude"] - col["altitude_ref"]
        t = col["time"]
        period = 1.0 / value_of(cache, PLANT, plant_values, "flap.frequency")
        t0 = max(t[0], t[-1] - period)
        return {"V_error_rms": float(np.sqrt(np.mean(e_v ** 2))),
                "altitude_error_rms": float(np.sqrt(np.mean(e_h ** 2))),
                "V_error_end": float(e_v[-1]), "altitude_error_end": float(e_h[-1]),
                "V_error_last_cycle": cycle_mean(t, e_v, t0, t[-1]),
                "altitude_error_last_cycle": cycle_mean(t, e_h, t0, t[-1]),
                "theta_max": float(np.max(np.abs(col["theta"]))),
                "featherAmplitude_end": float(col["featherAmplitude"][-1]),
                "tailDeflection_end": float(col["tailDeflection"][-1])}


SCENARIOS = {"wind-tunnel": WindTunnel, "trim": Trim, "closed-loop": ClosedLoop}


def targets(scenario, name, variables):
    """[(model identifier, variable)] that a point's `name` goes to in `scenario` (a class of SCENARIOS), as its
    run routes it: in a scenario of one FMU the name as it is; of both, `plant.` / `controller.` to that FMU,
    an unprefixed name to each FMU that has it. `variables`: {model identifier: {name: variable}}."""
    if len(scenario.FMUS) > 1:
        for prefix, mid in PREFIXES.items():
            if name.startswith(prefix):
                return [(mid, name[len(prefix):])] if name[len(prefix):] in variables[mid] else []
    return [(mid, name) for mid in scenario.FMUS if name in variables[mid]]


def settable_names(scenario, variables):
    """Every name a point of `scenario` may set (the parameters and inputs it does not set itself)."""
    names = set()
    for mid in scenario.FMUS:
        own = {n for n, v in variables[mid].items()
               if v.causality in ("parameter", "input") and n not in scenario.SETS.get(mid, {})}
        names |= own
        if len(scenario.FMUS) > 1:
            prefix = next(p for p, m in PREFIXES.items() if m == mid)
            names |= {prefix + n for n in own}
    return names


def check_names(scenario_name, names, model_descriptions):
    """Refuse (`Refused`, one line naming every bad name) the names a point of the scenario cannot set: no FMU of
    the scenario has it (with the closest valid names, difflib), it is not a parameter or an input, or the
    scenario sets it itself. `model_descriptions`: {model identifier: fmpy ModelDescription}."""
    scenario = SCENARIOS[scenario_name]
    variables = {mid: {v.name: v for v in md.modelVariables} for mid, md in model_descriptions.items()}
    valid = None
    problems = []
    for name in names:
        found = targets(scenario, name, variables)
        if not found:
            valid = valid if valid is not None else sorted(settable_names(scenario, variables))
            bare = next((name[len(p):] for p in PREFIXES if name.startswith(p)), name)
            close = list(dict.fromkeys(difflib.get_close_matches(name, valid, n=3)
                                       + difflib.get_close_matches(bare, valid, n=3)))[:3]
            fmus = " or ".join(scenario.FMUS)
            problems.append(f"{fmus} has no variable {name!r}"
                            + (f" (closest: {', '.join(close)})" if close else ""))
            continue
        sets = [(mid, v) for mid, v in found if v in scenario.SETS.get(mid, {})]
        if sets:
            mid, v = sets[0]
            problems.append(f"the {scenario_name} scenario sets {name} itself ({mid} {v} = "
                            f"{scenario.SETS[mid][v]}): drop it from --set and --vary")
            continue
        fixed = [(mid, v) for mid, v in found if variables[mid][v].causality not in ("parameter", "input")]
        if fixed:
            mid, v = fixed[0]
            causality = variables[mid][v].causality
            problems.append(f"{name} is {'an' if causality[0] in 'aeiou' else 'a'} {causality} of {mid}: a point "
                            "sets parameters and inputs only")
    if problems:
        raise Refused("; ".join(problems))


def make(name, **settings):
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; one of {', '.join(SCENARIOS)}")
    try:
        return SCENARIOS[name](**settings)
    except TypeError as exc:  # an unknown setting
        raise ValueError(f"{name}: {exc}") from exc
