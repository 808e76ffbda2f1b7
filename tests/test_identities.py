"""Exact identities between the model's parts (theory sections 6-8), for random valid cars."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import hand_matrices, random_cars, textbook_car
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import rolldesign as rd


@st.composite
def cars(draw, roll_effects: bool = True):
    vehicle, design = draw(random_cars(roll_effects))
    speed = draw(st.floats(3.0, 60.0, allow_nan=False))
    m = rd.evaluate(vehicle, design, speed) if _roll_stable(vehicle, design) else None
    assume(m is not None and abs(1 + m["equivalent_stability_factor"] * speed**2) > 0.05)
    return vehicle, design, speed


def _roll_stable(vehicle, design) -> bool:
    from rolldesign.model.geometry import effective_roll_stiffness

    return effective_roll_stiffness(vehicle, design) > 0.05 * design.roll_stiffness_total


@settings(max_examples=60, deadline=None)
@given(cars())
def test_three_dof_steady_state_equals_equivalent_two_dof(car):
    vehicle, design, speed = car
    steady = rd.state_space(vehicle, design, speed).steady_state()
    m = rd.evaluate(vehicle, design, speed)
    gain = m["yaw_rate_gain"]
    assert steady["yaw_rate"] == pytest.approx(gain, rel=1e-8)
    # a_y = V r and the steady roll angle of section 3
    assert steady["lateral_acceleration"] == pytest.approx(speed * gain, rel=1e-8)
    assert steady["roll_angle"] == pytest.approx(m["roll_gradient"] * speed * gain, rel=1e-8)
    # the cornering module's side slip and steer angle at any a_y give the same beta / delta
    a_y = 3.0
    at = rd.evaluate(vehicle, design, speed, lateral_acceleration=a_y)
    assert steady["side_slip"] == pytest.approx(at["side_slip_angle"] / at["steer_angle"], rel=1e-7, abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(cars())
def test_steer_angle_is_kinematic_plus_understeer_gradient(car):
    vehicle, design, speed = car
    a_y = 4.0
    m = rd.evaluate(vehicle, design, speed, lateral_acceleration=a_y)
    kinematic = vehicle.wheelbase * a_y / speed**2
    assert m["steer_angle"] - kinematic == pytest.approx(m["understeer_gradient"] * a_y, rel=1e-9, abs=1e-13)


@settings(max_examples=40, deadline=None)
@given(cars())
def test_equivalent_stability_factor_does_not_depend_on_speed(car):
    vehicle, design, speed = car
    slow = rd.evaluate(vehicle, design, speed)
    fast = rd.evaluate(vehicle, design, 2.5 * speed)
    assert fast["equivalent_stability_factor"] == pytest.approx(slow["equivalent_stability_factor"], rel=1e-12)
    assert slow["equivalent_stability_factor"] == pytest.approx(
        slow["stability_factor"] + slow["roll_stability_factor"], rel=1e-12
    )


def _effective(vehicle):
    kf = vehicle.cornering_stiffness_front / (1 + vehicle.compliance_steer_front * vehicle.cornering_stiffness_front)
    kr = vehicle.cornering_stiffness_rear / (1 + vehicle.compliance_steer_rear * vehicle.cornering_stiffness_rear)
    return kf, kr


@settings(max_examples=40, deadline=None)
@given(cars())
def test_natural_frequency_forms_agree(car):
    """P'^2 = P^2 + 4 K_f K_r l^2 B / (m I) = (2 l / (m k V))^2 K_f K_r (1 + A' V^2) (6.49-6.50)."""
    vehicle, design, V = car
    m = rd.evaluate(vehicle, design, V)
    kf, kr = _effective(vehicle)
    mass, inertia, l = vehicle.mass, vehicle.yaw_inertia, vehicle.wheelbase
    lf, lr = vehicle.cg_to_front_axle, vehicle.cg_to_rear_axle
    p2 = 4 * kf * kr * l**2 / (mass * inertia * V**2) - 2 * (lf * kf - lr * kr) / inertia
    expected = p2 + 4 * kf * kr * l**2 * m["roll_stability_factor"] / (mass * inertia)
    assert m["natural_frequency_squared"] == pytest.approx(expected, rel=1e-9)
    k = math.sqrt(inertia / mass)
    k_form = (2 * l / (mass * k * V)) ** 2 * kf * kr * (1 + m["equivalent_stability_factor"] * V**2)
    assert m["natural_frequency_squared"] == pytest.approx(k_form, rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(cars(roll_effects=False))
def test_without_roll_effects_frequency_and_damping_are_chapter_3(car):
    vehicle, design, V = car
    m = rd.evaluate(vehicle, design, V)
    assume(m["oscillatory_yaw_mode"])
    kf, kr = _effective(vehicle)
    mass, inertia, l = vehicle.mass, vehicle.yaw_inertia, vehicle.wheelbase
    lf, lr = vehicle.cg_to_front_axle, vehicle.cg_to_rear_axle
    two_d = 2 * (kf + kr) / (mass * V) + 2 * (lf**2 * kf + lr**2 * kr) / (inertia * V)
    p2 = 4 * kf * kr * l**2 / (mass * inertia * V**2) - 2 * (lf * kf - lr * kr) / inertia
    assert m["roll_stability_factor"] == 0.0
    assert m["natural_frequency"] == pytest.approx(math.sqrt(p2), rel=1e-10)
    assert m["damping_ratio"] == pytest.approx(two_d / (2 * math.sqrt(p2)), rel=1e-10)
    stability = -mass / (2 * l**2) * (lf * kf - lr * kr) / (kf * kr)
    assert m["stability_factor"] == pytest.approx(stability, rel=1e-12)


def test_compliance_scales_camber_thrust_like_cornering_force():
    """Compliance steer e = 1/(1+cK) scales the whole tyre force, so B (ratios K_c/K only) is unchanged."""
    vehicle, design = textbook_car(camber_rate_front=0.5, camber_rate_rear=0.4, roll_steer_rear=0.05)
    stiff = rd.evaluate(vehicle, design, 25.0)
    compliant = rd.evaluate(vehicle.replace(compliance_steer_front=2e-6, compliance_steer_rear=1e-6), design, 25.0)
    assert compliant["roll_stability_factor"] == pytest.approx(stiff["roll_stability_factor"], rel=1e-12)
    assert compliant["stability_factor"] > stiff["stability_factor"]  # front compliance is understeering


def test_state_space_matches_the_theory_sheet_assembled_by_hand():
    vehicle, design = textbook_car(
        roll_yaw_product=30.0,
        roll_centre_height_front=0.05,
        roll_centre_height_rear=0.1,
        camber_rate_front=0.6,
        camber_rate_rear=0.3,
        roll_steer_front=-0.02,
        roll_steer_rear=0.04,
    )
    V = 22.0
    M, F, H = hand_matrices(vehicle, design, V)
    ss = rd.state_space(vehicle, design, V)
    np.testing.assert_allclose(ss.A, np.linalg.solve(M, F), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(ss.B.ravel(), np.linalg.solve(M, H), rtol=1e-12)
    assert ss.states == ("side_slip", "yaw_rate", "roll_angle", "roll_rate")
