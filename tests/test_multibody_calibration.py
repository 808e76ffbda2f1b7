"""Issue 28's goal on data the model did not make: CommonRoad's multibody car (tests/multibody.py), its
step-steer and constant-speed steady-state tests at 80 km/h with noise, calibrated from a car whose
cornering stiffnesses are 25 % off, predicts the multibody car at 120 km/h (held out, a smaller steer
for a similar lateral acceleration) within 2 % on the yaw-rate gain and 5 % on the response time."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal

import rolldesign as rd
from rolldesign.calibration.metrics import step_features

multibody = pytest.importorskip("multibody")

TRAIN, HELD_OUT = 80 / 3.6, 120 / 3.6
STEP = math.radians(1.0)  # road wheel: a_y about 3.4 m/s^2 at 80 km/h
HELD_OUT_STEP = math.radians(0.45)  # about 3.3 m/s^2 at 120 km/h: the same small-amplitude regime
LEVELS = [0.5 + 1.5 * k for k in range(5)]  # the steady-state test: 5 steer levels of 0.25 deg, 1.5 s each
NOISE_STEP = (math.radians(0.05), 0.02, math.radians(0.01))  # yaw rate, a_y, roll
NOISE_STEADY = (math.radians(0.005), math.radians(0.01))  # steer, roll


@pytest.fixture(scope="session")
def simulations():
    """The three multibody runs (about 15 s of simulated driving), once per session."""
    p = multibody.parameters()
    step = multibody.simulate(p, TRAIN, [(0.5, STEP)], 3.5, 0.02)
    stair = multibody.simulate(p, TRAIN, [(t, math.radians(0.25)) for t in LEVELS], LEVELS[-1] + 1.5, 0.05)
    held = multibody.simulate(p, HELD_OUT, [(0.5, HELD_OUT_STEP)], 3.5, 0.02)
    return p, step, stair, held


def _model_step(vehicle, design, t, steer, speed):
    """The 3-DOF model's yaw rate driven by a measured steer (scipy lsim, independent of C2-C4)."""
    ss = rd.state_space(vehicle, design, speed)
    _, y, _ = scipy.signal.lsim((ss.A, ss.B, ss.C, ss.D), steer, t, interp=True)
    return y[:, 0]


def test_calibrated_on_80_kmh_tests_it_predicts_the_multibody_car_at_120_kmh(simulations):
    p, (t1, step, _), (t2, stair, speed2), (t3, held, _) = simulations
    rng = np.random.default_rng(28)
    levels = [*LEVELS[1:], LEVELS[-1] + 1.5]
    tests = [
        multibody.step_test(t1, step, TRAIN, rng, NOISE_STEP, "step 80 km/h"),
        multibody.steady_state_test(t2, stair, speed2, levels, rng, NOISE_STEADY, "steady 80 km/h"),
    ]
    # the steady points are settled: the yaw rate 0.2 s before each level's end is within 0.2 %
    ends = [int(np.searchsorted(t2, end - 1e-9)) - 1 for end in levels]
    np.testing.assert_allclose(stair["yaw_rate"][np.array(ends) - 4], stair["yaw_rate"][ends], rtol=2e-3)

    vehicle, design = multibody.rolldesign_car(p)
    start = vehicle.replace(
        cornering_stiffness_front=1.25 * vehicle.cornering_stiffness_front,
        cornering_stiffness_rear=0.75 * vehicle.cornering_stiffness_rear,
    )
    calibration = rd.calibrate(start, design, tests)
    assert calibration.converged
    assert calibration.names == ("yaw_inertia", "cornering_stiffness_front", "cornering_stiffness_rear", "roll_damping")
    for name in calibration.names:  # sigma for everything these tests identify
        assert 0 < calibration.std[name] < 0.1 * calibration.values[name], name

    # held out: the multibody car at 120 km/h
    measured = step_features(t3, held["steer_angle"], held["yaw_rate"])
    for car, gain_tolerance, time_tolerance in ((calibration, 0.02, 0.05), (None, None, None)):
        v, d = (calibration.vehicle, calibration.design) if car else (start, design)
        gain = rd.evaluate(v, d, HELD_OUT, metrics="yaw_rate_gain")["yaw_rate_gain"]
        response = _model_step(v, d, t3, held["steer_angle"], HELD_OUT)
        predicted = step_features(t3, held["steer_angle"], response)
        gain_error = gain / measured["yaw_rate_gain"] - 1
        time_error = predicted["yaw_rate_response_time"] / measured["yaw_rate_response_time"] - 1
        if car:
            assert abs(gain_error) < gain_tolerance, gain_error
            assert abs(time_error) < time_tolerance, time_error
        else:  # the starting car does not: the calibration did the work
            assert abs(gain_error) > 0.05, gain_error
