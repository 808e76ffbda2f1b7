"""Shared cars for the tests."""

from __future__ import annotations

from pathlib import Path

import pytest

import rolldesign as rd

ROOT = Path(__file__).resolve().parents[1]
SEDAN = ROOT / "rolldesign" / "examples" / "sedan.toml"


def textbook_car(**changes) -> tuple[rd.Vehicle, rd.Design]:
    """The car of Abe's Problems 6.1-6.2: m_S = 1400 kg, h_s = 0.52 m, roll axis on the ground."""
    vehicle = dict(
        mass=1500.0,
        sprung_mass=1400.0,
        yaw_inertia=2500.0,
        roll_inertia=500.0,
        cg_to_front_axle=1.1,
        cg_to_rear_axle=1.6,
        cg_height=0.52,
        track_front=1.5,
        track_rear=1.5,
        cornering_stiffness_front=60e3,
        cornering_stiffness_rear=60e3,
        camber_stiffness_front=6e3,
        camber_stiffness_rear=6e3,
        roll_damping=5000.0,
    )
    design = dict(
        roll_stiffness_front=65e3, roll_stiffness_rear=35e3, roll_centre_height_front=0.0, roll_centre_height_rear=0.0
    )
    for key, value in changes.items():
        (vehicle if key in rd.Vehicle.field_names() else design)[key] = value
    return rd.Vehicle(**vehicle), rd.Design(**design)


@pytest.fixture
def sedan() -> tuple[rd.Vehicle, rd.Design]:
    return rd.load(SEDAN)
