"""The calibration's outputs: sigma of derived quantities (C11) against ordinary least squares, a design
change's predicted effect with sigma (C13), the report, JSON, overlay figures and `rolldesign calibrate`."""

from __future__ import annotations

import json

import numpy as np
import pytest
from calibration_data import off_by, steady_state_test, step_test
from conftest import SEDAN

import rolldesign as rd
from rolldesign.calibration.uncertainty import metric_std, predicted_change
from rolldesign.car.test_file_writer import write_test
from rolldesign.cli import main

SPEED = 100 / 3.6


@pytest.fixture(scope="module")
def steady_only():
    vehicle, design = rd.load(SEDAN)
    test = steady_state_test(vehicle, design, SPEED, np.random.default_rng(5), noise=(np.radians(0.03), 0, 0))
    start = off_by(vehicle, cornering_stiffness_front=1.25, cornering_stiffness_rear=0.75)
    return vehicle, design, test, rd.calibrate(start, design, [test])


def test_the_understeer_gradient_has_the_sigma_of_ordinary_least_squares(steady_only):
    """A steady-state steer test identifies only U = A' l: delta = (l / V^2 + U) a_y (theory 6.6'). Its
    sigma from the Gauss-Newton covariance (C9, C11) equals the slope's standard error of a straight line
    through the origin, s / sqrt(sum a_y^2) with s^2 = RSS / (n - 1), although K_f, K_r have none."""
    vehicle, design, test, calibration = steady_only
    a_y, steer = test.channels["lateral_acceleration"], test.channels["steer_angle"]
    y = steer - vehicle.wheelbase * a_y / SPEED**2
    slope = (a_y @ y) / (a_y @ a_y)
    s2 = np.sum((y - slope * a_y) ** 2) / (len(y) - 1)
    value, sigma = metric_std(calibration, "understeer_gradient", SPEED)
    assert calibration.std["cornering_stiffness_front"] is None
    assert value == pytest.approx(slope, rel=1e-6)
    assert sigma == pytest.approx(np.sqrt(s2 / (a_y @ a_y)), rel=1e-4)
    assert calibration.tests[0].noise["steer_angle"] == pytest.approx(np.sqrt(s2), rel=1e-4)
    # the yaw inertia is not fitted, the yaw natural frequency depends on K_f, K_r apart: no sigma
    assert metric_std(calibration, "yaw_natural_frequency", SPEED)[1] is None


def test_a_design_change_is_predicted_with_its_sigma(car_step_calibration):
    """Theory section 6: a front camber-rate change moves A' l by m_S h_s / (l K_phi') (K_cf / K_f) dgamma,
    so its relative sigma is that of K_f; a rear roll-steer change moves it by m_S h_s / (l K_phi') dalpha,
    which no fitted parameter (K_f, K_r, I, C_phi) touches: sigma 0."""
    vehicle, design, calibration = car_step_calibration
    camber = calibration.design.replace(camber_rate_front=calibration.design.camber_rate_front + 0.3)
    change = predicted_change(calibration, camber, "understeer_gradient", SPEED)
    truth = [
        rd.evaluate(vehicle, d, SPEED, metrics="understeer_gradient")["understeer_gradient"]
        for d in (design.replace(camber_rate_front=design.camber_rate_front + 0.3), design)
    ]
    assert change.change == pytest.approx(truth[0] - truth[1], rel=0.05)
    relative = calibration.std["cornering_stiffness_front"] / calibration.values["cornering_stiffness_front"]
    assert change.std == pytest.approx(abs(change.change) * relative, rel=1e-6)
    assert change.significant
    steer = calibration.design.replace(roll_steer_rear=calibration.design.roll_steer_rear + 0.02)
    change = predicted_change(calibration, steer, "understeer_gradient", SPEED)
    assert change.change > 0 and change.std == pytest.approx(0.0, abs=1e-12 * change.change)


@pytest.fixture(scope="module")
def car_step_calibration():
    vehicle, design = rd.load(SEDAN)
    rng = np.random.default_rng(9)
    tests = [
        step_test(vehicle, design, 80 / 3.6, rng, (np.radians(0.1), 0.05, np.radians(0.02))),
        steady_state_test(vehicle, design, SPEED, rng, (np.radians(0.02), np.radians(0.01), 0)),
    ]
    start = off_by(vehicle, cornering_stiffness_front=1.25, cornering_stiffness_rear=0.75)
    return vehicle, design, rd.calibrate(start, design, tests)


def test_report_json_and_figures(car_step_calibration):
    _, _, calibration = car_step_calibration
    text = calibration.report()
    assert "yaw_rate_response_time_error" in text and "steer_angle_gradient_error" in text
    assert "cornering_stiffness_front" in text and "not identified" not in text
    data = json.loads(json.dumps(calibration.to_dict(), allow_nan=False))
    assert set(data["std"]) == set(calibration.names) and data["converged"] is True
    step = data["tests"]["step"]["metrics"]
    assert step["after"]["yaw_rate_nrms"] < 0.02 < step["before"]["yaw_rate_nrms"]
    figures = calibration.figures()
    assert set(figures) == {"step", "steady"}
    axes = figures["step"].axes
    assert len(axes) == 6 and axes[0].get_ylabel() == "yaw rate [deg/s]" and axes[3].get_xlabel() == "time [s]"
    import matplotlib.pyplot as plt

    for figure in figures.values():
        plt.close(figure)


def test_the_command_writes_the_calibrated_car_with_provenance(tmp_path, capsys):
    vehicle, design = rd.load(SEDAN)
    truth = off_by(vehicle, cornering_stiffness_front=0.9, cornering_stiffness_rear=1.1)
    rng = np.random.default_rng(2)
    step = step_test(truth, design, 80 / 3.6, rng, (np.radians(0.1), 0.05, np.radians(0.02)), samples=201)
    path = write_test(tmp_path / "step.csv", "step_steer", dict(step.channels), speed="80 km/h", name="step 80")
    status = main(
        [
            "calibrate",
            str(SEDAN),
            str(path),
            "--parameters",
            "cornering_stiffness_front,cornering_stiffness_rear",
            "--out",
            str(tmp_path / "out"),
        ]
    )  # noqa: E501
    out = capsys.readouterr().out
    assert status == 0, out
    assert "Test 'step 80'" in out and "overlay_step_80.png" in out
    car = (tmp_path / "out" / "car.toml").read_text()
    assert f"# test {path} sha256 {rd.read_test(path).sha256}" in car
    calibrated, _ = rd.load(tmp_path / "out" / "car.toml")
    data = json.loads((tmp_path / "out" / "calibration.json").read_text())
    for name in ("cornering_stiffness_front", "cornering_stiffness_rear"):
        assert getattr(calibrated, name) == pytest.approx(data["values"][name], rel=1e-12)
        assert abs(data["values"][name] - getattr(truth, name)) < 4 * data["std"][name]
    assert (tmp_path / "out" / "overlay_step_80.png").stat().st_size > 0
    assert main(["calibrate", str(SEDAN), str(path), "--parameters", "yaw_inertai"]) == 2
    assert (
        "rolldesign calibrate: error: parameters: 'yaw_inertai' is not a Vehicle or Design field"
        in capsys.readouterr().err
    )


def test_a_fitted_design_field_the_change_sets_is_the_designs_and_the_table(car_step_calibration):
    vehicle, design, _ = car_step_calibration
    rng = np.random.default_rng(13)
    tests = [
        step_test(vehicle, design, 80 / 3.6, rng, (np.radians(0.1), 0.05, np.radians(0.02))),
        steady_state_test(vehicle, design, SPEED, rng, (np.radians(0.02), np.radians(0.01), 0)),
    ]
    names = ["cornering_stiffness_front", "cornering_stiffness_rear", "roll_steer_rear"]
    calibration = rd.calibrate(vehicle, design, tests, parameters=names)
    assert calibration.std["roll_steer_rear"] is not None
    changed = calibration.design.replace(roll_steer_rear=0.08)
    change = predicted_change(calibration, changed, "understeer_gradient", SPEED)
    after = rd.evaluate(calibration.vehicle, changed, SPEED, metrics="understeer_gradient")["understeer_gradient"]
    assert change.after == pytest.approx(after, rel=1e-12)  # the design's 0.08, not the fitted value
    # its sigma: that of the "before" value alone (the "after" no longer depends on the fitted roll steer)
    before_sigma = metric_std(calibration, "understeer_gradient", SPEED)[1]
    assert change.std is not None and change.std != pytest.approx(before_sigma, rel=1e-3)
    from types import SimpleNamespace

    result = SimpleNamespace(
        design=changed,
        targets=(SimpleNamespace(metric="understeer_gradient", speed=SPEED, lateral_acceleration=None),),
        constraints=(),
    )
    table = calibration.changes_report(result).splitlines()
    assert table[0].split()[:5] == ["requirement", "before", "after", "change", "1"]
    assert table[1].startswith("understeer_gradient") and " deg/g" in table[1]
