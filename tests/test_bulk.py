"""Bulk evaluation: numpy-array fields broadcast like numpy and give exactly the one-car numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SEDAN_TYRES, random_cars
from hypothesis import given, settings
from hypothesis import strategies as st

import rolldesign as rd
from rolldesign.model.registry import MODE_METRICS, RESPONSE_METRICS, STEADY_STATE_METRICS


def _same(a: float, b: float, rtol: float = 1e-13) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b or abs(a - b) <= rtol * max(abs(a), abs(b))


def _check_against_single_cars(vehicle, design, speeds, a_y, kf, hr):
    many = rd.evaluate(
        vehicle,
        design.replace(roll_stiffness_front=kf[:, None], roll_centre_height_rear=hr),
        speeds[:, None, None],
        a_y,
    )
    shape = (len(speeds), len(kf), len(hr))
    assert all(value.shape == shape for value in many.values())
    checked = 0
    for i, speed in enumerate(speeds):
        for j, front in enumerate(kf):
            for k, rear in enumerate(hr):
                one = design.replace(roll_stiffness_front=front, roll_centre_height_rear=rear)
                try:
                    single = rd.evaluate(vehicle, one, speed, a_y)
                except rd.RollInstabilityError:
                    assert many["roll_stable"][i, j, k] == 0.0
                    assert all(
                        math.isnan(many[n][i, j, k])
                        for n in STEADY_STATE_METRICS
                        if n != "stability_factor" and n != "effective_roll_stiffness"
                    )
                    continue
                for name, value in single.items():
                    assert _same(value, float(many[name][i, j, k])), (name, value, many[name][i, j, k])
                checked += 1
    return checked


def test_arrays_broadcast_and_equal_the_single_car_numbers(sedan):
    vehicle, design = sedan
    kf = np.linspace(1e4, 9e4, 6)
    hr = np.array([0.0, 0.08, 0.16, 0.6])  # 0.6 m: roll axis above the CG for stiff fronts
    checked = _check_against_single_cars(vehicle, design, np.array([12.0, 30.0]), 3.0, kf, hr)
    assert checked >= 40


def test_load_sensitive_arrays_flag_what_a_single_car_raises():
    vehicle, design = rd.load(SEDAN_TYRES)
    single = rd.evaluate(vehicle, design, 25.0)
    limit = single["lateral_acceleration_limit"]
    a_y = np.array([0.0, 0.5 * limit, 0.9 * limit, 1.05 * limit])
    many = rd.evaluate(vehicle, design, 25.0, a_y)
    np.testing.assert_array_equal(many["steady_state_exists"], [1, 1, 1, 0])
    for k in range(3):
        one = rd.evaluate(vehicle, design, 25.0, float(a_y[k]))
        for name, value in one.items():
            assert _same(value, float(many[name][k]), rtol=1e-12), name
    with pytest.raises(rd.LimitExceededError):
        rd.evaluate(vehicle, design, 25.0, float(a_y[3]))
    # beyond the limit: the per-a_y metrics are NaN, the a_y-independent ones stay
    assert math.isnan(many["steer_angle"][3]) and math.isnan(many["front_slip_angle"][3])
    assert many["lateral_acceleration_limit"][3] == pytest.approx(limit, rel=1e-14)
    assert many["roll_gradient"][3] == pytest.approx(single["roll_gradient"], rel=1e-14)


def test_vehicle_and_tyre_fields_may_be_arrays_too(sedan):
    vehicle, design = sedan
    masses = np.array([1300.0, 1500.0, 1700.0])
    many = rd.evaluate(vehicle.replace(mass=masses, sprung_mass=0.9 * masses), design, 27.0)
    for k, mass in enumerate(masses):
        one = rd.evaluate(vehicle.replace(mass=mass, sprung_mass=0.9 * mass), design, 27.0)
        assert many["understeer_gradient"][k] == pytest.approx(one["understeer_gradient"], rel=1e-14)
    tyred, tyre_design = rd.load(SEDAN_TYRES)
    mu = np.array([0.9, 1.0, 1.1])
    front = tyred.tyre.front.replace(peak_friction=mu)
    many = rd.evaluate(tyred.replace(tyre=rd.TyreModel(front, tyred.tyre.rear)), tyre_design, 25.0, "0.4 g")
    for k in range(3):
        one_tyre = rd.TyreModel(tyred.tyre.front.replace(peak_friction=float(mu[k])), tyred.tyre.rear)
        one = rd.evaluate(tyred.replace(tyre=one_tyre), tyre_design, 25.0, "0.4 g")
        assert many["lateral_acceleration_limit_front"][k] == pytest.approx(one["lateral_acceleration_limit_front"])
    assert np.all(np.diff(many["lateral_acceleration_limit_front"]) > 0)


def test_metrics_selection_and_flags(sedan):
    vehicle, design = sedan
    result = rd.evaluate(vehicle, design.replace(roll_steer_rear=np.linspace(0, 0.1, 5)), 30.0, metrics=["roll_angle"])
    steady_flags = {"roll_stable", "understeering", "oversteering", "above_critical_speed", "oscillatory_yaw_mode"}
    assert set(result) == {"roll_angle", *steady_flags}
    with_modes = rd.evaluate(vehicle, design, 30.0, metrics=["yaw_damping_ratio"])
    assert with_modes["modes_converged"] == 1.0 and "directionally_stable" in with_modes
    with pytest.raises(rd.InputError, match="unknown metric 'roll_angel'.*did you mean 'roll_angle'"):
        rd.evaluate(vehicle, design, 30.0, metrics=["roll_angel"])


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"roll_stiffness_front": np.array([4e4, np.nan])},
            r"design\.roll_stiffness_front\[1\] = nan: expected a finite",
        ),
        ({"roll_stiffness_front": np.array([[4e4], [-1.0]])}, r"design\.roll_stiffness_front\[1, 0\] = -1: expected"),
        ({"roll_stiffness_front": np.array([True, False])}, r"design\.roll_stiffness_front = array of bool"),
        ({"roll_stiffness_front": np.array([], dtype=float)}, r"design\.roll_stiffness_front = empty array"),
        (
            {"roll_stiffness_front": np.ones(3), "roll_steer_rear": np.ones(4)},
            r"do not broadcast together: design\.roll_stiffness_front \(3,\), design\.roll_steer_rear \(4,\)",
        ),
    ],
)
def test_bad_arrays_name_the_element(sedan, changes, message):
    with pytest.raises(rd.InputError, match=message):
        sedan[1].replace(**changes)


def test_bad_speed_arrays_and_shapes(sedan):
    vehicle, design = sedan
    with pytest.raises(rd.InputError, match=r"speed\[2\] = 0 m/s: expected a forward speed > 0"):
        rd.evaluate(vehicle, design, np.array([10.0, 20.0, 0.0]))
    with pytest.raises(rd.InputError, match="do not broadcast"):
        rd.evaluate(vehicle, design.replace(roll_steer_rear=np.zeros(3)), np.array([10.0, 20.0]))
    with pytest.raises(rd.InputError, match=r"sprung_mass\[1\] = 1800: expected at most vehicle\.mass\[1\] = 1500"):
        vehicle.replace(sprung_mass=np.array([1000.0, 1800.0]))


def test_batch_arrays_are_read_only_copies(sedan):
    values = np.array([3e4, 5e4])
    design = sedan[1].replace(roll_stiffness_front=values)
    values[0] = -1.0  # the caller's array changing later does not change the design
    assert design.roll_stiffness_front[0] == 3e4
    with pytest.raises(ValueError):
        design.roll_stiffness_front[0] = 1.0
    assert design.shape == (2,) and sedan[1].shape == ()


#: Which flag, at 0, explains a NaN in which metrics (an independent statement of `rd.FLAGS`).
def _explained(name: str, r: dict, k=()) -> bool:
    flag = lambda f: f in r and float(np.asarray(r[f])[k]) == 0.0
    if flag("roll_stable"):
        return True
    if name == "characteristic_speed":
        return flag("understeering")
    if name == "critical_speed":
        return flag("oversteering")
    if name in ("natural_frequency", "damping_ratio"):
        return flag("oscillatory_yaw_mode")
    if name in ("yaw_natural_frequency", "yaw_damping_ratio") and flag("yaw_mode_defined"):
        return True
    if name in ("roll_natural_frequency", "roll_damping_ratio") and flag("roll_mode_defined"):
        return True
    if name == "yaw_rate_response_time" and flag("yaw_rate_response_in_range"):
        return True
    if name == "yaw_rate_bandwidth" and flag("yaw_rate_bandwidth_in_range"):
        return True
    if name in ("yaw_rate_peak_time", "yaw_rate_overshoot", "roll_angle_overshoot") and flag("step_peaks_proven"):
        return True
    if name in (*MODE_METRICS, *RESPONSE_METRICS):
        return (
            flag("roll_inertia_consistent")
            or flag("modes_converged")
            or (name in RESPONSE_METRICS and flag("directionally_stable"))
        )
    return False


@settings(max_examples=60, deadline=None)
@given(random_cars(), st.floats(1.0, 70.0), st.floats(-9.0, 9.0))
def test_evaluate_never_returns_nan_without_a_flag(car, speed, a_y):
    vehicle, design = car
    try:
        single = rd.evaluate(vehicle, design, speed, a_y)
    except rd.RollInstabilityError:
        single = None
    if single is not None:
        unexplained = [n for n, x in single.items() if math.isnan(x) and not _explained(n, single)]
        assert not unexplained, unexplained
    # the same car among others in one bulk call: same flags, same NaNs
    many = rd.evaluate(vehicle, design.replace(roll_steer_rear=np.array([design.roll_steer_rear, 0.0])), speed, a_y)
    for name, values in many.items():
        if math.isnan(values[0]):
            assert _explained(name, many, (0,)), name
        if single is not None and name in single:
            assert _same(single[name], float(values[0])), name
        elif single is None:
            assert many["roll_stable"][0] == 0.0


def test_steady_state_metrics_constant_lists_every_closed_form_metric():
    transient = {*MODE_METRICS, *RESPONSE_METRICS, "mode_residual", "yaw_mode_participation", "reduced_roll_inertia"}
    assert set(STEADY_STATE_METRICS) == set(rd.METRICS) - transient
    assert len(STEADY_STATE_METRICS) == 30


def test_threaded_bulk_evaluation_is_bit_identical_to_one_thread(sedan, monkeypatch):
    from rolldesign.compute import vectorize

    vehicle, design = sedan
    rng = np.random.default_rng(3)
    n = 3 * vectorize.CHUNK + 17  # several chunks, a ragged last one: the threaded path
    many = design.replace(
        roll_stiffness_front=rng.uniform(2e4, 9e4, n), roll_centre_height_rear=rng.uniform(0.0, 0.2, n)
    )
    monkeypatch.setattr(vectorize, "THREADS", 2)
    threaded = rd.evaluate(vehicle, many, 30.0, "0.4 g", metrics=STEADY_STATE_METRICS)
    monkeypatch.setattr(vectorize, "THREADS", 1)
    serial = rd.evaluate(vehicle, many, 30.0, "0.4 g", metrics=STEADY_STATE_METRICS)
    for name in threaded:
        np.testing.assert_array_equal(threaded[name], serial[name], err_msg=name)
    k = n - 1  # a design in the last chunk equals its single-car evaluation
    one = design.replace(
        roll_stiffness_front=float(many.roll_stiffness_front[k]),
        roll_centre_height_rear=float(many.roll_centre_height_rear[k]),
    )
    single = rd.evaluate(vehicle, one, 30.0, "0.4 g", metrics=STEADY_STATE_METRICS)
    assert all(_same(single[name], float(threaded[name][k]), rtol=0) for name in single)
