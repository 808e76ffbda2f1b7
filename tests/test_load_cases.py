"""Load cases in a study (issue 14): one NLP, one design for every case, each requirement per case.

The two-case study is solved together and every constraint re-evaluated in both cases with cars built
independently of the study code (`payload.laden` + `evaluate`)."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest
from conftest import SEDAN, SEDAN_TYRES, STUDIES

import rolldesign as rd
from rolldesign.car.payload import PointMass, laden
from rolldesign.optimization import load_study, optimize
from rolldesign.units import convert

STUDY = STUDIES / "laden_and_driver.toml"
DEG_PER_G = "rad/(m/s**2)", "deg/g"


def _independent_cars(design_for_roll_axis: rd.Design) -> dict[str, rd.Vehicle]:
    vehicle, _ = rd.load(SEDAN)
    return {"driver": vehicle, "laden": laden(vehicle, design_for_roll_axis, [PointMass(350.0, 2.9, 0.6)])}


def _roll_gradients(design: rd.Design) -> dict[str, float]:
    cars = _independent_cars(rd.load(SEDAN)[1])  # the cases are built with the baseline's roll axis
    return {name: convert(rd.evaluate(car, design, 30.0)["roll_gradient"], *DEG_PER_G) for name, car in cars.items()}


def _alone(study: rd.Study, name: str) -> rd.Study:
    """The study with only case ``name`` and the requirements that apply to it."""
    constraints = tuple(dataclasses.replace(c, cases=None) for c in study.constraints if c.cases in (None, (name,)))
    return study.replace(cases=tuple(c for c in study.cases if c.name == name), constraints=constraints)


def test_each_single_case_optimum_violates_the_other_case_and_together_both_hold():
    study = load_study(STUDY)
    driver_alone, laden_alone = (optimize(_alone(study, name)) for name in ("driver", "laden"))
    assert driver_alone.success and laden_alone.success
    # re-evaluated independently: each single-case optimum breaks a requirement of the other case
    driver_design = _roll_gradients(driver_alone.design)
    assert driver_design["driver"] >= 3.5 - 1e-6 and driver_design["laden"] > 4.5 + 0.2  # laden rolls 4.75 deg/g
    laden_design = _roll_gradients(laden_alone.design)
    assert laden_design["laden"] <= 4.5 + 1e-6 and laden_design["driver"] < 3.5 - 0.02  # driver-only 3.48 deg/g
    # one NLP, one design for both cases
    both = optimize(study)
    assert both.success, both.report()
    together = _roll_gradients(both.design)
    assert 3.5 - 1e-6 <= together["driver"] <= 4.5 + 1e-6
    assert together["laden"] <= 4.5 + 1e-6
    # every constraint is reported per case, and agrees with the independent evaluation
    rows = {(c.metric, c.case, c.min, c.max): c for c in both.constraints}
    assert len(both.constraints) == 3  # the max in both cases, the min in the driver case
    for (_, case, _, _), row in rows.items():
        assert convert(row.value, *DEG_PER_G) == pytest.approx(together[case], rel=1e-9)
        assert row.passed
    assert rows[("roll_gradient", "laden", None, convert(4.5, "deg/g", "rad/(m/s**2)"))].active
    data = json.loads(json.dumps(both.to_dict(timing=False)))
    assert {c["case"] for c in data["constraints"]} == {"driver", "laden"}
    assert all(c["passed"] and "margin" in c for c in data["constraints"])
    assert "laden" in both.report() and "case" in both.report() and "Load cases" in both.report()
    assert data["cases"]["laden"]["mass"] == 1850.0 and data["cases"]["driver"] == rd.load(SEDAN)[0].to_dict()


def test_worst_case_minimises_the_largest_case_error_in_epigraph_form():
    base = load_study(STUDY)
    target = rd.Target("understeer_gradient", "1.2 deg/g")
    study = base.replace(
        variables=(rd.Variable("roll_steer_rear", -0.1, 0.15),), targets=(target,), constraints=(),
        objective=rd.Objective(),
    )  # fmt: skip
    summed = optimize(study)
    worst = optimize(study.replace(objective=rd.Objective(worst_case=True)))
    assert summed.success and worst.success
    errors = {t.case: t.error for t in worst.targets}
    # the minimax design splits the error between the cases: equal and opposite
    assert errors["driver"] == pytest.approx(-errors["laden"], rel=1e-6)
    assert worst.objective == pytest.approx(max((e / target.value) ** 2 for e in errors.values()), rel=1e-6)
    largest = lambda r: max(abs(t.error) for t in r.targets)  # noqa: E731
    assert largest(worst) < largest(summed) - 1e-5
    summed_errors = [t.error for t in summed.targets]
    assert summed.objective == pytest.approx(sum((e / target.value) ** 2 for e in summed_errors), rel=1e-6)


def test_a_requirement_naming_a_case_reads_only_that_case():
    study = load_study(STUDY)
    only = study.replace(constraints=(rd.Constraint("roll_gradient", max="4.5 deg/g", cases=("laden",)),))
    result = optimize(only)
    assert [c.case for c in result.constraints] == ["laden"]
    assert convert(result.constraints[0].value, *DEG_PER_G) == pytest.approx(4.5, rel=1e-6)


def test_case_names_are_checked(tmp_path):
    text = STUDY.read_text().replace('case = "driver"', 'case = "drivr"').replace("../", f"{STUDIES.parent}/")
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(rd.InputError, match=r"constraint #2: unknown case 'drivr' \(did you mean 'driver'\?\)"):
        load_study(path)
    path.write_text(text.replace('name = "driver"', 'name = "laden"'))
    with pytest.raises(rd.InputError, match=r"the name 'laden' is used twice"):
        load_study(path)
    plain = f'car = "{SEDAN.as_posix()}"\n[variables]\nroll_steer_rear = [0, 0.1]\n[[constraint]]\n'
    path.write_text(plain + 'metric = "roll_gradient"\nmax = 0.1\ncase = "laden"\n')
    with pytest.raises(rd.InputError, match=r"case 'laden': the study has no \[\[case\]\] tables"):
        load_study(path)
    path.write_text(plain + 'metric = "roll_gradient"\nmax = 0.1\n[[case]]\nname = "a"\nroll_damping = 1\n')
    rd_study = load_study(path)  # roll damping is not varied here: a case may set it
    assert rd_study.cases[0].vehicle.roll_damping == 1.0
    path.write_text(path.read_text().replace("roll_steer_rear = [0, 0.1]", "roll_damping = [1000, 9000]"))
    with pytest.raises(rd.InputError, match=r"case 'a': sets 'roll_damping', which the study varies"):
        load_study(path)


def test_load_sensitive_cases_act_at_their_own_static_loads(tmp_path):
    text = f"""car = "{SEDAN_TYRES.as_posix()}"
[variables]
roll_stiffness_split = [0.4, 0.8]
[[case]]
name = "driver"
[[case]]
name = "laden"
payload = [{{ mass = "350 kg", x = "2.9 m", z = "0.6 m" }}]
[[constraint]]
metric = "understeer_gradient"
lateral_acceleration = "0.5 g"
min = "1.0 deg/g"
[objective]
change_weight = 1
"""
    path = tmp_path / "tyres.toml"
    path.write_text(text)
    study = load_study(path)
    result = optimize(study)
    assert result.success, result.report()
    vehicle, design = rd.load(SEDAN_TYRES)
    laden_car = study.cases[1].vehicle
    # the laden car's tyres were moved along the same curve (theory 11.7): stiffer at the heavier rear
    assert laden_car.cornering_stiffness_rear > vehicle.cornering_stiffness_rear
    for row in result.constraints:
        car = vehicle if row.case == "driver" else laden_car
        value = rd.evaluate(car, result.design, 30.0, lateral_acceleration=convert(0.5, "g", "m/s**2"))
        assert row.value == pytest.approx(value["understeer_gradient"], rel=1e-9)
        assert convert(row.value, *DEG_PER_G) >= 1.0 - 1e-6
    assert math.isfinite(result.objective)


def test_requirements_are_read_per_case_without_being_validated_again():
    import warnings

    study = load_study(STUDY)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        one = study.replace(constraints=(rd.Constraint("roll_gradient", max="4.5 deg/g", speed="100 km/h"),))
        assert len(caught) == 1  # the speed a steady-state metric ignores: said once, where it is written
        result = optimize(one)
        rd.check(one)
    assert len(caught) == 1
    assert [c.case for c in result.constraints] == ["driver", "laden"]


def test_a_case_may_not_change_the_track_of_a_car_with_suspension_hardware(tmp_path):
    """The hardware's roll stiffness, roll centres and rates follow the track (section 12): a case with
    another track would keep the study car's roll design, a silently wrong number, so it is refused."""
    from conftest import EXAMPLES

    path = tmp_path / "s.toml"
    head = f'car = "{(EXAMPLES / "sedan_hardware.toml").as_posix()}"\n[variables]\nroll_damping = [1000, 9000]\n'
    body = '[[constraint]]\nmetric = "roll_gradient"\nmax = 0.1\n[[case]]\nname = "wide"\n'
    path.write_text(head + body + 'track_front = "1.62 m"\n')
    with pytest.raises(rd.InputError, match=r"case 'wide': sets 'track_front' on a car whose roll design comes"):
        load_study(path)
    path.write_text(head + body + 'mass = "1700 kg"\n')  # other fields stay allowed
    assert load_study(path).cases[0].vehicle.mass == 1700.0
