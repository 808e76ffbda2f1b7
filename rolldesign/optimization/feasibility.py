"""Feasibility on re-evaluation: the constraint table of a design read again by `evaluate`
(`constraint_rows`), and whether a solve's answer meets every constraint (`feasible`)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import RolldesignError
from ..params import Design, Vehicle
from .case_reads import case_of
from .encoding import Numbers, decode
from .problem import Problem
from .reevaluation import baseline_read, read_metrics
from .result import ConstraintResult
from .study import STUDY_CAR, Study

#: Relative tolerance (of each constraint's scale) within which a re-evaluated constraint counts as met.
CONSTRAINT_TOLERANCE = 1e-6


def feasible(study: Study, problem: Problem, numbers: Numbers, z: np.ndarray) -> bool:
    try:
        vehicle, design = decode(study, problem, z, numbers)
        rows = constraint_rows(study, vehicle, design, numbers, np.zeros(len(study.constraints)))
    except RolldesignError:  # e.g. a design outside the model's validity
        return False
    return all(row.margin >= -CONSTRAINT_TOLERANCE * s for row, s in zip(rows, numbers.constraint_scales))


def constraint_rows(
    study: Study, vehicle: Vehicle, design: Design, numbers: Numbers, lam_g: np.ndarray
) -> list[ConstraintResult]:
    nt = len(study.targets)
    names = read_metrics(study)
    rows = []
    for i, c in enumerate(study.constraints):
        car = study.vehicle_of(case_of(c) or STUDY_CAR, vehicle)  # the requirement's load case
        value = baseline_read(car, design, c.metric, c.point, names)  # NaN where the design has none
        margins = [value - c.min if c.min is not None else math.inf, c.max - value if c.max is not None else math.inf]
        margin = min(margins) if math.isfinite(value) else -math.inf
        scale = numbers.constraint_scales[i]
        multiplier = float(lam_g[i]) / scale
        active = math.isfinite(value) and (abs(margin) <= 1e-5 * scale or abs(multiplier) * scale > 1e-8)
        margin = 0.0 if abs(margin) <= CONSTRAINT_TOLERANCE * scale else margin
        rows.append(
            ConstraintResult(
                c.metric,
                c.speed,
                c.lateral_acceleration,
                c.min,
                c.max,
                value,
                numbers.baseline_reads[nt + i],
                margin,
                bool(active),
                multiplier,
                max(0.0, -margin),
                case_of(c),
            )
        )
    return rows
