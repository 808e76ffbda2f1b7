"""The study's numbers in the NLP's terms: the parameter vector, constraint bounds, scales and start
(`numbers_of`), and a scaled decision vector decoded back into a car (`decode`).

A `Problem` is built once per structure; everything here is recomputed per solve from the study's
numbers (car, bounds, targets, operating points), in microseconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..car.suspension import is_hardware_variable
from ..model.compiled import tyre_kind, tyre_values
from ..model.symbols import design_values, vehicle_values
from ..params import Design, Vehicle
from .case_reads import case_index, case_of, objective_cases
from .influence import no_effect_variables
from .problem import Problem, Structure
from .reevaluation import baseline_read, read_metrics, read_point
from .study import OperatingPoint, Study
from .variables import VEHICLE_VARIABLES, baseline_value

if TYPE_CHECKING:
    from .result import Result


def structure_of(study: Study) -> Structure:
    """The solver-relevant structure of an `expanded` study (equal structures share a solver)."""
    return Structure(
        kind=tyre_kind(study.vehicle),
        variables=tuple(v.name for v in study.variables),
        targets=tuple(t.metric for t in study.targets),
        constraints=tuple(c.metric for c in study.constraints),
        objective_metric=study.objective.metric,
        objective_sense=study.objective.sense,
        cases=len(study.load_cases),
        target_cases=tuple(case_index(study, t) for t in study.targets),
        constraint_cases=tuple(case_index(study, c) for c in study.constraints),
        objective_cases=objective_cases(study),
        worst_case=study.objective.worst_case,
        suspension=_nlp_suspension(study),
        shared_points=_shared_points(study),
    )


def _nlp_suspension(study: Study):
    """The hardware the NLP recomputes roll parameters from: with hardware variables, or on compliant tyres
    (their roll parameters follow the whole car, theory 12.19-12.21, so design variables move them too)."""
    suspension = study.suspension
    if suspension is None:
        return None
    varied = any(is_hardware_variable(v.name) for v in study.variables)
    return suspension if varied or (suspension.compliant() and study.variables) else None


def _shared_points(study: Study) -> tuple[int, ...]:
    """Per read, the index of the first read at the same (speed, lateral acceleration, load case); ()
    when no two reads share one."""
    keys = [(*read_point(point), case) for _, point, case in reads(study)]
    first = tuple(keys.index(key) for key in keys)
    return first if first != tuple(range(len(keys))) else ()


def reads(study: Study) -> list[tuple[str, OperatingPoint, str]]:
    """(metric, point, case name) of every read of an `expanded` study, in `Structure.reads` order."""
    default = study.load_cases[0].name
    items: list[tuple[str, OperatingPoint, str]] = [(t.metric, t.point, case_of(t) or default) for t in study.targets]
    items += [(c.metric, c.point, case_of(c) or default) for c in study.constraints]
    if study.objective.metric:
        items += [(study.objective.metric, study.objective.point, name) for name in study.case_names(study.objective)]
    return items


def scale_of(*candidates: float | None) -> float:
    for value in candidates:
        if value is not None and math.isfinite(value) and abs(value) > 1e-12:
            return abs(value)
    return 1.0


@dataclass(frozen=True)
class Numbers:
    """The numeric side of a study: parameter vector and bounds for the built problem."""

    p: list[float]
    lbg: list[float]
    ubg: list[float]
    start: np.ndarray
    baseline_reads: list[float]
    target_scales: list[float]
    constraint_scales: list[float]
    #: Variables no requirement depends on (`influence`): held at their start (the baseline).
    fixed: tuple[int, ...] = ()

    def bounds(self, z0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(start, lower, upper) of the scaled variables for a solve from ``z0``: [0, 1], the fixed ones
        pinned to their start."""
        z0, lower, upper = np.array(z0, dtype=float), np.zeros(len(z0)), np.ones(len(z0))
        for i in self.fixed:
            z0[i] = lower[i] = upper[i] = self.start[i]
        return z0, lower, upper


def numbers_of(study: Study, problem: Problem) -> Numbers:
    """The numbers of an `expanded` study for its built problem."""
    vehicle, design = study.vehicle, study.design
    items = reads(study)
    names = read_metrics(study)
    baseline_reads = [
        baseline_read(study.vehicle_of(case), design, metric, point, names) for metric, point, case in items
    ]
    nt, nc = len(study.targets), len(study.constraints)
    lower = [v.lower for v in study.variables]
    upper = [v.upper for v in study.variables]
    base = [baseline_value(v.name, vehicle, design, study.suspension) for v in study.variables]
    start = np.clip([(b - lo) / (up - lo) for b, lo, up in zip(base, lower, upper)], 0.0, 1.0)
    c_scales = [scale_of(c.max, c.min, baseline_reads[nt + i]) for i, c in enumerate(study.constraints)]
    t_scales = [scale_of(t.value, baseline_reads[i]) for i, t in enumerate(study.targets)]
    cars = [case.vehicle for case in study.load_cases]
    p = problem.params.pack(
        {
            "vehicle": [x for car in cars for x in vehicle_values(car)],
            "tyre": [x for car in cars for x in tyre_values(car)],
            "baseline": design_values(design),
            "lower": lower,
            "upper": upper,
            "start": start.tolist(),
            "speed": [read_point(point)[0] for _, point, _ in items],
            "lateral_acceleration": [read_point(point)[1] for _, point, _ in items],
            "target_value": [t.value for t in study.targets],
            "target_weight": [t.weight for t in study.targets],
            "target_scale": t_scales,
            "constraint_scale": c_scales,
            "change_weight": [study.objective.change_weight],
            "objective_weight": [study.objective.weight],
            "objective_scale": [scale_of(value) for value in baseline_reads[nt + nc :]],
        }
    )
    guard_lower, guard_upper = problem.guard_bounds()
    lbg = [(-math.inf if c.min is None else c.min / s) for c, s in zip(study.constraints, c_scales)] + guard_lower
    ubg = [(math.inf if c.max is None else c.max / s) for c, s in zip(study.constraints, c_scales)] + guard_upper
    # with a change penalty a variable nothing else depends on stays at its baseline by itself
    fixed = no_effect_variables(problem, p, start) if study.objective.change_weight == 0 else ()
    return Numbers(p, lbg, ubg, start, baseline_reads, t_scales, c_scales, fixed)


def decode(study: Study, problem: Problem, z: np.ndarray, numbers: Numbers) -> tuple[Vehicle, Design]:
    """The car at a scaled decision vector: the study's vehicle with its varied fields (e.g. roll damping;
    every other field, its tyres included, exactly the study's) and the design. A load case's car is
    `Study.vehicle_of` (case, this vehicle)."""
    key = (study, problem, numbers, np.asarray(z, dtype=float).tobytes())
    if _LAST_DECODED and all(a is b for a, b in zip(_LAST_DECODED[0][:3], key[:3])) and _LAST_DECODED[0][3] == key[3]:
        return _LAST_DECODED[1]
    vehicle_vec, design_vec = problem.fast("car")(z, numbers.p)
    values = dict(zip(Vehicle.field_names(), np.asarray(vehicle_vec).ravel().tolist()))
    varied = {v.name: values[v.name] for v in study.variables if v.name in VEHICLE_VARIABLES}
    vehicle = study.vehicle.replace(**varied) if varied else study.vehicle
    design = Design(**dict(zip(Design.field_names(), np.asarray(design_vec).ravel().tolist())))
    _LAST_DECODED[:] = [key, (vehicle, design)]
    return vehicle, design


_LAST_DECODED: list = []  # [(study, problem, numbers, z bytes), (vehicle, design)]: same objects, same z


def scaled(study: Study, result: Result) -> np.ndarray:
    """A result's variable values as the scaled decision vector of ``study``."""
    z = [(result.variable_value(v.name) - v.lower) / v.scale for v in study.variables]
    return np.clip(z, 0.0, 1.0)
