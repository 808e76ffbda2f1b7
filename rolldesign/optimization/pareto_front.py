"""Pareto fronts between two metrics by the epsilon-constraint method, warm-started along the front."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..model.registry import metric_info
from ..progress import progress_bar
from ..report import display_value, format_number
from ..rich_display import html_table, optional
from .result import Result
from .solve import optimize
from .study import KNOWN_METRICS, Constraint, Objective, Study
from .variables import variable_units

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

    def _shown(self, objective: Objective, values: np.ndarray) -> np.ndarray:
        info = metric_info(objective.metric)
        return display_value(np.asarray(values, dtype=float), info.unit, info.display)

    def _labels(self) -> tuple[str, str]:
        return tuple(
            f"{o.metric} ({o.sense}{', at ' + o.point.label() if o.point.label() else ''})"
            for o in (self.first_objective, self.second_objective)
        )

    def __repr__(self) -> str:
        first, second = self.first_objective, self.second_objective
        a, b = self._shown(first, self.first), self._shown(second, self.second)
        unit = lambda o: metric_info(o.metric).display  # noqa: E731
        return (
            f"<ParetoFront of {first.metric} against {second.metric}: {len(self.results)} points, "
            f"{int(self.success.sum())} solved; {first.metric} {format_number(a[0])} to {format_number(a[-1])} "
            f"{unit(first)}, {second.metric} {format_number(b[0])} to {format_number(b[-1])} {unit(second)}>"
        )

    def _repr_html_(self) -> str:
        first, second = self.first_objective, self.second_objective
        variables = self.results[0].variables if self.results else ()
        header = [
            "point",
            *(f"{label} [{metric_info(o.metric).display or '-'}]" for label, o in zip(self._labels(), (first, second))),
            "",
            *(f"{name} [{variable_units(name)[1] or '-'}]" for name in variables),
        ]
        a, b = self._shown(first, self.first), self._shown(second, self.second)
        rows = []
        for k, result in enumerate(self.results):
            cells = [str(k + 1), format_number(a[k]), format_number(b[k]), "pass" if self.success[k] else "FAIL"]
            for name in variables:
                unit, display, _ = variable_units(name)
                cells.append(format_number(display_value(result.variable_value(name), unit, display)))
            rows.append(cells)
        caption = f"Pareto front: {len(rows)} points from the optimum of {first.metric} to that of {second.metric}"
        return html_table(header, rows, caption)

    def figure(self):
        """The front in display units, each point marked by whether it solved (`rolldesign.plots.pareto_figure`)."""
        from ..plots.front import pareto_figure  # figures sit above the optimiser

        return pareto_figure(self)

    def to_pandas(self):
        """One row per point of the front: both metrics, ``success`` and every variable (SI;
        ``attrs["units"]``). Needs pandas (the ``notebook`` extra)."""
        pd = optional("pandas", "ParetoFront.to_pandas")
        first, second = self.first_objective.metric, self.second_objective.metric
        variables = self.results[0].variables if self.results else ()
        columns = {first: self.first, second: self.second, "success": self.success}
        columns |= {name: [r.variable_value(name) for r in self.results] for name in variables}
        frame = pd.DataFrame(columns, index=pd.RangeIndex(1, len(self.results) + 1, name="point"))
        units = {first: metric_info(first).unit or "1", second: metric_info(second).unit or "1"}
        frame.attrs["units"] = units | {name: variable_units(name)[0] or "1" for name in variables}
        return frame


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
