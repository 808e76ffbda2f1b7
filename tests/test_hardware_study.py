"""Suspension hardware as study variables (theory section 12): the sedan's bars, instant centres and toe
curves designed for the default targets, checked by re-evaluating the hardware it returns; the NLP's
gradients against finite differences of the hardware; bad hardware variables as one-line errors."""

from __future__ import annotations

import json
import math

import casadi as ca
import numpy as np
import pytest
from conftest import EXAMPLES, STUDIES

import rolldesign as rd
from rolldesign.car.files import load_with_suspension
from rolldesign.car.suspension import centre_denominator
from rolldesign.cli import main
from rolldesign.optimization import Variable, load_study, optimize
from rolldesign.optimization.encoding import numbers_of, structure_of
from rolldesign.optimization.problem import problem_for
from rolldesign.units import convert

STUDY = STUDIES / "sedan_hardware_bars_and_instant_centres.toml"
SEDAN_HARDWARE = EXAMPLES / "sedan_hardware.toml"
DEG_PER_G = convert(1.0, "deg/g", "rad/(m/s**2)")


@pytest.fixture(scope="module")
def solved():
    study = load_study(STUDY)
    return study, optimize(study)


def test_the_sedan_hardware_study_reaches_the_default_targets_checked_by_re_evaluating_its_hardware(solved):
    study, result = solved
    assert result.success, result.message
    # the hardware it returns, turned into roll parameters by the float path of the car files (12.1-12.11)
    assert result.suspension is not None and result.suspension != study.suspension
    implied = result.suspension.design_fields(result.vehicle)
    assert set(implied) == set(rd.Design.field_names())  # both axles fully from hardware
    for name, value in implied.items():
        assert getattr(result.design, name) == pytest.approx(value, rel=1e-9, abs=1e-12), name
    design = rd.Design(**implied)
    m = rd.evaluate(result.vehicle, design, convert(100, "km/h", "m/s"))
    assert m["understeer_gradient"] == pytest.approx(2.5 * DEG_PER_G, rel=2e-3)
    assert m["damping_ratio"] == pytest.approx(0.8, rel=2e-3)
    assert m["roll_gradient"] <= 5 * DEG_PER_G * (1 + 1e-6)
    assert convert(m["natural_frequency"], "rad/s", "Hz") >= 1.1
    wheels = rd.evaluate(result.vehicle, design, 25.0, convert(0.8, "g", "m/s**2"))
    assert wheels["inner_wheel_load_front"] >= 0 and wheels["inner_wheel_load_rear"] >= 0
    # every variable stays in its box; what is not a variable is as built
    for v in study.variables:
        assert v.lower - 1e-12 <= result.variable_value(v.name) <= v.upper + 1e-12
    assert result.suspension.front.springs.wheel_rate == study.suspension.front.springs.wheel_rate
    assert result.suspension.rear.geometry.lower_outer == study.suspension.rear.geometry.lower_outer


def test_the_report_and_json_show_the_hardware_and_the_roll_parameters_it_implies(solved, tmp_path):
    _, result = solved
    report = result.report()
    assert "suspension.front.anti_roll_bar_wheel_rate" in report and "kN/m" in report
    assert "Roll parameters the hardware implies" in report and "camber_rate_front" in report
    data = result.to_dict(timing=False)
    bar = data["variables"]["suspension.front.anti_roll_bar_wheel_rate"]
    assert bar["before"] == pytest.approx(2 * 1815 * 0.6**2 / 0.2**2)
    assert bar["after"] == result.suspension.front.springs.anti_roll_bar_wheel_rate
    implied = data["implied_roll_parameters"]["roll_centre_height_front"]
    assert implied["after"] == result.design.roll_centre_height_front
    assert json.loads(json.dumps(data)) == data


def test_nlp_gradients_of_hardware_variables_match_finite_differences_of_the_hardware(solved):
    study, result = solved
    speed = convert(100, "km/h", "m/s")
    for name, metric in (
        ("suspension.front.anti_roll_bar_wheel_rate", "understeer_gradient"),
        ("suspension.front.upper_inner_z", "understeer_gradient"),
        ("suspension.rear.top_mount_y", "damping_ratio"),
        ("suspension.rear.bump_steer", "understeer_gradient"),
    ):
        gradient = next(
            value
            for i, variable, value in result.target_gradients
            if variable == name and study.targets[i].metric == metric
        )
        base = result.variable_value(name)
        h = 1e-6 * max(abs(base), 1e-3)

        def metric_at(value, name=name, metric=metric):
            hardware = result.suspension.with_quantities({name: value})
            design = rd.Design(**hardware.design_fields(result.vehicle))
            return rd.evaluate(result.vehicle, design, speed)[metric]

        central = (metric_at(base + h) - metric_at(base - h)) / (2 * h)
        assert gradient == pytest.approx(central, rel=1e-5), name


def test_hardware_variables_at_the_start_are_the_car_itself():
    study = load_study(STUDY)
    problem = problem_for(structure_of(study))
    numbers = numbers_of(study, problem)
    vehicle_vec, design_vec = problem.car(numbers.start, numbers.p)
    assert np.asarray(design_vec).ravel() == pytest.approx(study.design.values(), rel=1e-12)


def test_the_cli_reports_the_hardware(capsys):
    assert main(["optimize", str(STUDY)]) == 0
    out = capsys.readouterr().out
    assert "suspension.rear.bump_steer" in out and "mrad/m" in out and "roll_steer_rear" in out


def _study(tmp_path, variables: str, car=SEDAN_HARDWARE) -> str:
    path = tmp_path / "study.toml"
    path.write_text(
        f'car = "{car}"\n[variables]\n{variables}\n[[target]]\nmetric = "understeer_gradient"\nvalue = "2 deg/g"\n'
    )
    return path


@pytest.mark.parametrize(
    ("variables", "message"),
    [
        (
            '"suspension.front.wheel_rat" = [1, 2]',
            r"'wheel_rat' is not a hardware quantity \(did you mean 'wheel_rate'\?\)",
        ),
        ('"suspension.middle.wheel_rate" = [1, 2]', "expected a hardware quantity named suspension.front.<name>"),
        (
            '"suspension.front.top_mount_y" = [0.5, 0.6]',
            r"'suspension.front.top_mount_y' is not a quantity of the car's hardware",
        ),
        ("roll_stiffness_front = [1e4, 9e4]", r"'roll_stiffness_front' is set by the hardware of \[suspension.front\]"),
        ("roll_stiffness_split = [0.4, 0.7]", r"'roll_stiffness_split' is set by the hardware of \[suspension.front\]"),
        ("camber_rate_rear = [0, 1]", r"'camber_rate_rear' is set by the hardware of \[suspension.rear\]"),
        (
            '"suspension.front.anti_roll_bar_wheel_rate" = ["-1 kN/m", "9 kN/m"]',
            "the lower bound: expected a value >= 0",
        ),
        ('"suspension.front.anti_roll_bar_wheel_rate" = ["9 kN/m", "1 kN/m"]', "expected lower < upper"),
    ],
)
def test_bad_hardware_variables_are_one_line_errors(tmp_path, variables, message):
    with pytest.raises(rd.InputError, match=message) as info:
        load_study(_study(tmp_path, variables))
    assert "\n" not in str(info.value)


def test_hardware_variables_need_a_car_with_hardware(tmp_path):
    path = _study(tmp_path, '"suspension.front.wheel_rate" = [1e4, 5e4]', car=EXAMPLES / "sedan.toml")
    with pytest.raises(rd.InputError, match=r"needs a car with \[suspension.front\] hardware"):
        load_study(path)


def test_a_swing_arm_length_box_may_not_straddle_zero():
    with pytest.raises(rd.InputError, match="expected bounds of one sign"):
        Variable("suspension.front.swing_arm_length", -2.0, 3.0)
    assert Variable("suspension.front.swing_arm_length", -4.0, -1.0).scale == 3.0


def test_a_swing_arm_car_designs_its_instant_centre(tmp_path):
    # the swing-arm form as variables: swing-arm length and instant-centre height, against (12.6)-(12.7)
    text = SEDAN_HARDWARE.read_text()
    head = text[: text.index("upper_inner")]
    tail = text[text.index("bump_steer") :]
    car = tmp_path / "car.toml"
    car.write_text(f'{head}swing_arm_length = "1.5 m"\ninstant_centre_height = "160 mm"\n{tail}')
    study = tmp_path / "study.toml"
    study.write_text(
        f'car = "{car}"\n[variables.suspension.front]\nswing_arm_length = ["1 m", "10 m"]\n'
        'instant_centre_height = ["0 mm", "300 mm"]\n'
        '[[target]]\nmetric = "roll_axis_height"\nvalue = "60 mm"\n'
        '[[target]]\nmetric = "understeer_gradient"\nvalue = "2.0 deg/g"\n'
    )
    result = optimize(load_study(study))
    assert result.success, result.message
    _, _, suspension = load_with_suspension(car)
    length = result.variable_value("suspension.front.swing_arm_length")
    height = result.variable_value("suspension.front.instant_centre_height")
    share = result.suspension.shares(result.vehicle, result.design)["front"]  # (12.20) at the design found
    assert result.design.roll_centre_height_front == pytest.approx(height * 0.775 / length, rel=1e-9)
    assert result.design.camber_rate_front == pytest.approx(1 - share * 0.775 / length, rel=1e-9)
    m = rd.evaluate(result.vehicle, result.design, 25.0)
    assert m["roll_axis_height"] == pytest.approx(0.06, rel=1e-6)
    assert math.isclose(m["understeer_gradient"], 2.0 * DEG_PER_G, rel_tol=1e-6)


def test_moving_hardpoints_keeps_the_instant_centre_clear_of_the_contact_point():
    study = load_study(STUDY)
    problem = problem_for(structure_of(study))
    assert [kind for kind, _ in problem.structure.guards].count("linkage") == 2  # both axles move hardpoints
    assert any("front instant centre clear of the contact point" in label for label in problem.guard_labels)
    numbers = numbers_of(study, problem)
    g = np.asarray(problem_g(problem)(numbers.start, numbers.p)).ravel()
    assert g[-2:] == pytest.approx([1.0, 1.0], rel=1e-12)  # N / N(as built) at the built car
    # the margin is (12.10)'s N of the moved hardpoints over the built one's
    _, _, suspension = load_with_suspension(SEDAN_HARDWARE)
    front = suspension.front
    moved = front.with_quantities({"upper_inner_z": 0.47})
    margin = front.linkage_margin(1.55, {"upper_inner_z": 0.47})
    built, changed = (sus_denominator(h) for h in (front, moved))
    assert margin == pytest.approx(changed / built, rel=1e-14)


def problem_g(problem):
    return ca.Function("g", [problem.z, problem.params.vector], [problem.g])


def sus_denominator(hardware):
    return centre_denominator(hardware.geometry.centre(), 1.55)
