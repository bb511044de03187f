"""Third-party FMI tools accept both FMUs: fmpy's validator (fmpy.validation) and simulator, and fmu_manipulation_toolbox's
checker (`fmutool -check`). These are independent implementations of the standard's rules, so passing
them is the closest thing to a compliance certificate available here."""

import math
import re
import subprocess
import sys
from pathlib import Path

import fmpy
from fmpy.model_description import read_model_description
from fmpy.validation import validate_fmu


def test_fmpy_validate_reports_no_problems(fmu_path):
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "\n".join(problems)


def test_fmpy_simulates_default_experiment(fmu_path):
    md = read_model_description(str(fmu_path))
    assert md.defaultExperiment is not None, "no DefaultExperiment"
    assert md.defaultExperiment.stopTime is not None
    result = fmpy.simulate_fmu(str(fmu_path), fmi_type="CoSimulation")
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outputs, "no outputs"
    # fmpy keeps the DefaultExperiment attributes as the strings of the XML.
    start = float(md.defaultExperiment.startTime or 0.0)
    stop = float(md.defaultExperiment.stopTime)
    times = result["time"]
    assert math.isclose(times[0], start) and math.isclose(times[-1], stop, rel_tol=1e-9, abs_tol=1e-9)
    bad = [name for name in outputs if not all(math.isfinite(float(x)) for x in result[name])]
    assert bad == [], f"non-finite outputs: {bad}"
    print(f"{fmu_path.name}: {len(times)} points to t={times[-1]}, {len(outputs)} outputs finite")


def test_fmutool_check_reports_no_error(fmu_path):
    fmutool = Path(sys.executable).with_name("fmutool")
    run = subprocess.run(
        [str(fmutool), "-input", str(fmu_path), "-check"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    output = run.stdout + run.stderr
    print(output)
    assert run.returncode == 0, output
    # fmutool logs "LEVEL    | message"; its exit code is non-zero when a checker logged an error,
    # and the level prefix is checked too in case a future version changes that.
    problems = [line for line in output.splitlines() if re.match(r"\s*(ERROR|CRITICAL|FATAL)\b", line)]
    assert problems == [], "\n".join(problems)
