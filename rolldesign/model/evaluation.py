"""`evaluate`: the metrics of one car or of millions, SI, with the flags of `flags`.

One car calls the compiled CasADi Function of the car's tyre kind (`compiled`); arrays replay the
same SX graph with numpy (`rolldesign.compute.vectorize`). Only the metrics asked for (and those the flags
read) are computed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import cache
from typing import Any

import casadi as ca
import numpy as np

from ..compute.fast_call import FastFunction
from ..compute.native import BulkFunction  # issue 17: the compiled bulk path
from ..compute.vectorize import Workspace
from ..errors import InputError, suggest
from ..interrupts import deferred_interrupt
from ..params import Design, Vehicle, batch_shape
from .compiled import (
    CSE,
    MODEL_INPUT_NAMES,
    _steady_state,
    expressions,
    model_inputs,
    registry,
    tyre_kind,
    tyre_values,
)
from .flags import compute_flags, raise_for_steady_state
from .guards import check_roll_stability, operating_point
from .metric_values import Metrics
from .registry import CONDITIONAL, TRANSIENT_METRICS, TYRE_METRICS
from .symbols import design_values, vehicle_values


def wanted_metrics(kind: str, metrics: Sequence[str] | str | None) -> tuple[str, ...]:
    """The metric names asked for (default: all of the tyre model kind), checked, without repeats.

    Raises
    ------
    InputError
        For a name that is not a metric of ``kind`` (with the nearest names).
    """
    names = tuple(registry(kind))
    if metrics is None:
        return names
    if isinstance(metrics, str):
        metrics = [metrics]
    for name in metrics:
        if name in TYRE_METRICS and name not in names:
            raise InputError(f"metrics: {name!r} needs load-sensitive tyres (a [tyre] table)")
        if name not in names:
            raise InputError(f"metrics: unknown metric {name!r}{suggest(name, names)}")
    return tuple(dict.fromkeys(metrics))


def _needed(kind: str, wanted: tuple[str, ...]) -> tuple[str, ...]:
    """The metrics to compute: those asked for and those the flags read."""
    extra = ["effective_roll_stiffness", "equivalent_stability_factor", "natural_frequency_squared"]
    if TRANSIENT_METRICS & set(wanted):
        extra += ["reduced_roll_inertia", "mode_residual", "max_real_eigenvalue", "yaw_mode_participation"]
        extra += ["yaw_damping_ratio", "roll_damping_ratio"]
    if kind != "linear":
        extra += ["lateral_acceleration_limit", "limit_balance", *_WHEEL_LOADS]
    return tuple(dict.fromkeys((*wanted, *extra)))


_WHEEL_LOADS = ("inner_wheel_load_front", "outer_wheel_load_front", "inner_wheel_load_rear", "outer_wheel_load_rear")


@cache
def _evaluation(kind: str, names: tuple[str, ...]) -> ca.Function:
    """(vehicle, design, speed, a_y, tyre) -> (``names``' metrics, steady-state residuals), one CSE graph.

    With load-sensitive tyres the second output holds the scaled residuals of the steady state the
    metrics were read from: rows slip (2), limit (4), curvature (2) (empty for linear tyres).
    """
    exprs = expressions(kind)
    steady = _steady_state(kind)
    residuals = ca.SX(0, 1) if steady is None else steady.diagnostics()
    with deferred_interrupt():  # building runs in CasADi's C++, which may drop a Ctrl-C
        return ca.Function(
            "rolldesign_evaluation",
            model_inputs(kind),
            [ca.vertcat(*(exprs[n] for n in names)), residuals],
            MODEL_INPUT_NAMES,
            ["metrics", "residuals"],
            CSE,
        )


@cache
def _one_car(kind: str, names: tuple[str, ...]) -> FastFunction:
    """`_evaluation` for one car through its call buffer (`fast_call`: ~1 us instead of ~100 us a call)."""
    return FastFunction(_evaluation(kind, names))


@cache
def _bulk(kind: str, names: tuple[str, ...]) -> BulkFunction:
    """Bulk evaluation of `_evaluation`: compiled C or the numpy replay (`rolldesign.compute.native`, issue 17)."""
    return BulkFunction(_evaluation(kind, names))


def _raw(
    kind: str, rows: tuple, speed, a_y, names: tuple[str, ...], batch: bool, progress=None, out=None
) -> tuple[dict[str, Any], np.ndarray]:
    """Metric values and steady-state residuals: floats for one car (the casadi Function), arrays for
    many (compiled or replayed, `rolldesign.compute.native`; ``out``: a `Workspace`). ``rows`` are the
    vehicle, design and tyre values (`vehicle_values`, `design_values`, `tyre_values`)."""
    v, d, tyre = rows
    if batch:
        out, residuals = _bulk(kind, names).rows(v, d, [speed], [a_y], tyre, progress=progress, out=out)
    else:
        out, residuals = _one_car(kind, names)(v, d, speed, a_y, tyre)
        out = out.ravel()
    return dict(zip(names, out)), residuals


def evaluate(
    vehicle: Vehicle,
    design: Design,
    speed: object,
    lateral_acceleration: object = 0.0,
    metrics: Sequence[str] | None = None,
    progress: Callable[[int, int], None] | None = None,
    out: Workspace | None = None,
) -> Metrics:
    """Metrics of a car at a speed (and steady lateral acceleration), SI; for one car or millions.

    Parameters
    ----------
    vehicle, design
        The car and its roll design. Any numeric field may be a numpy array (``design.replace(
        roll_stiffness_front=np.linspace(2e4, 8e4, 100))``): the fields, ``speed`` and
        ``lateral_acceleration`` broadcast against each other like numpy arrays and every value
        returned is an array of the broadcast shape (bulk evaluation: the same SX graph compiled to C
        in a SIMD loop, or replayed with numpy where no compiler is there or the job is too small for a
        build to pay back: `rolldesign.compute.native`).
    speed
        Forward speed V [m/s] (> 0), a unit string ("100 km/h") or an array [m/s].
    lateral_acceleration
        Steady lateral acceleration a_y [m/s^2], a unit string ("0.5 g") or an array; only the
        per-a_y quantities (roll angle, steer angle, slip angles, wheel loads) depend on it.
    metrics
        Names to compute (default: all of the car's tyre model). Asking only for what is needed
        keeps bulk evaluation fast: the transient metrics are most of the graph.
    progress
        Bulk evaluation only: called with (designs done, total) as the work proceeds.
    out
        Bulk evaluation only: a `rolldesign.compute.vectorize.Workspace` whose arrays receive the metrics, reused
        from call to call (a sweep that streams allocates no new output memory); the arrays returned
        are then overwritten by the next call with the same workspace.

    Returns
    -------
    Metrics
        A dict (`rolldesign.model.metric_values.Metrics`, which also shows itself as a table in
        Jupyter and has ``to_pandas()``): metric name -> SI value (see `METRICS` and, for a car
        with load-sensitive tyres,
        `TYRE_METRICS` for units), then the flags of `FLAGS` (1.0/0.0): where a flag is 0.0 the
        metrics it covers are NaN, never a silent number. For one car, ``characteristic_speed`` is
        present only for an understeering car and ``critical_speed`` only for an oversteering one
        (neither at neutral steer, A' = 0); for arrays both are present, NaN where undefined.
        ``oscillatory_yaw_mode`` = 0 (P'^2 <= 0, the equivalent 2-DOF car at or above its critical
        speed) blanks ``natural_frequency`` and ``damping_ratio``; ``above_critical_speed`` marks a
        ``yaw_rate_gain`` (then negative) that belongs to an unstable equilibrium. The transient metrics are
        qualified by ``roll_inertia_consistent``, ``modes_converged`` and ``directionally_stable``
        (docs/transient.md). With load-sensitive tyres ``wheel_lift_front`` /
        ``wheel_lift_rear`` are 1.0 when that axle's inner tyre has lifted (section 4 load <= 0; it
        then makes no force); the yaw-rate gain, natural frequency, damping and stability factors
        stay those of the linearisation at a_y = 0.

    Raises
    ------
    InputError
        For a bad speed, lateral acceleration or metric name, or arrays that do not broadcast.
    RollInstabilityError
        One car only: the body is statically unstable in roll (K_phi <= m_S g h_s). Arrays flag it
        in ``roll_stable`` instead.
    LimitExceededError
        One car with load-sensitive tyres: |a_y| is beyond `lateral_acceleration_limit` (no steady
        state). Arrays flag it in ``steady_state_exists``.
    ConvergenceError
        One car with load-sensitive tyres: a Newton solve did not converge (within a hair of the
        limit). Arrays flag it in ``steady_state_converged``.
    """
    if not isinstance(vehicle, Vehicle):
        raise InputError(f"vehicle: expected a rolldesign.Vehicle, got {type(vehicle).__name__}")
    if not isinstance(design, Design):
        raise InputError(f"design: expected a rolldesign.Design, got {type(design).__name__}")
    speed, a_y = operating_point(speed, lateral_acceleration)
    kind = tyre_kind(vehicle)
    wanted = wanted_metrics(kind, metrics)
    rows = (vehicle_values(vehicle), design_values(design), tyre_values(vehicle))
    # (a 1-element array is a batch of one)
    batch = vehicle.is_batch or design.is_batch or any(isinstance(x, np.ndarray) for x in (speed, a_y, *rows[2]))
    shape = batch_shape(speed, a_y, *(x for row in rows for x in row)) if batch else ()
    raw, residuals = _raw(kind, rows, speed, a_y, _needed(kind, wanted), batch, progress, out)
    flags = compute_flags(raw, kind, wanted, speed, residuals, a_y, batch)
    if batch:
        result = {name: np.broadcast_to(raw[name], shape) for name in wanted}
        result |= {name: np.broadcast_to(np.asarray(flag, dtype=float), shape) for name, flag in flags.items()}
        return Metrics.read_at(result, speed, a_y, _varied_inputs(vehicle, design, speed, a_y))
    check_roll_stability(float(raw["effective_roll_stiffness"]))
    if kind != "linear":
        raise_for_steady_state(float(a_y), raw, flags)
    result = {name: float(raw[name]) for name in wanted}
    for name in CONDITIONAL & set(wanted):
        if not math.isfinite(result[name]):
            del result[name]
    return Metrics.read_at(result | {name: float(flag) for name, flag in flags.items()}, speed, a_y)


def _varied_inputs(vehicle: Vehicle, design: Design, speed: Any, a_y: Any) -> dict[str, np.ndarray]:
    """The array-valued inputs of a bulk evaluation (field name -> array, SI): the columns that tell
    the designs of `Metrics.to_pandas` apart."""
    fields = {name: getattr(vehicle, name) for name in Vehicle.field_names()}
    fields |= {name: getattr(design, name) for name in Design.field_names()}
    fields |= {"speed": speed, "lateral_acceleration": a_y}
    return {name: np.asarray(value) for name, value in fields.items() if isinstance(value, np.ndarray) and value.ndim}


__all__ = ["evaluate", "wanted_metrics"]
