"""Bulk evaluation compiled to machine code: CasADi-generated C in a SIMD loop over the designs.

`BulkFunction` is what `rolldesign.evaluate` calls for arrays. It runs one of two engines on the same SX
graph, with the same inputs, outputs and broadcasting (`rolldesign.compute.vectorize.BulkEvaluator`):

* `CompiledFunction`: the graph as C from CasADi's code generator (`casadi.CodeGenerator`), called per
  design inside a loop the compiler vectorises (``#pragma omp simd``), compiled once per machine with the
  system C compiler (``$CC``, else ``cc``) into a shared library in the user cache folder
  (``$XDG_CACHE_HOME/rolldesign``, else ``~/.cache/rolldesign``) and loaded with `ctypes`;
* the numpy replay (`rolldesign.compute.vectorize.NumpyFunction`), the fallback: where no compiler exists, the
  build fails (a one-line note on stderr, never an error), ``ROLLDESIGN_COMPILE=0``, or the job is too
  small for a build to pay back (`BulkFunction.should_build`).

Flags (`FLAGS`): ``-O3 -march=native`` (the machine's vector width), ``-fopenmp-simd`` (honours the
``omp simd`` pragma without the OpenMP runtime), ``-fno-math-errno`` (sqrt becomes one vector
instruction) and ``-ffp-contract=off``: no fused multiply-adds, so every +, -, *, / and sqrt rounds as
numpy's and the compiled results equal the replay's bit for bit; functions from the C library (exp,
atan2, ...) may differ from numpy's own in the last place (`TOLERANCE`). Not ``-ffast-math``: NaN must
stay NaN (the flags of `evaluate` read it).

The library's name is a hash of what decides its code: the generated C (this module's loop around
CasADi's code for the graph), the compiler's ``--version``, the flags and the processor (its name and
feature flags: ``-march=native`` code must not run on another processor sharing the home folder). A
build writes to a temporary name in the cache folder and renames it into place, so two processes
building at once both end with a whole library (the later rename wins, with identical content).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import hashlib
import os
import platform
import shlex
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path

import casadi as ca
import numpy as np

from ..errors import InputError
from ..output import write_atomic
from .simd_source import _VECTOR_LIBM, BLOCK, CodeError, source
from .vectorize import BulkEvaluator, NumpyFunction, Workspace

#: Compiler flags (see the module docstring); the C file and ``-o`` follow them.
FLAGS = (
    "-O3",
    "-march=native",
    "-fopenmp-simd",
    "-fno-math-errno",
    "-ffp-contract=off",
    "-fno-builtin-sin",
    "-fno-builtin-cos",
    "-fPIC",
    "-shared",
)
#: Largest relative difference between compiled and replayed results, where they are not bit-identical
#: (only the C library's exp, log, atan2, ... against numpy's own, one or two ulp, amplified by the
#: conditioning of the graph; the transient metrics' unrolled eigen-solves stay below it).
TOLERANCE = 1e-9
#: Seconds a build is expected to take: a fixed part and a part per instruction of the graph (measured
#: with gcc 12 on these 2-core machines: 0.6 s for the 210 instructions of the steady-state metrics,
#: 60 s for the 33,132 of all metrics with the transient ones, `benchmarks/bulk.py`).
BUILD_SECONDS = (0.5, 1.8e-3)
#: Seconds the numpy replay is expected to take per instruction and call (ufunc overhead) and per
#: instruction and design (measured with `benchmarks/bulk.py`: ~10^7 designs/s for 210 instructions).
REPLAY_SECONDS = (1.5e-6, 4.0e-10)
#: Seconds a compiled call may take before it is considered hung (a build is killed after this).
BUILD_TIMEOUT = 900


def mode() -> str:
    """``ROLLDESIGN_COMPILE``: ``"0"`` (never compile), ``"1"`` (always: build on first use whatever
    the size) or ``"auto"`` (default: use a cached library, build only when it pays back).

    Raises
    ------
    InputError
        For another value.
    """
    value = os.environ.get("ROLLDESIGN_COMPILE", "auto").strip().lower() or "auto"
    if value not in ("0", "1", "auto"):
        raise InputError(f"ROLLDESIGN_COMPILE = {value!r}: expected 0, 1 or auto")
    return value


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/rolldesign``, else ``~/.cache/rolldesign`` (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rolldesign"


@cache
def _compiler(cc: str) -> tuple[tuple[str, ...], str] | None:
    """(command, identity) of the C compiler ``cc``, or None when it does not answer ``--version``."""
    command = tuple(shlex.split(cc))
    if not command:
        return None
    try:
        answer = subprocess.run([*command, "--version"], capture_output=True, text=True, timeout=30, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return command, answer.stdout.strip()


def compiler() -> tuple[tuple[str, ...], str] | None:
    """The system C compiler: ``$CC`` (may include arguments), else ``cc``; None when there is none."""
    return _compiler(os.environ.get("CC") or "cc")


@cache
def _processor() -> str:
    """The processor's name and feature flags (what ``-march=native`` compiles for)."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
        wanted = [line for line in lines if line.startswith(("model name", "flags"))][:2]
        return "\n".join(wanted) or platform.processor()
    except OSError:
        return f"{platform.machine()} {platform.processor()}"


class CompiledFunction(BulkEvaluator):
    """An SX `casadi.Function` evaluated by its compiled library (`library`), with `BulkEvaluator.rows`.

    Parts are long (2^20 designs: ~30 ms at 37 M/s, `progress` still moves) and a thread gets at least
    8192 designs (a `ctypes` call releases the GIL, so the threads scale with no GIL between them).
    """

    chunk = 1 << 20
    min_part = 8192

    def __init__(self, function: ca.Function, path: Path):
        super().__init__(function)
        self.path = path
        self._loop = ctypes.CDLL(str(path)).rolldesign_loop
        self._loop.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_long]
        self._loop.restype = None

    def _part(self, inputs: list[list[np.ndarray]], outputs: list[np.ndarray], part: slice) -> None:
        n = part.stop - part.start
        pointers, is_array, keep = [], [], []
        for rows in inputs:
            for row in rows:
                if row.size == 1:
                    block = np.full(BLOCK, float(row[0]))
                    keep.append(block)
                    pointers.append(block.ctypes.data)
                    is_array.append(0)
                else:
                    row = np.ascontiguousarray(row, dtype=float)
                    keep.append(row)
                    pointers.append(row.ctypes.data + 8 * part.start)
                    is_array.append(1)
        targets = [
            block.ctypes.data + 8 * (r * block.shape[1] + part.start)
            for block in outputs
            for r in range(block.shape[0])
        ]
        flags = np.array(is_array or [0], dtype=np.intc)
        self._loop(
            (ctypes.c_void_p * max(len(pointers), 1))(*pointers),
            flags.ctypes.data,
            (ctypes.c_void_p * max(len(targets), 1))(*targets),
            n,
        )
        del keep  # the inputs lived until the loop returned


_NOTED: set[str] = set()


def note(message: str) -> None:
    """One line on stderr, once per process and message."""
    if message not in _NOTED:
        _NOTED.add(message)
        print(f"rolldesign: {message}", file=sys.stderr)


def library_path(function: ca.Function, code: str | None = None) -> Path | None:
    """Where the compiled library of ``function`` is (or would be) cached; None without a compiler."""
    found = compiler()
    if found is None:
        return None
    command, identity = found
    code = source(function) if code is None else code
    key = hashlib.sha256("\0".join([code, " ".join(command), identity, *FLAGS, _processor()]).encode()).hexdigest()
    return cache_folder() / f"{function.name()}-{key[:20]}.so"


def build(function: ca.Function, code: str | None = None) -> Path | None:
    """Compile ``function`` (its C: ``code``, default `source`) into its cached library (nothing to do
    when it is there); its path, or None (with a one-line note on stderr) when there is no compiler or
    the build fails."""
    code = source(function) if code is None else code
    path = library_path(function, code)
    if path is None:
        note(f"no C compiler ({os.environ.get('CC') or 'cc'}): bulk evaluation uses the numpy replay")
        return None
    if path.exists():
        return path
    command, _ = compiler()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=path.parent, prefix=".build-") as folder:
            c_file = Path(folder) / f"{function.name()}.c"
            write_atomic(c_file, code)  # (a temporary folder: deleted, whole or not, with it)
            temporary = Path(folder) / path.name
            subprocess.run(
                [*command, *FLAGS, "-o", str(temporary), str(c_file), *(["-lmvec"] if _VECTOR_LIBM else []), "-lm"],
                capture_output=True,
                text=True,
                timeout=BUILD_TIMEOUT,
                check=True,
            )
            os.replace(temporary, path)  # atomic: a reader sees no library or the whole one
    except subprocess.CalledProcessError as exc:
        reason = (exc.stderr or exc.stdout or "").strip().splitlines()
        note(f"compiling {function.name()} failed ({reason[0] if reason else exc}): using the numpy replay")
        return None
    except (OSError, subprocess.SubprocessError) as exc:
        note(f"compiling {function.name()} failed ({exc}): using the numpy replay")
        return None
    return path


class BulkFunction:
    """Bulk evaluation of an SX `casadi.Function`: compiled where it is built or pays, else the replay.

    The rule (``ROLLDESIGN_COMPILE=auto``): a library already in the cache folder is always used. A
    missing one is built when the replay time this graph has cost in this process, counting the call
    at hand (estimated: `REPLAY_SECONDS`), reaches the time a build is expected to take
    (`BUILD_SECONDS`): a small job never waits for a long build, and a process that keeps
    evaluating stops paying for the replay once it has paid as much as the build (at most twice the
    better choice made in hindsight). The transient graph (~60 s to build) is so built after ~10^6
    designs, the steady-state one (~0.6 s) after ~10^6 / 0.1 s of replay. ``ROLLDESIGN_COMPILE=1``
    builds on first use, ``0`` never uses compiled code.
    """

    def __init__(self, function: ca.Function):
        self.function = function
        self.replay = NumpyFunction(function)
        self._compiled: CompiledFunction | None = None
        self._checked = False  # the cache folder was looked at
        self._failed = False
        self._spent = 0.0  # seconds of replay so far
        self._lock = threading.Lock()
        self._code: str | None = None

    @property
    def build_seconds(self) -> float:
        """The expected build time [s] of this graph (`BUILD_SECONDS`)."""
        return BUILD_SECONDS[0] + BUILD_SECONDS[1] * self.function.n_instructions()

    def replay_seconds(self, designs: int) -> float:
        """The expected replay time [s] of ``designs`` designs (`REPLAY_SECONDS`)."""
        return self.function.n_instructions() * (REPLAY_SECONDS[0] + REPLAY_SECONDS[1] * designs)

    def should_build(self, designs: int) -> bool:
        """Whether a call on ``designs`` designs builds the missing library (the rule of the class)."""
        return self._spent + self.replay_seconds(designs) >= self.build_seconds

    def engine(self, designs: int) -> BulkEvaluator:
        """The evaluator a call on ``designs`` designs uses (looks in the cache, builds by the rule)."""
        setting = mode()
        if setting == "0" or self._failed:
            return self.replay
        if self._compiled is not None:
            return self._compiled
        with self._lock:
            if self._compiled is None and not self._failed:
                self._compiled = self._find(setting == "1" or self.should_build(designs))
        return self.replay if self._compiled is None else self._compiled

    def _find(self, build_now: bool) -> CompiledFunction | None:
        if not self._checked:
            self._checked = True
            if compiler() is None:
                self._failed = True
                note(f"no C compiler ({os.environ.get('CC') or 'cc'}): bulk evaluation uses the numpy replay")
                return None
            try:
                self._code = source(self.function)
            except CodeError as exc:
                self._failed = True
                note(f"{exc}: using the numpy replay")
                return None
            path = library_path(self.function, self._code)
            if path is not None and path.exists():
                return self._load(path)
        if not build_now:
            return None
        path = build(self.function, self._code)
        if path is None:
            self._failed = True
            return None
        return self._load(path)

    def _load(self, path: Path) -> CompiledFunction | None:
        try:
            return CompiledFunction(self.function, path)
        except (OSError, AttributeError) as exc:
            self._failed = True
            note(f"loading {path.name} failed ({exc}): using the numpy replay")
            return None

    def rows(
        self,
        *inputs: Sequence,
        progress: Callable[[int, int], None] | None = None,
        threads: int | None = None,
        out: Workspace | None = None,
    ) -> list[np.ndarray]:
        """`rolldesign.compute.vectorize.BulkEvaluator.rows` on the engine `engine` picks for this batch."""
        designs = int(np.prod(np.broadcast_shapes(*(np.shape(row) for rows in inputs for row in rows))))
        engine = self.engine(designs)
        tic = time.perf_counter()
        result = engine.rows(*inputs, progress=progress, threads=threads, out=out)
        if engine is self.replay:
            self._spent += time.perf_counter() - tic
        return result
