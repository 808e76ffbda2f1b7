"""Benchmark: re-solving the 8-variable default study, IPOPT (exact derivatives, built once) against
scipy SLSQP with finite-difference gradients on the identical NLP, side by side in one process.

Run: python benchmarks/optimize_resolve.py [--solves N]
Prints the median time per solve and the ratio; the issue asks for a median <= 5 ms and >= 10x.
"""

from __future__ import annotations

import argparse
import statistics
import time
from importlib.resources import files

import casadi as ca
import numpy as np
from scipy.optimize import minimize

from rolldesign.optimize import Target, load_study, optimize
from rolldesign.optimize.numbers import numbers_of, structure_of
from rolldesign.optimize.problem import problem_for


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solves", type=int, default=100)
    args = parser.parse_args()

    study = load_study(files("rolldesign") / "examples" / "default_study.toml")
    assert len(study.variables) == 8
    requested = np.linspace(2.0, 3.0, args.solves)  # understeer targets [deg/g], re-solved in turn
    studies = [
        study.replace(targets=(Target("understeer_gradient", f"{u} deg/g"), *study.targets[1:])) for u in requested
    ]
    optimize(studies[0])  # build once (not timed: every later solve reuses it)

    ipopt_solver, full = [], []
    for s in studies:
        tic = time.perf_counter()
        result = optimize(s)
        full.append(time.perf_counter() - tic)
        ipopt_solver.append(result.solve_time)
        assert result.success, result.message

    problem = problem_for(structure_of(study))
    g_fn = ca.Function("g", [problem.z, problem.params.vector], [problem.g])
    slsqp, agreement = [], []
    for s in studies[:: max(1, args.solves // 20)]:
        numbers = numbers_of(s, problem)
        tic = time.perf_counter()
        out = _slsqp(problem, g_fn, numbers)
        slsqp.append(time.perf_counter() - tic)
        agreement.append(abs(out.fun - optimize(s).objective) / max(1e-12, abs(out.fun)))

    median_ipopt, median_full, median_slsqp = (statistics.median(x) * 1e3 for x in (ipopt_solver, full, slsqp))
    print(f"8-variable default study, {len(studies)} re-solves (IPOPT) / {len(slsqp)} (SLSQP), same process")
    print(f"  IPOPT solver call, median          {median_ipopt:7.2f} ms   (target <= 5 ms)")
    print(f"  rolldesign.optimize() incl. checks {median_full:7.2f} ms")
    print(f"  scipy SLSQP, finite differences    {median_slsqp:7.2f} ms")
    print(f"  ratio SLSQP / IPOPT solve          {median_slsqp / median_ipopt:7.1f} x   (target >= 10x)")
    print(f"  ratio SLSQP / optimize()           {median_slsqp / median_full:7.1f} x")
    print(f"  objective agreement SLSQP vs IPOPT, median relative difference {statistics.median(agreement):.1e}")


if __name__ == "__main__":
    main()
