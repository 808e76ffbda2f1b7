"""`optimize`: solve a study with IPOPT (multi-start, optionally in processes), check the answer
independently and assemble the `Result`; `optimize_many` solves many studies.

Parallel work goes to processes, never threads (CasADi solvers are not thread-safe to share): pass
any `concurrent.futures.Executor` whose workers are processes -- a `ProcessPoolExecutor`, or e.g.
``dask.distributed.Client(...).get_executor()`` on a cluster. Each worker process builds a study's
solver once (`problem_for` caches it per process) and reuses it for every later task of the same
structure, so a pool kept alive across calls pays the build only once.
"""

from __future__ import annotations

import math
import os
import signal
import threading
from collections.abc import Iterable, Iterator, Sequence
from concurrent.futures import Executor
from contextlib import contextmanager

import numpy as np

from ..errors import InputError, RolldesignError
from ..params import whole_number
from . import diagnosis
from .numbers import (
    CONSTRAINT_TOLERANCE,
    DEFAULT_SPEED,
    METHODS,
    Numbers,
    Solve,
    baseline_read,
    decode,
    evaluated,
    fallback,
    latin_hypercube,
    numbers_of,
    reads,
    run_ipopt,
    run_sqp,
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
    executor: Executor | None = None,
    method: str = "ipopt",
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
        Solve the starting points in this many new processes (each builds its own solver once);
        pays off only for many starts (`benchmarks/run.py`: the pool's start-up costs about a second).
    executor
        Solve the starting points on this `concurrent.futures.Executor` (process-based: a
        `ProcessPoolExecutor` or a dask client's executor) instead; kept alive across calls, its
        workers keep their built solvers, so even tens of starts gain. The starts go in two chunks
        per worker; ``workers`` > 1 then says how many workers the executor has (default: its
        ``_max_workers`` if it has one, else the number of cores).
    method
        ``"ipopt"`` (default), or ``"sqp"``: CasADi's SQP method (exact Hessian, qpOASES) first, 5-10x
        faster on the smooth linear-tyre studies (`benchmarks/resolve.py`); where it does not
        converge, or its answer fails the independent re-evaluation, IPOPT solves from the same start,
        so the answer is never less right, only sometimes slower (the load-sensitive study, conflicting
        constraints). ``Result.solver`` says which solver's answer it is.

    Returns
    -------
    Result
        ``success`` only when the solver converged and every constraint holds on re-evaluation.
    """
    if not isinstance(study, Study):
        raise InputError(f"study: expected a Study, got {type(study).__name__}")
    whole_number(starts, "starts", 1)
    if method not in METHODS:
        raise InputError(f"method = {method!r}: expected one of {', '.join(map(repr, METHODS))}")
    problem = problem_for(structure_of(study))
    numbers = numbers_of(study, problem)
    points = [numbers.start if initial is None else scaled(study, initial)]
    if starts > 1:
        points += list(latin_hypercube(starts - 1, len(study.variables), seed))
    _check_parallel(workers, executor)
    task = (study, method)
    if executor is not None and len(points) > 1:
        runs = _in_chunks(executor, _solve_points, task, points, _size_of(executor, workers))
    elif workers > 1 and len(points) > 1:
        with _process_pool(workers) as pool:
            runs = _in_chunks(pool, _solve_points, task, points, workers)
    else:
        runs = _solve_points(task, points, verbose)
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


def _solve_points(
    task: tuple[Study, str], points: Sequence[np.ndarray], verbose: bool = False
) -> list[tuple[Solve, bool]]:
    """Solve a (study, method) from each starting point; each run with whether it is feasible on
    re-evaluation (an SQP answer that is not is solved again by IPOPT).

    Also the task a worker process runs: the solver is built once per process and structure.
    """
    study, method = task
    problem = problem_for(structure_of(study))
    numbers = numbers_of(study, problem)
    runs = []
    for z0 in points:
        if _STOP is not None and _STOP.is_set():  # the parent was interrupted: its answer is not wanted
            break
        sqp = method == "sqp" and not verbose  # (the verbose log is IPOPT's)
        run = run_sqp(problem, numbers, z0) if sqp else run_ipopt(problem, numbers, z0, verbose)
        feasible = run.converged and diagnosis.feasible(study, problem, numbers, run.z)
        if sqp and not feasible:  # not converged, or a constraint fails on re-evaluation: IPOPT decides
            run = fallback(run, run_ipopt(problem, numbers, z0, False))
            feasible = run.converged and diagnosis.feasible(study, problem, numbers, run.z)
        runs.append((run, feasible))
    return runs


def _in_chunks(executor: Executor, task, common, items: list, workers: int) -> list:
    """``task(common, chunk)`` over contiguous chunks of ``items`` on ``executor`` (two chunks per worker);
    the results concatenated in the order of ``items``. Pending chunks are cancelled on an error or Ctrl-C."""
    count = min(len(items), 2 * max(1, workers))
    bounds = np.linspace(0, len(items), count + 1).round().astype(int)
    futures = [executor.submit(task, common, items[a:b]) for a, b in zip(bounds[:-1], bounds[1:])]
    try:
        return [value for future in futures for value in future.result()]
    except BaseException:
        for future in futures:
            future.cancel()
        raise


def _check_parallel(workers: object, executor: object) -> None:
    whole_number(workers, "workers", 1)
    if executor is not None and not isinstance(executor, Executor):
        raise InputError(f"executor = {executor!r}: expected a concurrent.futures.Executor (process-based) or None")


def _size_of(executor: Executor, workers: int) -> int:
    """How many workers ``executor`` has: ``workers`` when given (> 1), else what it says, else the cores."""
    return workers if workers > 1 else getattr(executor, "_max_workers", None) or os.cpu_count() or 1


@contextmanager
def _process_pool(workers: int) -> Iterator[Executor]:
    """A new pool of ``workers`` spawned processes for one call.

    Its workers ignore SIGINT, so Ctrl-C reaches only this process. It then cancels what is pending
    and sets a stop event that the workers check between starts, so they return within one solve,
    and re-raises once they have (terminating them instead can hang multiprocessing at exit).
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context = multiprocessing.get_context("spawn")  # CasADi objects are not fork-safe to share
    stop = context.Event()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_init_worker, initargs=(stop,))
    try:
        _spawn_ignoring_interrupts(pool, workers)
        yield pool
    except BaseException:
        stop.set()
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown()


#: In a worker of `_process_pool`: set when the parent was interrupted.
_STOP = None


def _init_worker(stop) -> None:
    global _STOP
    _STOP = stop
    _ignore_interrupts()


def _ignore_interrupts() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _spawn_ignoring_interrupts(pool: Executor, workers: int) -> None:
    """Start the pool's processes now, with SIGINT ignored: an ignored signal stays ignored across
    exec, so a Ctrl-C while they import (about a second) does not print their tracebacks."""
    if threading.current_thread() is not threading.main_thread():
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        for _ in range(workers):  # a spawn pool starts one process per submit while none is idle
            pool.submit(_ignore_interrupts)
    finally:
        signal.signal(signal.SIGINT, previous)


def optimize_many(
    studies: Iterable[Study],
    workers: int = 1,
    executor: Executor | None = None,
    **options,
) -> list[Result]:
    """Solve many studies (e.g. one per target value or per car), optionally across processes.

    Parameters
    ----------
    studies
        The studies; studies of one structure (same variables, targets, constraints) share a solver.
    workers
        Solve in this many new processes (with ``executor``: how many workers it has, as in `optimize`).
    executor
        A process-based `concurrent.futures.Executor` to solve on (see the module notes).
    **options
        Passed to `optimize` for every study (``starts``, ``seed``, ``verbose``).

    Returns
    -------
    list of Result
        One per study, in order.
    """
    studies = list(studies)
    _check_parallel(workers, executor)
    for i, study in enumerate(studies):
        if not isinstance(study, Study):
            raise InputError(f"studies[{i}]: expected a Study, got {type(study).__name__}")
    if executor is None and (workers == 1 or len(studies) < 2):
        return [optimize(study, **options) for study in studies]
    if executor is not None:
        return _in_chunks(executor, _optimize_chunk, options, studies, _size_of(executor, workers))
    with _process_pool(workers) as pool:
        return _in_chunks(pool, _optimize_chunk, options, studies, workers)


def _optimize_chunk(options: dict, studies: list[Study]) -> list[Result]:
    return [optimize(study, **options) for study in studies]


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
    elif run.status == "Invalid_Number_Detected" and iterate_feasible:
        where = "at the starting point" if run.iterations == 0 else f"after {run.iterations} iterations"
        message = (
            f"IPOPT stopped {where} (Invalid_Number_Detected): a metric the study reads is undefined (NaN) "
            "there, e.g. natural_frequency or damping_ratio where P'^2 <= 0 (at or above the critical speed), "
            "or a metric at a lateral acceleration beyond the tyres' limit; "
            "the design shown is that point, NOT an optimum: start where the metrics exist (other bounds, "
            "more starts)"
        )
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
        solver=run.solver,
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


__all__ = ["optimize", "optimize_many"]
