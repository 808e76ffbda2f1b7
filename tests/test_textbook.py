"""Abe's chapter 6 Problems 6.1-6.3 (theory section 10), from the model's own metrics."""

from __future__ import annotations

import math

import pytest
from conftest import textbook_car

import rolldesign as rd
from rolldesign.units import convert


def test_problem_6_1_roll_angle_at_half_g():
    vehicle, design = textbook_car()
    g = vehicle.gravity
    m = rd.evaluate(vehicle, design, 20.0, lateral_acceleration=0.5 * g)
    assert m["roll_arm"] == pytest.approx(0.52)
    assert math.degrees(m["roll_angle"]) == pytest.approx(2.20, abs=0.005)
    assert math.degrees(m["roll_gradient"]) * g == pytest.approx(4.41, abs=0.005)


def test_problem_6_2_load_transfer_at_half_g():
    vehicle, design = textbook_car()
    m = rd.evaluate(vehicle, design, 20.0)
    half_g = 0.5 * vehicle.gravity
    assert m["load_transfer_front"] * half_g == pytest.approx(1666, abs=1.0)
    assert m["load_transfer_rear"] * half_g == pytest.approx(897, abs=1.0)


def test_problem_6_3_compliance_steer_reduces_cornering_stiffness_by_ten_percent():
    from rolldesign.model import handling

    vehicle, _ = textbook_car(compliance_steer_front="0.00185 rad/kN", cornering_stiffness_front="60 kN/rad")
    assert handling.compliance_factor_front(vehicle) == pytest.approx(0.900, abs=5e-4)
    assert handling.cornering_stiffness_front(vehicle) == pytest.approx(0.9 * 60e3, rel=1e-3)


def test_problem_6_4_camber_rate_acts_like_roll_steer_scaled_by_camber_to_cornering_stiffness():
    # K_c = K/10: a camber rate 10x a rear roll steer rate has the same effect on A' (with opposite sign
    # at the rear, since rear camber with the roll is oversteering).
    vehicle, design = textbook_car()
    steer = rd.evaluate(vehicle, design.replace(roll_steer_rear=0.02), 20.0)["equivalent_stability_factor"]
    camber = rd.evaluate(vehicle, design.replace(camber_rate_front=0.2), 20.0)["equivalent_stability_factor"]
    assert camber == pytest.approx(steer, rel=1e-12)


def test_units_in_deg_per_g_use_standard_gravity():
    assert convert(1.0, "deg/g", "rad/(m/s**2)") == pytest.approx(math.radians(1) / 9.80665)
    assert convert(1.0, "Hz", "rad/s") == pytest.approx(2 * math.pi)
