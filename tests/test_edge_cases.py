"""Numerical edge cases give explicit, documented answers: neutral steer, the critical speed and above,
no oscillatory yaw mode, beyond the limit -- a flag or an error, never an unexplained NaN."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import SEDAN_TYRES, oversteering_textbook_car, textbook_car

import rolldesign as rd
from rolldesign.cli import main
from rolldesign.model.registry import RESPONSE_METRICS


def _neutral():
    # l_f K_f = l_r K_r exactly and no roll effects: A = B = 0 in exact arithmetic and in floats
    return textbook_car(
        cg_to_front_axle=1.35, cg_to_rear_axle=1.35, camber_stiffness_front=0.0, camber_stiffness_rear=0.0
    )


def test_neutral_steer_has_neither_characteristic_nor_critical_speed():
    vehicle, design = _neutral()
    m = rd.evaluate(vehicle, design, 30.0)
    assert m["equivalent_stability_factor"] == 0.0
    assert m["understeering"] == 0.0 and m["oversteering"] == 0.0 and m["above_critical_speed"] == 0.0
    assert "characteristic_speed" not in m and "critical_speed" not in m
    assert m["yaw_rate_gain"] == pytest.approx(30.0 / 2.7, rel=1e-15)  # V / l: the kinematic gain
    many = rd.evaluate(vehicle, design, np.array([10.0, 30.0]))
    assert np.isnan(many["characteristic_speed"]).all() and np.isnan(many["critical_speed"]).all()
    assert (many["understeering"] == 0).all() and (many["oversteering"] == 0).all()


def test_below_at_and_above_the_critical_speed():
    vehicle, design = oversteering_textbook_car()
    critical = rd.evaluate(vehicle, design, 10.0)["critical_speed"]
    assert 20 < critical < 40
    below = rd.evaluate(vehicle, design, 0.9 * critical)
    assert below["above_critical_speed"] == 0.0 and below["yaw_rate_gain"] > 0
    assert below["oscillatory_yaw_mode"] == 1.0 and below["directionally_stable"] == 1.0
    above = rd.evaluate(vehicle, design, 1.2 * critical)
    assert above["above_critical_speed"] == 1.0 and above["oversteering"] == 1.0
    assert above["yaw_rate_gain"] < 0  # the equilibrium's gain, flagged: that equilibrium is unstable
    assert above["oscillatory_yaw_mode"] == 0.0
    assert math.isnan(above["natural_frequency"]) and math.isnan(above["damping_ratio"])
    # the exact 3-DOF model agrees: an unstable real root, no yaw mode, no step or frequency response
    assert above["directionally_stable"] == 0.0 and above["max_real_eigenvalue"] > 0
    assert above["yaw_mode_defined"] == 0.0 and math.isnan(above["yaw_natural_frequency"])
    assert all(math.isnan(above[name]) for name in RESPONSE_METRICS)
    step = rd.step_response(vehicle, design, 1.2 * critical, np.linspace(0, 4, 9))
    assert not step.stable and rd.step_response(vehicle, design, 0.9 * critical, [1.0]).stable
    yaw = np.abs(step.outputs["yaw_rate"])
    assert yaw[-1] > 10 * abs(step.steady["yaw_rate"]) and np.all(np.diff(yaw[2:]) > 0)  # it diverges


def test_cli_explains_the_undefined_values_above_the_critical_speed(tmp_path, capsys):
    vehicle, design = oversteering_textbook_car()
    car = tmp_path / "car.toml"
    fields = lambda x: "\n".join(f"{k} = {v!r}" for k, v in x.to_dict().items())  # noqa: E731
    car.write_text(f"[vehicle]\n{fields(vehicle)}\n[design]\n{fields(design)}\n")
    critical = rd.evaluate(vehicle, design, 10.0)["critical_speed"]
    assert main(["evaluate", str(car), "--speed", str(1.2 * critical)]) == 0
    out = capsys.readouterr().out
    assert "note: above the critical speed of" in out and "unstable equilibrium" in out
    assert "no oscillatory yaw mode" in out and "note: directionally_stable = 0" in out
    assert main(["evaluate", str(car), "--speed", str(1.2 * critical), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["natural_frequency"] is None and data["above_critical_speed"] == 1.0


def test_beyond_the_limit_is_an_error_for_one_car_and_a_flag_for_many(capsys):
    path = SEDAN_TYRES
    vehicle, design = rd.load(path)
    limit = rd.evaluate(vehicle, design, 25.0)["lateral_acceleration_limit"]
    with pytest.raises(rd.LimitExceededError, match="beyond the steady-state limit of .* g"):
        rd.evaluate(vehicle, design, 25.0, 1.01 * limit)
    assert main(["evaluate", str(path), "--speed", "25", "--lateral-acceleration", str(1.01 * limit)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "beyond the steady-state limit" in err and str(path) in err
    many = rd.evaluate(vehicle, design, 25.0, np.array([0.5, 1.01]) * limit)
    assert list(many["steady_state_exists"]) == [1.0, 0.0] and math.isnan(many["steer_angle"][1])
