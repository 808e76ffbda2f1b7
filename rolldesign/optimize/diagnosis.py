"""What a solve means: constraint tables re-evaluated independently, the elastic problem for
conflicting constraints, notes on targets that cannot all be met, and post-optimal sensitivities."""

from __future__ import annotations

import math

import numpy as np

from ..errors import RolldesignError
from ..model.metrics import metric_info
from ..params import Design, Vehicle
from ..report import display_value
from .numbers import CONSTRAINT_TOLERANCE, Numbers, Solve, baseline_read, call_solver, decode, snap
from .problem import Problem
from .result import ConstraintResult, RequirementSensitivity, TargetResult
from .study import OperatingPoint, Study

#: A target counts as reached when |error| <= this fraction of its scale (0.1 %).
TARGET_TOLERANCE = 1e-3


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
    rows = []
    for i, c in enumerate(study.constraints):
        value = baseline_read(vehicle, design, c.metric, c.point)  # NaN where the design has no such value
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
            )
        )
    return rows


def target_gradients(study: Study, problem: Problem, numbers: Numbers, z: np.ndarray):
    """d target metric / d variable (SI) at ``z``, from the exact Jacobian of the scaled residuals."""
    jac = np.asarray(problem.target_jacobian(z, numbers.p)).reshape(len(study.targets), len(study.variables))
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
            RequirementSensitivity(f"target {t.metric}{at_label(t.point)}", t.value, float(d), 0.01 * scale * d)
        )
    for c, lam, scale in zip(study.constraints, run.lam_g, numbers.constraint_scales):
        if lam != 0.0:
            bound, value = ("max", c.max) if lam > 0 else ("min", c.min)
            d = -lam / scale
            rows.append(
                RequirementSensitivity(f"{bound} {c.metric}{at_label(c.point)}", value, float(d), 0.01 * scale * d)
            )
    for v, lam in zip(study.variables, run.lam_x):  # active variable bounds (z in [0, 1])
        if lam != 0.0:
            which, value = ("upper", v.upper) if lam > 0 else ("lower", v.lower)
            d = -lam / v.scale
            rows.append(RequirementSensitivity(f"{which} bound of {v.name}", value, float(d), 0.01 * v.scale * d))
    largest = max((abs(r.per_percent) for r in rows), default=0.0)
    rows = [r for r in rows if abs(r.per_percent) > 1e-6 * largest]  # drop multiplier noise
    return tuple(sorted(rows, key=lambda r: -abs(r.per_percent)))


def at_label(point: OperatingPoint) -> str:
    label = point.label()
    return f" at {label}" if label else ""


def elastic_design(problem: Problem, numbers: Numbers, z0: np.ndarray) -> np.ndarray | None:
    """The design of least total (scaled) constraint violation; None if even that fails."""
    nc = problem.n_constraints
    x0 = np.concatenate([z0, np.zeros(2 * nc)])
    solver = problem.elastic_solver
    out, _ = call_solver(
        solver,
        x0=x0,
        p=numbers.p,
        lbx=[0.0] * len(x0),
        ubx=[1.0] * len(z0) + [math.inf] * 2 * nc,
        lbg=numbers.lbg,
        ubg=numbers.ubg,
    )
    if not solver.stats()["success"]:
        return None
    z = np.asarray(out["x"]).ravel()[: len(z0)]
    return snap(z)


def bound_text(row: ConstraintResult) -> str:
    info = metric_info(row.metric)
    parts = []
    if row.min is not None:
        parts.append(f">= {display_of(row.metric, row.min)}")
    if row.max is not None:
        parts.append(f"<= {display_of(row.metric, row.max)}")
    return f"{row.metric} {' and '.join(parts)} {info.display}" + at_label(
        OperatingPoint(row.speed, row.lateral_acceleration)
    )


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
        f"{t.metric} (error {display_of(t.metric, t.error)} {metric_info(t.metric).display})".replace(" )", ")")
        for t in missed
    )
    notes.append(f"targets not reached together: {names}")
    group = [t.metric for t in study.targets if t.metric in A_PRIME_ONLY]
    if len(group) >= 2:
        notes.append(
            f"{' and '.join(sorted(set(group)))} depend on the design only through the equivalent stability "
            "factor A' = A + B (sections 6-7: r/delta = (V/l)/(1 + A'V^2), omega_n'^2 = (2l/(mkV))^2 K_f K_r "
            "(1 + A'V^2)), so for a given car they cannot be set independently: they compete"
        )
    jac = np.asarray(problem.target_jacobian(z, numbers.p))
    free = [i for i, zi in enumerate(z) if 1e-6 < zi < 1 - 1e-6]
    if jac.size and len(study.targets) > 1:
        sv = np.linalg.svd(jac[:, free], compute_uv=False) if free else np.zeros(0)
        rank = int(np.sum(sv > 1e-6 * (sv.max() if sv.size else 1.0)))
        if rank < len(study.targets):
            notes.append(
                f"at the optimum the {len(free)} variable(s) not at a bound move the {len(study.targets)} targets "
                f"in only {rank} independent direction(s): add variables or widen bounds to separate them"
            )
    return notes
