"""FMUs extracted once per process and their co-simulation instances reused from run to run.

`FmuCache` is what a sweep worker holds (installed on every dask worker by `FmuCachePlugin`): each FMU archive
is unzipped once, on first use, into the cache's own temporary directory; its `modelDescription.xml` is read
once. `FmuCache.instance(model_identifier)` hands out an `Instance` in the FMI state *instantiated*: a fresh
`fmi2Instantiate` the first time, afterwards an idle instance brought back by `fmi2Reset` (FMI 2.0 §2.1.6: reset
returns the instance to the state right after instantiation, start values included). An instance whose run
failed is freed, not reset: after fmi2Error the FMI standard allows only fmi2FreeInstance (and fmi2Reset is
not something to trust with a broken instance).

`FmuCache.extractions` counts the unzips: the tests check that a sweep extracts each FMU once per worker.
"""

import itertools
import shutil
import tempfile
import threading
import weakref
from contextlib import contextmanager
from ctypes import byref
from pathlib import Path

# The FMU's log messages of one instance, kept to explain a failed point.
LOG_LIMIT = 50

# fmpy formats the FMU's variadic log messages in a native proxy that keeps *one* logger per process (the last
# one installed), so every instance gets the same logger function and the FMU's componentEnvironment (a key
# per instance) routes each message to its instance's log.
_INSTANCES = weakref.WeakValueDictionary()
_KEYS = itertools.count(1)
_LOGGER = None


def _route(env, instance_name, status, category, message):
    instance = _INSTANCES.get(env)
    if instance is not None:
        instance.log_message(status, message)


def _callbacks(instance):
    """The callback struct of one instance: the routing logger, fmpy's allocator, this instance's key."""
    global _LOGGER
    from fmpy import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy
    if _LOGGER is None:
        _LOGGER = fmi2CallbackLoggerTYPE(_route)
    key = next(_KEYS)
    _INSTANCES[key] = instance
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    callbacks.componentEnvironment = key
    addLoggerProxy(byref(callbacks))
    return callbacks


class Instance:
    """An fmpy `FMU2Slave` with its variables by name, values set by their declared type, and its log."""

    def __init__(self, unzipdir, model_description, instance_name):
        from fmpy.fmi2 import FMU2Slave
        self.md = model_description
        self.variables = {v.name: v for v in model_description.modelVariables}
        self.vr = {name: v.valueReference for name, v in self.variables.items()}
        self.log = []
        self._callbacks = _callbacks(self)
        self.fmu = FMU2Slave(guid=model_description.guid, unzipDirectory=unzipdir,
                             modelIdentifier=model_description.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        self.fmu.instantiate(callbacks=self._callbacks)
        self._log_problems()

    def _log_problems(self):
        # Errors and discards (why a step diverged) are always logged; warnings only with logging on in their
        # categories (crates/fmi/src/logger.rs). Set again after every reset, which may restore the defaults.
        self.fmu.setDebugLogging(True, ["logStatusWarning", "logStatusDiscard"])

    def log_message(self, status, message):
        labels = ["ok", "warning", "discard", "error", "fatal", "pending"]
        label = labels[status] if 0 <= status < len(labels) else str(status)
        self.log.append(f"[{label}] {message.decode('utf-8', 'replace')}")
        del self.log[:-LOG_LIMIT]

    def problems(self):
        """The log messages of status warning and worse, oldest first."""
        return [m for m in self.log if not m.startswith("[ok]")]

    def vrs(self, names):
        return [self.vr[n] for n in names]

    def set(self, values):
        """Set variables by name, each through the setter of its declared type (SI values, as declared)."""
        for name, value in values.items():
            if name not in self.variables:
                raise KeyError(f"{self.md.modelName} has no variable {name!r}")
            v = self.variables[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            elif v.type == "String":
                self.fmu.setString([v.valueReference], [str(value)])
            else:
                raise TypeError(f"{name}: unsupported type {v.type}")

    def reset(self):
        self.log.clear()
        self.fmu.reset()
        self._log_problems()

    def free(self):
        # fmpy's freeInstance also dlcloses the library; the next Instance dlopens it again from the same
        # extracted directory, which costs no unzip.
        self.fmu.freeInstance()


def fmu_file(fmu_dir, model_identifier):
    path = Path(fmu_dir) / f"{model_identifier}.fmu"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: build the FMUs with `cargo run --release -p fmu-build`")
    return path


def read_archives(fmu_dir, model_identifiers):
    """{model identifier: bytes of <fmu_dir>/<model identifier>.fmu}: what a worker on another machine gets."""
    return {mid: fmu_file(fmu_dir, mid).read_bytes() for mid in model_identifiers}


class FmuCache:
    """FMUs each extracted once, with a pool of idle instances. `source`: a directory of `<modelIdentifier>.fmu`
    files, or {model identifier: archive bytes} (so workers need not share a file system with the client)."""

    def __init__(self, source):
        self.source = source if isinstance(source, dict) else Path(source)
        self.extractions = 0
        self.instantiations = 0
        self._root = Path(tempfile.mkdtemp(prefix="animalopter-sweep-"))
        self._extracted = {}  # model identifier -> (unzipdir, model description)
        self._idle = {}  # model identifier -> [Instance]
        self._lock = threading.Lock()

    def archive(self, model_identifier):
        """The path of the FMU archive (written into the cache's directory when it came as bytes)."""
        if isinstance(self.source, dict):
            if model_identifier not in self.source:
                raise FileNotFoundError(f"no FMU {model_identifier!r} was shipped to this worker")
            path = self._root / f"{model_identifier}.fmu"
            path.write_bytes(self.source[model_identifier])
            return path
        return fmu_file(self.source, model_identifier)

    def extracted(self, model_identifier):
        """(unzip directory, model description) of the FMU, extracting it on first use only."""
        with self._lock:
            if model_identifier not in self._extracted:
                from fmpy import extract, read_model_description
                path = self.archive(model_identifier)
                unzipdir = extract(str(path), unzipdir=self._root / model_identifier)
                self.extractions += 1
                self._extracted[model_identifier] = (str(unzipdir), read_model_description(str(unzipdir)))
            return self._extracted[model_identifier]

    def model_description(self, model_identifier):
        return self.extracted(model_identifier)[1]

    def instance(self, model_identifier):
        """An instance in the state *instantiated*: an idle one reset, or a new one."""
        with self._lock:
            pool = self._idle.setdefault(model_identifier, [])
            idle = pool.pop() if pool else None
        if idle is not None:
            idle.reset()
            return idle
        unzipdir, md = self.extracted(model_identifier)
        with self._lock:
            self.instantiations += 1
        return Instance(unzipdir, md, model_identifier)

    def release(self, instance, healthy):
        """Back to the pool after a run (terminated), or freed if the run failed."""
        if healthy:
            with self._lock:
                self._idle.setdefault(instance.md.coSimulation.modelIdentifier, []).append(instance)
        else:
            try:
                instance.free()
            except Exception:  # a broken instance: nothing more to do with it
                pass

    @contextmanager
    def borrow(self, model_identifier):
        """An instance for one run: terminated and pooled afterwards, or freed if the run raised."""
        instance = self.instance(model_identifier)
        try:
            yield instance
            instance.fmu.terminate()
        except BaseException as exc:
            problems = [f"{model_identifier}: {m}" for m in instance.problems()]
            try:  # what the FMU logged explains the failure (runner.describe_failure shows it)
                exc.fmu_log = getattr(exc, "fmu_log", []) + problems
            except AttributeError:
                pass
            self.release(instance, healthy=False)
            raise
        self.release(instance, healthy=True)

    def stats(self):
        return {"extractions": self.extractions, "instantiations": self.instantiations}

    def close(self):
        with self._lock:
            idle, self._idle = self._idle, {}
        for pool in idle.values():
            for instance in pool:
                try:
                    instance.free()
                except Exception:
                    pass
        shutil.rmtree(self._root, ignore_errors=True)
