"""Bulk sweeps beyond one machine: a grid of designs split into chunks over any executor.

`scatter_sweep` cuts the flat index range of a grid (the outer product of its axes, as `rolldesign.sweep`) into
chunks and evaluates each on a `concurrent.futures`-style executor: a `ProcessPoolExecutor`, or a
``dask.distributed.Client(...).get_executor()`` whose workers are processes on a laptop
(``LocalCluster``) or on a cluster. The designs of a chunk are made in the worker from its index range,
so nothing of size N crosses the wire, and each chunk comes back *reduced* (by default to a
`SweepSummary`: per metric the least and largest value and where they are), since 10^8 designs times
30 metrics are 24 GB: the reduction, not the results, is what a sweep of that size can return.
Each worker evaluates its chunks with `rolldesign.evaluate` (compiled where built, `rolldesign.compute.native`)
into one reused `rolldesign.compute.vectorize.Workspace`.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..compute.vectorize import Workspace
from ..errors import InputError
from ..model.compiled import tyre_kind
from ..model.evaluation import evaluate, wanted_metrics
from ..model.flags import FLAGS
from ..model.guards import operating_point
from ..params import Design, Vehicle
from .parameter_sweep import grid_axes

#: Designs per chunk (about 30 ms of compiled work, a few seconds of numpy replay): short enough to
#: spread 10^8 designs over the workers in ~100 pieces, long enough that sending one costs nothing.
CHUNK = 1 << 20


@dataclass(frozen=True)
class SweepSummary:
    """What a chunk (or a whole sweep) reduces to.

    ``designs``: points evaluated; ``roll_stable``: how many of them are statically stable in roll;
    ``minimum`` / ``maximum``: metric name -> least / largest value (SI, NaN ignored; NaN when no point
    has a value); ``argmin`` / ``argmax``: metric name -> the flat grid index of that point (-1 when
    none; `point` turns it into the swept values).
    """

    designs: int
    roll_stable: int
    minimum: dict[str, float]
    maximum: dict[str, float]
    argmin: dict[str, int]
    argmax: dict[str, int]

    def merge(self, other: SweepSummary) -> SweepSummary:
        """The summary of both chunks' points (ties keep the lower index)."""
        low = {n: _better(self.minimum[n], self.argmin[n], other.minimum[n], other.argmin[n], -1) for n in self.minimum}
        high = {n: _better(self.maximum[n], self.argmax[n], other.maximum[n], other.argmax[n], 1) for n in self.maximum}
        return SweepSummary(
            self.designs + other.designs,
            self.roll_stable + other.roll_stable,
            {n: v for n, (v, _) in low.items()},
            {n: v for n, (v, _) in high.items()},
            {n: i for n, (_, i) in low.items()},
            {n: i for n, (_, i) in high.items()},
        )


def _better(a: float, i: int, b: float, j: int, sign: int) -> tuple[float, int]:
    """The extreme (``sign`` -1: least, +1: largest) of two (value, index) pairs; NaN loses, ties keep the
    lower index."""
    if math.isnan(b):
        return a, i
    if math.isnan(a) or sign * b > sign * a or (b == a and j < i):
        return b, j
    return a, i


def summarise(result: dict[str, np.ndarray], start: int) -> SweepSummary:
    """The default reduction of `scatter_sweep`: a chunk's metrics (``result`` of `evaluate`, flat
    arrays) whose first point has the flat grid index ``start``."""
    minimum, maximum, argmin, argmax = {}, {}, {}, {}
    for name, values in result.items():
        if name in FLAGS:
            continue
        finite = ~np.isnan(values)
        if not finite.any():
            minimum[name] = maximum[name] = math.nan
            argmin[name] = argmax[name] = -1
            continue
        low = int(np.nanargmin(values))
        high = int(np.nanargmax(values))
        minimum[name], maximum[name] = float(values[low]), float(values[high])
        argmin[name], argmax[name] = start + low, start + high
    stable = int(np.count_nonzero(result["roll_stable"]))
    return SweepSummary(len(result["roll_stable"]), stable, minimum, maximum, argmin, argmax)


@dataclass(frozen=True)
class _Task:
    """What every chunk of one sweep shares (pickled once per chunk: small)."""

    vehicle: Vehicle
    design: Design
    speed: float
    lateral_acceleration: float
    axes: dict[str, np.ndarray]
    metrics: tuple[str, ...]
    reduce: Callable[[dict[str, np.ndarray], int], Any]


_LOCAL = threading.local()


def _chunk(task: _Task, start: int, stop: int) -> Any:
    """Evaluate the grid points ``start:stop`` (flat indices) and reduce them (runs in a worker)."""
    shape = tuple(len(v) for v in task.axes.values())
    index = np.unravel_index(np.arange(start, stop), shape)
    values = {name: axis[i] for (name, axis), i in zip(task.axes.items(), index)}
    vehicle_fields = Vehicle.field_names()
    vehicle = task.vehicle.replace(**{n: v for n, v in values.items() if n in vehicle_fields})
    design = task.design.replace(**{n: v for n, v in values.items() if n not in vehicle_fields})
    workspace = getattr(_LOCAL, "workspace", None)
    if workspace is None:
        workspace = _LOCAL.workspace = Workspace()
    result = evaluate(vehicle, design, task.speed, task.lateral_acceleration, metrics=task.metrics, out=workspace)
    return task.reduce(result, start)


def scatter_sweep(
    executor: Executor | None,
    vehicle: Vehicle,
    design: Design,
    speed: object,
    grid: Mapping[str, Sequence[float] | np.ndarray],
    metrics: Sequence[str] | None = None,
    lateral_acceleration: object = 0.0,
    reduce: Callable[[dict[str, np.ndarray], int], Any] = summarise,
    chunk: int = CHUNK,
) -> Any:
    """Evaluate the full grid (outer product) of ``grid`` in chunks on ``executor`` and reduce it.

    Parameters
    ----------
    executor
        A `concurrent.futures.Executor` (``ProcessPoolExecutor``, a dask client's ``get_executor()``),
        or None to run the chunks here, one after the other.
    vehicle, design, speed, grid, metrics, lateral_acceleration
        As for `rolldesign.sweep` (the grid may sweep any `Vehicle` or `Design` field).
    reduce
        ``reduce(result, start)``: what a chunk returns, from its `evaluate` result (1-D arrays, valid
        only during the call: they live in a reused workspace) and the flat grid index of its first
        point. Must be picklable for process executors (a module-level function). Default: `summarise`.
    chunk
        Designs per chunk (default `CHUNK`).

    Returns
    -------
    The merged `SweepSummary` with the default ``reduce``; otherwise the list of the chunks' reductions,
    in grid order.

    Raises
    ------
    InputError
        For a bad grid, operating point, metric name or chunk size.
    """
    if not isinstance(vehicle, Vehicle) or not isinstance(design, Design):
        raise InputError("scatter_sweep: expected a rolldesign.Vehicle and a rolldesign.Design")
    if isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1:
        raise InputError(f"chunk = {chunk!r}: expected a whole number of designs >= 1")
    if executor is not None and not isinstance(executor, Executor):
        raise InputError(f"executor = {executor!r}: expected a concurrent.futures.Executor or None")
    speed, a_y = operating_point(speed, lateral_acceleration)
    if np.ndim(speed) or np.ndim(a_y):
        raise InputError("speed, lateral_acceleration: expected single values (sweep the car's fields in grid)")
    axes = grid_axes(grid)
    if not axes:
        raise InputError("grid: expected at least one swept field")
    names = wanted_metrics(tyre_kind(vehicle), metrics)
    task = _Task(vehicle, design, float(speed), float(a_y), axes, names, reduce)
    total = math.prod(len(v) for v in axes.values())
    bounds = [(start, min(start + chunk, total)) for start in range(0, total, chunk)]
    if executor is None:
        parts = [_chunk(task, a, b) for a, b in bounds]
    else:
        futures = [executor.submit(_chunk, task, a, b) for a, b in bounds]
        parts = [future.result() for future in futures]
    if reduce is summarise:
        merged = parts[0]
        for part in parts[1:]:
            merged = merged.merge(part)
        return merged
    return parts


def point(grid: Mapping[str, Sequence[float] | np.ndarray], index: int) -> dict[str, float]:
    """The swept values (SI) at flat grid index ``index`` (as in `SweepSummary.argmin`)."""
    axes = grid_axes(grid)
    shape = tuple(len(v) for v in axes.values())
    if not 0 <= index < math.prod(shape):
        raise InputError(f"index = {index}: expected 0 <= index < {math.prod(shape)} (the grid's points)")
    where = np.unravel_index(index, shape)
    return {name: float(axis[i]) for (name, axis), i in zip(axes.items(), where)}
