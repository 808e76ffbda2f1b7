"""The metrics compiled and evaluated: every quantity users read, target or constrain.

Each `Metric` of `registry` names one equation of the model modules and its units. All metrics are compiled into
one CasADi `Function` of (vehicle, design, speed, lateral acceleration, tyre); `evaluate` calls it, the
optimiser calls it symbolically, so the numbers and the gradients come from the same graph.

Two tyre models ("kinds") exist. ``"linear"``: the per-tyre K, K_c of the `Vehicle` (`METRICS`).
``"load_sensitive"``: a car with a ``[tyre]`` table (docs/tyres.md); its metrics are those of the linear
kind, with the per-a_y ones (slip and steer angles, the understeer gradient) from the nonlinear steady
state of `nonlinear`, plus the tyre-only metrics of `TYRE_METRICS` (limit, limit balance, ...).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any

import casadi as ca
import numpy as np

from ..compiled import BulkFunction  # issue 17: the compiled bulk path
from ..errors import ConvergenceError, InputError, LimitExceededError, RollInstabilityError, suggest
from ..interrupts import deferred_interrupt
from ..params import Design, Vehicle, batch_shape, checked
from ..units import convert
from ..vectorize import Workspace
from . import modes, nonlinear
from .registry import (
    CONDITIONAL,
    KINDS,
    METRICS,
    MODE_METRICS,
    RESPONSE_METRICS,
    STEADY_STATE_METRICS,
    TRANSIENT_METRICS,
    TYRE_METRICS,
    Metric,
    metric_info,
    registry,
)
from .symbols import design_values, symbols, tyre_symbols, vehicle_values


def _tyre_inputs(kind: str) -> tuple[object, ca.SX]:
    """Tyre namespace and tyre vector symbol of a kind (an empty 0x1 vector for the linear kind)."""
    if kind == "linear":
        return None, ca.SX(0, 1)
    return tyre_symbols()


@cache
def expressions(kind: str = "linear") -> dict[str, ca.SX]:
    """SX expression of every metric of a tyre model kind in the model symbols (built once)."""
    s = symbols()
    steady = _steady_state(kind)
    result = {}
    for name, metric in registry(kind).items():
        args = (s.vehicle, s.design, s.speed, s.lateral_acceleration)
        result[name] = ca.SX(metric.expression(*args, steady) if metric.tyre else metric.expression(*args))
    return result


@cache
def _steady_state(kind: str) -> nonlinear.SteadyState | None:
    """The symbolic load-sensitive steady state (None for linear tyres): one graph, shared by every
    metric that reads it and by the convergence residuals `evaluate` checks."""
    tyre, _ = _tyre_inputs(kind)
    if tyre is None:
        return None
    s = symbols()
    return nonlinear.SteadyState(s.vehicle, s.design, tyre, s.lateral_acceleration)


@dataclass(frozen=True)
class CompiledModel:
    """All metrics of one tyre model as one casadi.Function.

    ``function(vehicle, design, speed, lateral_acceleration, tyre) -> metrics`` where ``metrics`` is
    the vector of `names` (SI). The optimiser calls it with symbolic arguments, `evaluate` with numbers.
    """

    kind: str
    names: tuple[str, ...]
    function: ca.Function

    def index(self, name: str) -> int:
        return self.names.index(name)

    def subset(self, names: tuple[str, ...]) -> ca.Function:
        """The same Function restricted to ``names`` (its SX graph pruned to what they need).

        Symbolic callers (the optimiser) and bulk evaluation (sweeps) use it so that a cheap metric
        does not drag in the graph of an expensive one (e.g. the transient metrics).
        """
        return _subset(self.kind, tuple(names))


#: Function options of the compiled metrics: common-subexpression elimination. Each metric's equation
#: rebuilds the quantities it reads (K_phi, h_s, A', ...), so the raw graph repeats them; merged, the
#: steady-state metrics need 7x fewer instructions (faster `evaluate`, sweeps and IPOPT callbacks).
CSE = {"cse": True}


@cache
def _subset(kind: str, names: tuple[str, ...]) -> ca.Function:
    with deferred_interrupt():
        return _build_subset(kind, names)


def _build_subset(kind: str, names: tuple[str, ...]) -> ca.Function:
    model = compiled_model(kind)
    f = model.function
    args = [ca.SX.sym(f.name_in(i), f.size1_in(i)) for i in range(f.n_in())]
    out = f(*args)
    return ca.Function(
        f"{f.name()}_subset",
        args,
        [ca.vertcat(*(out[model.index(n)] for n in names))],
        [f.name_in(i) for i in range(f.n_in())],
        ["metrics"],
        CSE,
    )


def tyre_kind(vehicle: Vehicle) -> str:
    """Which tyre model describes this car.

    ``"linear"``: the per-tyre K, K_c of the `Vehicle`; ``"load_sensitive"``: the car has a
    ``[tyre]`` table (``vehicle.tyre``, docs/tyres.md).
    """
    return "linear" if vehicle.tyre is None else "load_sensitive"


def tyre_values(vehicle: Vehicle) -> list[float]:
    """Numeric tyre parameters for the ``tyre`` input of `CompiledModel.function` (none for linear).

    Load-sensitive: the front `Tyre` fields then the rear ones, in `Tyre.field_names` order.
    """
    return [] if vehicle.tyre is None else vehicle.tyre.values()


@cache
def compiled_model(kind: str = "linear") -> CompiledModel:
    """The `CompiledModel` of a tyre model kind (built once per process)."""
    with deferred_interrupt():  # building runs in CasADi's C++, which may drop a Ctrl-C
        return _compile(kind)


def _compile(kind: str) -> CompiledModel:
    s = symbols()
    _, tyre = _tyre_inputs(kind)
    exprs = expressions(kind)
    return CompiledModel(
        kind,
        tuple(exprs),
        ca.Function(
            "rolldesign_metrics",
            [s.vehicle_vector, s.design_vector, s.speed, s.lateral_acceleration, tyre],
            [ca.vertcat(*exprs.values())],
            ["vehicle", "design", "speed", "lateral_acceleration", "tyre"],
            ["metrics"],
            CSE,
        ),
    )


#: Largest scaled residual `evaluate` accepts from the unrolled Newton solves.
CONVERGENCE_TOLERANCE = 1e-7

#: The flags `evaluate` adds (1.0 yes / 0.0 no, arrays for arrays); where a flag is 0.0 the metrics it
#: covers are NaN (a single car raises instead for ``roll_stable``, ``steady_state_exists`` and
#: ``steady_state_converged``, which then cover every metric, or every per-a_y one).
FLAGS = {
    "roll_stable": "K_phi - m_S g h_s > 0; 0: every metric NaN (single car: RollInstabilityError)",
    "understeering": "A' > 0: characteristic_speed defined (A' = 0, neutral steer: neither speed exists)",
    "oversteering": "A' < 0: critical_speed defined",
    "above_critical_speed": "1 + A' V^2 <= 0: the steady state is unstable; yaw_rate_gain (< 0) is its equilibrium",
    "oscillatory_yaw_mode": "P'^2 > 0; 0: natural_frequency and damping_ratio NaN",
    "roll_inertia_consistent": "3-DOF mass matrix positive definite; 0: mode, step and frequency metrics NaN",
    "modes_converged": "modal factorisation converged; 0: mode, step and frequency metrics NaN",
    "directionally_stable": "3-DOF max real eigenvalue < 0; 0: step and frequency metrics NaN",
    "yaw_mode_defined": "the yaw factor's c > 0 (else a real pair of opposite sign, e.g. above the critical speed); "
    "0: yaw_natural_frequency, yaw_damping_ratio NaN",
    "roll_mode_defined": "the roll factor's c > 0; 0: roll_natural_frequency, roll_damping_ratio NaN",
    "yaw_rate_response_in_range": "the yaw rate reaches 90 % within the step search (30 s); 0: response time NaN",
    "yaw_rate_bandwidth_in_range": "the -3 dB point lies in 0.01-100 Hz; 0: yaw_rate_bandwidth NaN",
    "steady_state_exists": "tyres: |a_y| within the limit; 0: per-a_y metrics NaN (single car: LimitExceededError)",
    "steady_state_converged": "tyres: the Newton solves converged; 0: per-a_y (or all tyre) metrics NaN",
    "wheel_lift_front": "tyres: an inner front tyre has lifted (it makes no force)",
    "wheel_lift_rear": "tyres: an inner rear tyre has lifted",
}


def model_for(vehicle: Vehicle) -> CompiledModel:
    """The compiled model that describes ``vehicle`` (by its tyre model)."""
    return compiled_model(tyre_kind(vehicle))


_POSITIVE_SPEED = (lambda x: x > 0, "expected a forward speed > 0")


def operating_point(speed: object, lateral_acceleration: object = 0.0) -> tuple[Any, Any]:
    """Speed [m/s] (> 0) and lateral acceleration [m/s^2] from numbers, unit strings or numpy arrays."""
    return (
        checked(speed, "m/s", _POSITIVE_SPEED, "speed", show_unit=True),
        checked(lateral_acceleration, "m/s**2", (lambda x: True, ""), "lateral_acceleration"),
    )


def check_roll_stability(effective_roll_stiffness: float) -> None:
    """Raise `RollInstabilityError` when K_phi - m_S g h_s <= 0 (section 2)."""
    if not effective_roll_stiffness > 0:
        raise RollInstabilityError(
            f"design is statically unstable in roll: K_phi - m_S g h_s = {effective_roll_stiffness:.6g} N*m/rad, "
            "expected > 0 (raise roll stiffness or roll centres)"
        )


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
        extra += ["reduced_roll_inertia", "mode_residual", "max_real_eigenvalue"]
    if kind == "load_sensitive":
        extra += ["lateral_acceleration_limit", "limit_balance", *_WHEEL_LOADS]
    return tuple(dict.fromkeys((*wanted, *extra)))


_WHEEL_LOADS = ("inner_wheel_load_front", "outer_wheel_load_front", "inner_wheel_load_rear", "outer_wheel_load_rear")


@cache
def _evaluation(kind: str, names: tuple[str, ...]) -> ca.Function:
    """(vehicle, design, speed, a_y, tyre) -> (``names``' metrics, steady-state residuals), one CSE graph.

    With load-sensitive tyres the second output holds the scaled residuals of the steady state the
    metrics were read from: rows slip (2), limit (4), curvature (2) (empty for linear tyres).
    """
    s = symbols()
    _, tyre = _tyre_inputs(kind)
    exprs = expressions(kind)
    steady = _steady_state(kind)
    residuals = ca.SX(0, 1) if steady is None else steady.diagnostics()
    with deferred_interrupt():  # building runs in CasADi's C++, which may drop a Ctrl-C
        return ca.Function(
            "rolldesign_evaluation",
            [s.vehicle_vector, s.design_vector, s.speed, s.lateral_acceleration, tyre],
            [ca.vertcat(*(exprs[n] for n in names)), residuals],
            ["vehicle", "design", "speed", "lateral_acceleration", "tyre"],
            ["metrics", "residuals"],
            CSE,
        )


@cache
def _bulk(kind: str, names: tuple[str, ...]) -> BulkFunction:
    """Bulk evaluation of `_evaluation`: compiled C or the numpy replay (`rolldesign.compiled`, issue 17)."""
    return BulkFunction(_evaluation(kind, names))


def _raw(
    kind: str, rows: tuple, speed, a_y, names: tuple[str, ...], batch: bool, progress=None, out=None
) -> tuple[dict[str, Any], np.ndarray]:
    """Metric values and steady-state residuals: floats for one car (the casadi Function), arrays for
    many (compiled or replayed, `rolldesign.compiled`; ``out``: a `Workspace`). ``rows`` are the
    vehicle, design and tyre values (`vehicle_values`, `design_values`, `tyre_values`)."""
    v, d, tyre = rows
    if batch:
        out, residuals = _bulk(kind, names).rows(v, d, [speed], [a_y], tyre, progress=progress, out=out)
    else:
        out, residuals = (np.asarray(x) for x in _evaluation(kind, names)(v, d, speed, a_y, tyre))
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
) -> dict[str, Any]:
    """Metrics of a car at a speed (and steady lateral acceleration), SI; for one car or millions.

    Parameters
    ----------
    vehicle, design
        The car and its roll design. Any numeric field may be a numpy array (``design.replace(
        roll_stiffness_front=np.linspace(2e4, 8e4, 100))``): the fields, ``speed`` and
        ``lateral_acceleration`` broadcast against each other like numpy arrays and every value
        returned is an array of the broadcast shape (bulk evaluation: the same SX graph compiled to C
        in a SIMD loop, or replayed with numpy where no compiler is there or the job is too small for a
        build to pay back: `rolldesign.compiled`).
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
        Bulk evaluation only: a `rolldesign.vectorize.Workspace` whose arrays receive the metrics, reused
        from call to call (a sweep that streams allocates no new output memory); the arrays returned
        are then overwritten by the next call with the same workspace.

    Returns
    -------
    dict
        Metric name -> SI value (see `METRICS` and, for a car with load-sensitive tyres,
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
    values = (speed, a_y, *(x for row in rows for x in row))
    shape = batch_shape(*values)
    batch = any(isinstance(x, np.ndarray) for x in values)  # (a 1-element array is a batch of one)
    raw, residuals = _raw(kind, rows, speed, a_y, _needed(kind, wanted), batch, progress, out)
    flags = _flag(raw, kind, wanted, speed, residuals, a_y, batch)
    if batch:
        result = {name: np.broadcast_to(raw[name], shape) for name in wanted}
        return result | {name: np.broadcast_to(np.asarray(flag, dtype=float), shape) for name, flag in flags.items()}
    check_roll_stability(float(raw["effective_roll_stiffness"]))
    if kind == "load_sensitive":
        _raise_for_steady_state(float(a_y), raw, flags)
    result = {name: float(raw[name]) for name in wanted}
    for name in CONDITIONAL & set(wanted):
        if not math.isfinite(result[name]):
            del result[name]
    return result | {name: float(flag) for name, flag in flags.items()}


def _flag(raw: dict, kind: str, wanted, speed, residuals: np.ndarray, a_y, batch: bool) -> dict[str, Any]:
    """Compute the flags of `FLAGS` and blank (NaN) in ``raw`` what each 0 invalidates."""

    def blank(names, keep) -> None:
        _blank(raw, names, keep)

    flags: dict[str, Any] = {}
    stable = raw["effective_roll_stiffness"] > 0
    flags["roll_stable"] = stable
    blank([n for n in raw if n != "effective_roll_stiffness"], stable)
    a = raw["equivalent_stability_factor"]
    flags["understeering"], flags["oversteering"] = a > 0, a < 0
    blank(["characteristic_speed"], a > 0)
    blank(["critical_speed"], a < 0)
    above = a * speed**2 <= -1
    flags["above_critical_speed"] = above
    oscillatory = raw["natural_frequency_squared"] > 0
    flags["oscillatory_yaw_mode"] = oscillatory
    blank(["natural_frequency", "damping_ratio"], oscillatory)
    if TRANSIENT_METRICS & set(wanted):
        flags |= _transient_flags(raw)
    if kind == "load_sensitive":
        slip, limit, curvature = residuals[:2], residuals[2:6], residuals[6:]
        limit_ok = np.all(np.abs(limit) < CONVERGENCE_TOLERANCE, axis=0) & np.all(curvature < 0, axis=0)
        exists = np.abs(a_y) <= raw["lateral_acceleration_limit"]
        slip_ok = np.all(np.abs(slip) < CONVERGENCE_TOLERANCE, axis=0)
        if not batch:
            limit_ok, slip_ok = limit_ok[0], slip_ok[0]
            raw["_limit_residual"], raw["_slip_ok"], raw["_limit_ok"] = np.abs(limit).max(), slip_ok, limit_ok
        flags["steady_state_exists"] = exists & limit_ok
        flags["steady_state_converged"] = limit_ok & slip_ok
        per_a_y = [n for n in raw if n in _per_a_y()]
        blank([n for n in raw if n in TYRE_METRICS or n in per_a_y], limit_ok)
        blank(per_a_y, exists & slip_ok)
        for axle in ("front", "rear"):
            inner, outer = raw[f"inner_wheel_load_{axle}"], raw[f"outer_wheel_load_{axle}"]
            flags[f"wheel_lift_{axle}"] = (inner <= 0) | (outer <= 0)
    return flags


@cache
def _per_a_y() -> frozenset[str]:
    """Metrics of the load-sensitive kind that depend on a_y (undefined where there is no steady state)."""
    return frozenset(name for name, m in registry("load_sensitive").items() if m.needs_lateral_acceleration)


def _raise_for_steady_state(a_y: float, raw: dict, flags: dict) -> None:
    """One car with load-sensitive tyres: raise unless its steady state at ``a_y`` exists and was solved.

    Raises
    ------
    ConvergenceError
        When the limit solve did not converge to a force maximum (a car outside the model's range).
    LimitExceededError
        When |a_y| is above `lateral_acceleration_limit` (no steady state exists).
    ConvergenceError
        When the slip-angle solve did not converge (only within a hair of the limit).
    """
    if not raw["_limit_ok"]:
        raise ConvergenceError(
            f"the limit lateral acceleration could not be solved (scaled residuals {raw['_limit_residual']:.2g}): "
            "check the [tyre] table and the design"
        )
    limit = float(raw["lateral_acceleration_limit"])
    if not flags["steady_state_exists"]:
        axle = "front" if raw["limit_balance"] > 0 else "rear"
        raise LimitExceededError(
            f"lateral_acceleration = {convert(a_y, 'm/s**2', 'g'):.4g} g: beyond the steady-state "
            f"limit of {convert(limit, 'm/s**2', 'g'):.4g} g ({axle} axle saturates first), no steady state"
        )
    if not raw["_slip_ok"]:
        raise ConvergenceError(
            f"lateral_acceleration = {convert(a_y, 'm/s**2', 'g'):.4g} g: the slip angles could not "
            f"be solved this close to the limit of {convert(limit, 'm/s**2', 'g'):.4g} g"
        )


def _blank(raw: dict[str, Any], names, keep) -> None:
    """Set the metrics ``names`` in ``raw`` to NaN where ``keep`` is False (floats or arrays)."""
    if np.all(keep):
        return
    drop = ~np.asarray(keep)
    for name in names:
        if name in raw:
            value = raw[name]
            if isinstance(value, np.ndarray) and value.shape == drop.shape and value.flags.writeable:
                value[drop] = math.nan  # in place: a bulk result's own rows (issue 17: e.g. a Workspace's)
            else:
                raw[name] = np.where(keep, value, math.nan)


def _transient_flags(raw: dict[str, Any]) -> dict[str, Any]:
    """``roll_inertia_consistent``, ``modes_converged``, ``directionally_stable`` and the search-range and
    mode-existence flags; blanks in ``raw`` what they invalidate.

    When the mass matrix is not positive definite (``reduced_roll_inertia`` <= 0) or the modal
    factorisation did not converge (``mode_residual`` above `modes.RESIDUAL_TOLERANCE`), every mode,
    step and frequency metric is NaN; when the car has no stable steady state
    (``max_real_eigenvalue >= 0``) the step and frequency metrics are NaN. ``yaw_rate_response_in_range``
    and ``yaw_rate_bandwidth_in_range`` say whether those two were found within their search ranges
    (NaN otherwise, docs/transient.md); ``yaw_mode_defined`` / ``roll_mode_defined`` whether a mode's
    quadratic has c > 0, so that its natural frequency and damping ratio exist.
    """
    consistent = raw["reduced_roll_inertia"] > 0
    converged = consistent & (raw["mode_residual"] < modes.RESIDUAL_TOLERANCE)
    stable = converged & (raw["max_real_eigenvalue"] < 0)
    _blank(raw, (*MODE_METRICS, *RESPONSE_METRICS), converged)
    _blank(raw, RESPONSE_METRICS, stable)
    flags = {"roll_inertia_consistent": consistent, "modes_converged": converged, "directionally_stable": stable}
    # searched on bounded grids (step.MAX_TIME, frequency.GRID): e.g. just below an oversteering car's
    # critical speed the yaw rate rises too slowly and the bandwidth falls below 0.01 Hz
    for name, flag in (
        ("yaw_natural_frequency", "yaw_mode_defined"),
        ("roll_natural_frequency", "roll_mode_defined"),
        ("yaw_rate_response_time", "yaw_rate_response_in_range"),
        ("yaw_rate_bandwidth", "yaw_rate_bandwidth_in_range"),
    ):
        if name in raw:
            flags[flag] = (converged if flag.endswith("defined") else stable) & ~np.isnan(raw[name])
    return flags


__all__ = [
    "CONDITIONAL",
    "CONVERGENCE_TOLERANCE",
    "FLAGS",
    "KINDS",
    "METRICS",
    "MODE_METRICS",
    "RESPONSE_METRICS",
    "STEADY_STATE_METRICS",
    "TYRE_METRICS",
    "CompiledModel",
    "Metric",
    "check_roll_stability",
    "compiled_model",
    "evaluate",
    "expressions",
    "metric_info",
    "model_for",
    "operating_point",
    "registry",
    "tyre_kind",
    "tyre_values",
    "wanted_metrics",
]
