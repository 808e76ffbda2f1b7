"""`optimize`: solve a study (SQP first with the verified IPOPT fallback, or IPOPT; multi-start, optionally
in processes), check the answer independently and assemble the `Result`; `optimize_many` solves many
studies.

Parallel work goes to processes, never threads (CasADi solvers are not thread-safe to share): pass
any `concurrent.futures.Executor` whose workers are processes -- a `ProcessPoolExecutor`, or e.g.
``dask.distributed.Client(...).get_executor()`` on a cluster. Each worker process builds a study's
solver once (`problem_for` caches it per process) and reuses it for every later task of the same
structure, so a pool kept alive across calls pays the build only once.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor

import numpy as np

from ..errors import InputError
from ..params import whole_number
from ..progress import progress_bar
from . import feasibility
from .case_reads import expanded
from .encoding import Numbers, numbers_of, scaled, structure_of
from .outcome import result_of
from .parallel import check_parallel, in_chunks, process_pool, size_of, stopped
from .problem import Problem, problem_for
from .result import Result
from .solvers import METHODS, Solve, fallback, run_ipopt, run_sqp
from .starts import latin_hypercube
from .study import Study


def optimize(
    study: Study,
    starts: int = 1,
    seed: int | None = 0,
    verbose: bool = False,
    initial: Result | None = None,
    workers: int = 1,
    executor: Executor | None = None,
    method: str = "sqp",
    jit: bool = False,
    progress: bool | None = None,
) -> Result:
    """Solve a design study: SQP first, IPOPT where SQP's answer does not hold (or ``method="ipopt"``).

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
        ``"sqp"`` (default): CasADi's SQP method (exact Hessian, qpOASES) first, several times faster
        than IPOPT on the smooth linear-tyre studies and exact on active bounds (an interior-point
        solver stops within its tolerance of them; `benchmarks/precision.py`); where it does not
        converge, or its answer fails the independent re-evaluation, IPOPT solves from the same start,
        so the answer is never less right, only sometimes slower (the load-sensitive study, conflicting
        constraints). ``"ipopt"``: IPOPT alone. ``Result.solver`` says which solver's answer it is.
    jit
        Compile the NLP's functions to machine code (CasADi's jit, the system C compiler) before
        solving: ~1 s once per process and study structure (issue 17's NLP), then every solve faster;
        pays where many solves share a structure (multi-start, `pareto`, `optimize_many`). Without a
        compiler, or with ``ROLLDESIGN_COMPILE=0``, a one-line note says so and the solve runs
        uncompiled; so too where the build would take more than a minute (`solver_builds.JIT_LIMIT`:
        the exact 3-DOF studies' NLP, ~200 s) unless ``ROLLDESIGN_COMPILE=1``.
    progress
        A progress bar of the starts (tqdm, `rolldesign.progress`): True always, False never, None
        (default) for several starts where stderr is a terminal or in a notebook.

    Returns
    -------
    Result
        ``success`` only when the solver converged and every constraint holds on re-evaluation.
    """
    if not isinstance(study, Study):
        raise InputError(f"study: expected a Study, got {type(study).__name__}")
    study = expanded(study)  # one target / constraint per load case it applies to
    whole_number(starts, "starts", 1)
    if method not in METHODS:
        raise InputError(f"method = {method!r}: expected one of {', '.join(map(repr, METHODS))}")
    problem = problem_for(structure_of(study))
    numbers = numbers_of(study, problem)
    points = [numbers.start if initial is None else scaled(study, initial)]
    if starts > 1:
        points += list(latin_hypercube(starts - 1, len(study.variables), seed))
    check_parallel(workers, executor)
    task = (study, method, jit)
    show = progress if progress is not None else (None if len(points) > 1 and not verbose else False)
    with progress_bar(len(points), "starts", show) as bar:
        if executor is not None and len(points) > 1:
            runs = in_chunks(executor, _solve_points, task, points, size_of(executor, workers), bar.update)
        elif workers > 1 and len(points) > 1:
            with process_pool(workers) as pool:
                runs = in_chunks(pool, _solve_points, task, points, workers, bar.update)
        else:
            runs = _solve_points(task, points, verbose, bar.update, (problem, numbers))
    good = [run for run, ok in runs if ok]
    best = min(good or [run for run, _ in runs], key=lambda r: r.objective if math.isfinite(r.objective) else math.inf)
    reached = sum(abs(r.objective - best.objective) <= 1e-6 * max(1.0, abs(best.objective)) for r in good)
    total_iterations = sum(run.iterations for run, _ in runs)
    total_time = sum(run.time for run, _ in runs)
    return result_of(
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
    task: tuple[Study, str, bool],
    points: Sequence[np.ndarray],
    verbose: bool = False,
    done=None,
    prepared: tuple[Problem, Numbers] | None = None,
) -> list[tuple[Solve, bool]]:
    """Solve a (study, method, jit) from each starting point; each run with whether it is feasible on
    re-evaluation (an SQP answer that is not is solved again by IPOPT). ``prepared``: the study's
    problem and numbers when the caller has them.

    Also the task a worker process runs: the solver is built once per process and structure.
    """
    study, method, jit = task
    if prepared is None:
        problem = problem_for(structure_of(study))
        prepared = problem, numbers_of(study, problem)
    problem, numbers = prepared
    runs = []
    for z0 in points:
        if stopped():  # the parent was interrupted: its answer is not wanted
            break
        sqp = method == "sqp" and not verbose  # (the verbose log is IPOPT's)
        run = run_sqp(problem, numbers, z0, jit) if sqp else run_ipopt(problem, numbers, z0, verbose, jit)
        feasible = run.converged and feasibility.feasible(study, problem, numbers, run.z)
        if sqp and not feasible:  # not converged, or a constraint fails on re-evaluation: IPOPT decides
            run = fallback(run, run_ipopt(problem, numbers, z0, False, jit))
            feasible = run.converged and feasibility.feasible(study, problem, numbers, run.z)
        runs.append((run, feasible))
        if done is not None:
            done(1)
    return runs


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
        Passed to `optimize` for every study (``starts``, ``seed``, ``verbose``, ``method``, ``jit``);
        ``progress`` draws one bar over the studies (as in `optimize`; the studies' own starts draw none).

    Returns
    -------
    list of Result
        One per study, in order.
    """
    studies = list(studies)
    check_parallel(workers, executor)
    for i, study in enumerate(studies):
        if not isinstance(study, Study):
            raise InputError(f"studies[{i}]: expected a Study, got {type(study).__name__}")
    progress = options.pop("progress", None)
    options["progress"] = False
    with progress_bar(len(studies), "studies", progress if progress is not None or len(studies) > 1 else False) as bar:
        if executor is None and (workers == 1 or len(studies) < 2):
            return _optimize_chunk(options, studies, bar.update)
        if executor is not None:
            return in_chunks(executor, _optimize_chunk, options, studies, size_of(executor, workers), bar.update)
        with process_pool(workers) as pool:
            return in_chunks(pool, _optimize_chunk, options, studies, workers, bar.update)


def _optimize_chunk(options: dict, studies: list[Study], done=None) -> list[Result]:
    results = []
    for study in studies:
        results.append(optimize(study, **options))
        if done is not None:
            done(1)
    return results


__all__ = ["optimize", "optimize_many"]
