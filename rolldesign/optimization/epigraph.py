"""The NLP's x beyond the scaled design: the worst-case bound t of the epigraph form (`Objective.worst_case`,
min t subject to t >= each case's target error), its start and its bounds."""

from __future__ import annotations

import math

import casadi as ca

from .problem import Problem


def full_start(problem: Problem, z0, p) -> list[float]:
    """The NLP's starting vector: the scaled design ``z0``, and for the worst case its bound t at the
    largest case error there (a feasible start for the epigraph rows)."""
    z0 = [float(v) for v in z0]
    if not problem.structure.worst_case:
        return z0
    errors = [float(e) for e in ca.DM(problem.case_errors(z0, p)).full().ravel()]
    return [*z0, max((e for e in errors if math.isfinite(e)), default=0.0)]


def extra_bounds(problem: Problem, extra: int = 0) -> tuple[list[float], list[float]]:
    """Bounds of x after the scaled design: the worst-case bound t >= 0, then ``extra`` entries in
    [0, inf) (the elastic problem's slacks)."""
    more = extra + (1 if problem.structure.worst_case else 0)
    return [0.0] * more, [math.inf] * more
