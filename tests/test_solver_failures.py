"""IPOPT failures are reported with IPOPT's status, success = false and the design marked NOT optimal."""

from __future__ import annotations

import json

import pytest
from conftest import DEFAULT_STUDY, STUDIES, oversteering_textbook_car

import rolldesign as rd
from rolldesign.cli import main
from rolldesign.optimization import load_study, optimize
from rolldesign.optimization import problem as problem_module

DEFAULT = DEFAULT_STUDY
INFEASIBLE = STUDIES / "infeasible_roll_versus_understeer.toml"


@pytest.fixture
def two_iterations(monkeypatch):
    """IPOPT stopped after 2 iterations (a real Maximum_Iterations_Exceeded), in a fresh solver cache."""
    options = problem_module.Problem.options
    monkeypatch.setattr(problem_module.Problem, "options", lambda self, v: {**options(self, v), "ipopt.max_iter": 2})
    monkeypatch.setattr(problem_module, "_PROBLEMS", {})


def test_not_converged_is_reported_as_the_last_iterate_not_an_optimum(two_iterations):
    result = optimize(load_study(DEFAULT), method="ipopt")  # IPOPT's own report (SQP would not stop at 2)
    assert not result.success
    assert result.status == "Maximum_Iterations_Exceeded" and result.iterations == 2
    assert result.design_status == "not optimal: IPOPT's last iterate (IPOPT stopped: Maximum_Iterations_Exceeded)"
    # the iterate meets the constraints: say so, not "the least-violation problem does not solve"
    assert result.message.startswith("IPOPT did not converge (Maximum_Iterations_Exceeded)")
    assert "NOT an optimum" in result.message
    assert all(c.margin >= 0 for c in result.constraints)
    assert not any(c.active and c.margin > 0 for c in result.constraints)  # no multipliers from an iterate
    assert result.requirement_sensitivities == ()
    report = result.report()
    assert report.splitlines()[0].startswith("NOT SOLVED: the design below is NOT OPTIMAL (IPOPT: Maximum_Iter")
    assert "Design (NOT OPTIMAL: IPOPT's last iterate" in report
    data = result.to_dict()
    assert (data["success"], data["optimal"], data["status"]) == (False, False, "Maximum_Iterations_Exceeded")
    assert data["design_status"].startswith("not optimal")


def test_cli_exits_1_and_marks_the_json(two_iterations, capsys):
    assert main(["optimize", "--method", "ipopt", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["success"] is False and data["optimal"] is False
    assert data["status"] == "Maximum_Iterations_Exceeded"
    assert set(data["design"]) == set(rd.Design.field_names())  # the iterate is still shown, in full


def test_infeasible_study_is_not_optimal_and_exits_1(capsys):
    assert main(["optimize", str(INFEASIBLE), "--method", "ipopt", "--json"]) == 1  # IPOPT's status and report
    data = json.loads(capsys.readouterr().out)
    assert (data["success"], data["optimal"]) == (False, False)
    assert data["status"] == "Infeasible_Problem_Detected"
    assert data["design_status"] == "not optimal: the least-violation design (the constraints conflict)"
    assert [c["metric"] for c in data["conflicts"]] == ["understeer_gradient"]
    assert main(["optimize", str(INFEASIBLE), "--method", "ipopt"]) == 1
    report = capsys.readouterr().out
    assert "NOT SOLVED: the design below is NOT OPTIMAL (IPOPT: Infeasible_Problem_Detected" in report
    assert "Design (NOT OPTIMAL: the least-violation design" in report


def test_a_solved_study_is_optimal(capsys):
    assert main(["optimize", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["success"], data["optimal"], data["design_status"]) == (True, True, "optimal")


def test_nan_at_the_starting_point_is_reported_as_such(capfd):
    from rolldesign.optimization import Study, Target, Variable

    # an oversteering car read above its critical speed: natural_frequency is undefined at the start
    vehicle, design = oversteering_textbook_car()
    critical = rd.evaluate(vehicle, design, 10.0)["critical_speed"]
    study = Study(
        vehicle,
        design,
        variables=(Variable("roll_steer_rear", -0.01, 0.01),),
        targets=(Target("natural_frequency", "1 Hz", speed=1.5 * critical),),
    )
    result = optimize(study, method="ipopt")  # IPOPT's status and message (SQP's first try adds iterations)
    assert not result.success and result.status == "Invalid_Number_Detected" and result.iterations == 0
    assert result.message.startswith("IPOPT stopped at the starting point (Invalid_Number_Detected)")
    assert "NOT an optimum" in result.message and "P'^2 <= 0" in result.message
    assert result.design_status.startswith("not optimal")
    assert result.to_dict()["targets"][0]["achieved"] is None  # undefined, not a number
    assert capfd.readouterr().err == ""  # CasADi's "Failed to calculate multipliers" warning is not shown
