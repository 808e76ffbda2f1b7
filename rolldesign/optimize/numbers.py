"""The numeric side of a study: its NLP parameter vector and bounds, one IPOPT run, decoding a solution.

A `Problem` is built once per structure; everything here is recomputed per solve from the study's
numbers (car, bounds, targets, operating points), in microseconds.
"""

from __future__ import annotations

import math
import time
from contextlib import nullcontext
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from ..errors import RolldesignError
from ..interrupts import deferred_interrupt
from ..model.metrics import evaluate, tyre_kind, tyre_values
from ..model.symbols import design_values, vehicle_values
from ..output import silenced_output
from ..params import Design, Vehicle, whole_number
from .problem import Problem, Structure
from .study import OperatingPoint, Study, baseline_value

if TYPE_CHECKING:
    from .result import Result

#: Relative tolerance (of each constraint's scale) within which a re-evaluated constraint counts as met.
CONSTRAINT_TOLERANCE = 1e-6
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


def reads(study: Study) -> list[tuple[str, OperatingPoint]]:
    items: list[tuple[str, OperatingPoint]] = [(t.metric, t.point) for t in study.targets]
    items += [(c.metric, c.point) for c in study.constraints]
    if study.objective.metric:
        items.append((study.objective.metric, study.objective.point))
    return items


@lru_cache(maxsize=512)
def evaluated(vehicle: Vehicle, design: Design, speed: float, lateral_acceleration: float) -> dict[str, float]:
    """`evaluate`, memoised: a solve reads the same design at the same points several times."""
    return evaluate(vehicle, design, speed, lateral_acceleration)


def metric_at(vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint) -> float:
    return evaluated(vehicle, design, point.speed or DEFAULT_SPEED, point.lateral_acceleration or 0.0)[metric]


def baseline_read(vehicle: Vehicle, design: Design, metric: str, point: OperatingPoint) -> float:
    """A metric of the baseline, or NaN where the baseline has none (e.g. beyond its limit): the
    optimiser may well find designs that do, so this is not an error; reports show it as undefined."""
    try:
        return metric_at(vehicle, design, metric, point)
    except RolldesignError:
        return math.nan


def scale_of(*candidates: float | None) -> float:
    for value in candidates:
        if value is not None and math.isfinite(value) and abs(value) > 1e-12:
            return abs(value)
    return 1.0


@dataclass(frozen=True)
class Numbers:
    """The numeric side of a study: parameter vector and bounds for the built problem."""

    p: list[float]
    lbg: list[float]
    ubg: list[float]
    start: np.ndarray
    baseline_reads: list[float]
    target_scales: list[float]
    constraint_scales: list[float]


def numbers_of(study: Study, problem: Problem) -> Numbers:
    vehicle, design = study.vehicle, study.design
    items = reads(study)
    baseline_reads = [baseline_read(vehicle, design, metric, point) for metric, point in items]
    nt = len(study.targets)
    lower = [v.lower for v in study.variables]
    upper = [v.upper for v in study.variables]
    base = [baseline_value(v.name, vehicle, design) for v in study.variables]
    start = np.clip([(b - lo) / (up - lo) for b, lo, up in zip(base, lower, upper)], 0.0, 1.0)
    c_scales = [scale_of(c.max, c.min, baseline_reads[nt + i]) for i, c in enumerate(study.constraints)]
    t_scales = [scale_of(t.value, baseline_reads[i]) for i, t in enumerate(study.targets)]
    p = problem.params.pack(
        {
            "vehicle": vehicle_values(vehicle),
            "tyre": tyre_values(vehicle),
            "baseline": design_values(design),
            "lower": lower,
            "upper": upper,
            "start": start.tolist(),
            "speed": [point.speed or DEFAULT_SPEED for _, point in items],
            "lateral_acceleration": [point.lateral_acceleration or 0.0 for _, point in items],
            "target_value": [t.value for t in study.targets],
            "target_weight": [t.weight for t in study.targets],
            "target_scale": t_scales,
            "constraint_scale": c_scales,
            "change_weight": [study.objective.change_weight],
            "objective_weight": [study.objective.weight],
            "objective_scale": [scale_of(baseline_reads[-1]) if study.objective.metric else 1.0],
        }
    )
    guard_lower, guard_upper = problem.guard_bounds()
    lbg = [(-math.inf if c.min is None else c.min / s) for c, s in zip(study.constraints, c_scales)] + guard_lower
    ubg = [(math.inf if c.max is None else c.max / s) for c, s in zip(study.constraints, c_scales)] + guard_upper
    return Numbers(p, lbg, ubg, start, baseline_reads, t_scales, c_scales)


def decode(study: Study, problem: Problem, z: np.ndarray, numbers: Numbers) -> tuple[Vehicle, Design]:
    """The car at a scaled decision vector (the study's vehicle with its varied fields, e.g. its tyres kept)."""
    vehicle_vec, design_vec = problem.car(z, numbers.p)
    vehicle = study.vehicle.replace(**dict(zip(Vehicle.field_names(), np.asarray(vehicle_vec).ravel().tolist())))
    design = Design(**dict(zip(Design.field_names(), np.asarray(design_vec).ravel().tolist())))
    return vehicle, design


def scaled(study: Study, result: Result) -> np.ndarray:
    """A result's variable values as the scaled decision vector of ``study``."""
    z = [(result.variable_value(v.name) - v.lower) / v.scale for v in study.variables]
    return np.clip(z, 0.0, 1.0)


def latin_hypercube(n_points: int, dims: int, seed: int | None) -> np.ndarray:
    """``n_points`` Latin-hypercube points in [0, 1]^dims, reproducible for a given ``seed``.

    Raises
    ------
    InputError
        A seed that is not None or a whole number >= 0.
    """
    whole_number(seed, "seed", 0, or_none=True)
    rng = np.random.default_rng(seed)
    cells = np.array([rng.permutation(n_points) for _ in range(dims)]).T
    return (cells + rng.random((n_points, dims))) / n_points


@dataclass
class Solve:
    z: np.ndarray
    objective: float
    lam_g: np.ndarray
    lam_p: np.ndarray
    lam_x: np.ndarray
    status: str
    converged: bool
    iterations: int
    time: float
    #: Which solver found ``z``: "ipopt", "sqpmethod", or "ipopt after sqpmethod (<its status>)".
    solver: str = "ipopt"


def snap(z: np.ndarray) -> np.ndarray:
    """Put scaled variables within `BOUND_SNAP` of a bound on it (IPOPT stays ~1e-9 inside bounds)."""
    return np.where(z < BOUND_SNAP, 0.0, np.where(z > 1 - BOUND_SNAP, 1.0, z))


#: The NLP solvers `optimize` offers: IPOPT, and SQP with IPOPT as its fallback.
METHODS = ("ipopt", "sqp")


def fallback(sqp: Solve, ipopt: Solve) -> Solve:
    """IPOPT's solve after a failed SQP attempt; the status, iterations and time record both."""
    ipopt.solver = f"ipopt after sqpmethod ({sqp.status})"
    ipopt.iterations += sqp.iterations
    ipopt.time += sqp.time
    return ipopt


def call_solver(solver, quiet: bool = True, **arguments) -> tuple[dict, float]:
    """One call of a built nlpsol: its outputs and wall time [s].

    Ctrl-C is held during the call (CasADi would turn it into a failed solve). ``quiet`` discards what
    the solver prints: qpOASES' messages, and CasADi's warning after a failed solve ("Failed to
    calculate multipliers"); the Result reports the failure.
    """
    with deferred_interrupt(), silenced_output() if quiet else nullcontext():
        tic = time.perf_counter()
        out = solver(**arguments)
        return out, time.perf_counter() - tic


def run_ipopt(problem: Problem, numbers: Numbers, z0: np.ndarray, verbose: bool) -> Solve:
    solver = problem.verbose_solver if verbose else problem.solver
    return _solve_of(solver, *call_solver(solver, not verbose, **_arguments(numbers, z0)))


def run_sqp(problem: Problem, numbers: Numbers, z0: np.ndarray) -> Solve:
    """One solve with `Problem.sqp_solver`."""
    solve = _solve_of(problem.sqp_solver, *call_solver(problem.sqp_solver, **_arguments(numbers, z0)))
    solve.solver = "sqpmethod"
    return solve


def _arguments(numbers: Numbers, z0: np.ndarray) -> dict:
    return {"x0": z0, "p": numbers.p, "lbx": 0.0, "ubx": 1.0, "lbg": numbers.lbg, "ubg": numbers.ubg}


def _solve_of(solver, out: dict, elapsed: float) -> Solve:
    stats = solver.stats()
    z = np.asarray(out["x"]).ravel()
    z = snap(z)
    return Solve(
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
