"""What the Abe chapter-6 scripts share: the car of Problems 6.1-6.2 and the neutral-steer study."""

from __future__ import annotations

from importlib.resources import files

import rolldesign as rd
from rolldesign.optimization import Study, Target, Variable


def problem_car(**changes) -> tuple[rd.Vehicle, rd.Design]:
    """Problems 6.1-6.2 (rolldesign/examples/abe_problems.toml): m_S = 1400 kg, h_s = 0.52 m (roll axis
    on the ground), K_phi = 65 + 35 kN m/rad; ``changes`` replace Vehicle or Design fields."""
    vehicle, design = rd.load(files("rolldesign") / "examples" / "abe_problems.toml")
    vehicle_fields = rd.Vehicle.field_names()
    return (
        vehicle.replace(**{k: v for k, v in changes.items() if k in vehicle_fields}),
        design.replace(**{k: v for k, v in changes.items() if k not in vehicle_fields}),
    )


def neutral_steer_study(vehicle: rd.Vehicle, design: rd.Design) -> Study:
    """Problem 6.5: the rear roll-steer rate (within +-0.5 rad/rad) that makes A' = 0."""
    return Study(
        vehicle,
        design,
        variables=(Variable("roll_steer_rear", -0.5, 0.5),),
        targets=(Target("equivalent_stability_factor", 0.0),),
    )
