"""The independent re-evaluation of a solve: every metric the study reads, computed again by `evaluate`
at the decoded design (not from the NLP's graph), memoised because a solve reads one design at
several points several times."""

from __future__ import annotations

import math
from functools import lru_cache

from ..errors import RolldesignError
from ..model.evaluation import evaluate
from ..params import Design, Vehicle
from .study import OperatingPoint

#: The speed at which a metric is read when its study gives none (100 km/h) [m/s].
DEFAULT_SPEED = 100 / 3.6


@lru_cache(maxsize=512)
def evaluated(vehicle: Vehicle, design: Design, speed: float, lateral_acceleration: float) -> dict[str, float]:
    """`evaluate`, memoised: a solve reads the same design at the same points several times."""
    return evaluate(vehicle, design, speed, lateral_acceleration)


def metric_at(vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint) -> float:
    return evaluated(vehicle, design, point.speed or DEFAULT_SPEED, point.lateral_acceleration or 0.0)[metric]


def baseline_read(vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint) -> float:
    """A metric of the baseline, or NaN where the baseline has none (e.g. beyond its limit): the
    optimiser may well find designs that do, so this is not an error; reports show it as undefined."""
    try:
        return metric_at(vehicle, design, metric, point)
    except RolldesignError:
        return math.nan
