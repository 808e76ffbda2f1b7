"""Calibration on the other test kinds and tyre models: a frequency response alone, a car with
load-sensitive tyres (its steady state solved on the tyre curves, C1), and stated priors (C6)."""

from __future__ import annotations

import numpy as np
import pytest
from calibration_data import frequency_test, off_by, steady_state_test
from conftest import SEDAN, SEDAN_TYRES

import rolldesign as rd
from rolldesign.car.test_files import Measurement

V = 100 / 3.6
NAMES = ["yaw_inertia", "cornering_stiffness_front", "cornering_stiffness_rear"]


def test_a_frequency_response_identifies_stiffnesses_and_yaw_inertia():
    vehicle, design = rd.load(SEDAN)
    sweep = frequency_test(vehicle, design, V, frequencies_hz=np.geomspace(0.1, 4.0, 15))
    start = off_by(vehicle, cornering_stiffness_front=1.25, cornering_stiffness_rear=0.75, yaw_inertia=1.1)
    calibration = rd.calibrate(start, design, [sweep], parameters=NAMES)
    assert calibration.converged
    for name in NAMES:
        assert calibration.values[name] == pytest.approx(getattr(vehicle, name), rel=1e-6)


def test_a_load_sensitive_car_is_calibrated_on_its_own_tyre_curves():
    """Steady-state data made by `evaluate` on the car's load-sensitive tyres up to 0.6 g (where the
    steer is no longer linear in a_y): the fit on the same tyre model recovers K_f, K_r (C1)."""
    vehicle, design = rd.load(SEDAN_TYRES)
    a_y = np.linspace(0.5, 6.0, 12)
    rows = [rd.evaluate(vehicle, design, V, a, metrics=["steer_angle", "roll_angle", "side_slip_angle"]) for a in a_y]
    channels = {
        "speed": np.full(12, V),
        "lateral_acceleration": a_y,
        "yaw_rate": a_y / V,
        **{c: np.array([r[c] for r in rows]) for c in ("steer_angle", "roll_angle", "side_slip_angle")},
    }
    steer = channels["steer_angle"]
    assert (steer[-1] / a_y[-1]) / (steer[0] / a_y[0]) > 1.02  # the data are nonlinear
    test = Measurement("steady_state", channels, name="steady")
    start = off_by(vehicle, cornering_stiffness_front=1.2, cornering_stiffness_rear=0.85)
    calibration = rd.calibrate(start, design, [test])
    assert calibration.converged
    for name in ("cornering_stiffness_front", "cornering_stiffness_rear"):
        assert calibration.values[name] == pytest.approx(getattr(vehicle, name), rel=1e-6)


def test_a_stated_prior_holds_what_the_data_cannot_determine():
    """Steady-state steer alone does not separate K_f and K_r; a prior on K_r (its stated sigma) does:
    K_r's sigma is then at most the prior's, and both get one."""
    vehicle, design = rd.load(SEDAN)
    test = steady_state_test(vehicle, design, V, np.random.default_rng(4), noise=(np.radians(0.02), 0.0, 0.0))
    calibration = rd.calibrate(vehicle, design, [test], priors={"cornering_stiffness_rear": "1 kN/rad"})
    assert calibration.std["cornering_stiffness_rear"] <= 1000.0 * (1 + 1e-9)
    assert calibration.std["cornering_stiffness_front"] is not None and not calibration.not_identified
    with pytest.raises(rd.InputError, match=r"priors\.cornering_stiffness_rear = '-1 kN/rad': expected a sigma > 0"):
        rd.calibrate(vehicle, design, [test], priors={"cornering_stiffness_rear": "-1 kN/rad"})
