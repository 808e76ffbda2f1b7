"""Shared cars for the tests."""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings
from hypothesis import strategies as st

import rolldesign as rd

# CI (CI=true) draws hypothesis's examples from a fixed seed, so a landing is never decided by the draw;
# locally every run explores new examples
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "rolldesign" / "examples"
SEDAN = EXAMPLES / "sedan.toml"
SEDAN_TYRES = EXAMPLES / "sedan_tyres.toml"
DEFAULT_STUDY = EXAMPLES / "default_study.toml"
STUDIES = ROOT / "studies"


@cache
def _abe_problems_car() -> tuple[rd.Vehicle, rd.Design]:
    return rd.load(EXAMPLES / "abe_problems.toml")


def textbook_car(**changes) -> tuple[rd.Vehicle, rd.Design]:
    """The car of Abe's Problems 6.1-6.2 (rolldesign/examples/abe_problems.toml): m_S = 1400 kg,
    h_s = 0.52 m, roll axis on the ground; ``changes`` replace Vehicle or Design fields."""
    vehicle, design = _abe_problems_car()
    vehicle_fields = rd.Vehicle.field_names()
    return (
        vehicle.replace(**{k: v for k, v in changes.items() if k in vehicle_fields}),
        design.replace(**{k: v for k, v in changes.items() if k not in vehicle_fields}),
    )


def oversteering_textbook_car() -> tuple[rd.Vehicle, rd.Design]:
    """The textbook car with a soft rear axle and no camber thrust: oversteering, critical speed ~30 m/s."""
    return textbook_car(cornering_stiffness_rear=30e3, camber_stiffness_front=0.0, camber_stiffness_rear=0.0)


@pytest.fixture
def sedan() -> tuple[rd.Vehicle, rd.Design]:
    return rd.load(SEDAN)


def hand_matrices(v, d, V):
    """M, F, H of theory section 8 typed from the sheet (no compliance steer)."""
    kf, kr, kcf, kcr = (
        v.cornering_stiffness_front,
        v.cornering_stiffness_rear,
        v.camber_stiffness_front,
        v.camber_stiffness_rear,
    )
    lf, lr, ms = v.cg_to_front_axle, v.cg_to_rear_axle, v.sprung_mass
    hs = v.cg_height - (d.roll_centre_height_front * lr + d.roll_centre_height_rear * lf) / v.wheelbase
    y_phi = d.roll_steer_front * kf + d.roll_steer_rear * kr - d.camber_rate_front * kcf - d.camber_rate_rear * kcr
    n_phi = lf * d.roll_steer_front * kf - lr * d.roll_steer_rear * kr - lf * d.camber_rate_front * kcf
    n_phi += lr * d.camber_rate_rear * kcr
    ixz = v.roll_yaw_product
    M = np.array(
        [
            [v.mass * V, 0, 0, -ms * hs],
            [0, v.yaw_inertia, 0, -ixz],
            [-ms * hs * V, -ixz, 0, v.roll_inertia],
            [0, 0, 1, 0],
        ]
    )
    F = np.array(
        [
            [-2 * (kf + kr), -(v.mass * V + 2 * (lf * kf - lr * kr) / V), 2 * y_phi, 0],
            [-2 * (lf * kf - lr * kr), -2 * (lf**2 * kf + lr**2 * kr) / V, 2 * n_phi, 0],
            [0, ms * hs * V, -(d.roll_stiffness_total - ms * v.gravity * hs), -v.roll_damping],
            [0, 0, 0, 1],
        ]
    )
    H = np.array([2 * kf, 2 * lf * kf, 0, 0])
    return M, F, H


@st.composite
def random_cars(draw, roll_effects: bool = True):
    """Random valid cars (vehicle, design) over the range of road cars; without roll effects the
    camber and roll-steer rates and I_xz are 0."""
    f = lambda lo, hi: draw(st.floats(lo, hi, allow_nan=False))
    mass = f(800, 3000)
    vehicle = rd.Vehicle(
        mass=mass,
        sprung_mass=mass * f(0.75, 0.95),
        yaw_inertia=mass * f(1.0, 2.5),
        roll_inertia=mass * f(0.2, 0.6),
        roll_yaw_product=mass * f(-0.05, 0.05) if roll_effects else 0.0,
        cg_to_front_axle=f(0.9, 1.7),
        cg_to_rear_axle=f(0.9, 1.7),
        cg_height=f(0.35, 0.8),
        track_front=f(1.3, 1.8),
        track_rear=f(1.3, 1.8),
        cornering_stiffness_front=f(2e4, 1.2e5),
        cornering_stiffness_rear=f(2e4, 1.2e5),
        camber_stiffness_front=f(0, 1e4),
        camber_stiffness_rear=f(0, 1e4),
        roll_damping=f(500, 1e4),
        compliance_steer_front=f(0, 4e-6),
        compliance_steer_rear=f(0, 4e-6),
    )
    rates = (lambda lo, hi: f(lo, hi)) if roll_effects else (lambda lo, hi: 0.0)
    design = rd.Design(
        roll_stiffness_front=f(1e4, 1.5e5),
        roll_stiffness_rear=f(1e4, 1.5e5),
        roll_centre_height_front=f(-0.05, 0.2),
        roll_centre_height_rear=f(-0.05, 0.25),
        camber_rate_front=rates(-1, 1),
        camber_rate_rear=rates(-1, 1),
        roll_steer_front=rates(-0.15, 0.15),
        roll_steer_rear=rates(-0.15, 0.15),
    )
    return vehicle, design
