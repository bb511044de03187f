"""Command line: `python -m animalopter_sweep run ...` (a sweep) and `python -m animalopter_sweep bench` (points per
second on 1 and 2 local workers). See docs/sweeps.md."""

import argparse
import math
import os
import re
import sys
import time
from collections import Counter
from pathlib import Path

from . import Refused, design, fmu, results, runner, scenarios

REPO = Path(__file__).resolve().parents[2]
PROG = "python -m animalopter_sweep"


def settings_of(specs):
    """`--setting NAME=VALUE` → scenario keyword arguments (numbers; `a,b` for a pair such as v_step)."""
    out = {}
    for s in specs:
        name, value = design.split_assignment(s)
        parts = [design.parse_value(v) for v in value.split(",")]
        out[name.replace("-", "_")] = parts[0] if len(parts) == 1 else tuple(parts)
    return out


def print_progress(done, total):
    print(f"\r[{'#' * (40 * done // total):<40}] {done}/{total}", end="\n" if done == total else "",
          file=sys.stderr, flush=True)


def model_descriptions(fmu_dir, model_identifiers):
    """{model identifier: fmpy ModelDescription} read from <fmu_dir>/<model identifier>.fmu; a missing FMU is
    refused (with the command that builds it)."""
    from fmpy import read_model_description
    try:
        return {mid: read_model_description(str(fmu.fmu_file(fmu_dir, mid))) for mid in model_identifiers}
    except FileNotFoundError as exc:
        raise Refused(str(exc)) from None


def variable_units(mds):
    """{variable name: unit} of the FMUs (prefixed names too), for the plots' axes."""
    units = {}
    for mid in reversed(list(mds)):
        for v in mds[mid].modelVariables:
            if getattr(v, "unit", None):
                prefix = "plant." if mid == "Animalopter" else "controller."
                units[v.name] = units[prefix + v.name] = v.unit
    return units


def failure_summary(failed):
    """One line: the most common error of the failed rows (messages that differ only in their numbers, such as
    the value out of range, count as one)."""
    def shape(error):
        return re.sub(r"\d+(\.\d*)?([eE][-+]?\d+)?", "#", error)
    key, n = Counter(shape(r["error"]) for r in failed).most_common(1)[0]
    example = next(r["error"] for r in failed if shape(r["error"]) == key)
    return f"the most common error ({n} of {len(failed)} points): " + " ".join(example.split())


def run_design(points, scenario, args):
    """Rows of the design on the chosen engine: serial, a LocalCluster, or the scheduler at args.scheduler."""
    if args.serial:
        rows, stats = runner.run_serial(points, scenario, args.fmu_dir,
                                        progress=None if args.quiet else print_progress)
        return rows, {"serial": stats}
    from distributed import Client
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = runner.local_cluster(args.workers)
        client = Client(cluster)
    try:
        runner.install(client, args.fmu_dir)
        rows = runner.run_dask(points, scenario, client, progress=not args.quiet)
        return rows, runner.worker_stats(client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def cmd_run(args):
    points = design.build(args.design, args.vary, args.set, args.samples, args.seed)
    scenario = scenarios.make(args.scenario, **settings_of(args.setting))
    mds = model_descriptions(args.fmu_dir, type(scenario).FMUS)
    scenarios.check_names(args.scenario, [design.split_assignment(s)[0] for s in args.vary + args.set], mds)
    print(f"{args.scenario}: {len(points)} points ({args.design}), "
          f"{'serial' if args.serial else args.scheduler or f'LocalCluster of {args.workers} workers'}",
          file=sys.stderr)
    t0 = time.perf_counter()
    rows, stats = run_design(points, scenario, args)
    wall = time.perf_counter() - t0
    out = Path(args.out or REPO / "out" / "sweep" / args.scenario)
    out.mkdir(parents=True, exist_ok=True)
    table = results.write_csv(rows, type(scenario).OUTPUTS, out / "results.csv")
    failed = [r for r in rows if r["status"] != "ok"]
    print(f"{len(rows) - len(failed)} ok, {len(failed)} failed in {wall:.2f} s; table {table}")
    for r in failed:
        print(f"  point {r['index']} {r['values']}: {r['error']}")
    print(f"FMU extractions per worker: { {w: s['extractions'] for w, s in stats.items()} }")
    if rows and len(failed) == len(rows):
        print(f"{PROG} run: every point failed; {failure_summary(failed)}", file=sys.stderr)
        return 1
    varied = [design.split_assignment(s)[0] for s in args.vary]
    axes = args.map.split(",") if args.map else varied[:2]
    units = variable_units(mds)
    if args.scenario == "wind-tunnel" and len(axes) == 2:
        print(f"plot {results.thrust_lift_map(rows, out / 'thrust_lift_map.png', *axes, units=units)}")
    elif args.scenario == "trim":
        others = [a for a in axes if a not in ("V_ref", "controller.V_ref")]
        path = results.trim_envelope(rows, out / "trim_envelope.png", "V_ref", others[0] if others else None, units)
        print(f"plot {path}")
    elif args.scenario == "closed-loop":
        print(f"plot {results.closed_loop_errors(rows, out / 'closed_loop_errors.png', *axes[:2], units=units)}")
    return 1 if args.strict and failed else 0


def cmd_bench(args):
    """Points per second of one wind-tunnel sweep on LocalClusters of each size, measured in one run: the clusters
    are started and the FMUs extracted on every worker before any clock starts (the runs are timed, not the
    cluster start or the unzip), then the sizes take turns `repeats` times and each keeps its best time (the
    machine is shared: interleaving and the best of several runs keep the others' load out of the ratio)."""
    from contextlib import ExitStack
    from distributed import Client
    n_freq = max(1, args.points // 4)
    freqs = [3.0 + 5.0 * i / max(1, n_freq - 1) for i in range(n_freq)]
    points = design.grid({"V0": [8.0, 11.0, 14.0, 16.0], "flap.frequency": freqs},
                         {"flap.amplitude": 0.3490658503988659, "alpha0": 0.0, "featherAmplitude": 0.0})
    scenario = scenarios.make("wind-tunnel", cycles=args.cycles)
    best, busy = {}, {}
    with ExitStack() as stack:
        clients = {}
        for n in args.workers:
            cluster = stack.enter_context(runner.local_cluster(n))
            clients[n] = stack.enter_context(Client(cluster))
            runner.install(clients[n], args.fmu_dir)
            runner.prepare(clients[n], ["Animalopter"])
        for _ in range(args.repeats):
            for n, client in clients.items():
                t0 = time.perf_counter()
                rows = runner.run_dask(points, scenario, client, progress=False)
                wall = time.perf_counter() - t0
                failed = sum(r["status"] != "ok" for r in rows)
                if failed:
                    raise SystemExit(f"{failed} benchmark points failed: {rows[0]['error']}")
                if wall < best.get(n, math.inf):
                    best[n], busy[n] = wall, sum(r["wall_time_s"] for r in rows)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    print(f"wind tunnel, {len(points)} points ({args.cycles} cycles each, default strips), best of {args.repeats}; "
          f"{os.cpu_count()} CPUs, load average {load:.2f}")
    for n in args.workers:
        print(f"{n} worker(s): {best[n]:.3f} s, {len(points) / best[n]:.2f} points/s "
              f"(in the workers {busy[n] / len(points) * 1e3:.1f} ms per point)")
    base = args.workers[0]
    for n in args.workers[1:]:
        print(f"speed-up {n} vs {base} worker(s): {best[base] / best[n]:.2f}")
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__)
    p.add_argument("--fmu-dir", default=str(REPO / "target" / "fmu"), metavar="DIR", help="where Animalopter.fmu and "
                   "NidController.fmu are (default target/fmu)")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND",
                         help="run (a sweep) or bench (points per second); COMMAND --help for its options")
    r = sub.add_parser("run", help="run a sweep")
    r.add_argument("--scenario", choices=list(scenarios.SCENARIOS), default="wind-tunnel",
                   help="what each point runs (default wind-tunnel; see docs/sweeps.md)")
    r.add_argument("--design", choices=["grid", "lhs", "uniform"], default="grid",
                   help="grid: full factorial; lhs: Latin hypercube; uniform: uniform random (default grid)")
    r.add_argument("--vary", action="append", default=[], metavar="NAME=SPEC",
                   help="a factor: grid a,b,c or lo:hi:n; lhs/uniform lo:hi (SI, as declared in the FMU)")
    r.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a fixed value for every point")
    r.add_argument("--setting", action="append", default=[], metavar="NAME=VALUE",
                   help="a scenario setting, e.g. cycles=3 (wind-tunnel), settle=6 (trim), t_end=4 (closed-loop)")
    r.add_argument("--samples", type=int, metavar="N", help="number of points of a random design (needed by lhs and uniform)")
    r.add_argument("--seed", type=int, default=0, metavar="S", help="random seed of an lhs or uniform design (default 0)")
    engine = r.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=int, default=runner.default_workers(), metavar="N", help="LocalCluster size "
                        "(default: the CPUs this process may use)")
    engine.add_argument("--scheduler", metavar="ADDRESS", help="address of a running dask scheduler, e.g. tcp://host:8786")
    engine.add_argument("--serial", action="store_true", help="no dask: all points in this process")
    r.add_argument("--map", metavar="X,Y", help="the plot's axes (default: the first two varied factors)")
    r.add_argument("--out", metavar="DIR", help="output directory (default out/sweep/<scenario>)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--strict", action="store_true", help="exit 1 if any point failed")
    b = sub.add_parser("bench", help="points per second of a wind-tunnel sweep on 1 and 2 local workers")
    b.add_argument("--points", type=int, default=32, metavar="N",
                   help="grid size: 4 airspeeds (8-16 m/s) x N/4 flapping frequencies (3-8 Hz) (default 32)")
    b.add_argument("--cycles", type=int, default=3, metavar="N", help="flapping cycles per point (default 3)")
    b.add_argument("--workers", type=lambda s: [int(x) for x in s.split(",")], default=[1, 2], metavar="N,N,...",
                   help="LocalCluster sizes to time; the speed-ups are against the first (default 1,2)")
    b.add_argument("--repeats", type=int, default=3, metavar="N",
                   help="runs per cluster size, taking turns; each keeps its best time (default 3)")
    args = p.parse_args(argv)
    if args.command == "bench":
        return cmd_bench(args)
    try:
        return cmd_run(args)
    except Refused as exc:  # cannot work (a name no FMU has, workers without the package): one line, status 2
        print(f"{PROG} run: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # a malformed design or setting: say so, as argparse does
        p.error(str(exc))


if __name__ == "__main__":
    sys.exit(main())
