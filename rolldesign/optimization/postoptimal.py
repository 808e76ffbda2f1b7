"""Post-optimal sensitivities: how the optimum moves with each requirement (from the solver's
multipliers) and how each target metric moves with each variable (exact Jacobian)."""

from __future__ import annotations

import numpy as np

from .case_reads import case_of
from .encoding import Numbers
from .messages import at_label, case_label
from .problem import Problem
from .result import RequirementSensitivity
from .solvers import Solve
from .study import Study


def target_gradients(study: Study, problem: Problem, numbers: Numbers, z: np.ndarray):
    """d target metric / d variable (SI) at ``z``, from the exact Jacobian of the scaled residuals."""
    jac = problem.fast("target_jacobian")(z, numbers.p)[0].reshape(len(study.targets), len(study.variables))
    return tuple(
        (i, v.name, float(jac[i, j] * numbers.target_scales[i] / v.scale))
        for i in range(len(study.targets))
        for j, v in enumerate(study.variables)
    )


def requirement_sensitivities(study: Study, problem: Problem, numbers: Numbers, run: Solve):
    """d(objective*)/d(requirement) from IPOPT's multipliers: -lam_p for the target values,
    -lam_g / scale for constraint bounds, -lam_x / (upper - lower) for active variable bounds.
    Ranked by the cost of a 1 % change of each requirement's scale."""
    dfdp = -run.lam_p
    rows = []
    values = problem.params.block(dfdp, "target_value")
    for t, d, scale in zip(study.targets, values, numbers.target_scales):
        rows.append(
            RequirementSensitivity(
                f"target {t.metric}{at_label(t.point)}{case_label(case_of(t))}", t.value, float(d), 0.01 * scale * d
            )
        )
    for c, lam, scale in zip(study.constraints, run.lam_g, numbers.constraint_scales):
        if lam != 0.0:
            bound, value = ("max", c.max) if lam > 0 else ("min", c.min)
            d = -lam / scale
            rows.append(
                RequirementSensitivity(
                    f"{bound} {c.metric}{at_label(c.point)}{case_label(case_of(c))}", value, float(d), 0.01 * scale * d
                )
            )
    for v, lam in zip(study.variables, run.lam_x):  # active variable bounds (z in [0, 1])
        if lam != 0.0:
            which, value = ("upper", v.upper) if lam > 0 else ("lower", v.lower)
            d = -lam / v.scale
            rows.append(RequirementSensitivity(f"{which} bound of {v.name}", value, float(d), 0.01 * v.scale * d))
    largest = max((abs(r.per_percent) for r in rows), default=0.0)
    rows = [r for r in rows if abs(r.per_percent) > 1e-6 * largest]  # drop multiplier noise
    return tuple(sorted(rows, key=lambda r: -abs(r.per_percent)))
