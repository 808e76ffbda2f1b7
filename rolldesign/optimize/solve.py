"""`optimize`: solve a study with IPOPT, check the answer independently, diagnose what fails."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import InputError, RolldesignError
from ..model.metrics import evaluate, metric_info, tyre_kind, tyre_values
from ..model.symbols import design_values, vehicle_values
from ..params import Design, Vehicle
from ..units import convert
from .problem import Problem, Structure, problem_for
from .result import ConstraintResult, RequirementSensitivity, Result, TargetResult
from .study import Constraint, OperatingPoint, Study, Target, baseline_value

#: Relative tolerance (of each constraint's scale) within which a re-evaluated constraint counts as met.
CONSTRAINT_TOLERANCE = 1e-6
#: A target counts as reached when |error| <= this fraction of its scale (0.1 %).
TARGET_TOLERANCE = 1e-3
DEFAULT_SPEED = 100 / 3.6
#: Scaled variables this close to a bound are put on it (interior-point iterates stay just inside).
BOUND_SNAP = 1e-7


def structure_of(study: Study) -> Structure:
    """The solver-relevant structure of a study (two studies with equal structures share a solver)."""
    return Structure(
        kind=tyre_kind(study.vehicle),
        variables=tuple(v.name for v in study.variables),
        targets=tuple(t.metric for t in study.targets),
        constraints=tuple(c.metric for c in study.constraints),
        objective_metric=study.objective.metric,
        objective_sense=study.objective.sense,
    )


def _reads(study: Study) -> list[tuple[str, OperatingPoint]]:
    items: list[tuple[str, OperatingPoint]] = [(t.metric, t.point) for t in study.targets]
    items += [(c.metric, c.point) for c in study.constraints]
    if study.objective.metric:
        items.append((study.objective.metric, study.objective.point))
    return items


@lru_cache(maxsize=512)
def _evaluated(vehicle: Vehicle, design: Design, speed: float, lateral_acceleration: float) -> dict[str, float]:
    """`evaluate`, memoised: a solve reads the same design at the same points several times."""
    return evaluate(vehicle, design, speed, lateral_acceleration)


def _at(vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint) -> float:
    return _evaluated(vehicle, design, point.speed or DEFAULT_SPEED, point.lateral_acceleration or 0.0)[metric]


def _scale(*candidates: float | None) -> float:
    for value in candidates:
        if value is not None and math.isfinite(value) and abs(value) > 1e-12:
            return abs(value)
    return 1.0


@dataclass(frozen=True)
class _Numbers:
    """The numeric side of a study: parameter vector and bounds for the built problem."""

    p: list[float]
    lbg: list[float]
    ubg: list[float]
    start: np.ndarray
    baseline_reads: list[float]
    target_scales: list[float]
    constraint_scales: list[float]


def _numbers(study: Study, problem: Problem) -> _Numbers:
    vehicle, design = study.vehicle, study.design
    reads = _reads(study)
    baseline_reads = [_at(vehicle, design, metric, point) for metric, point in reads]
    nt = len(study.targets)
    lower = [v.lower for v in study.variables]
    upper = [v.upper for v in study.variables]
    base = [baseline_value(v.name, vehicle, design) for v in study.variables]
    start = np.clip([(b - lo) / (up - lo) for b, lo, up in zip(base, lower, upper)], 0.0, 1.0)
    c_scales = [_scale(c.max, c.min, baseline_reads[nt + i]) for i, c in enumerate(study.constraints)]
    t_scales = [_scale(t.value, baseline_reads[i]) for i, t in enumerate(study.targets)]
    p = problem.params.pack(
        {
            "vehicle": vehicle_values(vehicle),
            "tyre": tyre_values(vehicle),
            "baseline": design_values(design),
            "lower": lower,
            "upper": upper,
            "start": start.tolist(),
            "speed": [point.speed or DEFAULT_SPEED for _, point in reads],
            "lateral_acceleration": [point.lateral_acceleration or 0.0 for _, point in reads],
            "target_value": [t.value for t in study.targets],
            "target_weight": [t.weight for t in study.targets],
            "target_scale": t_scales,
            "constraint_scale": c_scales,
            "change_weight": [study.objective.change_weight],
            "objective_weight": [study.objective.weight],
            "objective_scale": [_scale(baseline_reads[-1]) if study.objective.metric else 1.0],
        }
    )
    guard_lower, guard_upper = problem.guard_bounds()
    lbg = [(-math.inf if c.min is None else c.min / s) for c, s in zip(study.constraints, c_scales)] + guard_lower
    ubg = [(math.inf if c.max is None else c.max / s) for c, s in zip(study.constraints, c_scales)] + guard_upper
    return _Numbers(p, lbg, ubg, start, baseline_reads, t_scales, c_scales)


def _decode(study: Study, problem: Problem, z: np.ndarray, numbers: _Numbers) -> tuple[Vehicle, Design]:
    """The car at a scaled decision vector (the study's vehicle with its varied fields, e.g. its tyres kept)."""
    vehicle_vec, design_vec = problem.car(z, numbers.p)
    vehicle = study.vehicle.replace(**dict(zip(Vehicle.field_names(), np.asarray(vehicle_vec).ravel().tolist())))
    design = Design(**dict(zip(Design.field_names(), np.asarray(design_vec).ravel().tolist())))
    return vehicle, design


def _scaled(study: Study, result: Result) -> np.ndarray:
    """A result's variable values as the scaled decision vector of ``study``."""
    z = [(result.variable_value(v.name) - v.lower) / v.scale for v in study.variables]
    return np.clip(z, 0.0, 1.0)


def _latin_hypercube(n_points: int, dims: int, seed: int | None) -> np.ndarray:
    rng = np.random.default_rng(seed)
    cells = np.array([rng.permutation(n_points) for _ in range(dims)]).T
    return (cells + rng.random((n_points, dims))) / n_points


@dataclass
class _Solve:
    z: np.ndarray
    objective: float
    lam_g: np.ndarray
    lam_p: np.ndarray
    lam_x: np.ndarray
    status: str
    converged: bool
    iterations: int
    time: float


def _run(problem: Problem, numbers: _Numbers, z0: np.ndarray, verbose: bool) -> _Solve:
    solver = problem.verbose_solver if verbose else problem.solver
    tic = time.perf_counter()
    out = solver(x0=z0, p=numbers.p, lbx=0.0, ubx=1.0, lbg=numbers.lbg, ubg=numbers.ubg)
    elapsed = time.perf_counter() - tic
    stats = solver.stats()
    z = np.asarray(out["x"]).ravel()
    z = np.where(z < BOUND_SNAP, 0.0, np.where(z > 1 - BOUND_SNAP, 1.0, z))  # IPOPT stays ~1e-9 inside bounds
    return _Solve(
        z,
        float(out["f"]),
        np.asarray(out["lam_g"]).ravel(),
        np.asarray(out["lam_p"]).ravel(),
        np.asarray(out["lam_x"]).ravel(),
        stats["return_status"],
        bool(stats["success"]),
        int(stats["iter_count"]),
        elapsed,
    )


def optimize(
    study: Study,
    starts: int = 1,
    seed: int | None = 0,
    verbose: bool = False,
    initial: Result | None = None,
    workers: int = 1,
) -> Result:
    """Solve a design study with IPOPT.

    Parameters
    ----------
    study
        The study (`load_study` or built in code).
    starts
        Number of starting points: the baseline design, plus ``starts - 1`` Latin-hypercube points
        spread inside the variable bounds. The best feasible optimum is returned.
    seed
        Seed of the starting points.
    verbose
        Print IPOPT's iteration log.
    initial
        Start from this earlier result's design instead of the baseline (a warm start along a
        continuation, e.g. a Pareto front). The change penalty still measures from the baseline.
    workers
        Solve the starting points in this many processes (each builds its own solver once); pays
        off for many starts of an expensive study (`benchmarks/multistart.py`).

    Returns
    -------
    Result
        ``success`` only when IPOPT converged and every constraint holds on re-evaluation.
    """
    if starts < 1:
        raise InputError(f"starts = {starts}: expected at least 1")
    problem = problem_for(structure_of(study))
    numbers = _numbers(study, problem)
    points = [numbers.start if initial is None else _scaled(study, initial)]
    if starts > 1:
        points += list(_latin_hypercube(starts - 1, len(study.variables), seed))
    if workers < 1:
        raise InputError(f"workers = {workers}: expected at least 1")
    if workers > 1 and len(points) > 1:
        solved = _run_in_processes(study, points, workers)
    else:
        solved = [_run(problem, numbers, z0, verbose) for z0 in points]
    runs = [(run, run.converged and _feasible(study, problem, numbers, run.z)) for run in solved]
    good = [run for run, ok in runs if ok]
    best = min(good or [run for run, _ in runs], key=lambda r: r.objective if math.isfinite(r.objective) else math.inf)
    reached = sum(abs(r.objective - best.objective) <= 1e-6 * max(1.0, abs(best.objective)) for r in good)
    total_iterations = sum(run.iterations for run, _ in runs)
    total_time = sum(run.time for run, _ in runs)
    return _result(
        study,
        problem,
        numbers,
        best,
        bool(good),
        len(points),
        max(reached, 1 if good else 0),
        total_iterations if starts > 1 else best.iterations,
        total_time,
    )


def _solve_chunk(study: Study, points: list[np.ndarray]) -> list[_Solve]:
    """Worker process: build (once per process) and solve from each starting point."""
    problem = problem_for(structure_of(study))
    numbers = _numbers(study, problem)
    return [_run(problem, numbers, z0, False) for z0 in points]


def _run_in_processes(study: Study, points: list[np.ndarray], workers: int) -> list[_Solve]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    chunks = [points[i::workers] for i in range(workers)]
    context = multiprocessing.get_context("spawn")  # CasADi objects are not fork-safe to share
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        results = list(pool.map(_solve_chunk, [study] * len(chunks), chunks))
    order = [i for k in range(workers) for i in range(k, len(points), workers)]
    solved: list[_Solve] = [None] * len(points)  # type: ignore[list-item]
    for index, run in zip(order, (run for chunk in results for run in chunk)):
        solved[index] = run
    return solved


def _feasible(study: Study, problem: Problem, numbers: _Numbers, z: np.ndarray) -> bool:
    try:
        vehicle, design = _decode(study, problem, z, numbers)
        rows = _constraint_rows(study, vehicle, design, numbers, np.zeros(len(study.constraints)))
    except RolldesignError:  # e.g. a design outside the model's validity
        return False
    return all(row.margin >= -CONSTRAINT_TOLERANCE * s for row, s in zip(rows, numbers.constraint_scales))


def _constraint_rows(
    study: Study, vehicle: Vehicle, design: Design, numbers: _Numbers, lam_g: np.ndarray
) -> list[ConstraintResult]:
    nt = len(study.targets)
    rows = []
    for i, c in enumerate(study.constraints):
        value = _at(vehicle, design, c.metric, c.point)
        margins = [value - c.min if c.min is not None else math.inf, c.max - value if c.max is not None else math.inf]
        margin = min(margins)
        scale = numbers.constraint_scales[i]
        multiplier = float(lam_g[i]) / scale
        active = abs(margin) <= 1e-5 * scale or abs(multiplier) * scale > 1e-8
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


def _result(
    study: Study,
    problem: Problem,
    numbers: _Numbers,
    run: _Solve,
    feasible: bool,
    starts: int,
    reached: int,
    iterations: int,
    solve_time: float,
) -> Result:
    z, lam_g = run.z, run.lam_g
    if not feasible and study.constraints:
        elastic = _elastic(problem, numbers, z)
        if elastic is not None:
            z, lam_g = elastic, np.zeros_like(lam_g)
    vehicle, design = _decode(study, problem, z, numbers)
    constraints = _constraint_rows(study, vehicle, design, numbers, lam_g)
    conflicts = (
        ()
        if feasible
        else tuple(
            row
            for row, scale in zip(constraints, numbers.constraint_scales)
            if row.violation > CONSTRAINT_TOLERANCE * scale
        )
    )
    targets = tuple(
        TargetResult(
            t.metric,
            t.speed,
            t.lateral_acceleration,
            t.value,
            _at(vehicle, design, t.metric, t.point),
            numbers.baseline_reads[i],
            t.weight,
        )
        for i, t in enumerate(study.targets)
    )
    success = run.converged and feasible
    if success:
        message = ""
    elif conflicts:
        message = _conflict_message(study, constraints, conflicts, z)
    elif not run.converged:
        message = f"IPOPT did not converge ({run.status}): the design shown is the last iterate, not an optimum"
    else:
        message = "IPOPT converged but a constraint fails on re-evaluation: the design is not feasible"
    notes = _target_notes(study, problem, numbers, z, targets)
    point = _report_point(study)
    before = dict(_evaluated(study.vehicle, study.design, point.speed, point.lateral_acceleration))
    after = dict(_evaluated(vehicle, design, point.speed, point.lateral_acceleration))
    return Result(
        success=success,
        status=run.status,
        message=message,
        vehicle=vehicle,
        design=design,
        baseline=study.design,
        baseline_vehicle=study.vehicle,
        variables=tuple(v.name for v in study.variables),
        objective=float(problem.objective(z, numbers.p)),
        targets=targets,
        constraints=tuple(constraints),
        metrics_point=point,
        metrics_before=before,
        metrics_after=after,
        iterations=iterations,
        solve_time=solve_time,
        starts=starts,
        starts_reached=reached,
        conflicts=conflicts,
        notes=tuple(notes),
        requirement_sensitivities=_requirement_sensitivities(study, problem, numbers, run) if success else (),
        target_gradients=_target_gradients(study, problem, numbers, z),
    )


def _target_gradients(study: Study, problem: Problem, numbers: _Numbers, z: np.ndarray):
    """d target metric / d variable (SI) at ``z``, from the exact Jacobian of the scaled residuals."""
    jac = np.asarray(problem.target_jacobian(z, numbers.p)).reshape(len(study.targets), len(study.variables))
    return tuple(
        (i, v.name, float(jac[i, j] * numbers.target_scales[i] / v.scale))
        for i in range(len(study.targets))
        for j, v in enumerate(study.variables)
    )


def _requirement_sensitivities(study: Study, problem: Problem, numbers: _Numbers, run: _Solve):
    """d(objective*)/d(requirement) from IPOPT's multipliers: -lam_p for the target values,
    -lam_g / scale for constraint bounds, -lam_x / (upper - lower) for active variable bounds.
    Ranked by the cost of a 1 % change of each requirement's scale."""
    dfdp = -run.lam_p
    rows = []
    values = problem.params.block(dfdp, "target_value")
    for t, d, scale in zip(study.targets, values, numbers.target_scales):
        rows.append(
            RequirementSensitivity(f"target {t.metric}{_at_label(t.point)}", t.value, float(d), 0.01 * scale * d)
        )
    for c, lam, scale in zip(study.constraints, run.lam_g, numbers.constraint_scales):
        if lam != 0.0:
            bound, value = ("max", c.max) if lam > 0 else ("min", c.min)
            d = -lam / scale
            rows.append(
                RequirementSensitivity(f"{bound} {c.metric}{_at_label(c.point)}", value, float(d), 0.01 * scale * d)
            )
    for v, lam in zip(study.variables, run.lam_x):  # active variable bounds (z in [0, 1])
        if lam != 0.0:
            which, value = ("upper", v.upper) if lam > 0 else ("lower", v.lower)
            d = -lam / v.scale
            rows.append(RequirementSensitivity(f"{which} bound of {v.name}", value, float(d), 0.01 * v.scale * d))
    largest = max((abs(r.per_percent) for r in rows), default=0.0)
    rows = [r for r in rows if abs(r.per_percent) > 1e-6 * largest]  # drop multiplier noise
    return tuple(sorted(rows, key=lambda r: -abs(r.per_percent)))


def _at_label(point: OperatingPoint) -> str:
    label = point.label()
    return f" at {label}" if label else ""


def _elastic(problem: Problem, numbers: _Numbers, z0: np.ndarray) -> np.ndarray | None:
    """The design of least total (scaled) constraint violation; None if even that fails."""
    nc = problem.n_constraints
    solver = problem.elastic_solver
    x0 = np.concatenate([z0, np.zeros(2 * nc)])
    out = solver(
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
    return np.where(z < BOUND_SNAP, 0.0, np.where(z > 1 - BOUND_SNAP, 1.0, z))


def _bound_text(row: ConstraintResult) -> str:
    info = metric_info(row.metric)
    parts = []
    if row.min is not None:
        parts.append(f">= {display_of(row.metric, row.min)}")
    if row.max is not None:
        parts.append(f"<= {display_of(row.metric, row.max)}")
    where = OperatingPoint(row.speed, row.lateral_acceleration).label()
    return f"{row.metric} {' and '.join(parts)} {info.display}" + (f" at {where}" if where else "")


def display_of(metric: str, value: float) -> str:
    info = metric_info(metric)
    return f"{convert(value, info.unit or 'dimensionless', info.display or 'dimensionless'):.4g}"


def _conflict_message(
    study: Study, rows: list[ConstraintResult], conflicts: tuple[ConstraintResult, ...], z: np.ndarray
) -> str:
    missed = [
        f"{_bound_text(c)} misses by {display_of(c.metric, c.violation)} {metric_info(c.metric).display}".rstrip()
        for c in conflicts
    ]
    binding = [_bound_text(row) for row in rows if row.active and row not in conflicts]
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


def _target_notes(
    study: Study, problem: Problem, numbers: _Numbers, z: np.ndarray, targets: tuple[TargetResult, ...]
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


def _report_point(study: Study) -> OperatingPoint:
    speeds = [point.speed for _, point in _reads(study) if point.speed is not None]
    accelerations = [point.lateral_acceleration for _, point in _reads(study) if point.lateral_acceleration]
    return OperatingPoint(speeds[0] if speeds else DEFAULT_SPEED, accelerations[0] if accelerations else 0.0)


__all__ = ["Constraint", "Study", "Target", "optimize"]
