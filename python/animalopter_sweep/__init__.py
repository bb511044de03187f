"""animalopter_sweep: design-space sweeps of the animalopter FMUs on dask.distributed (docs/sweeps.md).

`python -m animalopter_sweep --help` for the command line; modules: `design` (grid, Latin hypercube, uniform),
`scenarios` (wind tunnel, trim, closed loop), `runner` (serial and dask runs, the per-worker FMU cache),
`fmu` (extract once, reset and reuse instances), `master` (the closed-loop fmpy master), `results` (CSV, plots).
"""


class Refused(Exception):
    """A sweep that cannot work, refused before any point runs: the message is one line for the user (the command
    line prints it and exits with status 2)."""
