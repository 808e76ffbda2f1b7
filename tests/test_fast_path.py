"""The fast default of `optimize` (issue 17): SQP first (deterministic: the same answer whatever was solved
before), a re-check that evaluates only what the study reads, every metric of the Result on demand,
and the opt-in jit with its fallback."""

from __future__ import annotations

import pickle

import pytest
from conftest import DEFAULT_STUDY, STUDIES

import rolldesign as rd
from rolldesign.compute import native
from rolldesign.optimization import Target, load_study, optimize, reevaluation
from rolldesign.optimization import problem as problem_module
from rolldesign.optimization.encoding import numbers_of, structure_of


def test_the_default_is_sqp_and_independent_of_what_was_solved_before():
    study = load_study(DEFAULT_STUDY)
    first = optimize(study)
    assert first.solver == "sqpmethod" and first.success
    other = study.replace(targets=(Target("understeer_gradient", "3.5 deg/g"), *study.targets[1:]))
    optimize(other, starts=3, seed=9)  # a different history for the solver
    again = optimize(study)
    assert again.objective == first.objective and again.design == first.design  # bit for bit
    ipopt = optimize(study, method="ipopt")
    assert first.objective == pytest.approx(ipopt.objective, rel=1e-5)  # (IPOPT: within its tolerance)
    # the default study's active constraints are nonlinear 3-DOF responses (issue 13): both solvers stop
    # within their tolerances of them, so SQP is no worse than IPOPT to 1e-6, not to the last digit
    assert first.objective <= ipopt.objective * (1 + 1e-6)


def test_the_recheck_evaluates_only_the_metrics_the_study_reads(monkeypatch):
    study = load_study(DEFAULT_STUDY).replace(
        targets=(Target("understeer_gradient", "2.7 deg/g"), *load_study(DEFAULT_STUDY).targets[1:])
    )
    asked = []
    evaluate = reevaluation.evaluate

    def recording(vehicle, design, speed, lateral_acceleration, metrics=None):
        asked.append(metrics)
        return evaluate(vehicle, design, speed, lateral_acceleration, metrics=metrics)

    monkeypatch.setattr(reevaluation, "evaluate", recording)
    reevaluation.evaluated.cache_clear()
    result = optimize(study)
    reads = reevaluation.read_metrics(study)
    # the default study reads the exact 3-DOF response (issue 13), not the equivalent 2-DOF proxy
    assert set(reads) == {"understeer_gradient", "yaw_damping_ratio", "yaw_rate_overshoot", "roll_gradient"} | {
        "yaw_natural_frequency",
        "inner_wheel_load_front",
        "inner_wheel_load_rear",
    }
    assert asked and all(metrics == reads for metrics in asked)  # never every metric during the solve
    # every metric of the optimum at the report point, when read, equal to evaluate's
    after = dict(result.metrics_after)
    assert None in asked  # (now evaluated, on demand)
    want = rd.evaluate(
        result.vehicle, result.design, result.metrics_point.speed, result.metrics_point.lateral_acceleration
    )
    assert after.keys() == want.keys() and all(after[k] == want[k] or after[k] != after[k] for k in want)
    assert pickle.loads(pickle.dumps(result)).metrics_after == after  # crosses to and from worker processes


def test_jit_gives_the_uncompiled_optimum(monkeypatch, tmp_path):
    if native.compiler() is None:
        pytest.skip("no C compiler (cc / $CC) on this machine")
    monkeypatch.setattr(problem_module, "_PROBLEMS", {})
    monkeypatch.chdir(tmp_path)  # CasADi's jit writes jit_tmp*.c into the working folder: none may stay
    # a steady-state study (the default study now reads the 3-DOF response, whose jit build takes minutes)
    study = load_study(STUDIES / "understeer_and_damping.toml")
    plain, compiled = optimize(study), optimize(study, jit=True)
    problem = problem_module.problem_for(structure_of(study))
    assert problem.jit_sqp_solver is not None  # it was built and used
    assert compiled.success and compiled.solver == "sqpmethod"
    assert compiled.objective == pytest.approx(plain.objective, rel=1e-9)
    for v in study.variables:
        assert compiled.variable_value(v.name) == pytest.approx(plain.variable_value(v.name), rel=1e-7, abs=1e-10)
    assert numbers_of(study, problem).p  # (the same parameter vector for both)
    assert list(tmp_path.iterdir()) == []


def test_without_compilation_jit_falls_back_with_one_line(monkeypatch, capsys):
    monkeypatch.setattr(problem_module, "_PROBLEMS", {})
    monkeypatch.setattr(native, "_NOTED", set())
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "0")
    study = load_study(DEFAULT_STUDY)
    result = optimize(study, jit=True)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "jit:" in err and "uncompiled" in err
    plain = optimize(study)
    assert result.objective == plain.objective and result.design == plain.design


def test_reads_at_one_operating_point_share_one_graph_and_give_the_same_nlp():
    """Reads at the same (speed, lateral acceleration, load case) use one parameter and one graph (the
    default study's three exact-model reads at 100 km/h: one modal factorisation, not three); the NLP
    and its Jacobian are those of the NLP with a graph per read, at random designs."""
    import dataclasses

    import casadi as ca
    import numpy as np

    from rolldesign.optimization.case_reads import expanded

    study = expanded(load_study(DEFAULT_STUDY))
    structure = structure_of(study)
    # understeer, yaw damping, overshoot, roll gradient, yaw frequency at 100 km/h; inner wheel loads at 0.8 g
    assert structure.shared_points == (0, 0, 0, 0, 0, 5, 5)
    shared = problem_module.Problem(structure)
    separate = problem_module.Problem(dataclasses.replace(structure, shared_points=()))
    numbers = numbers_of(study, shared)
    z = np.random.default_rng(3).uniform(0, 1, (len(study.variables), 20))

    def values(problem):
        fg = ca.vertcat(problem.f, problem.g)
        function = ca.Function("fg", [problem.z, problem.params.vector], [fg, ca.jacobian(fg, problem.z)])
        out = function.map(z.shape[1])(z, numbers.p)
        return [np.asarray(x) for x in out]

    for a, b in zip(values(shared), values(separate)):
        assert np.isfinite(a).mean() > 0.9
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)
    assert shared.g.numel() == separate.g.numel()
    nodes = [ca.Function("g", [p.z, p.params.vector], [p.g]).n_instructions() for p in (shared, separate)]
    assert nodes[0] < 0.8 * nodes[1]  # (measured 20,055 against 28,805: two modal factorisations fewer)


def test_a_jit_too_long_to_build_is_skipped_with_one_line_unless_forced(monkeypatch, capsys, tmp_path):
    """A jit whose build is expected to take longer than `JIT_LIMIT` (the exact-model studies: ~200 s)
    is not built: one line says so and the solve is the uncompiled one; ROLLDESIGN_COMPILE=1 builds it."""
    from rolldesign.optimization import solver_builds

    if native.compiler() is None:
        pytest.skip("no C compiler (cc / $CC) on this machine")
    monkeypatch.setattr(problem_module, "_PROBLEMS", {})
    monkeypatch.setattr(native, "_NOTED", set())
    monkeypatch.chdir(tmp_path)
    study = load_study(STUDIES / "understeer_and_damping.toml")
    plain = optimize(study)
    problem = problem_module.problem_for(structure_of(study))
    size = solver_builds.nlp_instructions(problem.sqp_solver)
    assert 1000 < size < 20_000  # a steady-state NLP: ~1 s to build
    expected = solver_builds.JIT_SECONDS[0] + solver_builds.JIT_SECONDS[1] * size
    monkeypatch.setattr(solver_builds, "JIT_LIMIT", expected / 2)  # as if it were a long build
    skipped = optimize(study, jit=True)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "jit:" in err and f"{size:,} instructions" in err and "uncompiled" in err
    assert problem.jit_sqp_solver is None
    assert skipped.objective == plain.objective and skipped.design == plain.design  # the same solver ran
    monkeypatch.setattr(problem_module, "_PROBLEMS", {})
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "1")
    forced = optimize(study, jit=True)
    assert problem_module.problem_for(structure_of(study)).jit_sqp_solver is not None
    assert forced.objective == pytest.approx(plain.objective, rel=1e-9)
