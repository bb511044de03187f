"""The animalopter closed loop in Python masters: fmpy's FMU2Slave (same coupling as the Rust master
crates/test-kit/src/master.rs), fmpy's SSP simulator on examples/ssp/SystemStructure.ssd, and a
container FMU made by fmu_manipulation_toolbox's fmucontainer. Shared by test_closed_loop.py.

As a script: `python tests/python/closed_loop.py ssp|container` writes target/fmu/ClosedLoop.ssp (the shipped
SSD: commands held at the trim) or target/fmu/container/ClosedLoop.fmu from the FMUs in target/fmu.

The fmpy master itself (coupling, scenario) is animalopter_sweep.master (python/), which the sweep tool runs
too; this module gives it freshly extracted FMUs.
"""

import csv
import os
import shutil
import subprocess
import sys
import zipfile
from dataclasses import replace
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "python"))

from animalopter_sweep.fmu import Instance  # noqa: E402
from animalopter_sweep.master import (CONTROLS, MEASURED, Scenario, fly_ordered, initial_parameters,  # noqa: E402,F401
                                      real_starts, references)

FMU_DIR = Path(os.environ.get("ANIMALOPTER_FMU_DIR", REPO / "target" / "fmu"))
SSD = REPO / "examples" / "ssp" / "SystemStructure.ssd"
TURBULENCE_SSD = REPO / "examples" / "ssp" / "Turbulence.ssd"


def fmu_path(model_identifier):
    path = FMU_DIR / f"{model_identifier}.fmu"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: build the FMUs with `cargo run --release -p fmu-build`")
    return path


def plant_defaults():
    from fmpy import read_model_description
    return real_starts(read_model_description(str(fmu_path("Animalopter"))))


class Slave(Instance):
    """An instance of the FMU in FMU_DIR, extracted into its own temporary directory (removed by free)."""

    def __init__(self, model_identifier, instance_name):
        from fmpy import extract, read_model_description
        path = fmu_path(model_identifier)
        self.unzipdir = extract(str(path))
        super().__init__(self.unzipdir, read_model_description(str(path)), instance_name)

    def free(self):
        self.fmu.terminate()
        super().free()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def fly_fmpy(sc):
    """The Rust master's `Ordered` coupling on fmpy (animalopter_sweep.master.fly_ordered) on freshly extracted
    FMUs. Returns rows like the Rust CSV."""
    plant, ctrl = Slave("Animalopter", "plant"), Slave("NidController", "controller")
    try:
        return fly_ordered(plant, ctrl, sc)
    finally:
        plant.free()
        ctrl.free()


COMMANDS = ["V_ref", "altitude_ref"]
SSD_NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}


def references_ssv():
    """The controller's parameter set resources/references.ssv: V_ref and altitude_ref at the plant's default
    V0 and altitude0 (the trim), read from the Animalopter.fmu that is packed, so the number lives only in the
    plant's variable table."""
    defaults = plant_defaults()
    params = "".join(f'    <ssv:Parameter name="{name}"><ssv:Real value="{defaults[start]!r}"/></ssv:Parameter>\n'
                     for name, start in zip(COMMANDS, ["V0", "altitude0"]))
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
            'version="1.0" name="references">\n  <ssv:Parameters>\n' + params + '  </ssv:Parameters>\n'
            '</ssv:ParameterSet>\n')


def commanded_ssd():
    """SystemStructure.ssd with the commands V_ref and altitude_ref as inputs of the system, connected to the
    controller's inputs of the same names: what `fly_ssp` gives commands over time through. Without `input`
    for them, fmpy.ssp.simulate_ssp feeds them 0 (its connectors start at 0), which is why the shipped SSD
    leaves them unconnected."""
    import xml.etree.ElementTree as ET
    for prefix, uri in SSD_NS.items():
        ET.register_namespace(prefix, uri)
    root = ET.parse(SSD).getroot()
    system = root.find("ssd:System", SSD_NS)
    ssd, ssc = (f"{{{SSD_NS[k]}}}" for k in ("ssd", "ssc"))
    connectors = ET.Element(ssd + "Connectors")
    system.insert(0, connectors)
    controller = system.find("ssd:Elements/ssd:Component[@name='controller']/ssd:Connectors", SSD_NS)
    connections = system.find("ssd:Connections", SSD_NS)
    for name in COMMANDS:
        for parent in (connectors, controller):
            ET.SubElement(ET.SubElement(parent, ssd + "Connector", name=name, kind="input"), ssc + "Real")
        ET.SubElement(connections, ssd + "Connection", startConnector=name, endElement="controller",
                      endConnector=name)
    return ET.tostring(root, encoding="unicode", xml_declaration=True)


def build_ssp(out=None, commands=False):
    """ClosedLoop.ssp: SystemStructure.ssd, both FMUs and the controller's parameter set (`references_ssv`)
    under resources/. With `commands`, the SSD of `commanded_ssd` (V_ref and altitude_ref system inputs)."""
    out = Path(out or FMU_DIR / "ClosedLoop.ssp")
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        if commands:
            z.writestr("SystemStructure.ssd", commanded_ssd())
        else:
            z.write(SSD, "SystemStructure.ssd")
        z.writestr("resources/references.ssv", references_ssv())
        for mid in ["Animalopter", "NidController"]:
            z.write(fmu_path(mid), f"resources/{mid}.fmu")
    return out


def turbulence_ssv(severity="light", seed=1):
    """The Atmosphere's parameter set resources/turbulence.ssv of Turbulence.ssd: the Dryden severity (an
    Enumeration, by item name as SSP writes it) and the seed. fmpy's simulate_ssp reads no parameter
    bindings: give it the same values as `atmosphere.*` in its parameter_set (`turbulence_parameters`)."""
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
            'version="1.0" name="turbulence">\n  <ssv:Parameters>\n'
            f'    <ssv:Parameter name="turbulence.severity"><ssv:Enumeration value="{severity}"/></ssv:Parameter>\n'
            f'    <ssv:Parameter name="turbulence.seed"><ssv:Integer value="{seed}"/></ssv:Parameter>\n'
            '  </ssv:Parameters>\n</ssv:ParameterSet>\n')


def turbulence_parameters(severity="light", seed=1):
    """`turbulence_ssv` as fmpy's simulate_ssp takes it: a parameter set of `atmosphere.*` values, the
    severity as its number in the Atmosphere's modelDescription."""
    from types import SimpleNamespace
    from fmpy import read_model_description
    md = read_model_description(str(fmu_path("Atmosphere")))
    items = next(t for t in md.typeDefinitions if t.name == "TurbulenceSeverity").items
    value = 1 + [i.name for i in items].index(severity)
    return SimpleNamespace(parameters=[SimpleNamespace(name="atmosphere.turbulence.severity", value=value),
                                       SimpleNamespace(name="atmosphere.turbulence.seed", value=seed)])


def build_turbulence_ssp(out=None, severity="light", seed=1):
    """ClosedLoopTurbulence.ssp: Turbulence.ssd, the three FMUs, the controller's commands at the trim
    (`references_ssv`) and the Atmosphere's turbulence (`turbulence_ssv`) under resources/."""
    out = Path(out or FMU_DIR / "ClosedLoopTurbulence.ssp")
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(TURBULENCE_SSD, "SystemStructure.ssd")
        z.writestr("resources/references.ssv", references_ssv())
        z.writestr("resources/turbulence.ssv", turbulence_ssv(severity, seed))
        for mid in ["Animalopter", "NidController", "Atmosphere"]:
            z.write(fmu_path(mid), f"resources/{mid}.fmu")
    return out


def initial_controls(sc):
    """The controller's controls at t = 0 for the scenario's start, as the Rust master and `fly_fmpy` give them
    to the plant in initialization mode (the controller given the plant's initial outputs and the commands at
    t = 0): the first row of a one-step `fly_fmpy`. Returns (featherAmplitude, tailDeflection)."""
    columns, rows = fly_fmpy(replace(sc, t_end=sc.h))
    return tuple(rows[0][columns.index(c)] for c in CONTROLS)


def ssp_parameters(sc):
    """The SSP parameter set of the scenario: the plant's perturbed start and, as the plant's initial
    `featherAmplitude`/`tailDeflection`, the controller's initial controls (`initial_controls`).

    Why the controls: fmpy's SSP simulator initializes every FMU alone, and the plant builds its initial
    flight state at fmi2ExitInitializationMode from the controls it holds then (lag states after the warm-up
    cycle, the cycle means that feed the tail). With its own start values (the design trim) it starts from
    another periodic state than the plant of the Rust master, which holds the controller's first controls
    there: an initial-state difference that does not shrink with h (docs/closed-loop.md, "The SSP run").
    fmpy's simulator has no connector start values, so these are given as the plant's input start values."""
    defaults = plant_defaults()
    params = dict(initial_parameters(sc, defaults))
    params.update(zip(CONTROLS, initial_controls(sc)))
    return params


# fmpy's SSP player writes its connectors, 0 at the start, into the plant before the first step: the plant keeps
# the warm-up of the controls above instead of flying it again with those zeros (init.followControls).
SSP_BOOLEANS = {"init.followControls": False}


def fly_ssp(sc, ssp):
    """fmpy.ssp.simulate_ssp on `ssp` as build_ssp(commands=True) makes it (Jacobi: every component steps with
    the connector values of the previous communication point; connectors start at 0; the plant starts with the
    controls of `ssp_parameters`). Returns its structured array."""
    from types import SimpleNamespace
    from fmpy.ssp.simulation import simulate_ssp
    defaults = plant_defaults()
    params = [SimpleNamespace(name=f"plant.{k}", value=v) for k, v in ssp_parameters(sc).items()]
    params += [SimpleNamespace(name=f"plant.{k}", value=float(v)) for k, v in SSP_BOOLEANS.items()]
    return simulate_ssp(str(ssp), stop_time=sc.t_end, step_size=sc.h,
                        parameter_set=SimpleNamespace(parameters=params),
                        input={"V_ref": lambda t: references(sc, defaults, t)[0],
                               "altitude_ref": lambda t: references(sc, defaults, t)[1]})


SSP_QUIRKS = ("zero_start", "late_commands", "running_clock")


def emulate_ssp(sc, quirks=SSP_QUIRKS):
    """fmpy.ssp.simulate_ssp's loop (FMPy 0.3.32) on FMU2Slave, for finding what makes it differ from the Rust
    master (docs/closed-loop.md, "The SSP run"). The plant starts as `fly_ssp` starts it (`ssp_parameters`).
    Per communication point, plant then controller: set inputs from the connectors, step, read outputs; then
    the connections copy outputs to inputs. With all `quirks` it is simulate_ssp call for call; without any it
    is the Rust master's Jacobi coupling:
    - "zero_start": connectors start at 0 (plant controls 0 over the first step, the controller's first sample
      with measurements and commands 0) instead of the values at the end of initialization;
    - "late_commands": the commands reach the controller through the connections, one step late;
    - "running_clock": the communication point is a running sum of h, not k·h.
    Returns ({channel: values after each step}, times), like test_closed_loop.ssp_run."""
    plant, ctrl = Slave("Animalopter", "plant"), Slave("NidController", "controller")
    defaults = real_starts(plant.md)
    p, c = plant.fmu, ctrl.fmu
    y_vrs, u_in = plant.vrs(MEASURED), plant.vrs(CONTROLS)
    cy_in, cu_out, ref_vrs = ctrl.vrs(MEASURED), ctrl.vrs(CONTROLS), ctrl.vrs(["V_ref", "altitude_ref"])
    try:
        for fmu in (p, c):
            fmu.setupExperiment(startTime=0.0)
        params = ssp_parameters(sc)
        p.setReal(plant.vrs(params), list(params.values()))
        p.setBoolean(plant.vrs(SSP_BOOLEANS), list(SSP_BOOLEANS.values()))
        if "zero_start" not in quirks or "late_commands" not in quirks:
            c.setReal(ref_vrs, list(references(sc, defaults, 0.0)))  # as the Rust master
        for fmu in (p, c):
            fmu.enterInitializationMode()
        if "zero_start" not in quirks:
            c.setReal(cy_in, p.getReal(y_vrs))
        for fmu in (p, c):
            fmu.exitInitializationMode()
        zero = "zero_start" in quirks
        y, u = ([0.0] * 5, [0.0] * 2) if zero else (p.getReal(y_vrs), c.getReal(cu_out))
        r = [0.0, 0.0] if zero else list(references(sc, defaults, 0.0))
        out, times, t = {ch: [] for ch in MEASURED + CONTROLS}, [], 0.0
        for k in range(round(sc.t_end / sc.h)):
            if "running_clock" not in quirks:
                t = k * sc.h
            command = list(references(sc, defaults, t))
            if "late_commands" not in quirks:
                r = command
            p.setReal(u_in, u)
            p.doStep(t, sc.h)
            c.setReal(cy_in, y)
            c.setReal(ref_vrs, r)
            c.doStep(t, sc.h)
            y, u, r = p.getReal(y_vrs), c.getReal(cu_out), command
            for name, value in zip(MEASURED + CONTROLS, list(y) + list(u)):
                out[name].append(value)
            times.append(t + sc.h)
            t += sc.h
        return out, times
    finally:
        plant.free()
        ctrl.free()


CONTAINER_OUTPUTS = [("Animalopter.fmu", n) for n in MEASURED + ["x"]] + \
                    [("NidController.fmu", n) for n in CONTROLS + ["theta_ref"]]


RESET_INPUT = "plant.reset"


def container_description(sc, defaults):
    """The fmucontainer CSV: both FMUs, the loop's links, the commands as container inputs, the measured
    plant outputs and the controls as container outputs (prefixed plant./controller.), the perturbed start
    as START values of the plant, and the plant's `container.reset` (option -reset-ports) as the container
    input `plant.reset`.

    Why the reset: fmucontainer initializes the FMUs in link order and cuts the loop before the plant, so
    the plant leaves initialization with its inputs at the container's link buffers, which start at 0
    (a START value on a linked input is overwritten by the link). The plant builds its initial flight state
    (lag states, cycle means, internal step) from the controls at fmi2ExitInitializationMode, so it would
    start from the periodic state of featherAmplitude = tailDeflection = 0 and then fly with the
    controller's 0.25 rad: a start-up transient that does not shrink with h. Raising `plant.reset` for the
    first step makes the container reset the plant and initialize it again at t = 0 with its inputs at the
    controller's initial outputs, which is how the Rust master initializes it (plant inputs set to the
    controller's outputs in initialization mode)."""
    lines = ["rule;from_fmu;from_port;to_fmu;to_port", "FMU;Animalopter.fmu;;;", "FMU;NidController.fmu;;;"]
    lines += [f"LINK;Animalopter.fmu;{m};NidController.fmu;{m}" for m in MEASURED]
    lines += [f"LINK;NidController.fmu;{u};Animalopter.fmu;{u}" for u in CONTROLS]
    lines += [f"INPUT;;{r};NidController.fmu;{r}" for r in ["V_ref", "altitude_ref"]]
    lines.append(f"INPUT;;{RESET_INPUT};Animalopter.fmu;container.reset")
    for fmu, port in CONTAINER_OUTPUTS:
        prefix = "plant" if fmu.startswith("Animalopter") else "controller"
        lines.append(f"OUTPUT;{fmu};{port};;{prefix}.{port}")
    lines += [f"START;Animalopter.fmu;{k};{v!r};" for k, v in initial_parameters(sc, defaults).items()]
    return "\n".join(lines) + "\n"


def build_container(sc, workdir):
    """ClosedLoop.fmu in `workdir`, made by `fmucontainer` with step sc.h (explicit ports and links only)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for mid in ["Animalopter", "NidController"]:
        shutil.copy(fmu_path(mid), workdir / f"{mid}.fmu")
    (workdir / "ClosedLoop.csv").write_text(container_description(sc, plant_defaults()))
    tool = Path(sys.executable).with_name("fmucontainer")
    run = subprocess.run([str(tool), "-fmu-directory", str(workdir), "-container", f"ClosedLoop.csv:{sc.h!r}",
                          "-no-auto-input", "-no-auto-output", "-no-auto-link", "-reset-ports"],
                         capture_output=True, text=True, timeout=600)
    log = run.stdout + run.stderr
    if run.returncode != 0 or not (workdir / "ClosedLoop.fmu").is_file():
        raise RuntimeError(f"fmucontainer failed ({run.returncode}):\n{log}")
    return workdir / "ClosedLoop.fmu", log


def fly_container(sc, container):
    """The container FMU simulated by fmpy at step sc.h, with the commands as input signals and
    `plant.reset` true over the first step only (a Boolean input: fmpy holds it, no interpolation), which
    re-initializes the plant with the controller's initial controls (see `container_description`)."""
    import numpy as np
    import fmpy
    defaults = plant_defaults()
    times = sorted({0.0, sc.h, sc.v_step[0], sc.altitude_step[0], sc.t_end})
    rows = []
    for i, t in enumerate(times):
        if i > 0:
            rows.append((t,) + references(sc, defaults, times[i - 1]) + (False,))  # hold up to the step
        rows.append((t,) + references(sc, defaults, t) + (t == 0.0,))
    signals = np.array(rows, dtype=[("time", np.float64), ("V_ref", np.float64), ("altitude_ref", np.float64),
                                    (RESET_INPUT, np.bool_)])
    return fmpy.simulate_fmu(str(container), fmi_type="CoSimulation", stop_time=sc.t_end, step_size=sc.h,
                             output_interval=sc.h, input=signals)


def run_rust(sc, out, coupling="ordered"):
    """The Rust master (examples/closed_loop.rs) on the same scenario; returns (columns, rows)."""
    cmd = ["cargo", "run", "--quiet", "--release", "--example", "closed_loop", "--",
           "--no-plots", "--out", str(out), "--fmu-dir", str(FMU_DIR), "--coupling", coupling] + sc.cli()
    run = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=1800)
    if run.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{run.stderr}")
    return read_csv(Path(out) / "closed_loop.csv")


def read_csv(path):
    with open(path) as f:
        reader = csv.reader(f)
        columns = next(reader)
        return columns, [[float(x) for x in r] for r in reader]


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "ssp"
    if what == "ssp":
        print(build_ssp())
    elif what == "container":
        print(build_container(Scenario(), FMU_DIR / "container")[0])
    elif what == "turbulence":
        print(build_turbulence_ssp())
    else:
        sys.exit(f"usage: {sys.argv[0]} ssp|container|turbulence")
