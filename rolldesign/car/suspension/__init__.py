"""Suspension hardware behind an axle's roll parameters (theory section 12).

The input layer between the car files and the model: springs and anti-roll bars give the roll
stiffness, the front-view linkage (a swing arm, double-wishbone hardpoints or a MacPherson strut)
gives the roll-centre height and the camber rate, the toe curve gives the roll steer. Every
equation is one function of `equations`, written for floats, numpy arrays and CasADi SX alike, so
that the optimiser can make hardware quantities NLP variables; `specs` gives each quantity's unit and
admissible values, `linkages` the three front-view geometries, `hardware` the validated hardware of
one car and the `Design` fields it implies; `tables` reads a car file's ``[suspension.front]`` /
``[suspension.rear]``.

Conventions (theory section 12): front view of the axle's left wheel, y to the left from the
centreline, z up from the ground, the tyre contact point at (d/2, 0); all values SI.
"""

from .equations import *  # noqa: F403  (the equations, one function each)
from .equations import __all__ as _equations
from .hardware import (
    DERIVED,
    AxleHardware,
    Springs,
    Suspension,
    is_hardware_variable,
    split_variable_name,
    variable_name,
)
from .linkages import DoubleWishbone, Geometry, MacPherson, SwingArm
from .specs import AXLES, quantity_info
from .tables import KEYS, axle_from_table, key_info, suspension_from_table

__all__ = [
    *_equations,
    "AXLES",
    "DERIVED",
    "KEYS",
    "AxleHardware",
    "DoubleWishbone",
    "Geometry",
    "MacPherson",
    "Springs",
    "Suspension",
    "SwingArm",
    "axle_from_table",
    "is_hardware_variable",
    "quantity_info",
    "split_variable_name",
    "variable_name",
    "key_info",
    "suspension_from_table",
]
