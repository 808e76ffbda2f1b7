"""Benchmark: building and re-solving the 8-variable default study, IPOPT (exact derivatives, built
once) against scipy SLSQP with finite-difference gradients on the identical NLP, in one process.

Run: python benchmarks/resolve.py [--solves N]
Goals (issue 7): median re-solve <= 5 ms and >= 10x faster than SLSQP-FD.
"""

from __future__ import annotations

import statistics
import time

import casadi as ca
import numpy as np
from _common import EQUIVALENT_STUDY, main
from scipy.optimize import minimize

from rolldesign.optimization import Target, load_study, optimize
from rolldesign.optimization.encoding import numbers_of, structure_of
from rolldesign.optimization.problem import Problem, problem_for


def _slsqp(problem, g_fn, numbers):
    """scipy SLSQP on the same objective, constraints and bounds; gradients by finite differences."""
    p, lbg, ubg = numbers.p, np.array(numbers.lbg), np.array(numbers.ubg)
    low, high = np.isfinite(lbg), np.isfinite(ubg)

    def g(z):
        return np.asarray(g_fn(z, p)).ravel()

    constraints = [
        {"type": "ineq", "fun": lambda z: (g(z) - lbg)[low]},
        {"type": "ineq", "fun": lambda z: (ubg - g(z))[high]},
    ]
    return minimize(
        lambda z: float(problem.objective(z, p)),
        numbers.start,
        method="SLSQP",
        bounds=[(0, 1)] * len(numbers.start),
        constraints=constraints,
        options={"maxiter": 500, "ftol": 1e-12},
    )


def run(solves: int = 100) -> dict:
    study = load_study(EQUIVALENT_STUDY)
    assert len(study.variables) == 8
    requested = np.linspace(2.0, 3.0, solves)  # understeer targets [deg/g], re-solved in turn
    studies = [
        study.replace(targets=(Target("understeer_gradient", f"{u} deg/g"), *study.targets[1:])) for u in requested
    ]
    tic = time.perf_counter()
    assert Problem(structure_of(study)).solver is not None  # a fresh build: symbolic NLP + IPOPT instance
    build = time.perf_counter() - tic
    optimize(studies[0], method="ipopt")  # the cached build every later solve reuses (not timed)

    solver_times, full_times, iterations, objectives = [], [], [], []
    for s in studies:
        tic = time.perf_counter()
        result = optimize(s, method="ipopt")
        full_times.append(time.perf_counter() - tic)
        solver_times.append(result.solve_time)
        iterations.append(result.iterations)
        objectives.append(result.objective)  # the IPOPT answers the other methods are compared with
        assert result.success, result.message

    sqp_times, sqp_agreement, sqp_solvers = [], [], set()
    optimize(studies[0], method="sqp")  # build the SQP solver once (not timed)
    for s, ipopt in zip(studies, objectives):
        result = optimize(s, method="sqp")
        sqp_times.append(result.solve_time)
        sqp_solvers.add(result.solver)
        assert result.success, result.message
        sqp_agreement.append(abs(result.objective - ipopt) / max(1e-12, abs(result.objective)))

    problem = problem_for(structure_of(study))
    g_fn = ca.Function("g", [problem.z, problem.params.vector], [problem.g])
    slsqp, agreement = [], []
    step = max(1, solves // 20)
    for s, ipopt in zip(studies[::step], objectives[::step]):
        numbers = numbers_of(s, problem)
        tic = time.perf_counter()
        out = _slsqp(problem, g_fn, numbers)
        slsqp.append(time.perf_counter() - tic)
        agreement.append(abs(out.fun - ipopt) / max(1e-12, abs(out.fun)))
    median_solver, median_full, median_slsqp = (statistics.median(x) for x in (solver_times, full_times, slsqp))
    return {
        "variables": len(study.variables),
        "build_seconds": build,
        "resolves": len(studies),
        "median_resolve_ms": median_solver * 1e3,
        "median_optimize_ms": median_full * 1e3,
        "median_iterations": statistics.median(iterations),
        "slsqp_fd_median_ms": median_slsqp * 1e3,
        "speedup_over_slsqp_fd": median_slsqp / median_solver,
        "speedup_over_slsqp_fd_full_optimize": median_slsqp / median_full,
        "objective_agreement_median_relative": statistics.median(agreement),
        "sqp_median_resolve_ms": statistics.median(sqp_times) * 1e3,
        "sqp_speedup_over_ipopt": median_solver / statistics.median(sqp_times),
        "sqp_objective_agreement_max_relative": max(sqp_agreement),
        "sqp_solvers_used": sorted(sqp_solvers),
    }


def report(r: dict) -> str:
    return "\n".join(
        [
            f"re-solve: {r['variables']}-variable default study, {r['resolves']} targets re-solved in one process",
            f"  build (symbolic NLP + IPOPT)         {r['build_seconds'] * 1e3:8.1f} ms   (once per study structure)",
            f"  IPOPT solve, median                  {r['median_resolve_ms']:8.2f} ms   (goal <= 5 ms; "
            f"{r['median_iterations']:.0f} iterations)",
            f"  optimize() incl. re-evaluation       {r['median_optimize_ms']:8.2f} ms",
            f"  scipy SLSQP, finite differences      {r['slsqp_fd_median_ms']:8.2f} ms",
            f"  speed-up over SLSQP-FD               {r['speedup_over_slsqp_fd']:8.1f} x    (goal >= 10x; "
            f"{r['speedup_over_slsqp_fd_full_optimize']:.1f}x counting the whole optimize())",
            f"  objectives agree to (median, relative) {r['objective_agreement_median_relative']:.1e}",
            f"  method='sqp' (the default), median   {r['sqp_median_resolve_ms']:8.2f} ms   "
            f"({r['sqp_speedup_over_ipopt']:.1f}x IPOPT; objectives within "
            f"{r['sqp_objective_agreement_max_relative']:.1e}"
            f"; answered by {', '.join(r['sqp_solvers_used'])})",
        ]
    )


if __name__ == "__main__":
    main(__doc__, run, report, solves=100)
