"""The independent re-evaluation of a solve: every metric the study reads, computed again by `evaluate`
at the decoded design (not from the NLP's graph), memoised because a solve reads one design at
several points several times."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from functools import lru_cache

from ..errors import RolldesignError
from ..model.evaluation import evaluate
from ..params import Design, Vehicle
from .study import OperatingPoint, Study

#: The speed at which a metric is read when its study gives none (100 km/h) [m/s].
DEFAULT_SPEED = 100 / 3.6


def read_metrics(study: Study) -> tuple[str, ...]:
    """The metrics a study reads (targets, constraints, objective): all the re-check evaluates (issue 17:
    every metric of the model, the transient ones included, cost twice as much)."""
    names = [t.metric for t in study.targets] + [c.metric for c in study.constraints]
    if study.objective.metric:
        names.append(study.objective.metric)
    return tuple(dict.fromkeys(names))


@lru_cache(maxsize=512)
def evaluated(
    vehicle: Vehicle, design: Design, speed: float, lateral_acceleration: float, metrics: tuple[str, ...] | None = None
) -> dict[str, float]:
    """`evaluate` (of ``metrics``, default all), memoised: a solve reads the same design at the same
    points several times."""
    return evaluate(vehicle, design, speed, lateral_acceleration, metrics=metrics)


def read_point(point: OperatingPoint) -> tuple[float, float]:
    """(speed [m/s], lateral acceleration [m/s^2]) at which a requirement with ``point`` is read: its own,
    else `DEFAULT_SPEED` and 0 (the NLP's parameters, its shared points and the re-check all read this)."""
    return point.speed or DEFAULT_SPEED, point.lateral_acceleration or 0.0


def metric_at(
    vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint, metrics: tuple[str, ...] | None = None
) -> float:
    """``metric`` at ``point``, from one evaluation of ``metrics`` (which must hold it; default all)."""
    return evaluated(vehicle, design, *read_point(point), metrics)[metric]


def baseline_read(
    vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint, metrics: tuple[str, ...] | None = None
) -> float:
    """A metric of the baseline, or NaN where the baseline has none (e.g. beyond its limit): the
    optimiser may well find designs that do, so this is not an error; reports show it as undefined."""
    try:
        return metric_at(vehicle, design, metric, point, metrics)
    except RolldesignError:
        return math.nan


class OnFirstRead:
    """A container a `Result` carries whose content is computed when first read (`_compute`, once): read
    by reports and JSON, not by the solve (issue 17). Shown and pickled (to or from a worker process) as
    the plain container."""

    def _compute(self):
        raise NotImplementedError

    def _all(self):
        if "_content" not in self.__dict__:
            self._content = self._compute()
        return self._content

    def __repr__(self) -> str:
        return repr(self._all())

    def __reduce__(self):
        content = self._all()
        return type(content), (content,)


class LazyMetrics(OnFirstRead, Mapping):
    """Every metric of a car at a point (SI), {} where the car has no steady state there."""

    def __init__(self, vehicle: Vehicle, design: Design, point: OperatingPoint):
        self._args = (vehicle, design, point.speed, point.lateral_acceleration)

    def _compute(self) -> dict[str, float]:
        try:
            return dict(evaluated(*self._args))
        except RolldesignError:
            return {}

    def __getitem__(self, name: str) -> float:
        return self._all()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._all())

    def __len__(self) -> int:
        return len(self._all())
