"""One call of an NLP solver (IPOPT or CasADi's SQP method) on a built `Problem`, as a `Solve`
record: the scaled design, objective, multipliers, status and time."""

from __future__ import annotations

import time
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from ..interrupts import deferred_interrupt
from ..output import silenced_output
from .encoding import Numbers
from .epigraph import extra_bounds, full_start
from .problem import Problem

#: Scaled variables this close to a bound are put on it (interior-point iterates stay just inside).
BOUND_SNAP = 1e-7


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


def call_solver(problem: Problem, name: str, quiet: bool = True, **arguments) -> tuple[dict, float]:
    """One call of the built nlpsol ``name`` of ``problem`` (`Problem.fast`: through its buffer, ~0.6 ms
    less per solve than converting to and from casadi.DM): its outputs and wall time [s].

    Ctrl-C is held during the call (CasADi would turn it into a failed solve). ``quiet`` discards what
    the solver prints: qpOASES' messages, and CasADi's warning after a failed solve ("Failed to
    calculate multipliers"); the Result reports the failure.
    """
    fast = problem.fast(name)
    with deferred_interrupt(), silenced_output() if quiet else nullcontext():
        tic = time.perf_counter()
        out = fast.named(**arguments)
        return out, time.perf_counter() - tic


def run_ipopt(problem: Problem, numbers: Numbers, z0: np.ndarray, verbose: bool, jit: bool = False) -> Solve:
    """One solve with `Problem.solver` (``jit``: its compiled twin where it builds)."""
    name = "verbose_solver" if verbose else "jit_solver" if jit and problem.jit_solver else "solver"
    return _solve_of(problem, name, *call_solver(problem, name, not verbose, **_arguments(problem, numbers, z0)))


def run_sqp(problem: Problem, numbers: Numbers, z0: np.ndarray, jit: bool = False) -> Solve:
    """One solve with `Problem.sqp_solver` (``jit``: its compiled twin where it builds)."""
    name = "jit_sqp_solver" if jit and problem.jit_sqp_solver else "sqp_solver"
    solve = _solve_of(problem, name, *call_solver(problem, name, **_arguments(problem, numbers, z0)))
    solve.solver = "sqpmethod"
    return solve


def _arguments(problem: Problem, numbers: Numbers, z0: np.ndarray) -> dict:
    z0, lower, upper = numbers.bounds(z0)
    extra_lower, extra_upper = extra_bounds(problem)  # (a worst-case bound)
    lbx, ubx = [*lower, *extra_lower], [*upper, *extra_upper]
    x0 = full_start(problem, z0, numbers.p)
    return {"x0": x0, "p": numbers.p, "lbx": lbx, "ubx": ubx, "lbg": numbers.lbg, "ubg": numbers.ubg}


def _solve_of(problem: Problem, name: str, out: dict, elapsed: float) -> Solve:
    try:
        stats = problem.fast(name).stats()
    except RuntimeError as exc:  # CasADi 3.8's sqpmethod can end in a state its stats cannot name
        stats = {"return_status": f"unnamed solver state ({str(exc).splitlines()[-1].strip()})", "success": False}
        stats["iter_count"] = 0  # (not known; the fallback solves again)
    z = np.asarray(out["x"]).ravel()[: len(problem.structure.variables)]  # (without a worst-case bound)
    z = snap(z)
    return Solve(
        z,
        np.asarray(out["f"]).item(),
        np.asarray(out["lam_g"]).ravel(),
        np.asarray(out["lam_p"]).ravel(),
        np.asarray(out["lam_x"]).ravel(),
        stats["return_status"],
        bool(stats["success"]),
        int(stats["iter_count"]),
        elapsed,
    )
