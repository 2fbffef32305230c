"""Shared fixtures and helpers of the Python test suite of dist/TrackVehicle.fmu and its
companions dist/TrackIrregularity.fmu and dist/SkyhookController.fmu.

- `fmu_path`: the FMU, built once per session with scripts/build-fmu (which builds all three)
  when one is missing or older than anything it is built from; `companion(name)` the same for a
  companion, extracted and kept loaded, with its model description;
- `cli`: the command-line tool (target/release/trackvehicle) and `closed_form`, which runs its
  `simulate` command: the core library's closed-form free response, the reference the FMU's
  outputs are compared with;
- `fmu_dir`, `md`: the extracted FMU and its model description;
- `Slave` / `slave`: an fmpy FMU2Slave with a logger that records (status, category, message);
- `isolated`: runs a snippet in a fresh Python process (misuse that could crash the process must
  fail its test, not end the run).

This file is also imported by the subprocesses of `isolated` (it is plain Python apart from the
fixtures), so the helpers below must not depend on pytest being the caller.
"""

from __future__ import annotations

import ctypes
import hashlib
import itertools
import json
import os
import subprocess
import sys
import textwrap
import threading
import zlib
from ctypes import byref
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
FMU = REPO / "dist" / "TrackVehicle.fmu"
COMPANIONS = ("TrackIrregularity", "SkyhookController")
# The shipped configurations scripts/build-fmu exports (TrackVehicleTrain.fmu's binary each).
EXPORTED = ("coach", "freight", "train4")
FMUS = ([FMU] + [REPO / "dist" / f"{name}.fmu" for name in COMPANIONS]
        + [REPO / "dist" / f"{name}.fmu" for name in EXPORTED])
CLI = REPO / "target" / "release" / "trackvehicle"

# FMI 2.0 status codes.
OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)

# The release of shared/paper/default-case.json: carbody point 1 +10 mm, point 2 +5 mm (down).
PAPER_RELEASE = {"initial.z1": 0.01, "initial.z2": 0.005}


# --------------------------------------------------------------------------------------------
# Building
# --------------------------------------------------------------------------------------------


def _sources() -> list[Path]:
    """Everything the FMUs are built from."""
    files = [REPO / "Cargo.toml", REPO / "Cargo.lock", REPO / "scripts" / "build-fmu"]
    for folder in ("src", "crates", "fmu-template", "modelDescription", "configs"):
        files += [p for p in (REPO / folder).rglob("*") if p.is_file()]
    return [p for p in files if p.exists()]


def fmu_is_stale() -> bool:
    if not all(f.exists() for f in FMUS):
        return True
    built = min(f.stat().st_mtime for f in FMUS)
    return any(p.stat().st_mtime > built for p in _sources())


def build_fmu() -> Path:
    if fmu_is_stale():
        run = subprocess.run([str(REPO / "scripts" / "build-fmu")], cwd=REPO,
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError(f"scripts/build-fmu failed ({run.returncode}):\n"
                               f"{run.stdout}\n{run.stderr}")
    return FMU


def build_cli() -> Path:
    # Cheap when up to date (cargo decides); always run so the binary matches the sources.
    run = subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "trackvehicle"],
                         cwd=REPO, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"cargo build --release --bin trackvehicle failed:\n{run.stderr}")
    return CLI


# --------------------------------------------------------------------------------------------
# The closed form (the command-line tool)
# --------------------------------------------------------------------------------------------


# track.foundation = 0, 1, 2 (the FMU's Integer parameter) in the parameter file.
FOUNDATION_TYPES = ("winkler", "two_layer", "three_layer")

# The typical layered tracks of docs/track.md as FMU start values.
TWO_LAYERS = {"track.foundation": 1, "track.foundation.sp": 8.2e8, "track.foundation.kp": 6.5e4,
              "track.foundation.ms": 618.0, "track.foundation.sb": 7.3e7,
              "track.foundation.kb": 1.2e5}
THREE_LAYERS = {"track.foundation": 2, "track.foundation.sp": 2.17e8,
                "track.foundation.kp": 2.5e5, "track.foundation.ms": 418.0,
                "track.foundation.sb": 4.59e8, "track.foundation.kb": 1.96e5,
                "track.foundation.mb": 1771.0, "track.foundation.sg": 2.58e8,
                "track.foundation.kg": 1.04e5}


def split_start_values(start_values: dict) -> tuple[dict, dict, dict]:
    """FMU start values -> (params JSON, initial JSON, the rest: probe.xi, sensor.x)."""
    params: dict = {}
    initial: dict = {}
    rest: dict = {}
    for name, value in start_values.items():
        if name.startswith("initial."):
            initial[name.split(".", 1)[1]] = value
        elif name == "track.foundation" or name.startswith("track.foundation."):
            # The FMU's type number and layer values: the parameter file's "foundation"
            # object (every layer value the type uses must be among the start values).
            foundation = params.setdefault("track", {}).setdefault("foundation", {})
            if name == "track.foundation":
                foundation["type"] = FOUNDATION_TYPES[int(value)]
            else:
                foundation[name.rsplit(".", 1)[1]] = value
        elif name.split(".")[0] in ("track", "vehicle", "contact"):
            group, key = name.split(".", 1)
            params.setdefault(group, {})[key] = value
        elif name in ("v", "g"):
            params[name] = value
        else:
            rest[name] = value
    return params, initial, rest


def read_csv(path: Path) -> dict[str, np.ndarray]:
    names = path.read_text().split("\n", 1)[0].strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def _tag(*what) -> str:
    return hashlib.sha1(json.dumps(what, sort_keys=True).encode()).hexdigest()[:16]


def closed_form(workdir: Path, start_values: dict | None = None, t_end: float = 1.0,
                dt: float = 1e-3, cli: Path = CLI) -> dict[str, np.ndarray]:
    """`trackvehicle simulate`: the closed-form free response at t = 0, dt, ..., t_end for the
    FMU start values `start_values` (parameters and initial.* offsets)."""
    params, initial, _ = split_start_values(start_values or {})
    workdir.mkdir(parents=True, exist_ok=True)
    tag = _tag(params, initial, t_end, dt)
    p, i, out = (workdir / f"params-{tag}.json", workdir / f"initial-{tag}.json",
                 workdir / f"closed-form-{tag}.csv")
    p.write_text(json.dumps(params))
    i.write_text(json.dumps(initial))
    run = subprocess.run([str(cli), "simulate", "--params", str(p), "--initial", str(i),
                          "--t-end", repr(float(t_end)), "--dt", repr(float(dt)),
                          "--csv", str(out)],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"trackvehicle simulate failed: {run.stderr}")
    return read_csv(out)


def closed_form_at(workdir: Path, t: float, start_values: dict | None = None,
                   cli: Path = CLI) -> dict[str, float]:
    """The closed form at one time t (one exact step of length t from the release)."""
    table = closed_form(workdir, start_values, t_end=t, dt=t, cli=cli)
    return {k: float(v[-1]) for k, v in table.items()}


def modes_json(workdir: Path, start_values: dict | None = None, cli: Path = CLI) -> dict:
    """`trackvehicle modes --json` for the parameters among `start_values`."""
    params, _, _ = split_start_values(start_values or {})
    workdir.mkdir(parents=True, exist_ok=True)
    p = workdir / f"modes-{_tag(params)}.json"
    p.write_text(json.dumps(params))
    run = subprocess.run([str(cli), "modes", "--json", "--params", str(p)],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"trackvehicle modes failed: {run.stderr}")
    return json.loads(run.stdout)


def assert_matches(got: dict, ref: dict, names, rtol: float, what: str = "") -> float:
    """Every channel of `names` in `got` equals `ref` within `rtol`, relative to the value itself,
    or, for a channel that passes through zero over the run, to its largest magnitude over the
    run (a relative error means nothing next to a zero crossing). Returns the largest error."""
    worst = 0.0
    for name in names:
        a, b = np.asarray(got[name], dtype=float), np.asarray(ref[name], dtype=float)
        assert a.shape == b.shape, f"{what}{name}: {a.shape} samples vs {b.shape}"
        if b.min() <= 0.0 <= b.max():
            scale = np.full_like(b, np.max(np.abs(b)))
        else:
            scale = np.abs(b)
        err = np.abs(a - b)
        # A channel that is identically zero must be exactly zero.
        rel = np.where(scale > 0, err / np.where(scale > 0, scale, 1.0),
                       np.where(err > 0, np.inf, 0.0))
        k = int(np.argmax(rel))
        assert rel[k] <= rtol, (f"{what}{name}[{k}]: {a[k]!r} vs closed form {b[k]!r} "
                                f"(error {rel[k]:.3e} of scale {scale[k]:.3e} > {rtol:g})")
        worst = max(worst, float(rel[k]))
    return worst


# --------------------------------------------------------------------------------------------
# FMU2Slave with a recording logger
# --------------------------------------------------------------------------------------------

# fmpy's native logger proxy (it expands the "%s" format the FMU logs with) keeps ONE Python
# logger for the whole process. So there is one logger, and each Slave is told apart by the
# componentEnvironment pointer it passes at instantiation, which the FMU hands back to the logger.
_LOGS: dict[int, list] = {}
UNROUTED: list = []
_ENV_IDS = itertools.count(0x1000)
_LOG_LOCK = threading.Lock()


def _record(env, instance_name, status, category, message):
    entry = (int(status), (category or b"").decode("utf-8", "replace"),
             (message or b"").decode("utf-8", "replace"))
    with _LOG_LOCK:
        _LOGS.get(env or 0, UNROUTED).append(entry)


_LOGGER = fmi2CallbackLoggerTYPE(_record)
_ALLOCATE = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


def make_callbacks(env: int | None = None, with_logger: bool = True) -> fmi2CallbackFunctions:
    callbacks = fmi2CallbackFunctions()
    if with_logger:
        callbacks.logger = _LOGGER
    callbacks.allocateMemory = _ALLOCATE
    callbacks.freeMemory = _FREE
    callbacks.componentEnvironment = env
    if with_logger:
        addLoggerProxy(byref(callbacks))
    return callbacks


def status_of(call, *args) -> int:
    """The fmi2Status of an fmpy call (fmpy raises for fmi2Discard and worse)."""
    try:
        result = call(*args)
    except FMICallException as e:
        return e.status
    return result if isinstance(result, int) else OK


class Slave:
    """An instance of the FMU through fmpy's FMU2Slave, its log and a few conveniences.

    `call(name, *args)` calls an `fmi2*` function of the binary with the instance as the first
    argument and returns the raw fmi2Status (no exception for errors)."""

    def __init__(self, fmu_dir, md, name: str = "tv", logging_on: bool = False,
                 instantiate: bool = True, with_logger: bool = True):
        self.md = md
        self.env = next(_ENV_IDS)
        self.log: list = []
        _LOGS[self.env] = self.log
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(fmu_dir),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.callbacks = make_callbacks(self.env, with_logger)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.kind = {v.name: v.type for v in md.modelVariables}
        self.outputs = [v.name for v in md.modelVariables if v.causality == "output"
                        and v.type == "Real"]
        self.t = 0.0
        self.freed = False
        if instantiate:
            self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    # raw access -------------------------------------------------------------------------
    @property
    def component(self):
        return self.fmu.component

    def call(self, name: str, *args) -> int:
        return status_of(getattr(self.fmu, name), self.fmu.component, *args)

    def raw(self, name: str, *args):
        """The fmi2 function with arbitrary arguments (also for fmi2Instantiate)."""
        return self.fmu._functions[name](*args)

    # the usual sequence -----------------------------------------------------------------
    def set(self, values: dict) -> int:
        """fmi2SetReal of the Real variables among `values`, then fmi2SetInteger of the
        Integer ones (the foundation's type); the first status that is not fmi2OK, if any."""
        status = OK
        for kind, call, ctype in (("Real", "fmi2SetReal", ctypes.c_double),
                                  ("Integer", "fmi2SetInteger", ctypes.c_int)):
            names = [n for n in values if self.kind[n] == kind]
            if not names:
                continue
            arr = (ctypes.c_uint * len(names))(*[self.vr[n] for n in names])
            cast = float if kind == "Real" else int
            vals = (ctype * len(names))(*[cast(values[n]) for n in names])
            got = self.call(call, arr, len(names), vals)
            status = got if status == OK else status
        return status

    def get(self, names) -> list[float]:
        reals = [n for n in names if self.kind[n] == "Real"]
        assert len(reals) == len(names), "get() reads Real variables; use get_int()"
        return self.fmu.getReal([self.vr[n] for n in names])

    def get1(self, name: str) -> float:
        return self.get([name])[0]

    def get_int(self, name: str) -> int:
        return self.fmu.getInteger([self.vr[name]])[0]

    def set_int(self, values: dict) -> int:
        vrs = [self.vr[n] for n in values]
        arr = (ctypes.c_uint * len(vrs))(*vrs)
        vals = (ctypes.c_int * len(vrs))(*[int(values[n]) for n in values])
        return self.call("fmi2SetInteger", arr, len(vrs), vals)

    def init(self, start_values: dict | None = None, start_time: float = 0.0,
             stop_time: float | None = None, check: bool = True) -> int:
        """setupExperiment, start values, enter and exit initialisation; the exit's status."""
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        if start_values:
            assert self.set(start_values) == OK, self.log
        self.fmu.enterInitializationMode()
        status = self.call("fmi2ExitInitializationMode")
        if check:
            assert status in (OK, WARNING), self.log
        self.t = start_time
        return status

    def step(self, h: float) -> int:
        status = self.call("fmi2DoStep", self.t, h, 1)
        if status in (OK, WARNING):
            self.t += h
        return status

    def run(self, steps, names, allow_warning: bool = False) -> np.ndarray:
        """Steps of the sizes in `steps`; the values of `names` at the start and after each
        step, one row per communication point. Every step must return fmi2OK (or fmi2Warning
        with `allow_warning`, e.g. a contact that is lost)."""
        rows = [self.get(names)]
        for h in steps:
            status = self.step(h)
            assert status == OK or (allow_warning and status == WARNING), self.log
            rows.append(self.get(names))
        return np.array(rows)

    def messages(self, status: int | None = None, category: str | None = None) -> list[str]:
        return [m for s, c, m in self.log
                if (status is None or s == status) and (category is None or c == category)]

    def free(self):
        """fmi2FreeInstance only: the library stays loaded (fmpy's freeInstance also unloads
        it, which other live instances of the same library would not survive)."""
        if not self.freed:
            self.fmu._functions["fmi2FreeInstance"](self.fmu.component)
            self.freed = True


# --------------------------------------------------------------------------------------------
# Serialised FMU states (format of crates/fmi2/src/c_api/snapshot.rs)
# --------------------------------------------------------------------------------------------


CHECKSUM = 4   # the trailing CRC-32 (IEEE, zlib's), little-endian


def with_checksum(body: bytes) -> bytes:
    """A state body with the trailing CRC-32 recomputed (a forged but well-formed state)."""
    return body + zlib.crc32(body).to_bytes(CHECKSUM, "little")


def token_span(blob: bytes) -> tuple[int, int]:
    """Where the instantiation token lies in a serialised state: after the magic (8 bytes) and
    the format version (u32), postcard's string, its length a varint (one byte below 128)."""
    n = blob[12]
    assert n < 128, "a token of one length byte"
    return 13, 13 + n


# --------------------------------------------------------------------------------------------
# Isolated runs
# --------------------------------------------------------------------------------------------

_PREAMBLE = """\
import json, struct, sys, ctypes
from ctypes import (byref, c_double, c_uint, c_int, c_size_t, c_void_p, c_char_p, POINTER,
                    create_string_buffer)
sys.path.insert(0, {here!r})
from conftest import *
from fmpy import read_model_description
FMU_DIR = {fmu_dir!r}
MD = read_model_description(FMU_DIR)
RESULT = {{}}
"""


def run_isolated(code: str, fmu_dir, timeout: float = 60.0) -> dict:
    """Runs `code` in a fresh Python process with this module's names, FMU_DIR, MD and a dict
    RESULT, which is returned (with the process's other output under "__output__"). A crash
    (signal, abort, non-zero exit) raises AssertionError with the process's output."""
    script = (_PREAMBLE.format(here=str(HERE), fmu_dir=str(fmu_dir)) + textwrap.dedent(code)
              + "\nprint('@@RESULT@@' + json.dumps(RESULT))\n")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=timeout, cwd=str(REPO))
    if run.returncode != 0:
        how = (f"killed by signal {-run.returncode}" if run.returncode < 0
               else f"exited with {run.returncode}")
        raise AssertionError(f"the isolated process {how}\n--- stdout\n{run.stdout[-4000:]}\n"
                             f"--- stderr\n{run.stderr[-4000:]}")
    lines = [ln for ln in run.stdout.splitlines() if ln.startswith("@@RESULT@@")]
    assert lines, f"no result from the isolated process:\n{run.stdout}\n{run.stderr}"
    result = json.loads(lines[-1][len("@@RESULT@@"):])
    # What the process printed besides the result (libcosim logs to the console).
    result["__output__"] = "\n".join(ln for ln in run.stdout.splitlines()
                                     if not ln.startswith("@@RESULT@@")) + run.stderr
    return result


# --------------------------------------------------------------------------------------------
# Fixtures
# --------------------------------------------------------------------------------------------


_KEEP_LOADED: list = []


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    try:
        return build_fmu()
    except RuntimeError as e:
        pytest.fail(str(e), pytrace=False)


@pytest.fixture(scope="session")
def cli() -> Path:
    try:
        return build_cli()
    except RuntimeError as e:
        pytest.fail(str(e), pytrace=False)


@pytest.fixture(scope="session")
def fmu_dir(fmu_path, tmp_path_factory) -> Path:
    d = Path(extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("fmu"))))
    # Keep the binary loaded for the whole session: fmpy unloads it when an FMU2Slave or
    # simulate_fmu frees its instance, and instances of other tests may still be alive.
    lib = d / "binaries" / "linux64" / "TrackVehicle.so"
    _KEEP_LOADED.append(ctypes.CDLL(str(lib)))
    return d


@pytest.fixture(scope="session")
def md(fmu_dir):
    return read_model_description(str(fmu_dir))


@pytest.fixture(scope="session")
def vr(md) -> dict[str, int]:
    return {v.name: v.valueReference for v in md.modelVariables}


@pytest.fixture(scope="session")
def output_names(md) -> list[str]:
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


@pytest.fixture(scope="session")
def cli_output_names(output_names) -> list[str]:
    """The outputs the closed form (`trackvehicle simulate`) writes: all but the rail probes."""
    return [n for n in output_names if n not in ("rail.z_probe", "rail.z_sensor")]


@pytest.fixture(scope="session")
def cf_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("closed-form")


@pytest.fixture(scope="session")
def reference_case() -> dict:
    """shared/paper/default-case.json (beside the checkout, or via TRACKVEHICLE_SHARED)."""
    candidates = [Path(os.environ["TRACKVEHICLE_SHARED"]) / "paper" / "default-case.json"] \
        if os.environ.get("TRACKVEHICLE_SHARED") else []
    candidates += [REPO.parent / "shared" / "paper" / "default-case.json",
                   Path("/work/shared/paper/default-case.json")]
    for c in candidates:
        if c.exists():
            return json.loads(c.read_text())
    pytest.fail(f"shared/paper/default-case.json not found (looked at {candidates})")


@pytest.fixture
def slave(fmu_dir, md):
    """A factory of Slaves, all freed at the end of the test."""
    made: list[Slave] = []

    def make(**kwargs) -> Slave:
        s = Slave(fmu_dir, md, **kwargs)
        made.append(s)
        return s

    yield make
    for s in made:
        if s.component and not s.freed:
            s.free()


@pytest.fixture
def isolated(fmu_dir):
    return lambda code, timeout=60.0: run_isolated(code, fmu_dir, timeout)


class Companion:
    """A companion FMU: its path, extracted directory (binary kept loaded) and description."""

    def __init__(self, name: str, path: Path, directory: Path):
        self.name, self.path, self.dir = name, path, directory
        self.md = read_model_description(str(directory))

    def slave(self, **kwargs) -> Slave:
        return Slave(self.dir, self.md, **kwargs)

    def isolated(self, code: str, timeout: float = 60.0) -> dict:
        return run_isolated(code, self.dir, timeout)


@pytest.fixture(scope="session")
def companion(fmu_path, tmp_path_factory):
    """companion(name): TrackIrregularity or SkyhookController, built with TrackVehicle."""
    made: dict = {}

    def get(name: str) -> Companion:
        if name not in made:
            path = REPO / "dist" / f"{name}.fmu"
            d = Path(extract(str(path), unzipdir=str(tmp_path_factory.mktemp(name))))
            _KEEP_LOADED.append(ctypes.CDLL(str(d / "binaries" / "linux64" / f"{name}.so")))
            made[name] = Companion(name, path, d)
        return made[name]

    return get
