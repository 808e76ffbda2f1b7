"""Pareto fronts between two metrics by the epsilon-constraint method, warm-started along the front."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..progress import progress_bar
from .result import Result
from .solve import optimize
from .study import KNOWN_METRICS, Constraint, Objective, Study

#: Small change penalty that makes each point of the front unique where the metrics leave freedom.
REGULARISATION = 1e-6


@dataclass(frozen=True)
class ParetoFront:
    """The trade-off between two metrics.

    ``first`` and ``second`` hold the metric values (SI) at each point, from the optimum of the
    first metric alone to the optimum of the second alone; ``results`` the full `Result` of each
    point (designs, constraint tables); ``success`` whether that point solved and is feasible.
    """

    first_objective: Objective
    second_objective: Objective
    first: np.ndarray
    second: np.ndarray
    success: np.ndarray
    results: tuple[Result, ...]

    @property
    def designs(self):
        return tuple(r.design for r in self.results)

    @property
    def iterations(self) -> int:
        return sum(r.iterations for r in self.results)


def _objective(spec: str | Objective) -> Objective:
    return spec if isinstance(spec, Objective) else Objective(metric=spec)


def _regularised(objective: Objective) -> Objective:
    """The objective with only the small change penalty that makes optima unique."""
    return dataclasses.replace(objective, change_weight=REGULARISATION, weight=1.0)


def _value(result: Result, objective: Objective) -> float:
    return result.metric_at(objective.metric, objective.point)


def pareto(
    study: Study,
    first: str | Objective,
    second: str | Objective,
    points: int = 11,
    warm_start: bool = True,
    jit: bool = False,
    progress: bool | None = None,
) -> ParetoFront:
    """The Pareto front of two metrics over the study's variables and constraints.

    Parameters
    ----------
    study
        Supplies the car, baseline, variables and constraints; its targets and objective are set aside.
    first, second
        Metric names (minimised) or `Objective` s with ``sense`` "minimize"/"maximize" and the
        operating point (speed, lateral acceleration) where each metric is read.
    points
        Number of points on the front, including both ends.
    warm_start
        Start each point from the previous one (continuation along the front).
    jit
        Compile the NLP's functions once for all the front's solves (`optimize`'s ``jit``).
    progress
        A progress bar of the points (tqdm): True always, False never, None (default) where stderr
        is a terminal or in a notebook.

    The ends are the optima of each metric alone; in between, the first metric is optimised with the
    second constrained to evenly spaced levels between its values at the two ends.
    """
    if points < 2:
        raise InputError(f"points = {points}: expected at least 2")
    first, second = _objective(first), _objective(second)
    for objective in (first, second):
        if objective.metric is None or objective.metric not in KNOWN_METRICS:
            raise InputError(f"pareto: unknown metric {objective.metric!r}")
    base = study.replace(targets=(), objective=_regularised(first))
    with progress_bar(points, "front", progress) as bar:
        alone_first = optimize(base, progress=False, jit=jit)
        alone_second = optimize(base.replace(objective=_regularised(second)), progress=False, jit=jit)
        bar.update(2)
        for end, name in ((alone_first, first.metric), (alone_second, second.metric)):
            if not end.success:
                raise InputError(f"pareto: optimising {name} alone fails ({end.status}): {end.message}")
        levels = np.linspace(_value(alone_first, second), _value(alone_second, second), points)
        results = [alone_first]
        previous = alone_first
        for level in levels[1:-1]:
            bound = {"min": level} if second.sense == "maximize" else {"max": level}
            epsilon = Constraint(
                second.metric, speed=second.speed, lateral_acceleration=second.lateral_acceleration, **bound
            )
            result = optimize(
                base.replace(constraints=(*study.constraints, epsilon)),
                initial=previous if warm_start else None,
                progress=False,
                jit=jit,
            )
            results.append(result)
            bar.update(1)
            if result.success:
                previous = result
        results.append(alone_second)
    return ParetoFront(
        first,
        second,
        np.array([_value(r, first) for r in results]),
        np.array([_value(r, second) for r in results]),
        np.array([r.success for r in results]),
        tuple(results),
    )
