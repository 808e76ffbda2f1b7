"""Evaluate a CasADi SX Function on numpy arrays, at vectorised-numpy speed.

`casadi.Function.map` with numpy in/out converts every point through DM and is ~20x slower than
numpy. Here the Function's own instruction list (the same SX graph that IPOPT differentiates) is
replayed once with numpy arrays in its work registers, so N designs cost one pass of numpy ufuncs.
"""

from __future__ import annotations

import math
import os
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
#: Threads for batches of many chunks (one per core, at most 4).
THREADS = min(4, os.cpu_count() or 1)

ArrayLike = float | Sequence[float] | np.ndarray


class NumpyFunction:
    """A numpy replay of an SX `casadi.Function` (dense inputs and outputs).

    Call it with one array-like per input, each of shape ``(n_in,)`` or ``(n_in, *batch)`` (scalars and
    ``(n_in, 1)`` broadcast); it returns one array per output of shape ``(n_out, *batch)``. `rows`
    takes each input as a list of rows that broadcast against each other like numpy arrays, so a
    parameter that does not vary stays a scalar and costs nothing per point.
    """

    def __init__(self, function: ca.Function):
        if not function.is_a("SXFunction"):
            raise TypeError(f"NumpyFunction needs an SX Function, got {function.class_name()}")
        self.function = function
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
    ) -> list[np.ndarray]:
        """Evaluate with each input given row by row; rows broadcast against each other.

        Returns one array per output, of shape ``(n_out, *broadcast shape)``. Large batches are
        evaluated ``chunk`` points at a time, in ``threads`` threads (default `THREADS`; numpy
        releases the GIL inside its ufuncs); ``progress(done, total)`` is called after each chunk.
        """
        f = self.function
        chunk = CHUNK if chunk is None else chunk
        for i, rows in enumerate(inputs):
            if len(rows) != f.nnz_in(i):
                raise ValueError(f"{f.name()} input {f.name_in(i)}: {len(rows)} rows, expected {f.nnz_in(i)}")
        arrays = [[np.asarray(row, dtype=float) for row in rows] for rows in inputs]
        shape = np.broadcast_shapes(*(row.shape for rows in arrays for row in rows))
        total = math.prod(shape)
        outputs = [np.empty((f.nnz_out(i), total)) for i in range(f.n_out())]
        if total <= chunk:
            self._replay(arrays, outputs, slice(None), shape)
            if progress is not None:
                progress(total, total)
        else:
            flat = [[_flat(row, shape) for row in rows] for rows in arrays]
            parts = [slice(start, min(start + chunk, total)) for start in range(0, total, chunk)]

            def work(part: slice) -> slice:
                self._replay([[row if row.size == 1 else row[part] for row in rows] for rows in flat], outputs, part)
                return part

            threads = THREADS if threads is None else threads
            if threads > 1 and len(parts) >= 2 * threads:
                # numpy's ufuncs release the GIL: chunks in threads use every core (each thread has its
                # own work registers and writes its own columns of the outputs)
                with ThreadPoolExecutor(threads) as pool:
                    finished = pool.map(work, parts)
                    for part in finished:
                        if progress is not None:
                            progress(part.stop, total)
            else:
                for part in parts:
                    work(part)
                    if progress is not None:
                        progress(part.stop, total)
        return [out.reshape(out.shape[0], *shape) for out in outputs]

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


def _flat(row: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``row`` broadcast to ``shape`` and flattened (a view when it already has that shape; size 1 stays)."""
    if row.size == 1:
        return row.reshape(1)
    if row.shape == shape:
        return row.reshape(-1)
    return np.broadcast_to(row, shape).reshape(-1)
