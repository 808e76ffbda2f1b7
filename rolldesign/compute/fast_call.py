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
    """``function`` called through per-thread call buffers: ``fast(*inputs)`` -> list of arrays.

    Each input is a float, a sequence of floats or an array with the input's number of nonzeros (dense
    inputs: its number of elements, column-major). Each result is a new 2-D array shaped as the output
    (``numpy.asarray`` of the ordinary call's `casadi.DM`; sparse outputs are densified). `named` takes
    and gives the inputs and outputs by name, as ``function(**inputs)`` does.
    """

    def __init__(self, function: ca.Function):
        self.source = function  # (the Function asked for; `function` is its densified twin if need be)
        if not all(function.sparsity_out(i).is_dense() for i in range(function.n_out())):
            inputs = function.mx_in()
            outputs = [ca.densify(x) for x in function.call(inputs)]
            function = ca.Function(function.name() + "_dense", inputs, outputs)
        self.function = function
        self._shapes = [function.size_out(i) for i in range(function.n_out())]
        self._names_in = function.name_in()
        self._names_out = function.name_out()
        self._defaults = [function.default_in(i) for i in range(function.n_in())]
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
            # (np.ndim of a list would convert it once more: only arrays can have more than one dimension
            # here, a nested sequence is not an input these Functions take)
            array[:] = value.ravel(order="F") if isinstance(value, np.ndarray) and value.ndim > 1 else value
        trigger()
        return [array.reshape(shape, order="F") for array, shape in zip((a.copy() for a in outputs), self._shapes)]

    def stats(self) -> dict:
        """The statistics of this thread's last call (a solver's ``return_status``, ``iter_count``, ...): a
        buffered call keeps its own, ``function.stats()`` does not see them."""
        return self._buffers()[0].stats()

    def named(self, **values: float | Sequence[float] | np.ndarray) -> dict[str, np.ndarray]:
        """Inputs by name (a missing one takes the Function's default, e.g. -inf for an nlpsol's lbx),
        outputs by name."""
        unknown = set(values) - set(self._names_in)
        if unknown:
            raise KeyError(f"{self.function.name()}: no input {sorted(unknown)[0]!r}")
        ordered = [values.get(name, default) for name, default in zip(self._names_in, self._defaults)]
        return dict(zip(self._names_out, self(*ordered)))


__all__ = ["FastFunction"]
