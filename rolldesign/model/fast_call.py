"""One car through a CasADi Function at C speed: its call buffer instead of Python's argument conversion.

Calling a `casadi.Function` from Python converts every argument to a `casadi.DM` and every result back:
~100 us for the metrics of one car, against ~1 us for the evaluation itself (measured on the 151
instructions of a study's steady-state metrics; issue 17). `casadi.Function.buffer` gives a buffer whose
arguments and results are memory we own: `FastFunction` keeps one per thread (a buffer is not safe to
share between threads) over numpy arrays, copies the inputs in, triggers the evaluation and returns
copies of the results. The values are those of the ordinary call, bit for bit (the same compiled
evaluation).
"""

from __future__ import annotations

import threading
from collections.abc import Sequence

import casadi as ca
import numpy as np


class FastFunction:
    """``function`` called through per-thread call buffers: ``fast(*inputs)`` -> list of 1-D arrays.

    Each input is a float, a sequence of floats or a 1-D array of the input's number of nonzeros (dense
    inputs: its number of elements); each result is a new 1-D array of the output's nonzeros.
    """

    def __init__(self, function: ca.Function):
        self.function = function
        self._local = threading.local()

    def _buffers(self) -> tuple:
        buffers = getattr(self._local, "buffers", None)
        if buffers is None:
            f = self.function
            buffer, trigger = f.buffer()
            inputs = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())]
            outputs = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
            for i, array in enumerate(inputs):
                buffer.set_arg(i, memoryview(array))
            for i, array in enumerate(outputs):
                buffer.set_res(i, memoryview(array))
            buffers = self._local.buffers = (buffer, trigger, inputs, outputs)
        return buffers

    def __call__(self, *values: float | Sequence[float] | np.ndarray) -> list[np.ndarray]:
        _, trigger, inputs, outputs = self._buffers()
        for array, value in zip(inputs, values, strict=True):
            array[:] = value
        trigger()
        return [array.copy() for array in outputs]


__all__ = ["FastFunction"]
