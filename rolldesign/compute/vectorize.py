"""Evaluate a CasADi SX Function on numpy arrays, at vectorised-numpy speed.

`casadi.Function.map` with numpy in/out converts every point through DM and is ~20x slower than
numpy. Here the Function's own instruction list (the same SX graph that IPOPT differentiates) is
replayed once with numpy arrays in its work registers, so N designs cost one pass of numpy ufuncs.

`BulkEvaluator` is what every bulk path shares: the inputs row by row, broadcasting, the output
arrays (new, or reused from a `Workspace`), the split into parts and the threads. `NumpyFunction` (the
replay, here) and `rolldesign.compiled.CompiledFunction` (the same graph as machine code) fill it in.
"""

from __future__ import annotations

import math
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import casadi as ca
import numpy as np

_BINARY = {
    ca.OP_ADD: np.add,
    ca.OP_SUB: np.subtract,
    ca.OP_MUL: np.multiply,
    ca.OP_DIV: np.divide,
    ca.OP_POW: np.power,
    ca.OP_CONSTPOW: np.power,
    ca.OP_ATAN2: np.arctan2,
    ca.OP_FMIN: np.fmin,
    ca.OP_FMAX: np.fmax,
    ca.OP_FMOD: np.fmod,
    ca.OP_COPYSIGN: np.copysign,
    ca.OP_HYPOT: np.hypot,
    ca.OP_LT: lambda a, b: (a < b) * 1.0,
    ca.OP_LE: lambda a, b: (a <= b) * 1.0,
    ca.OP_EQ: lambda a, b: (a == b) * 1.0,
    ca.OP_NE: lambda a, b: (a != b) * 1.0,
    ca.OP_AND: lambda a, b: np.logical_and(a, b) * 1.0,
    ca.OP_OR: lambda a, b: np.logical_or(a, b) * 1.0,
    ca.OP_IF_ELSE_ZERO: lambda c, x: np.where(c != 0, x, 0.0),
}
_UNARY = {
    ca.OP_ASSIGN: lambda a: a,
    ca.OP_NEG: np.negative,
    ca.OP_SQ: np.square,
    ca.OP_TWICE: lambda a: 2.0 * a,
    ca.OP_INV: np.reciprocal,
    ca.OP_SQRT: np.sqrt,
    ca.OP_SIN: np.sin,
    ca.OP_COS: np.cos,
    ca.OP_TAN: np.tan,
    ca.OP_ASIN: np.arcsin,
    ca.OP_ACOS: np.arccos,
    ca.OP_ATAN: np.arctan,
    ca.OP_EXP: np.exp,
    ca.OP_LOG: np.log,
    ca.OP_FABS: np.abs,
    ca.OP_SIGN: np.sign,
    ca.OP_FLOOR: np.floor,
    ca.OP_CEIL: np.ceil,
    ca.OP_TANH: np.tanh,
    ca.OP_SINH: np.sinh,
    ca.OP_COSH: np.cosh,
    ca.OP_ASINH: np.arcsinh,
    ca.OP_ACOSH: np.arccosh,
    ca.OP_ATANH: np.arctanh,
    ca.OP_NOT: lambda a: (a == 0) * 1.0,
    ca.OP_LOG1P: np.log1p,
    ca.OP_EXPM1: np.expm1,
}


#: Points per pass of the replay. Measured on 2 cores for 10^6 designs (`benchmarks/bulk.py`): 8192 to
#: 65536 run alike in one thread (~8 M/s); two threads gain only with long chunks (65536: ~11.5 M/s,
#: 8192: slower than one thread, the GIL between short ufuncs dominates).
CHUNK = 65536
#: Threads for batches of several parts (one per core, at most 4).
THREADS = min(4, os.cpu_count() or 1)
#: The shortest part the replay hands to a thread: a batch of at least ``THREADS * MIN_PART`` points is
#: split over the threads even when it is shorter than ``THREADS`` chunks (issue 17: medium arrays ran on
#: one core below 4 x 65536 points). Below ~16384 points a part is so short that the GIL between its ufuncs
#: costs more than the second core gains (`benchmarks/bulk.py`, "medium" rows).
MIN_PART = 16384

ArrayLike = float | Sequence[float] | np.ndarray


class Workspace:
    """Output arrays reused from one bulk evaluation to the next (``out=`` of `BulkEvaluator.rows` and
    `rolldesign.evaluate`).

    A sweep that streams (the same evaluation over and over on new designs) otherwise allocates fresh
    output memory on every call, and the first touch of fresh pages costs as much as the compiled
    arithmetic itself (issue 17: 37 M designs/s into new arrays, 80 M/s into reused ones). The arrays a
    call returns are views of this workspace: the next call with it overwrites them (as numpy's ``out=``).
    """

    def __init__(self) -> None:
        self._arrays: dict[tuple[int, tuple[int, ...]], np.ndarray] = {}

    def take(self, index: int, shape: tuple[int, ...]) -> np.ndarray:
        """The float array kept for output ``index`` (allocated again only when ``shape`` changes)."""
        array = self._arrays.get((index, shape))
        if array is None:
            self._arrays = {k: a for k, a in self._arrays.items() if k[0] != index}
            array = self._arrays[(index, shape)] = np.empty(shape)
        return array


class BulkEvaluator:
    """A dense SX `casadi.Function` evaluated on many points at once, inputs given row by row.

    Subclasses say how one part of the points is computed (`_part`; `_whole` for a batch in one piece,
    which may keep broadcast rows unexpanded) and how long a part is (`chunk`, `min_part`).
    """

    #: Points per part of a long batch (also how often ``progress`` is called).
    chunk = CHUNK
    #: Shortest part worth a thread of its own (see `MIN_PART`).
    min_part = MIN_PART

    def __init__(self, function: ca.Function):
        self.function = function

    def __call__(self, *args: ArrayLike) -> list[np.ndarray]:
        f = self.function
        if len(args) != f.n_in():
            raise ValueError(f"{f.name()}: {len(args)} inputs given, expected {f.n_in()}")
        inputs = []
        for i, arg in enumerate(args):
            array = np.asarray(arg, dtype=float)
            array = array.reshape(1) if array.ndim == 0 else array
            if array.shape[0] != f.nnz_in(i):
                raise ValueError(f"{f.name()} input {f.name_in(i)}: {array.shape[0]} rows, expected {f.nnz_in(i)}")
            inputs.append(list(array))
        return self.rows(*inputs)

    def rows(
        self,
        *inputs: Sequence[ArrayLike],
        chunk: int | None = None,
        progress: Callable[[int, int], None] | None = None,
        threads: int | None = None,
        out: Workspace | None = None,
    ) -> list[np.ndarray]:
        """Evaluate with each input given row by row; rows broadcast against each other.

        Returns one array per output, of shape ``(n_out, *broadcast shape)``. Large batches are
        evaluated ``chunk`` points at a time (default: the class's `chunk`), in ``threads`` threads
        (default `THREADS`; numpy's ufuncs and the compiled loop release the GIL); a batch of at least
        ``threads * min_part`` points is split over the threads even when shorter than that.
        ``progress(done, total)`` is called after each part; ``out``: a `Workspace` whose arrays the
        outputs are written into (and returned as views of).
        """
        f = self.function
        chunk = self.chunk if chunk is None else chunk
        threads = THREADS if threads is None else threads
        for i, rows in enumerate(inputs):
            if len(rows) != f.nnz_in(i):
                raise ValueError(f"{f.name()} input {f.name_in(i)}: {len(rows)} rows, expected {f.nnz_in(i)}")
        arrays = [[np.asarray(row, dtype=float) for row in rows] for rows in inputs]
        shape = np.broadcast_shapes(*(row.shape for rows in arrays for row in rows))
        total = math.prod(shape)
        outputs = [
            np.empty((f.nnz_out(i), total)) if out is None else out.take(i, (f.nnz_out(i), total))
            for i in range(f.n_out())
        ]
        parts = _parts(total, chunk, threads, self.min_part)
        if len(parts) == 1 and self._whole(arrays, outputs, shape):
            if progress is not None:
                progress(total, total)
        else:
            flat = [[_flat(row, shape) for row in rows] for rows in arrays]

            def work(part: slice) -> slice:
                self._part(flat, outputs, part)
                return part

            if threads > 1 and len(parts) > 1:
                # each thread has its own work registers and writes its own columns of the outputs
                for part in _pool(threads).map(work, parts):
                    if progress is not None:
                        progress(part.stop, total)
            else:
                for part in parts:
                    work(part)
                    if progress is not None:
                        progress(part.stop, total)
        return [out.reshape(out.shape[0], *shape) for out in outputs]

    def _whole(self, inputs: list[list[np.ndarray]], outputs: list[np.ndarray], shape: tuple[int, ...]) -> bool:
        """Evaluate the whole batch in one piece from unexpanded rows; False: not done, use `_part`."""
        return False

    def _part(self, inputs: list[list[np.ndarray]], outputs: list[np.ndarray], part: slice) -> None:
        """Write columns ``part`` of the outputs from the flattened inputs (rows of size 1 or the batch's)."""
        raise NotImplementedError


class NumpyFunction(BulkEvaluator):
    """A numpy replay of an SX `casadi.Function` (dense inputs and outputs).

    Call it with one array-like per input, each of shape ``(n_in,)`` or ``(n_in, *batch)`` (scalars and
    ``(n_in, 1)`` broadcast); it returns one array per output of shape ``(n_out, *batch)``. `rows`
    takes each input as a list of rows that broadcast against each other like numpy arrays, so a
    parameter that does not vary stays a scalar and costs nothing per point.
    """

    def __init__(self, function: ca.Function):
        if not function.is_a("SXFunction"):
            raise TypeError(f"NumpyFunction needs an SX Function, got {function.class_name()}")
        super().__init__(function)
        self._program = []
        for k in range(function.n_instructions()):
            op = function.instruction_id(k)
            if op not in (ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST) and op not in _BINARY and op not in _UNARY:
                raise NotImplementedError(f"CasADi operation {op} has no numpy replay")
            self._program.append(
                (
                    op,
                    tuple(function.instruction_input(k)),
                    tuple(function.instruction_output(k)),
                    function.instruction_constant(k),
                )
            )
        self._work_size = function.sz_w()

    def _whole(self, inputs, outputs, shape) -> bool:
        self._replay(inputs, outputs, slice(None), shape)
        return True

    def _part(self, inputs, outputs, part) -> None:
        self._replay([[row if row.size == 1 else row[part] for row in rows] for rows in inputs], outputs, part)

    def _replay(self, inputs: list[list[np.ndarray]], outputs: list[np.ndarray], part: slice, shape=None) -> None:
        """One pass of the instruction list; writes columns ``part`` of the (flattened) outputs."""
        w: list = [0.0] * self._work_size
        with np.errstate(all="ignore"):
            for op, i, o, constant in self._program:
                if op == ca.OP_INPUT:
                    w[o[0]] = inputs[i[0]][i[1]]
                elif op == ca.OP_OUTPUT:
                    value = w[i[0]]
                    if shape is not None:
                        value = np.broadcast_to(value, shape).reshape(-1)
                    outputs[o[0]][o[1], part] = value
                elif op == ca.OP_CONST:
                    w[o[0]] = constant
                elif op in _BINARY:
                    w[o[0]] = _BINARY[op](w[i[0]], w[i[1]])
                else:
                    w[o[0]] = _UNARY[op](w[i[0]])


def _parts(total: int, chunk: int, threads: int, min_part: int) -> list[slice]:
    """Consecutive slices covering ``range(total)``: parts of at most ``chunk`` points, and at least
    ``threads`` parts (of at least ``min_part`` points each) when the batch is long enough to share."""
    count = -(-total // chunk)
    if threads > 1 and total >= threads * min_part:
        count = max(count, min(threads, total // min_part))
        count = -(-count // threads) * threads  # whole rounds of the threads
    if count <= 1:
        return [slice(0, total)]
    size = -(-total // count)
    return [slice(start, min(start + size, total)) for start in range(0, total, size)]


_POOLS: dict[int, ThreadPoolExecutor] = {}
_POOL_LOCK = threading.Lock()


def _pool(threads: int) -> ThreadPoolExecutor:
    """A thread pool kept for the process (starting threads for every medium batch would cost more
    than its second core gains)."""
    with _POOL_LOCK:
        pool = _POOLS.get(threads)
        if pool is None:
            pool = _POOLS[threads] = ThreadPoolExecutor(threads, thread_name_prefix="rolldesign-bulk")
        return pool


def _flat(row: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``row`` broadcast to ``shape`` and flattened (a view when it already has that shape; size 1 stays)."""
    if row.size == 1:
        return row.reshape(1)
    if row.shape == shape:
        return row.reshape(-1)
    return np.broadcast_to(row, shape).reshape(-1)
