"""The opt-in SQP fast path: the same answers as IPOPT, IPOPT wherever SQP fails, no banner on stdout."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import DEFAULT_STUDY, STUDIES

from rolldesign.optimization import load_study, optimize
from rolldesign.optimization import problem as problem_module

DEFAULT = DEFAULT_STUDY


@pytest.mark.parametrize(
    "path", [DEFAULT, STUDIES / "understeer_and_damping.toml", STUDIES / "transient_roll_damping.toml"]
)
def test_sqp_answers_as_ipopt_does(path):
    study = load_study(path)
    ipopt, sqp = optimize(study, method="ipopt"), optimize(study, method="sqp")
    assert ipopt.success and sqp.success
    assert sqp.solver == "sqpmethod" and ipopt.solver == "ipopt"
    assert sqp.objective == pytest.approx(ipopt.objective, rel=1e-5)
    assert sqp.objective <= ipopt.objective * (1 + 1e-6)  # never a worse optimum on these
    assert sqp.iterations <= 25
    for name in study.variables:
        assert sqp.variable_value(name.name) == pytest.approx(ipopt.variable_value(name.name), rel=1e-4, abs=1e-6)
    # post-optimal sensitivities come from the SQP multipliers just as well
    # (IPOPT, an interior-point method, also lists bounds with multipliers of ~1e-9; SQP's are 0)
    by_name = {r.requirement: r for r in ipopt.requirement_sensitivities}
    assert sqp.requirement_sensitivities
    for r in sqp.requirement_sensitivities:
        assert r.derivative == pytest.approx(by_name[r.requirement].derivative, rel=2e-3, abs=1e-9)
    largest = max(abs(r.per_percent) for r in ipopt.requirement_sensitivities)
    listed = {r.requirement for r in sqp.requirement_sensitivities}
    assert all(abs(r.per_percent) < 1e-3 * largest for name, r in by_name.items() if name not in listed)


def test_where_sqp_fails_ipopt_answers(monkeypatch):
    # SQP held to 2 iterations (in a fresh solver cache), so that it runs out of them on this study
    options = problem_module.Problem.sqp_options
    monkeypatch.setattr(problem_module.Problem, "sqp_options", lambda self: {**options(self), "max_iter": 2})
    monkeypatch.setattr(problem_module, "_PROBLEMS", {})
    study = load_study(STUDIES / "roll_balance_tyres.toml")  # load-sensitive tyres
    ipopt, sqp = optimize(study, method="ipopt"), optimize(study, method="sqp")
    assert sqp.solver.startswith("ipopt after sqpmethod (") and sqp.success
    assert sqp.objective == ipopt.objective and sqp.design == ipopt.design
    conflict = load_study(STUDIES / "infeasible_roll_versus_understeer.toml")
    a, b = optimize(conflict, method="ipopt"), optimize(conflict, method="sqp")
    assert not a.success and not b.success and b.solver.startswith("ipopt after sqpmethod")
    assert b.message == a.message and b.design == a.design


def test_cli_sqp_prints_clean_json():
    out = subprocess.run(
        [sys.executable, "-m", "rolldesign.cli", "optimize", "--method", "sqp", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)  # qpOASES' banner would break this
    assert data["solver"] == "sqpmethod" and data["success"]
    assert out.stderr == ""
