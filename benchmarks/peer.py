"""Benchmark: the default study's `optimize()` against what a user would write by hand.

Run: python benchmarks/peer.py [--solves N]
The peer: the same NLP (objective, constraints, guards, bounds) written in plain Python formulas of the
same metrics (docs/theory.md sections 2-7; no CasADi) and solved with ``scipy.optimize.minimize(method=
"SLSQP")`` with finite-difference gradients. Its numbers (target values and scales, bounds) are read
from the study once, outside the timing. It checks itself: its constraint vector at the baseline equals
rolldesign's to 1e-12 (asserted) and the agreement of its optima with ours is reported.
Goal (issue 17): the default `optimize()` >= 10x faster than the peer, <= 0.6 ms median.
"""

from __future__ import annotations

import math
import statistics
import time

import casadi as ca
import numpy as np
from _common import DEFAULT_STUDY, EQUIVALENT_STUDY, main, median_time
from scipy.optimize import minimize

import rolldesign as rd
from rolldesign.optimization import Target, load_study, optimize
from rolldesign.optimization.case_reads import expanded
from rolldesign.optimization.encoding import numbers_of, structure_of
from rolldesign.optimization.problem import problem_for

STUDY = EQUIVALENT_STUDY


class HandWritten:
    """The default study's NLP in plain Python (math on floats): ``objective(z)`` and ``constraints(z)``
    in the order of rolldesign's (constraints, then the roll and the two yaw-mode guards)."""

    def __init__(self, study: rd.Study, numbers):
        v = study.vehicle
        self.v, self.base = v, study.design
        self.lower = np.array([x.lower for x in study.variables])
        self.upper = np.array([x.upper for x in study.variables])
        self.names = [x.name for x in study.variables]
        assert self.names == [
            "roll_stiffness_split",
            "roll_stiffness_total",
            "roll_centre_height_front",
            "roll_centre_height_rear",
            "camber_rate_front",
            "camber_rate_rear",
            "roll_steer_front",
            "roll_steer_rear",
        ]
        self.start = np.asarray(numbers.start)
        self.targets = [(t.value, t.weight, s) for t, s in zip(study.targets, numbers.target_scales)]
        self.constraint_scales = numbers.constraint_scales
        self.change_weight = study.objective.change_weight
        self.speed = study.targets[1].point.speed  # damping ratio and natural frequency: 100 km/h
        self.a_y = study.constraints[2].point.lateral_acceleration  # inner wheel loads: 0.8 g
        self._z, self._values = None, None

    def _metrics(self, z):
        if self._z is not None and np.array_equal(z, self._z):
            return self._values
        v = self.v  # (the Vehicle's fields are plain floats)
        split, total, hf, hr, gf, gr, sf, sr = (lo + (up - lo) * x for lo, up, x in zip(self.lower, self.upper, z))
        kpf, kpr = total * split, total * (1 - split)
        m, ms, g, lf, lr, inertia = (
            v.mass,
            v.sprung_mass,
            v.gravity,
            v.cg_to_front_axle,
            v.cg_to_rear_axle,
            v.yaw_inertia,
        )
        l = lf + lr
        ef = 1 / (1 + v.compliance_steer_front * v.cornering_stiffness_front)
        er = 1 / (1 + v.compliance_steer_rear * v.cornering_stiffness_rear)
        kf, kr = ef * v.cornering_stiffness_front, er * v.cornering_stiffness_rear
        kcf, kcr = ef * v.camber_stiffness_front, er * v.camber_stiffness_rear
        hs = v.cg_height - (hf * lr + hr * lf) / l  # roll arm (section 2)
        kphi = kpf + kpr
        keff = kphi - ms * g * hs
        roll_gradient = ms * hs / keff
        wf = ms / v.track_front * (kpf * hs / keff + lr * hf / l)  # load transfer (section 4)
        wr = ms / v.track_rear * (kpr * hs / keff + lf * hr / l)
        inner_f = m * g * lr / (2 * l) - wf * self.a_y
        inner_r = m * g * lf / (2 * l) - wr * self.a_y
        a = -m / (2 * l**2) * (lf * kf - lr * kr) / (kf * kr)  # stability factor (section 6)
        bf = ms * hs * (kcf / kf * gf - sf) / (lf * keff)
        br = ms * hs * (sr - kcr / kr * gr) / (lr * keff)
        understeer = (a + (lf * bf + lr * br) / l) * l
        V = self.speed
        lfe, lre = lf * (1 + bf * V**2), lr * (1 + br * V**2)  # equivalent 2-DOF car (section 7)
        p2 = 4 * kf * kr * l * (lfe + lre) / (m * inertia * V**2) - 2 * (lf * kf - lr * kr) / inertia
        damping = 2 * (kf + kr) / (m * V) + 2 * (lf * lfe * kf + lr * lre * kr) / (inertia * V)
        wn = math.sqrt(p2) if p2 > 0 else math.nan
        zeta = damping / (2 * wn)
        f = sum(w * ((x - value) / s) ** 2 for (value, w, s), x in zip(self.targets, (understeer, zeta)))
        f += self.change_weight * float(np.dot(z - self.start, z - self.start))
        cs = self.constraint_scales
        g_vec = np.array([roll_gradient / cs[0], wn / cs[1], inner_f / cs[2], inner_r / cs[3], keff / kphi, p2, p2])
        self._z, self._values = z.copy(), (f, g_vec)
        return self._values

    def objective(self, z) -> float:
        return self._metrics(z)[0]

    def constraints(self, z) -> np.ndarray:
        return self._metrics(z)[1]

    def solve(self, lbg, ubg):
        lbg, ubg = np.asarray(lbg), np.asarray(ubg)
        low, high = np.isfinite(lbg), np.isfinite(ubg)

        def margins(z):  # one constraint function (one finite-difference Jacobian per iteration)
            g = self.constraints(z)
            return np.concatenate([(g - lbg)[low], (ubg - g)[high]])

        constraints = [{"type": "ineq", "fun": margins}]
        return minimize(
            self.objective,
            self.start,
            method="SLSQP",
            bounds=[(0, 1)] * len(self.start),
            constraints=constraints,
            options={"maxiter": 500, "ftol": 1e-12},
        )


def studies(solves: int) -> list[rd.Study]:
    """The default study with its understeer target moved across 2-3 deg/g (re-solves, as in resolve.py)."""
    study = load_study(STUDY)
    return [
        study.replace(targets=(Target("understeer_gradient", f"{u} deg/g"), *study.targets[1:]))
        for u in np.linspace(2.0, 3.0, solves)
    ]


def run(solves: int = 60) -> dict:
    cases = studies(solves)
    problem = problem_for(structure_of(cases[0]))
    numbers = numbers_of(cases[0], problem)
    peer = HandWritten(cases[0], numbers)
    g_fn = ca.Function("g", [problem.z, problem.params.vector], [problem.g])
    ours_g = np.asarray(g_fn(numbers.start, numbers.p)).ravel()
    np.testing.assert_allclose(peer.constraints(numbers.start), ours_g, rtol=1e-12)  # the peer is the same NLP
    optimize(cases[0])  # build once (not timed)
    ours_times, solver_times, peer_times, agreement, solvers = [], [], [], [], set()
    for study in cases:  # interleaved, so that a slower stretch of the (shared) machine hits both alike
        tic = time.perf_counter()
        result = optimize(study)
        ours_times.append(time.perf_counter() - tic)
        solver_times.append(result.solve_time)
        assert result.success, result.message
        solvers.add(result.solver)
        n = numbers_of(study, problem)
        hand = HandWritten(study, n)
        tic = time.perf_counter()
        out = hand.solve(n.lbg, n.ubg)
        peer_times.append(time.perf_counter() - tic)
        agreement.append(abs(out.fun - result.objective) / max(1e-12, abs(result.objective)))
    optimize(cases[0], jit=True)  # build the compiled NLP functions once (not timed)
    jit_times = []
    for study in cases:
        tic = time.perf_counter()
        optimize(study, jit=True)
        jit_times.append(time.perf_counter() - tic)
    exact = exact_default_study()
    ours, theirs = statistics.median(ours_times), statistics.median(peer_times)
    solver = statistics.median(solver_times)
    # one evaluate() of the optimum on every metric, against only the metrics the study reads
    study, design = cases[0], result.design
    read = sorted({t.metric for t in study.targets} | {c.metric for c in study.constraints})
    t_all, _ = median_time(lambda: rd.evaluate(study.vehicle, design, 27.8, 0.0), 200)
    t_read, _ = median_time(lambda: rd.evaluate(study.vehicle, design, 27.8, 0.0, metrics=read), 200)
    return {
        "solves": solves,
        "optimize_median_ms": ours * 1e3,
        "solver_call_median_ms": solver * 1e3,
        "around_the_solver_median_ms": (ours - solver) * 1e3,
        "around_the_solver_share": (ours - solver) / ours,
        "evaluate_all_metrics_ms": t_all * 1e3,
        "evaluate_read_metrics_ms": t_read * 1e3,
        "slsqp_peer_median_ms": theirs * 1e3,
        "jit_optimize_median_ms": statistics.median(jit_times) * 1e3,
        "speedup_over_peer": theirs / ours,
        "objective_agreement_max_relative": max(agreement),
        "solvers_used": sorted(solvers),
        **exact,
    }


def exact_default_study(solves: int = 5) -> dict:
    """The bundled default study (the exact 3-DOF response since issue 13): its first optimize() (the
    symbolic build of the step-response graph and its solver) and the median of re-solves with the
    understeer target moved across 2.1-2.3 deg/g. No peer: a hand-written script of the global step
    peaks with a proven tail is not what a user writes."""
    study = load_study(DEFAULT_STUDY)
    tic = time.perf_counter()
    optimize(study)
    first = time.perf_counter() - tic
    times, solvers = [], set()
    for u in np.linspace(2.1, 2.3, solves):
        tic = time.perf_counter()
        result = optimize(study.replace(targets=(Target("understeer_gradient", f"{u} deg/g"),)))
        times.append(time.perf_counter() - tic)
        assert result.success, result.message
        solvers.add(result.solver)
    problem = problem_for(structure_of(expanded(study)))
    return {
        "exact_default_hessian_instructions": problem.sqp_solver.get_function("nlp_hess_l").n_instructions(),
        "exact_default_first_optimize_s": first,
        "exact_default_optimize_median_ms": statistics.median(times) * 1e3,
        "exact_default_solvers_used": sorted(solvers),
    }


def report(r: dict) -> str:
    return "\n".join(
        [
            f"the benchmark NLP (the former default study, equivalent 2-DOF model), {r['solves']} re-solves: "
            "optimize() against a hand-written SLSQP peer",
            f"  rolldesign optimize(), median        {r['optimize_median_ms']:8.2f} ms   (goal <= 0.6 ms; "
            f"answered by {', '.join(r['solvers_used'])})",
            f"  of which the solver call             {r['solver_call_median_ms']:8.2f} ms   (Python around it: "
            f"{r['around_the_solver_share']:.0%})",
            f"  one evaluate(): every metric {r['evaluate_all_metrics_ms']:.3f} ms, the study's "
            f"{r['evaluate_read_metrics_ms']:.3f} ms",
            f"  optimize(jit=True), median           {r['jit_optimize_median_ms']:8.2f} ms",
            f"  plain-Python formulas + SLSQP (FD)   {r['slsqp_peer_median_ms']:8.2f} ms",
            f"  speed-up over the peer               {r['speedup_over_peer']:8.1f} x    (goal >= 10x; "
            f"objectives agree to {r['objective_agreement_max_relative']:.1e})",
            f"the bundled default study (exact 3-DOF step response): first optimize() "
            f"{r['exact_default_first_optimize_s']:.1f} s (builds), then "
            f"{r['exact_default_optimize_median_ms']:.0f} ms median ({', '.join(r['exact_default_solvers_used'])})",
        ]
    )


if __name__ == "__main__":
    main(__doc__, run, report, solves=60)
