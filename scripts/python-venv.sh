#!/usr/bin/env bash
# Makes sure .venv (at the repository root) has the pinned Python tools of tests/python/requirements.txt:
# creates it if it is missing, installs the requirements again into one that lacks any of them (e.g. after a
# package was added to requirements.txt). Used by ./run-tests and ./run-sweep.
set -euo pipefail
cd "$(dirname "$0")/.."

venv=.venv
if ! "$venv/bin/python" -c 'import fmpy, pytest, fmu_manipulation_toolbox, dask, distributed, matplotlib' 2>/dev/null; then
    python3 -m venv "$venv"
    # `python -m pip`, not bin/pip: a venv copied from elsewhere keeps the old path in its scripts' shebangs.
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
fi
