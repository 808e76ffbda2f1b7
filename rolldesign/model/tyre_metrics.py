"""Registry family: the metrics of the load-sensitive tyre (docs/tyres.md), read from the nonlinear
steady state of `nonlinear` (the ``steady`` argument, a `nonlinear.SteadyState`).

Entries with the name of a linear metric replace it for a car with a ``[tyre]`` table (the per-a_y
quantities); the others are new (limit, limit balance, outer wheel loads, ...). A new tyre metric
is one `_t` entry here.
"""

from __future__ import annotations

import casadi as ca

from . import cornering
from .metric import GRADIENT, Metric, _t

ENTRIES: tuple[Metric, ...] = (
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
