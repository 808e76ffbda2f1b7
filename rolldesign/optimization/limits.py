"""Reads beyond the tyres' limit: a target, constraint or objective metric read at a lateral
acceleration the car cannot hold in steady state (docs/tyres.md, "The limit") has no value there.

The optimiser's solvers see that only as NaN (IPOPT: Invalid_Number_Detected); the report says it in
the words of `evaluate`: "beyond the steady-state limit of 0.9325 g".
"""

from __future__ import annotations

import math

from ..model.compiled import tyre_kind
from ..params import Design, Vehicle
from ..units import convert
from .reevaluation import baseline_read
from .study import OperatingPoint, Study


def _limit(vehicle: Vehicle, design: Design) -> tuple[float, str]:
    """(lateral_acceleration_limit [m/s^2], the axle that saturates first) of a car with tyres."""
    limit = baseline_read(vehicle, design, "lateral_acceleration_limit", OperatingPoint())
    balance = baseline_read(vehicle, design, "limit_balance", OperatingPoint())
    return limit, "front" if balance > 0 else "rear"


def beyond_limit(study: Study, vehicle: Vehicle, design: Design) -> list[str]:
    """One phrase per read of ``study`` whose lateral acceleration is beyond the steady-state limit of the
    design (``vehicle``, ``design``) and of the baseline; empty for a car with linear tyres."""
    if tyre_kind(study.vehicle) == "linear":
        return []
    limits = {"design shown": _limit(vehicle, design), "baseline": _limit(study.vehicle, study.design)}
    items = [("target", t) for t in study.targets] + [("constraint", c) for c in study.constraints]
    if study.objective.metric is not None:
        items.append(("objective", study.objective))
    phrases = []
    for kind, item in items:
        a_y = item.lateral_acceleration
        over = {name: value for name, value in limits.items() if a_y is not None and abs(a_y) >= value[0]}
        if len(over) < len(limits) or not all(math.isfinite(limit) for limit, _ in limits.values()):
            continue  # some design holds it: not a read beyond the limit
        g = lambda x: f"{convert(x, 'm/s**2', 'g'):.4g} g"  # noqa: E731
        (limit, axle), (base, _) = limits["design shown"], limits["baseline"]
        of = (
            f"{g(limit)} ({axle} axle saturates first; baseline {g(base)})"
            if abs(limit - base) > 1e-9 * base
            else f"{g(limit)} ({axle} axle saturates first)"
        )
        phrases.append(
            f"{kind} {item.metric}: lateral_acceleration = {g(a_y)} is beyond the steady-state limit of {of}, "
            "no steady state: read it below the limit"
        )
    return phrases
