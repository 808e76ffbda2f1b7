"""The 3-DOF model linearised about the nonlinear steady state at a lateral acceleration (docs/transient.md
L1-L5): the incremental DC gain identity, the a_y -> 0 limit, linear-tyre cars unchanged, studies and CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd
from rolldesign.analysis import transient
from rolldesign.analysis.transient import state_space_at
from rolldesign.cli import main

V = 100 / 3.6
TRANSIENT = (
    "yaw_natural_frequency",
    "yaw_damping_ratio",
    "roll_natural_frequency",
    "roll_damping_ratio",
    "max_real_eigenvalue",
    "yaw_rate_response_time",
    "yaw_rate_overshoot",
    "roll_angle_overshoot",
    "yaw_rate_bandwidth",
    "yaw_rate_phase_lag_1hz",
)


@pytest.fixture(scope="module")
def car():
    return rd.load(SEDAN_TYRES)


@pytest.mark.parametrize("a_y", [0.5, 2.0, 4.0, 6.0])
def test_the_dc_yaw_gain_of_the_linearisation_is_the_incremental_gain_of_the_nonlinear_steady_state(car, a_y):
    vehicle, design = car
    h = 1e-4
    steer = [rd.evaluate(vehicle, design, V, a, metrics=["steer_angle"])["steer_angle"] for a in (a_y - h, a_y + h)]
    incremental = (1 / V) / ((steer[1] - steer[0]) / (2 * h))  # finite difference, independent of L5's jacobian
    dc = state_space_at(vehicle, design, V, a_y).steady_state()["yaw_rate"]  # -C A^-1 B of the linearisation
    assert dc == pytest.approx(incremental, rel=1e-7)
    assert rd.evaluate(vehicle, design, V, a_y)["yaw_rate_gain"] == pytest.approx(dc, rel=1e-10)


@pytest.mark.parametrize("a_y", [2.0, 4.0])
def test_the_dc_gain_identity_holds_for_a_magic_formula_car(a_y):
    """The same identity with the tyres of a .tir file (MF 6.1): the linearisation reads each axle's local
    cornering and camber stiffness from the Magic Formula curves at its solved loads and slips."""
    vehicle, design = rd.load(SEDAN.parent / "sedan_mf.toml")
    h = 1e-4
    steer = [rd.evaluate(vehicle, design, V, a, metrics=["steer_angle"])["steer_angle"] for a in (a_y - h, a_y + h)]
    incremental = (1 / V) / ((steer[1] - steer[0]) / (2 * h))
    dc = state_space_at(vehicle, design, V, a_y).steady_state()["yaw_rate"]
    assert dc == pytest.approx(incremental, rel=1e-7)
    linear = rd.evaluate(vehicle, design, V, 0.0)["yaw_rate_gain"]
    assert rd.evaluate(vehicle, design, V, a_y)["yaw_rate_gain"] == pytest.approx(dc, rel=1e-10)
    assert dc < linear * (1 - 0.01)  # measured 6.91 -> 6.69 (2 m/s^2), 5.86 (4 m/s^2): re-linearised


def test_at_zero_lateral_acceleration_everything_is_the_linear_model(car):
    vehicle, design = car
    tyres = rd.evaluate(vehicle, design, V, 0.0)
    linear = rd.evaluate(vehicle.replace(tyre=None), design, V, 0.0)
    for name in (*TRANSIENT, "yaw_rate_gain", "yaw_mode_participation"):
        assert tyres[name] == pytest.approx(linear[name], rel=1e-9, abs=1e-12), name
    near = rd.evaluate(vehicle, design, V, 1e-3)
    for name in TRANSIENT:
        assert near[name] == pytest.approx(linear[name], rel=1e-5, abs=1e-9), name
    np.testing.assert_allclose(state_space_at(vehicle, design, V, 0.0).A, rd.state_space(vehicle, design, V).A)


def test_the_response_changes_with_lateral_acceleration_as_the_tyres_saturate(car):
    vehicle, design = car
    values = [rd.evaluate(vehicle, design, V, a) for a in (0.0, 2.0, 4.0, 6.0)]
    gains = [m["yaw_rate_gain"] for m in values]
    overshoots = [m["yaw_rate_overshoot"] for m in values]
    assert gains == sorted(gains, reverse=True) and gains[-1] < 0.7 * gains[0]  # the understeer grows
    assert overshoots == sorted(overshoots)  # measured 12.4, 14.5, 22.6, 44.2 %
    assert all(m["modes_converged"] == 1.0 and m["step_peaks_proven"] == 1.0 for m in values)


def test_a_car_with_linear_tyres_has_the_same_response_at_any_lateral_acceleration():
    vehicle, design = rd.load(SEDAN)
    at_zero, at_four = (rd.evaluate(vehicle, design, V, a) for a in (0.0, 4.0))
    for name in (*TRANSIENT, "yaw_rate_gain"):
        assert at_four[name] == at_zero[name], name
    np.testing.assert_array_equal(state_space_at(vehicle, design, V, 4.0).A, rd.state_space(vehicle, design, V).A)


def test_cli_response_at_a_lateral_acceleration(tmp_path, capsys):
    out = tmp_path / "resp"
    args = ["response", str(SEDAN_TYRES), "--speed", "100 km/h", "--lateral-acceleration", "4 m/s**2"]
    assert main([*args, "--out", str(out)]) == 0
    assert "linearised at a_y = 0.408 g" in capsys.readouterr().out
    data = json.loads((out / "response.json").read_text())
    assert data["lateral_acceleration"] == 4.0
    expected = transient.transient_metrics(*rd.load(SEDAN_TYRES), V, 4.0)
    assert data["metrics"]["yaw_rate_overshoot"] == pytest.approx(expected["yaw_rate_overshoot"])
    assert expected["yaw_rate_overshoot"] > transient.transient_metrics(*rd.load(SEDAN_TYRES), V)["yaw_rate_overshoot"]


def test_a_study_constrains_the_overshoot_at_a_lateral_acceleration(tmp_path):
    vehicle, design = rd.load(SEDAN_TYRES)
    study = rd.Study(
        vehicle=vehicle,
        design=design,
        variables=(rd.Variable("roll_steer_rear", -0.1, 0.15),),
        targets=(rd.Target("understeer_gradient", "2.5 deg/g"),),
        constraints=(
            rd.Constraint("yaw_rate_overshoot", max="21 %", speed="100 km/h", lateral_acceleration="4 m/s**2"),
        ),
    )
    result = rd.optimize(study)
    assert result.success
    after = rd.evaluate(result.vehicle, result.design, V, 4.0)["yaw_rate_overshoot"]
    assert after == pytest.approx(0.21, abs=1e-6)  # active: more roll steer would raise understeer and overshoot
    assert rd.evaluate(vehicle, design, V, 4.0)["yaw_rate_overshoot"] > 0.21  # the baseline: 22.6 %
