"""`optimize`: solve a study with IPOPT (multi-start, optionally in processes), check the answer
independently and assemble the `Result`."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, RolldesignError
from . import diagnosis
from .numbers import (
    CONSTRAINT_TOLERANCE,
    DEFAULT_SPEED,
    Numbers,
    Solve,
    baseline_read,
    decode,
    evaluated,
    latin_hypercube,
    numbers_of,
    reads,
    run_ipopt,
    scaled,
    structure_of,
)
from .problem import Problem, problem_for
from .result import Result, TargetResult
from .study import OperatingPoint, Study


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
    if not isinstance(study, Study):
        raise InputError(f"study: expected a Study, got {type(study).__name__}")
    if isinstance(starts, bool) or not isinstance(starts, (int, np.integer)) or starts < 1:
        raise InputError(f"starts = {starts!r}: expected a whole number >= 1")
    problem = problem_for(structure_of(study))
    numbers = numbers_of(study, problem)
    points = [numbers.start if initial is None else scaled(study, initial)]
    if starts > 1:
        points += list(latin_hypercube(starts - 1, len(study.variables), seed))
    if workers < 1:
        raise InputError(f"workers = {workers}: expected at least 1")
    if workers > 1 and len(points) > 1:
        solved = _run_in_processes(study, points, workers)
    else:
        solved = [run_ipopt(problem, numbers, z0, verbose) for z0 in points]
    runs = [(run, run.converged and diagnosis.feasible(study, problem, numbers, run.z)) for run in solved]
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


def _solve_chunk(study: Study, points: list[np.ndarray]) -> list[Solve]:
    """Worker process: build (once per process) and solve from each starting point."""
    problem = problem_for(structure_of(study))
    numbers = numbers_of(study, problem)
    return [run_ipopt(problem, numbers, z0, False) for z0 in points]


def _run_in_processes(study: Study, points: list[np.ndarray], workers: int) -> list[Solve]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    chunks = [points[i::workers] for i in range(workers)]
    context = multiprocessing.get_context("spawn")  # CasADi objects are not fork-safe to share
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        results = list(pool.map(_solve_chunk, [study] * len(chunks), chunks))
    order = [i for k in range(workers) for i in range(k, len(points), workers)]
    solved: list[Solve] = [None] * len(points)  # type: ignore[list-item]
    for index, run in zip(order, (run for chunk in results for run in chunk)):
        solved[index] = run
    return solved


def _result(
    study: Study,
    problem: Problem,
    numbers: Numbers,
    run: Solve,
    feasible: bool,
    starts: int,
    reached: int,
    iterations: int,
    solve_time: float,
) -> Result:
    z, lam_g = run.z, run.lam_g if run.converged else np.zeros_like(run.lam_g)  # no multipliers without an optimum
    # the least-violation design only where the constraints fail at IPOPT's answer (not merely where
    # IPOPT stopped early at a design that meets them: that is reported as the last iterate)
    iterate_feasible = feasible or diagnosis.feasible(study, problem, numbers, z)
    elastic = diagnosis.elastic_design(problem, numbers, z) if not iterate_feasible and study.constraints else None
    if elastic is not None:
        z, lam_g = elastic, np.zeros_like(lam_g)
    vehicle, design = decode(study, problem, z, numbers)
    constraints = diagnosis.constraint_rows(study, vehicle, design, numbers, lam_g)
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
            baseline_read(vehicle, design, t.metric, t.point),  # NaN where the design has none
            numbers.baseline_reads[i],
            t.weight,
        )
        for i, t in enumerate(study.targets)
    )
    success = run.converged and feasible
    if success:
        message = ""
    elif conflicts and elastic is not None:
        message = diagnosis.conflict_message(study, constraints, conflicts, z)
    elif not run.converged and iterate_feasible:
        message = (
            f"IPOPT did not converge ({run.status}): the design shown is its last iterate, which meets every "
            "constraint but is NOT an optimum"
        )
    elif elastic is not None:
        message = (
            f"IPOPT: {run.status}; the design shown meets every constraint (found by the least-violation "
            "problem) but is NOT an optimum"
        )
    elif not feasible and study.constraints:
        message = (
            f"IPOPT: {run.status}; not even the least-violation problem solves within the model's validity "
            f"guards ({'; '.join(dict.fromkeys(problem.guard_labels))}): the design shown is not feasible"
        )
    elif not run.converged:
        message = f"IPOPT did not converge ({run.status}): the design shown is its last iterate, NOT an optimum"
    else:
        message = "IPOPT converged but a constraint fails on re-evaluation: the design is not feasible"
    notes = diagnosis.target_notes(study, problem, numbers, z, targets)
    point = _report_point(study)
    before = _metrics_or_empty(study.vehicle, study.design, point)
    after = _metrics_or_empty(vehicle, design, point)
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
        requirement_sensitivities=diagnosis.requirement_sensitivities(study, problem, numbers, run) if success else (),
        target_gradients=diagnosis.target_gradients(study, problem, numbers, z),
    )


def _metrics_or_empty(vehicle, design, point: OperatingPoint) -> dict[str, float]:
    """Every metric at the report point, or {} where the car has no steady state there."""
    try:
        return dict(evaluated(vehicle, design, point.speed, point.lateral_acceleration))
    except RolldesignError:
        return {}


def _report_point(study: Study) -> OperatingPoint:
    speeds = [point.speed for _, point in reads(study) if point.speed is not None]
    accelerations = [point.lateral_acceleration for _, point in reads(study) if point.lateral_acceleration]
    return OperatingPoint(speeds[0] if speeds else DEFAULT_SPEED, accelerations[0] if accelerations else 0.0)


__all__ = ["optimize"]
