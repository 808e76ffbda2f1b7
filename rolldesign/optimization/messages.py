"""The words of a result: requirement labels, the conflict message of the elastic problem, and
notes on targets that cannot all be met (in display units)."""

from __future__ import annotations

import numpy as np

from ..model.registry import metric_info
from ..report import display_value
from .encoding import Numbers
from .problem import Problem
from .result import ConstraintResult, TargetResult
from .study import OperatingPoint, Study

#: A target counts as reached when |error| <= this fraction of its scale (0.1 %).
TARGET_TOLERANCE = 1e-3


def at_label(point: OperatingPoint) -> str:
    label = point.label()
    return f" at {label}" if label else ""


def bound_text(row: ConstraintResult) -> str:
    info = metric_info(row.metric)
    parts = []
    if row.min is not None:
        parts.append(f">= {display_of(row.metric, row.min)}")
    if row.max is not None:
        parts.append(f"<= {display_of(row.metric, row.max)}")
    return (
        f"{row.metric} {' and '.join(parts)} {info.display}"
        + at_label(OperatingPoint(row.speed, row.lateral_acceleration))
        + case_label(row.case)
    )


def _unit_of(metric: str) -> str:
    return metric_info(metric).display


def case_label(case: str | None) -> str:
    """`` in case 'laden'`` (empty for a study without [[case]] tables)."""
    return f" in case {case!r}" if case else ""


def display_of(metric: str, value: float) -> str:
    info = metric_info(metric)
    return f"{display_value(value, info.unit, info.display):.4g}"


def conflict_message(
    study: Study, rows: list[ConstraintResult], conflicts: tuple[ConstraintResult, ...], z: np.ndarray
) -> str:
    missed = [
        f"{bound_text(c)} misses by {display_of(c.metric, c.violation)} {metric_info(c.metric).display}".rstrip()
        for c in conflicts
    ]
    binding = [bound_text(row) for row in rows if row.active and row not in conflicts]
    at_bounds = [v.name for v, zi in zip(study.variables, z) if zi <= 1e-6 or zi >= 1 - 1e-6]
    against = binding + ([f"the bounds of {', '.join(at_bounds)}"] if at_bounds else [])
    text = (
        "the constraints cannot all hold within the variable bounds; least violation (elastic problem): "
        + "; ".join(missed)
    )
    return text + (f"; it conflicts with {' and '.join(against)}" if against else "")


#: Metrics that, for a given car, depend on the design only through A' (theory sections 6-7).
A_PRIME_ONLY = {
    "equivalent_stability_factor",
    "understeer_gradient",
    "yaw_rate_gain",
    "natural_frequency",
    "natural_frequency_squared",
    "characteristic_speed",
    "critical_speed",
    "roll_stability_factor",
}


def target_notes(
    study: Study, problem: Problem, numbers: Numbers, z: np.ndarray, targets: tuple[TargetResult, ...]
) -> list[str]:
    notes = []
    missed = [t for t, s in zip(targets, numbers.target_scales) if abs(t.error) > TARGET_TOLERANCE * s]
    if not missed:
        return notes
    names = ", ".join(
        f"{t.metric}{case_label(t.case)} (error {display_of(t.metric, t.error)} {_unit_of(t.metric)}".rstrip() + ")"
        for t in missed
    )
    notes.append(f"targets not reached together: {names}")
    per_case: dict[str | None, set[str]] = {}
    for t in targets:
        if t.metric in A_PRIME_ONLY:
            per_case.setdefault(t.case, set()).add(t.metric)
    group = max(per_case.values(), key=len, default=set())
    if len(group) >= 2:
        notes.append(
            f"{' and '.join(sorted(set(group)))} depend on the design only through the equivalent stability "
            "factor A' = A + B (sections 6-7: r/delta = (V/l)/(1 + A'V^2), omega_n'^2 = (2l/(mkV))^2 K_f K_r "
            "(1 + A'V^2)), so for a given car they cannot be set independently: they compete"
        )
    jac = problem.fast("target_jacobian")(z, numbers.p)[0]
    free = [i for i, zi in enumerate(z) if 1e-6 < zi < 1 - 1e-6 and i not in numbers.fixed]
    if jac.size and len(study.targets) > 1:
        sv = np.linalg.svd(jac[:, free], compute_uv=False) if free else np.zeros(0)
        rank = int(np.sum(sv > 1e-6 * (sv.max() if sv.size else 1.0)))
        if rank < len(study.targets):
            notes.append(
                f"at the optimum the {len(free)} variable(s) not at a bound move the {len(study.targets)} targets "
                f"in only {rank} independent direction(s): add variables or widen bounds to separate them"
            )
    return notes
