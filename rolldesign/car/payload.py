"""Payload: point masses added to a car, and the laden car they make (theory section 11).

An input layer between the files and the model: a load case's ``payload = [{ mass = "350 kg",
x = "2.9 m", z = "0.6 m" }]`` (x behind the front axle, z above the ground) turns into the `Vehicle`
fields it changes — mass, sprung mass, CG position and height, yaw and roll inertia and the roll-yaw
product — by equations (11.1)-(11.6). Every payload mass is sprung, on the centreline and a point;
distances to the roll axis are measured at the roll axis of the design given (section 11).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError, suggest
from ..params import NON_NEGATIVE, POSITIVE, Design, Vehicle, checked

#: The `Vehicle` fields a payload sets (a load case may not also override them explicitly).
LADEN_FIELDS = (
    "mass",
    "sprung_mass",
    "cg_to_front_axle",
    "cg_to_rear_axle",
    "cg_height",
    "yaw_inertia",
    "roll_inertia",
    "roll_yaw_product",
)

_ANY_POSITION = (lambda x: True, "")


@dataclass(frozen=True)
class PointMass:
    """A payload mass on the car's centreline (SI numbers or unit strings).

    Parameters
    ----------
    mass
        m_i [kg], > 0.
    x
        Distance behind the front axle [m] (negative: ahead of it; beyond l: behind the rear axle).
    z
        Height of its centre above the ground [m], >= 0.
    """

    mass: float
    x: float
    z: float
    where: str = field(default="payload", compare=False, repr=False)

    def __post_init__(self) -> None:
        for name, unit, check in (("mass", "kg", POSITIVE), ("x", "m", _ANY_POSITION), ("z", "m", NON_NEGATIVE)):
            value = getattr(self, name)
            if not isinstance(value, (int, float, str)) or isinstance(value, bool):
                raise InputError(f"{self.where}.{name} = {value!r}: expected a number (SI, {unit}) or a unit string")
            object.__setattr__(self, name, checked(value, unit, check, f"{self.where}.{name}"))


_KEYS = ("mass", "x", "z")


def payload_from_toml(items: Any, where: str = "payload") -> tuple[PointMass, ...]:
    """The point masses of a TOML ``payload = [{ mass = ..., x = ..., z = ... }, ...]`` array.

    Raises
    ------
    InputError
        Not an array of tables, an unknown or missing key (``payload[2]: unknown key 'y' ...``), a
        wrong unit or an impossible value, naming the entry.
    """
    if isinstance(items, Mapping):
        items = [items]
    if not isinstance(items, list):
        raise InputError(f"{where} = {items!r}: expected an array of {{ mass = ..., x = ..., z = ... }} tables")
    masses = []
    for i, item in enumerate(items):
        at = f"{where}[{i + 1}]"
        if not isinstance(item, Mapping):
            raise InputError(f"{at} = {item!r}: expected a table {{ mass = ..., x = ..., z = ... }}")
        for key in item:
            if key not in _KEYS:
                extra = " (payload masses sit on the centreline)" if key == "y" else ""
                raise InputError(f"{at}: unknown key {key!r}{suggest(key, _KEYS)}{extra}")
        missing = [key for key in _KEYS if key not in item]
        if missing:
            meaning = {"mass": "its mass", "x": "its distance behind the front axle", "z": "its height"}
            raise InputError(f"{at}: missing {missing[0]!r} ({meaning[missing[0]]})")
        masses.append(PointMass(item["mass"], item["x"], item["z"], where=at))
    return tuple(masses)


def roll_axis_height(design: Design, wheelbase: float, x: float) -> float:
    """h_ra(x) = h_f + (h_r - h_f) x / l [m]: the roll axis x behind the front axle (section 11)."""
    return (
        design.roll_centre_height_front
        + (design.roll_centre_height_rear - design.roll_centre_height_front) * x / wheelbase
    )


def laden_fields(vehicle: Vehicle, design: Design, payload: Iterable[PointMass]) -> dict[str, float]:
    """The `Vehicle` fields of the car with ``payload`` aboard, equations (11.1)-(11.6) [SI].

    Parameters
    ----------
    vehicle
        The unladen car (one car: plain floats).
    design
        The design whose roll centres define the roll axis the payload's I_phi, I_xz are taken about.
    payload
        The point masses (none: the car's own values).

    Returns
    -------
    dict
        Field name -> value, for each name of `LADEN_FIELDS`.
    """
    masses: Sequence[PointMass] = tuple(payload)
    wheelbase = vehicle.wheelbase
    total = sum(p.mass for p in masses)
    mass = vehicle.mass + total  # (11.1)
    sprung_mass = vehicle.sprung_mass + total
    front = (vehicle.mass * vehicle.cg_to_front_axle + sum(p.mass * p.x for p in masses)) / mass  # (11.2)
    shift = front - vehicle.cg_to_front_axle
    height = (vehicle.sprung_mass * vehicle.cg_height + sum(p.mass * p.z for p in masses)) / sprung_mass  # (11.3)
    yaw_inertia = (
        vehicle.yaw_inertia + vehicle.mass * shift**2 + sum(p.mass * (p.x - front) ** 2 for p in masses)
    )  # (11.4)
    above_axis = [p.z - roll_axis_height(design, wheelbase, p.x) for p in masses]
    roll_inertia = vehicle.roll_inertia + sum(p.mass * d**2 for p, d in zip(masses, above_axis))  # (11.5)
    roll_arm = vehicle.cg_height - roll_axis_height(design, wheelbase, vehicle.cg_to_front_axle)
    product = (
        vehicle.roll_yaw_product
        + vehicle.sprung_mass * roll_arm * shift
        + sum(p.mass * (front - p.x) * d for p, d in zip(masses, above_axis))
    )  # (11.6)
    return {
        "mass": mass,
        "sprung_mass": sprung_mass,
        "cg_to_front_axle": front,
        "cg_to_rear_axle": wheelbase - front,
        "cg_height": height,
        "yaw_inertia": yaw_inertia,
        "roll_inertia": roll_inertia,
        "roll_yaw_product": product,
    }


def laden(vehicle: Vehicle, design: Design, payload: Iterable[PointMass]) -> Vehicle:
    """``vehicle`` with ``payload`` aboard (theory section 11); its tyres as given.

    The laden car's static axle loads change; a load case with load-sensitive tyres moves the
    tyres to them separately (the linear tyre of sections 5-8 does not depend on load).

    Raises
    ------
    InputError
        For a batch vehicle or design (numpy-array fields: build each case from one car), or a
        payload mass ahead of the front axle or behind the rear so far that the CG leaves the
        wheelbase (``vehicle.cg_to_rear_axle = ...: expected a value > 0``).
    """
    if vehicle.shape or design.shape:
        raise InputError("payload: expected one car (plain floats), got array fields")
    return vehicle.replace(**laden_fields(vehicle, design, payload))
