"""Where the FMUs under test are: $ANIMALOPTER_FMU_DIR, else <repo>/target/fmu (fmu-build's default). The
repository's Python package (python/animalopter_sweep) is importable from the tests."""

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "python"))
FMU_DIR = Path(os.environ.get("ANIMALOPTER_FMU_DIR", REPO / "target" / "fmu"))
MODEL_IDENTIFIERS = ["Animalopter", "NidController", "Atmosphere"]


@pytest.fixture(params=MODEL_IDENTIFIERS)
def fmu_path(request):
    path = FMU_DIR / f"{request.param}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} not found: build the FMUs with `cargo run --release -p fmu-build`")
    return path
