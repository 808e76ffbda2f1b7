"""Plausibility ranges of a road car: a value outside them is warned about, not rejected.

The admissible ranges of `rolldesign.params` reject what cannot describe a car (a negative mass); these
ranges flag what is possible but unlikely for a road car (a passenger car, SUV or light van), which is
most often a unit slip: ``cg_height = 550`` meant in mm, ``--speed 100`` meant in km/h. A value outside
its range gives one `PlausibilityWarning` naming the field, the value and, where a common unit slip
brings it into the range, that slip:

    vehicle.cg_height = 550 m: outside the usual road-car range 0.3 to 1.2 m; given in mm? (550 mm = 0.55 m)

Warnings never stop a computation (a race car or a truck may lie outside); the CLI prints each as one
line on stderr and ``--quiet`` silences them; a script filters them with the `warnings` module
(``warnings.simplefilter("ignore", rolldesign.PlausibilityWarning)``).
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Mapping

from ..errors import PlausibilityWarning

#: field -> (lowest, highest) plausible value for a road car, SI. Design fields may be 0 where a car
#: can have none (camber and roll-steer rates); ranges are wide on purpose: they catch unit slips
#: (factors of 1000, 57.3, 3.6), not unusual cars.
RANGES: dict[str, tuple[float, float]] = {
    # [vehicle]
    "mass": (400.0, 5000.0),
    "sprung_mass": (300.0, 4500.0),
    "yaw_inertia": (200.0, 15000.0),
    "roll_inertia": (50.0, 3000.0),
    "roll_yaw_product": (-1000.0, 1000.0),
    "cg_to_front_axle": (0.4, 3.0),
    "cg_to_rear_axle": (0.4, 3.0),
    "cg_height": (0.25, 1.2),
    "track_front": (1.0, 2.2),
    "track_rear": (1.0, 2.2),
    "cornering_stiffness_front": (1.0e4, 3.0e5),
    "cornering_stiffness_rear": (1.0e4, 3.0e5),
    "camber_stiffness_front": (0.0, 5.0e4),
    "camber_stiffness_rear": (0.0, 5.0e4),
    "roll_damping": (200.0, 5.0e4),
    "compliance_steer_front": (0.0, 2.0e-5),
    "compliance_steer_rear": (0.0, 2.0e-5),
    "gravity": (9.7, 9.9),
    # [design]
    "roll_stiffness_front": (2.0e3, 5.0e5),
    "roll_stiffness_rear": (2.0e3, 5.0e5),
    "roll_stiffness_total": (1.0e4, 8.0e5),
    "roll_centre_height_front": (-0.3, 0.6),
    "roll_centre_height_rear": (-0.3, 0.6),
    "camber_rate_front": (-2.0, 2.0),
    "camber_rate_rear": (-2.0, 2.0),
    "roll_steer_front": (-0.5, 0.5),
    "roll_steer_rear": (-0.5, 0.5),
    # [tyre]
    "peak_friction": (0.3, 2.0),
    "stiffness_peak_load": (1.0e3, 4.0e4),
    # operating point
    "speed": (1.0, 75.0),
}

#: SI unit -> the units a value in it is commonly slipped from: (name, factor to SI).
SLIPS: dict[str, tuple[tuple[str, float], ...]] = {
    "m": (("mm", 1e-3), ("cm", 1e-2), ("in", 0.0254)),
    "kg": (("t", 1e3), ("lb", 0.45359237)),
    "N": (("kN", 1e3),),
    "N/rad": (("kN/rad", 1e3), ("N/deg", 180 / math.pi), ("kN/deg", 180e3 / math.pi)),
    "N*m/rad": (("kN*m/rad", 1e3), ("N*m/deg", 180 / math.pi), ("kN*m/deg", 180e3 / math.pi)),
    "N*m*s/rad": (("kN*m*s/rad", 1e3), ("N*m*s/deg", 180 / math.pi)),
    "rad/N": (("rad/kN", 1e-3), ("deg/N", math.pi / 180), ("deg/kN", math.pi / 180e3)),
    "m/s": (("km/h", 1 / 3.6), ("mph", 0.44704)),
    "m/s**2": (("g", 9.80665),),
    "rad/rad": (("%", 1e-2),),
}


def _likely_slips(name: str, value: float, unit: str) -> list[str]:
    low, high = RANGES[name]
    return [
        f"{value:g} {slip} = {value * factor:.4g} {unit}"
        for slip, factor in SLIPS.get(unit, ())
        if low <= value * factor <= high
    ]


def plausibility_message(name: str, value: object, unit: str, where: str | None = None) -> str | None:
    """The one-line remark on ``value`` [SI ``unit``] of field ``name``, or None when it is plausible.

    Arrays (bulk evaluation) and names without a range are not checked.
    """
    if name not in RANGES or isinstance(value, bool) or not isinstance(value, numbers.Real):
        return None
    value = float(value)
    low, high = RANGES[name]
    if low <= value <= high or not math.isfinite(value):
        return None
    shown_unit = "" if unit in ("dimensionless", "") else f" {unit}"
    message = (
        f"{where or name} = {value:g}{shown_unit}: outside the usual road-car range {low:g} to {high:g}{shown_unit}"
    )
    slips = _likely_slips(name, value, unit)
    if slips:
        kinds = " or ".join(s.split(" = ")[0].split(" ", 1)[1] for s in slips)
        message += f"; given in {kinds}? ({'; '.join(slips)})"
    return message


def warn_if_implausible(name: str, value: object, unit: str, where: str | None = None) -> None:
    """Issue a `PlausibilityWarning` when ``value`` is outside the road-car range of ``name``."""
    message = plausibility_message(name, value, unit, where)
    if message is not None:
        warnings.warn(message, PlausibilityWarning, stacklevel=3)


def check_fields(values: Mapping[str, object], units: Mapping[str, str], section: str) -> None:
    """`warn_if_implausible` for every field of a `Vehicle`, `Design` or `Tyre` (``section.name`` in the text)."""
    for name, value in values.items():
        warn_if_implausible(name, value, units[name], f"{section}.{name}")


def warn_if_implausible_speed(value: object, where: str) -> None:
    """`warn_if_implausible` for a speed as given (a number in m/s or a unit string); a speed that is not
    one, or not > 0, is left to the caller's error."""
    from ..errors import InputError
    from ..units import to_si

    try:
        speed = to_si(value, "m/s", where)
    except InputError:
        return
    if speed > 0:
        warn_if_implausible("speed", speed, "m/s", where)
