"""Running a design: serially in this process, or on a dask.distributed cluster.

Every point becomes one row (`run_point`): its values, the scenario's outputs, `status` (ok or failed),
`error` (the exception and the FMU's warnings and errors, for a failed point), `wall_time_s` and `worker`.
A point's failure is caught where it happens, so it never reaches dask as a task error (no retries, no
cancelled sweep); a worker that dies under a point (a crash of the FMU's process) shows up as that future's
error: the tasks lost with it run again one by one, and the point that kills its worker alone is recorded as
failed the same way.

On a cluster, `FmuCachePlugin` gives every worker one `FmuCache`: the FMU archives travel inside the plugin
(bytes, so workers on other machines need no shared file system), each worker extracts each FMU once and its
tasks reuse the instances (fmi2Reset between runs).
"""

import logging
import os
import socket
import time

from . import Refused
from .fmu import FmuCache, read_archives

PLUGIN_NAME = "animalopter-fmus"
MODEL_IDENTIFIERS = ["Animalopter", "NidController"]
PACKAGE = __name__.split(".")[0]
WORKER_SETUP_HINT = (f"the dask workers cannot import {PACKAGE}: put this repository's python/ on PYTHONPATH on "
                     "the scheduler and every worker, e.g. `PYTHONPATH=<repo>/python dask worker "
                     "tcp://SCHEDULER:8786 --nworkers N --nthreads 1` (docs/sweeps.md, \"A real cluster\")")


def run_point(cache, scenario, index, values, worker="local"):
    """One point as a row; never raises for a failure of the point itself."""
    start = time.perf_counter()
    row = {"index": index, "values": dict(values), "outputs": {}, "status": "ok", "error": "", "worker": worker}
    try:
        row["outputs"] = scenario.run(cache, values)
    except Exception as exc:  # the point failed: record why, go on with the others
        row["status"] = "failed"
        row["error"] = describe_failure(exc)
    row["wall_time_s"] = time.perf_counter() - start
    return row


def describe_failure(exc):
    """`Type: message`, plus what the FMU logged (warnings and worse) during the failing run."""
    text = f"{type(exc).__name__}: {exc}"
    log = getattr(exc, "fmu_log", None)
    if log:
        text += " | FMU log: " + " / ".join(log[-3:])
    return text


def run_serial(points, scenario, source, progress=None):
    """All points one after the other in this process, on one FmuCache (the reference the cluster must match)."""
    cache = FmuCache(source)
    try:
        rows = []
        for i, values in enumerate(points):
            rows.append(run_point(cache, scenario, i, values))
            if progress:
                progress(i + 1, len(points))
        return rows, cache.stats()
    finally:
        cache.close()


try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # dask not installed: serial runs still work
    WorkerPlugin = object


class FmuCachePlugin(WorkerPlugin):
    """Installs one FmuCache per worker (built from the archive bytes it carries), closed at teardown."""

    name = PLUGIN_NAME

    def __init__(self, archives):
        self.archives = archives
        self.cache = None

    def setup(self, worker):
        self.cache = FmuCache(self.archives)

    def teardown(self, worker):
        if self.cache is not None:
            self.cache.close()


def worker_cache():
    from distributed import get_worker
    return get_worker().plugins[PLUGIN_NAME].cache


def _run_on_worker(scenario, index, values):
    from distributed import get_worker
    worker = get_worker()
    return run_point(worker_cache(), scenario, index, values, worker=f"{socket.gethostname()}:{worker.name}")


def _stats(dask_worker):
    return dask_worker.plugins[PLUGIN_NAME].cache.stats()


def worker_stats(client):
    """{worker address: FmuCache.stats()} of every worker."""
    return client.run(_stats)


def missing_package(exc):
    """Whether `exc` (as the client receives it, a worker's or the scheduler's error re-raised, often as a plain
    Exception carrying the original's repr) says that this package could not be imported there."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        if isinstance(exc, ModuleNotFoundError) and (exc.name or "").split(".")[0] == PACKAGE:
            return True
        if f"No module named '{PACKAGE}" in str(exc):
            return True
        exc = exc.__cause__ or exc.__context__
    return False


def install(client, fmu_dir):
    """Ship the FMUs to every worker (present and future) as the cache plugin. Workers that cannot import this
    package (its plugin class comes to them pickled by name) are refused with `WORKER_SETUP_HINT`."""
    plugin = FmuCachePlugin(read_archives(fmu_dir, MODEL_IDENTIFIERS))
    try:
        client.register_plugin(plugin, name=PLUGIN_NAME)
    except Exception as exc:
        if missing_package(exc):
            raise Refused(WORKER_SETUP_HINT) from None
        raise


def prepare(client, scenario_needs=MODEL_IDENTIFIERS):
    """Extract the FMUs on every worker now (for benchmarks that time the runs, not the unzip)."""
    def extract_all(dask_worker):
        cache = dask_worker.plugins[PLUGIN_NAME].cache
        for mid in scenario_needs:
            cache.extracted(mid)
        return cache.stats()
    return client.run(extract_all)


def run_dask(points, scenario, client, progress=True):
    """All points as tasks on `client` (its workers must have the plugin: `install`). Rows in point order.

    A worker that dies takes with it every task it held, the one that killed it and those queued behind it.
    So the tasks that died are run again, one at a time: a point that kills its worker on its own as well is
    the culprit and is failed (KilledWorker), the others get their rows."""
    from distributed import progress as progress_bar, wait
    futures = client.map(_run_on_worker, [scenario] * len(points), range(len(points)), points, pure=False)
    if progress:
        progress_bar(futures)  # a text bar on stdout, returns when all are done
    wait(futures)
    for future in futures:  # a task that could not even be unpickled there: the set-up, not a point, is wrong
        if future.status == "error" and missing_package(future.exception()):
            raise Refused(WORKER_SETUP_HINT)
    rows = [future.result() if future.status == "finished" else None for future in futures]
    for i, row in enumerate(rows):
        if row is None:
            alone = client.submit(_run_on_worker, scenario, i, points[i], pure=False)
            wait(alone)
            rows[i] = alone.result() if alone.status == "finished" else task_failure(i, points[i], alone)
    return rows


def task_failure(index, values, future):
    """The row of a point whose task itself failed (its worker died): the point is failed, the sweep goes on."""
    try:
        error = future.exception()
    except Exception as exc:  # a cancelled future has no exception of its own
        error = exc
    return {"index": index, "values": dict(values), "outputs": {}, "status": "failed",
            "error": describe_failure(error), "wall_time_s": float("nan"), "worker": ""}


def local_cluster(n_workers):
    """A LocalCluster of n worker processes with one thread each (the FMUs are CPU-bound; processes avoid the
    GIL between ctypes calls). A task whose worker dies is not retried (allowed-failures 0): a point that crashes
    the FMU would crash every worker it is retried on; it fails once, its worker is restarted by the nanny."""
    import dask
    from distributed import LocalCluster
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                            silence_logs=logging.ERROR)


def default_workers():
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
