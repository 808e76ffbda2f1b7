"""The metric registry: every quantity users read, target or constrain, with its equation and units.

Each `Metric` names one equation of the model modules (geometry, handling, cornering, the 3-DOF
modes, step and frequency responses, the load-sensitive steady state) and its SI and display units.
`rolldesign.model.metrics` compiles them into one CasADi Function per tyre model kind.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from ..errors import InputError
from . import cornering, frequency, geometry, handling, modes, step, three_dof
from .symbols import symbols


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

#: Metrics computed from the 3-DOF modal factorisation (undefined where it did not converge).
TRANSIENT_METRICS = frozenset({*MODE_METRICS, *RESPONSE_METRICS, "mode_residual", "yaw_mode_participation"})

#: The closed-form steady-state metrics of the linear model (theory sections 2-7): every metric of
#: `METRICS` except the 3-DOF ones. Cheap: bulk evaluation runs at about 10^7 designs/s.
STEADY_STATE_METRICS: tuple[str, ...] = tuple(
    name for name in METRICS if name not in TRANSIENT_METRICS and name != "reduced_roll_inertia"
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
        "front K_eq(a_y) per tyre: mean K of its two tyres at their loads (past lift 0 and 2 F_s)",
        lambda v, d, V, a, s: s.equivalent_cornering_stiffness("front"),
    ),
    _t(
        "equivalent_cornering_stiffness_rear",
        "N/rad",
        "kN/rad",
        "rear K_eq(a_y) per tyre: mean K of its two tyres at their loads (past lift 0 and 2 F_s)",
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


def _depends(metric: Metric, sym: ca.SX) -> bool:
    from .metrics import expressions

    kind = "load_sensitive" if metric.tyre else "linear"
    return bool(ca.depends_on(expressions(kind)[metric.name], sym))
