"""Designs: the points of a sweep, each a dict {FMI variable name: value}.

A factor is `NAME=SPEC`: for a grid, `a,b,c` (those values) or `lo:hi:n` (n values from lo to hi, ends
included); for a random design `lo:hi` (a range). `fixed` values go into every point unchanged. Values are
SI, as the modelDescription declares them (angles in rad). Booleans are `true`/`false`.
"""

import itertools

import numpy as np


def parse_value(text):
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    try:
        return int(t)
    except ValueError:
        return float(t)


def split_assignment(text):
    name, sep, spec = text.partition("=")
    if not sep or not name.strip():
        raise ValueError(f"expected NAME=VALUE, got {text!r}")
    return name.strip(), spec.strip()


def grid_values(spec):
    """`a,b,c` or `lo:hi:n`."""
    if ":" in spec:
        parts = spec.split(":")
        if len(parts) != 3:
            raise ValueError(f"grid range must be lo:hi:n, got {spec!r}")
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
        return [float(x) for x in np.linspace(lo, hi, n)]
    return [parse_value(x) for x in spec.split(",")]


def grid(factors, fixed=None):
    """The full factorial design: every combination of the factors' values (the last factor varies fastest)."""
    names = list(factors)
    return [{**(fixed or {}), **dict(zip(names, combo))}
            for combo in itertools.product(*(factors[n] for n in names))]


def latin_hypercube(ranges, n, seed, fixed=None):
    """n points, each factor's range cut into n equal strata with one point in each, strata paired at random;
    within a stratum uniform. Reproducible from `seed` (numpy's PCG64)."""
    rng = np.random.default_rng(seed)
    columns = {}
    for name, (lo, hi) in ranges.items():
        u = (rng.permutation(n) + rng.random(n)) / n
        columns[name] = lo + (hi - lo) * u
    return [{**(fixed or {}), **{name: float(columns[name][i]) for name in ranges}} for i in range(n)]


def uniform(ranges, n, seed, fixed=None):
    """n points uniform in the box of the ranges, reproducible from `seed`."""
    rng = np.random.default_rng(seed)
    columns = {name: lo + (hi - lo) * rng.random(n) for name, (lo, hi) in ranges.items()}
    return [{**(fixed or {}), **{name: float(columns[name][i]) for name in ranges}} for i in range(n)]


def parse_range(spec):
    parts = spec.split(":")
    if len(parts) != 2:
        raise ValueError(f"a random design's factor is lo:hi, got {spec!r}")
    return float(parts[0]), float(parts[1])


def build(kind, factor_specs, fixed_specs=(), samples=None, seed=0):
    """The design from command-line style specs (lists of `NAME=SPEC`)."""
    fixed = dict(split_assignment(s) for s in fixed_specs)
    fixed = {k: parse_value(v) for k, v in fixed.items()}
    specs = [split_assignment(s) for s in factor_specs]
    both = sorted({name for name, _ in specs} & set(fixed))
    if both:
        raise ValueError(f"both varied and fixed: {', '.join(both)}")
    if kind == "grid":
        return grid({name: grid_values(spec) for name, spec in specs}, fixed)
    if samples is None or samples < 1:
        raise ValueError(f"a {kind} design needs --samples N")
    ranges = {name: parse_range(spec) for name, spec in specs}
    if kind == "lhs":
        return latin_hypercube(ranges, samples, seed, fixed)
    if kind == "uniform":
        return uniform(ranges, samples, seed, fixed)
    raise ValueError(f"unknown design {kind!r}: grid, lhs or uniform")
