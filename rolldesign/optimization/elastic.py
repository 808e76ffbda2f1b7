"""The elastic (least-violation) problem: where the constraints cannot all hold, the design that
violates them least in total (scaled), solved by `Problem.elastic_solver`."""

from __future__ import annotations

import numpy as np

from .encoding import Numbers
from .epigraph import extra_bounds, full_start
from .problem import Problem
from .solvers import call_solver, snap


def elastic_design(problem: Problem, numbers: Numbers, z0: np.ndarray) -> np.ndarray | None:
    """The design of least total (scaled) constraint violation; None if even that fails."""
    nc = problem.n_constraints
    z0, lower, upper = numbers.bounds(z0)  # the variables no requirement depends on stay fixed
    x0 = np.concatenate([full_start(problem, z0, numbers.p), np.zeros(2 * nc)])
    extra_lower, extra_upper = extra_bounds(problem, 2 * nc)  # (a worst-case bound, then the slacks)
    out, _ = call_solver(
        problem,
        "elastic_solver",
        x0=x0,
        p=numbers.p,
        lbx=[*lower, *extra_lower],
        ubx=[*upper, *extra_upper],
        lbg=numbers.lbg,
        ubg=numbers.ubg,
    )
    if not problem.fast("elastic_solver").stats()["success"]:
        return None
    z = np.asarray(out["x"]).ravel()[: len(z0)]
    return snap(z)
