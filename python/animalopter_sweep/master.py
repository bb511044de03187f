"""The closed loop of plant and NID controller on fmpy, with the Rust master's `Ordered` coupling
(crates/test-kit/src/master.rs; wiring as in the interface: plant outputs V, alpha, theta, q, altitude
→ controller inputs of the same names, controller outputs featherAmplitude, tailDeflection → plant inputs).

Shared by the sweep's closed-loop scenario and by tests/python/closed_loop.py (which checks it bitwise against
the Rust master). It takes instances already in the FMI state *instantiated* (`fmu.Instance`), so a sweep
worker runs it on its cached, reset instances; it leaves them initialized (the caller terminates them).

The scenario is the Rust example's: start off trim (V0 + dv0, alpha0 and theta0 + dalpha0), a step in V_ref
from the plant's default V0, a step in altitude_ref from the default altitude0.
"""

import math
from dataclasses import dataclass, field

MEASURED = ["V", "alpha", "theta", "q", "altitude"]
CONTROLS = ["featherAmplitude", "tailDeflection"]


@dataclass
class Scenario:
    t_end: float = 8.0
    h: float = 1e-3
    dv0: float = -0.5
    dalpha0: float = math.radians(2.0)
    v_step: tuple = (3.0, 0.5)
    altitude_step: tuple = (5.0, 2.0)
    # > 0: V_ref ramps to its step value at this rate (m/s²) from the step time, instead of jumping.
    v_ramp: float = 0.0
    plant_params: dict = field(default_factory=dict)
    controller_params: dict = field(default_factory=dict)

    def cli(self):
        """The same scenario as options of the Rust example (which sets plant parameters only)."""
        if self.controller_params or self.v_ramp > 0:
            raise ValueError("the Rust example takes no controller parameters and no V_ref ramp")
        args = ["--t-end", repr(self.t_end), "--step", repr(self.h), "--dv0", repr(self.dv0),
                "--dalpha0", repr(math.degrees(self.dalpha0)),
                "--v-step", f"{self.v_step[0]!r},{self.v_step[1]!r}",
                "--altitude-step", f"{self.altitude_step[0]!r},{self.altitude_step[1]!r}"]
        for name, value in self.plant_params.items():
            args += ["--plant", f"{name}={value!r}"]
        return args


def real_starts(model_description):
    return {v.name: float(v.start) for v in model_description.modelVariables
            if v.type == "Real" and v.start is not None}


def initial_parameters(sc, defaults):
    """The plant parameters of the perturbed start (the scenario's plant_params last, so they win)."""
    params = {"V0": defaults["V0"] + sc.dv0, "alpha0": defaults["alpha0"] + sc.dalpha0,
              "theta0": defaults["theta0"] + sc.dalpha0}
    params.update(sc.plant_params)
    return params


def references(sc, defaults, t):
    t_step, dv = sc.v_step
    if t < t_step:
        dv = 0.0
    elif sc.v_ramp > 0:
        dv = math.copysign(min(abs(dv), sc.v_ramp * (t - t_step)), dv)
    v = defaults["V0"] + dv
    h = defaults["altitude0"] + (sc.altitude_step[1] if t >= sc.altitude_step[0] else 0.0)
    return v, h


def fly_ordered(plant, ctrl, sc):
    """At each communication point plant outputs → controller inputs → controller outputs → plant inputs, then
    both step over h. `plant`, `ctrl`: instantiated `fmu.Instance`s. Returns (columns, rows) like the Rust
    master's CSV: time, every Real output of the plant, the controls, theta_ref, V_ref, altitude_ref."""
    defaults = real_starts(plant.md)
    p, c = plant.fmu, ctrl.fmu
    p.setupExperiment(startTime=0.0, stopTime=sc.t_end)
    c.setupExperiment(startTime=0.0, stopTime=sc.t_end)
    plant.set(initial_parameters(sc, defaults))
    ctrl.set(sc.controller_params)
    ref_vrs = ctrl.vrs(["V_ref", "altitude_ref"])
    c.setReal(ref_vrs, list(references(sc, defaults, 0.0)))
    y_vrs, u_in = plant.vrs(MEASURED), plant.vrs(CONTROLS)
    cy_in, cu_out = ctrl.vrs(MEASURED), ctrl.vrs(CONTROLS + ["theta_ref"])
    outputs = [v.name for v in plant.md.modelVariables if v.causality == "output" and v.type == "Real"]
    all_y = plant.vrs(outputs)
    p.enterInitializationMode()
    c.enterInitializationMode()
    c.setReal(cy_in, p.getReal(y_vrs))
    p.setReal(u_in, c.getReal(cu_out)[:2])
    p.exitInitializationMode()
    c.exitInitializationMode()
    columns = ["time"] + outputs + CONTROLS + ["theta_ref", "V_ref", "altitude_ref"]
    rows = []
    n = round(sc.t_end / sc.h)
    for k in range(n + 1):
        t = k * sc.h
        refs = references(sc, defaults, t)
        c.setReal(ref_vrs, list(refs))
        c.setReal(cy_in, p.getReal(y_vrs))
        u = c.getReal(cu_out)
        p.setReal(u_in, u[:2])
        rows.append([t] + list(p.getReal(all_y)) + list(u) + list(refs))
        if k == n:
            break
        p.doStep(t, sc.h)
        c.doStep(t, sc.h)
    return columns, rows
