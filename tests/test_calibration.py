"""rd.calibrate (docs/calibration.md): the predictions against independent implementations, recovery of a
known car from a wrong start, identifiability (no sigma for what the tests cannot determine), K&C
regression, and the coverage of the 2-sigma intervals over 200 seeded noisy draws."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from calibration_data import (
    frequency_test,
    off_by,
    steady_state_test,
    step_input,
    step_measurement,
    step_outputs,
    step_test,
)
from conftest import SEDAN

import rolldesign as rd
from rolldesign.calibration import predictions
from rolldesign.car.test_file_writer import write_test
from rolldesign.model.symbols import design_values, vehicle_values

V = 80 / 3.6
NAMES = ("yaw_inertia", "cornering_stiffness_front", "cornering_stiffness_rear")
WRONG = {"cornering_stiffness_front": 1.25, "cornering_stiffness_rear": 0.75, "yaw_inertia": 1.1}


@pytest.fixture(scope="module")
def car():
    return rd.load(SEDAN)


def _call(function, vehicle, design, *arguments):
    scale = [getattr(vehicle, n) for n in NAMES]
    out, J = function(np.ones(3), scale, vehicle_values(vehicle), design_values(design), *arguments)
    return np.asarray(out).ravel(), np.asarray(J), scale


def test_step_prediction_is_scipy_lsim_and_its_jacobian_the_finite_difference(car):
    vehicle, design = car
    t, steer = step_input(201, 0.01)
    ss = rd.state_space(vehicle, design, V)
    function = predictions.step_steer_function(201, NAMES, predictions.squarings_for(ss.A, ss.B, 0.01))
    out, J, scale = _call(function, vehicle, design, V, 0.01, steer)
    reference = step_outputs(vehicle, design, V, t, steer)  # from rest: steer[0] = 0
    np.testing.assert_allclose(out.reshape(4, -1).T, reference, rtol=0, atol=1e-12 * np.abs(reference).max())
    for k, name in enumerate(NAMES):  # central differences of lsim itself
        step = 1e-5
        up = step_outputs(vehicle.replace(**{name: scale[k] * (1 + step)}), design, V, t, steer)
        down = step_outputs(vehicle.replace(**{name: scale[k] * (1 - step)}), design, V, t, steer)
        numeric = ((up - down) / (2 * step)).T.ravel()
        np.testing.assert_allclose(J[:, k], numeric, rtol=0, atol=1e-6 * np.abs(numeric).max())


def test_frequency_and_steady_predictions_match_numpy(car):
    vehicle, design = car
    sweep = frequency_test(vehicle, design, V)
    n = len(sweep)
    out, _, _ = _call(
        predictions.frequency_response_function(n, NAMES), vehicle, design, V, sweep.channels["frequency"]
    )
    for k, channel in enumerate(predictions.FREQUENCY_CHANNELS):
        np.testing.assert_allclose(out[k * n : (k + 1) * n], sweep.channels[channel], rtol=1e-12, atol=1e-15)
    steady = steady_state_test(vehicle, design, V, side_slip=True)
    function = predictions.steady_state_function("linear", len(steady), NAMES)
    a_y = steady.channels["lateral_acceleration"]
    out, _, _ = _call(function, vehicle, design, [], np.full((1, len(a_y)), V), a_y.reshape(1, -1))
    for k, channel in enumerate(("steer_angle", "roll_angle", "side_slip_angle")):
        # the compiled model's steady state (theory 6.6', 6.1) equals the 3-DOF state space's (section 8)
        np.testing.assert_allclose(out[k * 12 : (k + 1) * 12], steady.channels[channel], rtol=1e-10)


def test_a_wrong_car_is_recovered_exactly_from_noiseless_tests(car):
    vehicle, design = car
    tests = [step_test(vehicle, design, V), steady_state_test(vehicle, design, 100 / 3.6)]
    calibration = rd.calibrate(off_by(vehicle, **WRONG), design, tests, parameters=list(NAMES))
    assert calibration.converged
    for name in NAMES:
        assert calibration.values[name] == pytest.approx(getattr(vehicle, name), rel=1e-7)
        assert getattr(calibration.vehicle, name) == calibration.values[name]
    after = calibration.tests[0].metrics["after"]
    assert after["yaw_rate_nrms"] < 1e-7 and abs(after["yaw_rate_response_time_error"]) < 1e-6
    assert calibration.tests[0].metrics["before"]["yaw_rate_nrms"] > 0.05


def test_a_steady_state_steer_test_identifies_only_the_understeer_gradient(car):
    vehicle, design = car
    rng = np.random.default_rng(3)
    steady = steady_state_test(vehicle, design, 100 / 3.6, rng, noise=(np.radians(0.02), np.radians(0.01), 0.0))
    start = off_by(vehicle, **{k: WRONG[k] for k in ("cornering_stiffness_front", "cornering_stiffness_rear")})
    calibration = rd.calibrate(start, design, [steady])
    assert calibration.names == ("cornering_stiffness_front", "cornering_stiffness_rear")
    assert calibration.std == {"cornering_stiffness_front": None, "cornering_stiffness_rear": None}
    assert len(calibration.not_identified) == 1 and "not identified" in calibration.report()
    # what it does determine: A' l, the understeer gradient (theory 6.45), to within its noise
    truth = rd.evaluate(vehicle, design, 100 / 3.6, metrics="understeer_gradient")["understeer_gradient"]
    fitted = rd.evaluate(calibration.vehicle, calibration.design, 100 / 3.6, metrics="understeer_gradient")
    fitted = fitted["understeer_gradient"]
    assert fitted == pytest.approx(truth, rel=0.02)
    # with the side slip as well (beta depends on K_r alone, C1), both stiffnesses have a sigma
    steady = steady_state_test(vehicle, design, 100 / 3.6, rng, noise=(np.radians(0.02),) * 3, side_slip=True)
    calibration = rd.calibrate(start, design, [steady])
    assert all(s is not None and s > 0 for s in calibration.std.values()) and not calibration.not_identified


def test_a_step_test_separates_stiffnesses_and_yaw_inertia_with_sigma(car):
    vehicle, design = car
    rng = np.random.default_rng(7)
    noise = (np.radians(0.1), 0.05, np.radians(0.02))
    tests = [step_test(vehicle, design, V, rng, noise)]
    calibration = rd.calibrate(off_by(vehicle, **WRONG), design, tests)
    assert set(calibration.names) == {*NAMES, "roll_damping"}  # roll measured: the damping too
    for name in calibration.names:
        sigma = calibration.std[name]
        assert 0 < sigma < 0.05 * getattr(vehicle, name)
        assert abs(calibration.values[name] - getattr(vehicle, name)) < 4 * sigma
    noise_hat = calibration.tests[0].noise
    for k, channel in enumerate(("yaw_rate", "lateral_acceleration", "roll_angle")):
        assert noise_hat[channel] == pytest.approx(noise[k], rel=0.15)  # sigma-hat from the residuals (C8)
    rho = calibration.correlation
    assert rho["yaw_inertia"]["yaw_inertia"] == pytest.approx(1.0)
    front, rear = "cornering_stiffness_front", "cornering_stiffness_rear"
    assert rho[front][rear] == pytest.approx(rho[rear][front], rel=1e-12) and -1 < rho[front][rear] < 1
    json.dumps(calibration.to_dict())


def test_the_2_sigma_intervals_cover_the_truth_in_95_percent_of_200_draws(car):
    """Data made by rolldesign's state space (scipy lsim) with known parameters and Gaussian noise: the
    true values inside +/- 2 sigma in about 95 % of 200 seeded draws, for every parameter."""
    vehicle, design = car
    t, steer = step_input(61, 0.05)  # a 3 s record at 20 Hz: small, and exact for the discretisation (C2)
    clean = step_outputs(vehicle, design, V, t, steer)
    noise = (np.radians(0.2), 0.1, 0.0)
    inside = np.zeros((200, 3), bool)
    for draw in range(200):
        rng = np.random.default_rng(1000 + draw)
        test = step_measurement(t, steer, clean, V, rng, noise, roll=False)
        calibration = rd.calibrate(vehicle, design, [test], parameters=list(NAMES))
        assert calibration.converged
        inside[draw] = [abs(calibration.values[n] - getattr(vehicle, n)) <= 2 * calibration.std[n] for n in NAMES]
    coverage = inside.mean(axis=0)
    # binomial: 200 draws at p = 0.954 have a standard deviation of 1.5 %
    assert np.all((coverage > 0.90) & (coverage < 0.995)), coverage


def test_kc_regression_gives_the_rig_values_with_sigma_and_warns_where_the_car_differs(car, tmp_path):
    vehicle, design = car
    rng = np.random.default_rng(11)
    roll = np.radians(np.linspace(-3, 3, 13))
    moment_noise = 30.0
    channels = {
        "roll_angle": roll,
        "roll_moment_front": 70e3 * roll + rng.normal(0, moment_noise, 13),
        "roll_moment_rear": design.roll_stiffness_rear * roll,
        "camber_front": design.camber_rate_front * roll,  # exactly the car's: no warning
        "toe_rear": design.roll_steer_rear * roll,
        "roll_centre_height_front": design.roll_centre_height_front + np.tile([-1e-3, 1e-3], 7)[:13],
    }
    path = write_test(tmp_path / "kc.csv", "kc_roll", channels)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        calibration = rd.calibrate(vehicle, design, [path])
    lines = [str(w.message) for w in caught if issubclass(w.category, rd.RolldesignWarning)]
    assert len(lines) == 1 and "K&C roll_stiffness_front = 69.9" in lines[0] and "\n" not in lines[0]
    slope, cov = np.polyfit(roll, rd.read_test(path).channels["roll_moment_front"], 1, cov="unscaled")
    residual = rd.read_test(path).channels["roll_moment_front"] - np.polyval(slope, roll)
    sigma = np.sqrt(cov[0, 0] * residual @ residual / (13 - 2))
    assert calibration.values["roll_stiffness_front"] == pytest.approx(slope[0], rel=1e-9)
    assert calibration.std["roll_stiffness_front"] == pytest.approx(sigma, rel=1e-6)
    assert calibration.design.roll_stiffness_front == calibration.values["roll_stiffness_front"]
    assert calibration.values["camber_rate_front"] == pytest.approx(design.camber_rate_front, rel=1e-6)
    heights = channels["roll_centre_height_front"]
    assert calibration.values["roll_centre_height_front"] == pytest.approx(heights.mean(), rel=1e-12)
    assert calibration.std["roll_centre_height_front"] == pytest.approx(heights.std(ddof=1) / np.sqrt(13), rel=1e-9)
    assert calibration.names == ()  # nothing dynamic to fit


def test_bad_calibration_arguments_are_one_line_errors(car):
    vehicle, design = car
    steady = steady_state_test(vehicle, design, V)
    with pytest.raises(rd.InputError, match=r"parameters: 'yaw_inertai' is not a Vehicle or Design field \(did you"):
        rd.calibrate(vehicle, design, [steady], parameters=["yaw_inertai"])
    with pytest.raises(rd.InputError, match="expected at least one measured test"):
        rd.calibrate(vehicle, design, [])
    with pytest.raises(rd.InputError, match=r"priors: 'mass' is not a fitted parameter"):
        rd.calibrate(vehicle, design, [steady], priors={"mass": "10 kg"})
