"""The metric registry and its evaluation: every quantity users read, target or constrain.

Each `Metric` names one equation of the model modules and its units. All metrics are compiled into
one CasADi `Function` of (vehicle, design, speed, lateral acceleration, tyre); `evaluate` calls it, the
optimiser calls it symbolically, so the numbers and the gradients come from the same graph.

Two tyre models ("kinds") exist. ``"linear"``: the per-tyre K, K_c of the `Vehicle` (`METRICS`).
``"load_sensitive"``: a car with a ``[tyre]`` table (docs/tyres.md); its metrics are those of the linear
kind, with the per-a_y ones (slip and steer angles, the understeer gradient) from the nonlinear steady
state of `nonlinear`, plus the tyre-only metrics of `TYRE_METRICS` (limit, limit balance, ...).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from ..errors import ConvergenceError, InputError, LimitExceededError, RollInstabilityError
from ..params import Design, Vehicle
from ..units import convert, to_si
from . import cornering, frequency, geometry, handling, modes, nonlinear, step, three_dof
from .symbols import design_values, symbols, tyre_symbols, vehicle_values


@dataclass(frozen=True)
class Metric:
    """One evaluable quantity: its equation and its units (SI as computed, display for people)."""

    name: str
    unit: str
    display: str
    description: str
    expression: Callable[..., object]  # (v, d, speed, lateral_acceleration) -> SX
    #: True for a load-sensitive-tyre metric: ``expression(v, d, speed, a_y, steady)`` with
    #: ``steady`` a `nonlinear.SteadyState`.
    tyre: bool = False

    @property
    def needs_speed(self) -> bool:
        """True when the value depends on the speed V."""
        return _depends(self, symbols().speed)

    @property
    def needs_lateral_acceleration(self) -> bool:
        """True when the value depends on the lateral acceleration a_y."""
        return _depends(self, symbols().lateral_acceleration)


def _m(name, unit, display, description, expression) -> Metric:
    return Metric(name, unit, display, description, expression)


def _t(name, unit, display, description, expression) -> Metric:
    return Metric(name, unit, display, description, expression, tyre=True)


PER_G = "N/(m/s**2)"
GRADIENT = "rad/(m/s**2)"

_REGISTRY: tuple[Metric, ...] = (
    _m(
        "roll_axis_height",
        "m",
        "mm",
        "roll-axis height under the CG h_ra",
        lambda v, d, V, a: geometry.roll_axis_height(v, d),
    ),
    _m("roll_arm", "m", "mm", "CG to roll axis h_s", lambda v, d, V, a: geometry.roll_arm(v, d)),
    _m(
        "roll_stiffness_total",
        "N*m/rad",
        "kN*m/rad",
        "total roll stiffness K_phi",
        lambda v, d, V, a: geometry.roll_stiffness_total(d),
    ),
    _m(
        "roll_stiffness_split",
        "",
        "%",
        "front share of roll stiffness",
        lambda v, d, V, a: geometry.roll_stiffness_split(d),
    ),
    _m(
        "effective_roll_stiffness",
        "N*m/rad",
        "kN*m/rad",
        "K_phi - m_S g h_s (must be > 0)",
        lambda v, d, V, a: geometry.effective_roll_stiffness(v, d),
    ),
    _m(
        "roll_gradient",
        GRADIENT,
        "deg/g",
        "roll angle per lateral acceleration",
        lambda v, d, V, a: geometry.roll_gradient(v, d),
    ),
    _m(
        "load_transfer_front",
        PER_G,
        "N/g",
        "front load transfer per tyre, per a_y",
        lambda v, d, V, a: geometry.load_transfer_front(v, d),
    ),
    _m(
        "load_transfer_rear",
        PER_G,
        "N/g",
        "rear load transfer per tyre, per a_y",
        lambda v, d, V, a: geometry.load_transfer_rear(v, d),
    ),
    _m(
        "load_transfer_distribution_front",
        "",
        "%",
        "front share of lateral load transfer",
        lambda v, d, V, a: geometry.load_transfer_distribution_front(v, d),
    ),
    _m(
        "wheel_lift_lateral_acceleration_front",
        "m/s**2",
        "g",
        "a_y at which the inner front tyre lifts",
        lambda v, d, V, a: geometry.wheel_lift_lateral_acceleration_front(v, d),
    ),
    _m(
        "wheel_lift_lateral_acceleration_rear",
        "m/s**2",
        "g",
        "a_y at which the inner rear tyre lifts",
        lambda v, d, V, a: geometry.wheel_lift_lateral_acceleration_rear(v, d),
    ),
    _m(
        "stability_factor",
        "s**2/m**2",
        "s**2/m**2",
        "stability factor A without roll",
        lambda v, d, V, a: handling.stability_factor(v),
    ),
    _m(
        "roll_stability_factor",
        "s**2/m**2",
        "s**2/m**2",
        "roll contribution B",
        lambda v, d, V, a: handling.roll_stability_factor(v, d),
    ),
    _m(
        "equivalent_stability_factor",
        "s**2/m**2",
        "s**2/m**2",
        "equivalent stability factor A' = A + B",
        lambda v, d, V, a: handling.equivalent_stability_factor(v, d),
    ),
    _m(
        "understeer_gradient",
        GRADIENT,
        "deg/g",
        "understeer gradient A' l",
        lambda v, d, V, a: handling.understeer_gradient(v, d),
    ),
    _m(
        "characteristic_speed",
        "m/s",
        "km/h",
        "characteristic speed sqrt(1/A') (understeer only)",
        lambda v, d, V, a: handling.characteristic_speed(v, d),
    ),
    _m(
        "critical_speed",
        "m/s",
        "km/h",
        "critical speed sqrt(-1/A') (oversteer only)",
        lambda v, d, V, a: handling.critical_speed(v, d),
    ),
    _m(
        "yaw_rate_gain",
        "1/s",
        "1/s",
        "steady yaw-rate gain r/delta",
        lambda v, d, V, a: handling.yaw_rate_gain(v, d, V),
    ),
    _m(
        "natural_frequency_squared",
        "1/s**2",
        "1/s**2",
        "P'^2 of the equivalent 2-DOF model",
        lambda v, d, V, a: handling.natural_frequency_squared(v, d, V),
    ),
    _m(
        "natural_frequency",
        "rad/s",
        "Hz",
        "yaw natural frequency omega_n'",
        lambda v, d, V, a: handling.natural_frequency(v, d, V),
    ),
    _m("damping_ratio", "", "", "yaw damping ratio zeta'", lambda v, d, V, a: handling.damping_ratio(v, d, V)),
    _m("roll_angle", "rad", "deg", "steady roll angle at a_y", lambda v, d, V, a: geometry.roll_angle(v, d, a)),
    _m(
        "steer_angle",
        "rad",
        "deg",
        "road-wheel steer angle at a_y",
        lambda v, d, V, a: cornering.steer_angle(v, d, V, a),
    ),
    _m(
        "front_slip_angle",
        "rad",
        "deg",
        "front tyre slip angle at a_y",
        lambda v, d, V, a: cornering.front_slip_angle(v, d, a),
    ),
    _m(
        "rear_slip_angle",
        "rad",
        "deg",
        "rear tyre slip angle at a_y",
        lambda v, d, V, a: cornering.rear_slip_angle(v, d, a),
    ),
    _m(
        "side_slip_angle",
        "rad",
        "deg",
        "body side slip at the roll axis at a_y",
        lambda v, d, V, a: cornering.side_slip_angle(v, d, V, a),
    ),
    _m(
        "inner_wheel_load_front",
        "N",
        "N",
        "inner front tyre load at a_y",
        lambda v, d, V, a: cornering.inner_wheel_load_front(v, d, a),
    ),
    _m(
        "inner_wheel_load_rear",
        "N",
        "N",
        "inner rear tyre load at a_y",
        lambda v, d, V, a: cornering.inner_wheel_load_rear(v, d, a),
    ),
    _m(
        "wheel_lift_margin_front",
        "",
        "%",
        "inner front tyre load / static load at a_y (0: lift)",
        lambda v, d, V, a: cornering.wheel_lift_margin_front(v, d, a),
    ),
    _m(
        "wheel_lift_margin_rear",
        "",
        "%",
        "inner rear tyre load / static load at a_y (0: lift)",
        lambda v, d, V, a: cornering.wheel_lift_margin_rear(v, d, a),
    ),
    # transient response of the 3-DOF model (theory section 8; docs/transient.md)
    _m(
        "yaw_natural_frequency",
        "rad/s",
        "Hz",
        "3-DOF yaw-mode natural frequency",
        lambda v, d, V, a: modes.yaw_natural_frequency(v, d, V),
    ),
    _m(
        "yaw_damping_ratio",
        "",
        "",
        "3-DOF yaw-mode damping ratio",
        lambda v, d, V, a: modes.yaw_damping_ratio(v, d, V),
    ),
    _m(
        "roll_natural_frequency",
        "rad/s",
        "Hz",
        "3-DOF roll-mode natural frequency",
        lambda v, d, V, a: modes.roll_natural_frequency(v, d, V),
    ),
    _m(
        "roll_damping_ratio",
        "",
        "",
        "3-DOF roll-mode damping ratio",
        lambda v, d, V, a: modes.roll_damping_ratio(v, d, V),
    ),
    _m(
        "reduced_roll_inertia",
        "kg*m**2",
        "kg*m**2",
        "I_phi - (m_S h_s)^2/m - I_xz^2/I (must be > 0 for the 3-DOF model)",
        lambda v, d, V, a: three_dof.reduced_roll_inertia(v, d),
    ),
    _m(
        "max_real_eigenvalue",
        "1/s",
        "1/s",
        "largest real part of the 3-DOF eigenvalues (< 0: stable)",
        lambda v, d, V, a: modes.max_real_eigenvalue(v, d, V),
    ),
    _m(
        "yaw_rate_response_time",
        "s",
        "s",
        "step steer: time to 90 % of steady yaw rate",
        lambda v, d, V, a: step.step_metrics(v, d, V)["yaw_rate_response_time"],
    ),
    _m(
        "yaw_rate_peak_time",
        "s",
        "s",
        "step steer: time of the yaw-rate peak (inf: no overshoot)",
        lambda v, d, V, a: step.step_metrics(v, d, V)["yaw_rate_peak_time"],
    ),
    _m(
        "yaw_rate_overshoot",
        "",
        "%",
        "step steer: yaw-rate peak / steady - 1 (0: none)",
        lambda v, d, V, a: step.step_metrics(v, d, V)["yaw_rate_overshoot"],
    ),
    _m(
        "roll_angle_overshoot",
        "",
        "%",
        "step steer: roll-angle peak / steady - 1 (0: none)",
        lambda v, d, V, a: step.step_metrics(v, d, V)["roll_angle_overshoot"],
    ),
    _m(
        "yaw_rate_bandwidth",
        "rad/s",
        "Hz",
        "-3 dB bandwidth of yaw rate per steer",
        lambda v, d, V, a: frequency.yaw_rate_bandwidth(v, d, V),
    ),
    _m(
        "yaw_rate_phase_lag_1hz",
        "rad",
        "deg",
        "phase lag of yaw rate behind steer at 1 Hz",
        lambda v, d, V, a: frequency.yaw_rate_phase_lag_1hz(v, d, V),
    ),
    _m(
        "mode_residual",
        "",
        "",
        "convergence check of the modal factorisation (~1e-16)",
        lambda v, d, V, a: modes.mode_residual(v, d, V),
    ),
    _m(
        "yaw_mode_participation",
        "",
        "",
        "participation of side slip + yaw rate in the yaw mode (~1 pure, 0.5 mixed; may exceed 1)",
        lambda v, d, V, a: modes.yaw_mode_participation(v, d, V),
    ),
)

#: Every metric by name, in display order.
METRICS: dict[str, Metric] = {metric.name: metric for metric in _REGISTRY}

#: Metrics that are defined only on one side of a sign change; `evaluate` leaves them out there.
CONDITIONAL = {"characteristic_speed", "critical_speed"}

#: Metrics of the 3-DOF modes (undefined when the modal factorisation did not converge).
MODE_METRICS = (
    "yaw_natural_frequency",
    "yaw_damping_ratio",
    "roll_natural_frequency",
    "roll_damping_ratio",
    "max_real_eigenvalue",
)
#: Step and frequency metrics (undefined, in addition, for a car without a stable steady state).
RESPONSE_METRICS = (
    "yaw_rate_response_time",
    "yaw_rate_peak_time",
    "yaw_rate_overshoot",
    "roll_angle_overshoot",
    "yaw_rate_bandwidth",
    "yaw_rate_phase_lag_1hz",
)

_TYRE_REGISTRY: tuple[Metric, ...] = (
    # per-a_y quantities of the linear kind, now from the nonlinear steady state
    _t(
        "understeer_gradient",
        GRADIENT,
        "deg/g",
        "local understeer gradient d(delta - l/R)/d a_y at a_y (A' l at a_y = 0)",
        lambda v, d, V, a, s: ca.jacobian(s.understeer_angle, a),
    ),
    _t("steer_angle", "rad", "deg", "road-wheel steer angle at a_y", lambda v, d, V, a, s: s.steer_angle(V)),
    _t("front_slip_angle", "rad", "deg", "front tyre slip angle at a_y", lambda v, d, V, a, s: s.front_slip_angle),
    _t("rear_slip_angle", "rad", "deg", "rear tyre slip angle at a_y", lambda v, d, V, a, s: s.rear_slip_angle),
    _t(
        "side_slip_angle",
        "rad",
        "deg",
        "body side slip at the roll axis at a_y",
        lambda v, d, V, a, s: s.side_slip_angle(V),
    ),
    # load-sensitive tyre only
    _t(
        "understeer_angle",
        "rad",
        "deg",
        "delta - l/R at a_y (the handling diagram's ordinate)",
        lambda v, d, V, a, s: s.understeer_angle,
    ),
    _t(
        "outer_wheel_load_front",
        "N",
        "N",
        "outer front tyre load at a_y",
        lambda v, d, V, a, s: cornering.outer_wheel_load_front(v, d, a),
    ),
    _t(
        "outer_wheel_load_rear",
        "N",
        "N",
        "outer rear tyre load at a_y",
        lambda v, d, V, a, s: cornering.outer_wheel_load_rear(v, d, a),
    ),
    _t(
        "equivalent_cornering_stiffness_front",
        "N/rad",
        "kN/rad",
        "front K_eq(a_y) per tyre: mean K of the two loaded tyres",
        lambda v, d, V, a, s: s.equivalent_cornering_stiffness("front"),
    ),
    _t(
        "equivalent_cornering_stiffness_rear",
        "N/rad",
        "kN/rad",
        "rear K_eq(a_y) per tyre: mean K of the two loaded tyres",
        lambda v, d, V, a, s: s.equivalent_cornering_stiffness("rear"),
    ),
    _t(
        "lateral_acceleration_limit_front",
        "m/s**2",
        "g",
        "a_y at which the front axle saturates",
        lambda v, d, V, a, s: s.front_limit[1],
    ),
    _t(
        "lateral_acceleration_limit_rear",
        "m/s**2",
        "g",
        "a_y at which the rear axle saturates",
        lambda v, d, V, a, s: s.rear_limit[1],
    ),
    _t(
        "lateral_acceleration_limit",
        "m/s**2",
        "g",
        "highest steady a_y (min of the axle limits)",
        lambda v, d, V, a, s: s.lateral_acceleration_limit,
    ),
    _t(
        "limit_balance",
        "",
        "",
        "(a*_r - a*_f)/(a*_r + a*_f): > 0 front saturates first (understeer)",
        lambda v, d, V, a, s: s.limit_balance,
    ),
)

#: Metrics of the load-sensitive tyre that replace (same name) or add to `METRICS`.
TYRE_METRICS: dict[str, Metric] = {metric.name: metric for metric in _TYRE_REGISTRY}

#: The tyre model kinds and their metric registries, in display order.
KINDS = ("linear", "load_sensitive")


def registry(kind: str = "linear") -> dict[str, Metric]:
    """Name -> `Metric` of one tyre model kind (the load-sensitive kind: linear names first, then new ones)."""
    if kind == "linear":
        return dict(METRICS)
    if kind == "load_sensitive":
        return {name: TYRE_METRICS.get(name, metric) for name, metric in METRICS.items()} | TYRE_METRICS
    raise InputError(f"tyre model kind {kind!r}: expected one of {', '.join(KINDS)}")


def metric_info(name: str) -> Metric:
    """The `Metric` (units, description) of any metric name of any kind."""
    return TYRE_METRICS.get(name) or METRICS[name]


def _tyre_inputs(kind: str) -> tuple[object, ca.SX]:
    """Tyre namespace and tyre vector symbol of a kind (an empty 0x1 vector for the linear kind)."""
    if kind == "linear":
        return None, ca.SX(0, 1)
    return tyre_symbols()


@cache
def expressions(kind: str = "linear") -> dict[str, ca.SX]:
    """SX expression of every metric of a tyre model kind in the model symbols (built once)."""
    s = symbols()
    tyre, _ = _tyre_inputs(kind)
    steady = nonlinear.SteadyState(s.vehicle, s.design, tyre, s.lateral_acceleration) if tyre else None
    result = {}
    for name, metric in registry(kind).items():
        args = (s.vehicle, s.design, s.speed, s.lateral_acceleration)
        result[name] = ca.SX(metric.expression(*args, steady) if metric.tyre else metric.expression(*args))
    return result


def _depends(metric: Metric, sym: ca.SX) -> bool:
    kind = "load_sensitive" if metric.tyre else "linear"
    return bool(ca.depends_on(expressions(kind)[metric.name], sym))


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


@cache
def _diagnostics_function() -> ca.Function:
    """(vehicle, design, a_y, tyre) -> convergence residuals of the load-sensitive steady state."""
    s = symbols()
    names, tyre = tyre_symbols()
    steady = nonlinear.SteadyState(s.vehicle, s.design, names, s.lateral_acceleration)
    return ca.Function(
        "rolldesign_tyre_diagnostics",
        [s.vehicle_vector, s.design_vector, s.lateral_acceleration, tyre],
        [steady.diagnostics()],
        ["vehicle", "design", "lateral_acceleration", "tyre"],
        ["residuals"],
        CSE,
    )


#: Largest scaled residual `evaluate` accepts from the unrolled Newton solves.
CONVERGENCE_TOLERANCE = 1e-7


def check_steady_state(vehicle: Vehicle, design: Design, lateral_acceleration: float, result: dict) -> None:
    """Raise unless the load-sensitive steady state at ``lateral_acceleration`` exists and was solved.

    Raises
    ------
    ConvergenceError
        When the limit solve did not converge to a force maximum (a car outside the model's range).
    LimitExceededError
        When |a_y| is above `lateral_acceleration_limit` (no steady state exists).
    ConvergenceError
        When the slip-angle solve did not converge (only within a hair of the limit).
    """
    args = (vehicle_values(vehicle), design_values(design), lateral_acceleration, tyre_values(vehicle))
    residual = np.asarray(_diagnostics_function()(*args)).ravel()
    slip, limit, curvature = residual[:2], residual[2:6], residual[6:]
    if not (np.all(np.abs(limit) < CONVERGENCE_TOLERANCE) and np.all(curvature < 0)):
        raise ConvergenceError(
            f"the limit lateral acceleration could not be solved (scaled residuals {np.abs(limit).max():.2g}): "
            "check the [tyre] table and the design"
        )
    limit_value = result["lateral_acceleration_limit"]
    if abs(lateral_acceleration) > limit_value:
        axle = "front" if result["limit_balance"] > 0 else "rear"
        raise LimitExceededError(
            f"lateral_acceleration = {convert(lateral_acceleration, 'm/s**2', 'g'):.4g} g: beyond the steady-state "
            f"limit of {convert(limit_value, 'm/s**2', 'g'):.4g} g ({axle} axle saturates first), no steady state"
        )
    if not np.all(np.abs(slip) < CONVERGENCE_TOLERANCE):
        raise ConvergenceError(
            f"lateral_acceleration = {convert(lateral_acceleration, 'm/s**2', 'g'):.4g} g: the slip angles could not "
            f"be solved this close to the limit of {convert(limit_value, 'm/s**2', 'g'):.4g} g"
        )


def model_for(vehicle: Vehicle) -> CompiledModel:
    """The compiled model that describes ``vehicle`` (by its tyre model)."""
    return compiled_model(tyre_kind(vehicle))


def metric_values(vehicle: Vehicle, design: Design, speed: float, lateral_acceleration: float) -> dict[str, float]:
    """Raw metric values (no checks, no flags): name -> SI float."""
    model = model_for(vehicle)
    args = (vehicle_values(vehicle), design_values(design), speed, lateral_acceleration, tyre_values(vehicle))
    return dict(zip(model.names, np.asarray(model.function(*args)).ravel().tolist()))


def operating_point(speed: object, lateral_acceleration: object = 0.0) -> tuple[float, float]:
    """Speed [m/s] (> 0) and lateral acceleration [m/s^2] from numbers or unit strings."""
    speed = to_si(speed, "m/s", "speed")
    if speed <= 0:
        raise InputError(f"speed = {speed:g} m/s: expected a forward speed > 0")
    return speed, to_si(lateral_acceleration, "m/s**2", "lateral_acceleration")


def check_roll_stability(effective_roll_stiffness: float) -> None:
    """Raise `RollInstabilityError` when K_phi - m_S g h_s <= 0 (section 2)."""
    if not effective_roll_stiffness > 0:
        raise RollInstabilityError(
            f"design is statically unstable in roll: K_phi - m_S g h_s = {effective_roll_stiffness:.6g} N*m/rad, "
            "expected > 0 (raise roll stiffness or roll centres)"
        )


def evaluate(vehicle: Vehicle, design: Design, speed: object, lateral_acceleration: object = 0.0) -> dict[str, float]:
    """Every metric of the car at a speed (and steady lateral acceleration), SI.

    Parameters
    ----------
    vehicle, design
        The car and its roll design.
    speed
        Forward speed V [m/s] or a unit string ("100 km/h").
    lateral_acceleration
        Steady lateral acceleration a_y [m/s^2] or a unit string ("0.5 g"); only the per-a_y
        quantities (roll angle, steer angle, slip angles, wheel loads) depend on it.

    Returns
    -------
    dict
        Metric name -> SI value (see `METRICS` and, for a car with load-sensitive tyres,
        `TYRE_METRICS` for units). ``oscillatory_yaw_mode`` is 1.0 when the
        equivalent 2-DOF model has an oscillatory yaw mode (P'^2 > 0) and 0.0 otherwise; then
        ``natural_frequency`` and ``damping_ratio`` are NaN, documented as undefined.
        ``characteristic_speed`` is present only for an understeering car, ``critical_speed`` only for
        an oversteering one. ``modes_converged`` and ``directionally_stable`` (1.0/0.0) qualify the
        transient metrics of the 3-DOF model (docs/transient.md): where they are 0.0 the metrics they
        invalidate are NaN (see `flag_transient`).
        With load-sensitive tyres ``wheel_lift_front`` / ``wheel_lift_rear`` are
        1.0 when that axle's inner tyre has lifted (section 4 load <= 0; it then makes no force) and
        0.0 otherwise; the yaw-rate gain, natural frequency, damping and stability factors stay those
        of the linearisation at a_y = 0.

    Raises
    ------
    RollInstabilityError
        When the body is statically unstable in roll (K_phi <= m_S g h_s): no metric is meaningful.
    LimitExceededError
        Load-sensitive tyres only: |a_y| is beyond `lateral_acceleration_limit` (no steady state).
    ConvergenceError
        Load-sensitive tyres only: a Newton solve did not converge (within a hair of the limit).
    """
    speed, a_y = operating_point(speed, lateral_acceleration)
    result = metric_values(vehicle, design, speed, a_y)
    check_roll_stability(result["effective_roll_stiffness"])
    if tyre_kind(vehicle) == "load_sensitive":
        check_steady_state(vehicle, design, a_y, result)
        result["wheel_lift_front"] = float(
            result["inner_wheel_load_front"] <= 0 or result["outer_wheel_load_front"] <= 0
        )
        result["wheel_lift_rear"] = float(result["inner_wheel_load_rear"] <= 0 or result["outer_wheel_load_rear"] <= 0)
    oscillatory = result["natural_frequency_squared"] > 0
    result["oscillatory_yaw_mode"] = float(oscillatory)
    if not oscillatory:
        result["natural_frequency"] = result["damping_ratio"] = math.nan
    for name in CONDITIONAL:
        if not math.isfinite(result[name]):
            del result[name]
    flag_transient(result)
    return result


def flag_transient(result: dict[str, float]) -> None:
    """Add ``roll_inertia_consistent``, ``modes_converged`` and ``directionally_stable`` (1.0/0.0);
    blank what they invalidate.

    When the mass matrix is not positive definite (``reduced_roll_inertia`` <= 0) or the modal
    factorisation did not converge (``mode_residual`` above `modes.RESIDUAL_TOLERANCE`), every mode,
    step and frequency metric is set to NaN; when the car has no stable steady state
    (``max_real_eigenvalue >= 0``) the step and frequency metrics are NaN.
    """
    consistent = result["reduced_roll_inertia"] > 0
    result["roll_inertia_consistent"] = float(consistent)
    converged = consistent and result["mode_residual"] < modes.RESIDUAL_TOLERANCE
    result["modes_converged"] = float(converged)
    if not converged:
        for name in (*MODE_METRICS, *RESPONSE_METRICS):
            result[name] = math.nan
    stable = converged and result["max_real_eigenvalue"] < 0
    result["directionally_stable"] = float(stable)
    if not stable:
        for name in RESPONSE_METRICS:
            result[name] = math.nan
