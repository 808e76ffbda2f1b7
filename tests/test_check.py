"""Requirement checks (issue 14): `rolldesign.check`, `rolldesign check` exit codes, tolerances, the
pytest helper and the example requirement-test file in studies/."""

from __future__ import annotations

import importlib.util
import json
import math

import pytest
from conftest import SEDAN, STUDIES

import rolldesign as rd
from rolldesign.car.payload import PointMass, laden
from rolldesign.cli import main
from rolldesign.optimization import load_study, optimize
from rolldesign.units import convert

SHEET = STUDIES / "sedan_requirements.toml"
SIGNED_OFF = STUDIES / "sedan_signed_off.toml"


def test_check_rows_are_evaluated_per_case_independently():
    check = rd.check(SHEET, SIGNED_OFF)
    assert check.passed and not check.failures
    vehicle, _ = rd.load(SEDAN)
    _, design = rd.load(SIGNED_OFF)
    cars = {"driver": vehicle, "laden": laden(vehicle, rd.load(SEDAN)[1], [PointMass(350.0, 2.9, 0.6)])}
    assert len(check.rows) == 8  # 2 targets (driver) + roll max in 2 cases + 2 single-case + wheel load in 2
    for row in check.rows:
        at = {"speed": row.speed or 100 / 3.6, "lateral_acceleration": row.lateral_acceleration or 0.0}
        assert row.achieved == rd.evaluate(cars[row.case], design, **at)[row.metric]
        if row.kind == "target":
            assert row.margin == pytest.approx(row.tolerance - abs(row.achieved - row.requested), abs=1e-15)
        else:
            bounds = [row.achieved - row.min if row.min is not None else math.inf]
            bounds.append(row.max - row.achieved if row.max is not None else math.inf)
            assert row.margin == pytest.approx(min(bounds), abs=1e-15)
    tolerances = {row.metric: row.tolerance for row in check.rows if row.kind == "target"}
    assert tolerances["understeer_gradient"] == pytest.approx(convert(0.3, "deg/g", "rad/(m/s**2)"), rel=1e-12)
    assert tolerances["damping_ratio"] == pytest.approx(0.075, rel=1e-12)  # "10 %" of 0.75
    data = json.loads(json.dumps(check.to_dict()))
    assert data["passed"] and data["failures"] == 0 and len(data["requirements"]) == 8


def test_the_baseline_fails_laden_and_says_so():
    check = rd.check(SHEET)
    assert not check.passed
    assert [(row.metric, row.case) for row in check.failures] == [("roll_gradient", "laden")]
    failed = check.failures[0]
    assert failed.margin == pytest.approx(convert(4.6, "deg/g", "rad/(m/s**2)") - failed.achieved, rel=1e-12)
    assert "FAILED: 1 of 8 fail" in check.table() and "FAIL" in check.table()


def test_the_default_tolerance_is_five_percent_and_a_zero_target_needs_an_absolute_one():
    study = load_study(SHEET)
    target = rd.Target("roll_gradient", "3.6 deg/g", cases=("driver",))
    check = rd.check(study.replace(targets=(target,), constraints=()))
    assert check.rows[0].tolerance == pytest.approx(0.05 * target.value, rel=1e-12)
    assert check.rows[0].passed  # 3.66 deg/g is within 5 % of 3.6
    zero = rd.Target("understeer_gradient", 0.0, cases=("laden",))
    with pytest.raises(rd.InputError, match=r"a tolerance in % of 0 .* is 0: give an absolute tolerance"):
        rd.check(study.replace(targets=(zero,), constraints=()))
    absolute = rd.Target("understeer_gradient", 0.0, cases=("laden",), tolerance="0.1 deg/g")
    assert rd.check(study.replace(targets=(absolute,), constraints=())).passed  # laden: 0.07 deg/g
    for bad, message in ((-1, "expected a tolerance >= 0"), ("x %", "expected a percentage"), ("2 kg", "wrong unit")):
        with pytest.raises(rd.InputError, match=message):
            rd.Target("understeer_gradient", 0.0, tolerance=bad)


def test_a_design_optimize_returns_passes_its_own_check(tmp_path):
    study = load_study(STUDIES / "laden_and_driver.toml")
    result = optimize(study)
    assert result.success
    assert rd.check(study, result).passed  # constraints on their bounds pass within 1e-6 of their scale
    assert not rd.check(study).passed


def test_check_exit_codes(tmp_path, capsys):
    assert main(["check", str(SHEET), "--design", str(SIGNED_OFF)]) == 0
    assert "PASSED" in capsys.readouterr().out
    assert main(["check", str(SHEET)]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "laden" in out
    assert main(["check", str(SHEET), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["passed"] is False
    assert main(["check", str(tmp_path / "missing.toml")]) == 2
    assert "no such file" in capsys.readouterr().err
    bad = tmp_path / "design.toml"
    bad.write_text("[design]\nroll_stiffness_front = -1\n")
    assert main(["check", str(SHEET), "--design", str(bad)]) == 2
    assert "roll_stiffness_front = -1: expected a value >= 0" in capsys.readouterr().err


def test_the_example_requirement_tests_in_studies_run_and_pass():
    spec = importlib.util.spec_from_file_location("sedan_requirements", STUDIES / "test_sedan_requirements.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    tests = [getattr(module, name) for name in dir(module) if name.startswith("test_")]
    assert len(tests) == 2
    for test in tests:
        test()


def test_assert_requirements_fails_with_the_table():
    from rolldesign.testing import assert_requirements

    with pytest.raises(AssertionError) as caught:
        assert_requirements(SHEET)
    text = str(caught.value)
    assert text.startswith("requirements fail: roll_gradient (laden)")
    assert "sedan_requirements: FAILED" in text and "inner_wheel_load_front" in text
