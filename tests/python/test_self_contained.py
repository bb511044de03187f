"""The repository stands on its own: no tracked file reads or cites a folder outside it.

`scripts/isolated-clone.sh` (run by CI) proves it by running the tests in a fresh clone with every
`shared` folder hidden; this test says which line is at fault before anything runs, and also
catches citations in docs and comments that no test would execute.
"""
import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]

# A sibling folder of the checkout, a design note or data set outside it, or a user's or the
# workplace's absolute path. Built from pieces so that this file does not match itself.
FORBIDDEN = [
    re.compile(re.escape("../" + "shared")),
    re.compile(r"\bshared/(reference|design|paper|hooks)\b"),
    re.compile(r"(?<![\w.])/(work|root|home|Users)/"),
]

# Binary or generated files that cannot cite anything.
SKIP_SUFFIXES = {".fmu", ".so", ".png", ".lock"}


def tracked_files():
    out = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, check=True, capture_output=True
    ).stdout
    return [ROOT / p for p in out.decode().split("\0") if p]


def test_no_tracked_file_points_outside_the_repository():
    offenders = []
    for path in tracked_files():
        if path.suffix in SKIP_SUFFIXES or not path.is_file():
            continue
        data = path.read_bytes()
        if b"\0" in data:  # binary (fuzz seeds)
            continue
        for n, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            if any(p.search(line) for p in FORBIDDEN):
                offenders.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()[:120]}")
    assert not offenders, "lines that point outside the repository:\n" + "\n".join(offenders)
