"""The hardware quantities: units, admissible values, display units, and the checks of one value."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ...errors import InputError
from ...params import ANY, NON_NEGATIVE, POSITIVE, checked
from .equations import Point

AXLES = ("front", "rear")


@dataclass(frozen=True)
class _Spec:
    unit: str
    description: str
    check: tuple = POSITIVE


def _validate(obj: Any, specs: Mapping[str, _Spec], where: str) -> None:
    for name, spec in specs.items():
        value = getattr(obj, name)
        if value is not None:
            object.__setattr__(obj, name, checked(value, spec.unit, spec.check, f"{where}.{name}"))


def _point(value: Any, where: str) -> Point:
    """A front-view point ``[y, z]`` (numbers in m or unit strings) as a tuple of floats."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise InputError(f"{where} = {value!r}: expected a front-view point [y, z] (m, or unit strings)")
    return tuple(float(checked(x, "m", ANY, f"{where}[{i}]")) for i, x in enumerate(value))


SPRINGS = {
    "wheel_rate": _Spec("N/m", "spring rate at the wheel k_w (motion ratio included), per wheel", NON_NEGATIVE),
    "anti_roll_bar_wheel_rate": _Spec(
        "N/m", "anti-roll bar's rate at each wheel, opposite wheel travel k_b", NON_NEGATIVE
    ),
    "tyre_vertical_stiffness": _Spec("N/m", "vertical stiffness of one tyre k_t (in series; omitted = rigid)"),
}
SPRING_PARTS = {
    "spring_rate": _Spec("N/m", "the coil spring's own rate k_s"),
    "spring_motion_ratio": _Spec("dimensionless", "spring travel per wheel travel i_s"),
    "anti_roll_bar_torsional_rate": _Spec("N*m/rad", "anti-roll bar torque per rad of end-to-end twist", NON_NEGATIVE),
    "anti_roll_bar_lever_arm": _Spec("m", "length of each of the bar's levers a"),
    "anti_roll_bar_motion_ratio": _Spec("dimensionless", "drop-link travel per wheel travel i_b"),
}
SWING_ARM = {
    "swing_arm_length": _Spec(
        "m",
        "contact point to front-view instant centre L, + inboard (inf: parallel arms)",
        (lambda x: x != 0, "expected a length != 0 (+ inboard, - outboard, inf: parallel arms)"),
    ),
    "instant_centre_height": _Spec("m", "front-view instant centre height above ground h_ic", ANY),
}
OTHER = {
    "bump_steer": _Spec("rad/m", "toe change per wheel travel b, + = toe-in in bump", ANY),
    "unsprung_mass": _Spec("kg", "the axle's unsprung mass m_u (both wheels)", NON_NEGATIVE),
    "unsprung_cg_height": _Spec("m", "the unsprung mass's CG height above ground h_u", NON_NEGATIVE),
}
DOUBLE_WISHBONE_POINTS = ("upper_inner", "upper_outer", "lower_inner", "lower_outer")
MACPHERSON_POINTS = ("top_mount", "strut_point", "lower_inner", "lower_outer")

#: Display units of the hardware quantities (SI unit -> unit shown in reports).
DISPLAY = {"N/m": "kN/m", "m": "mm", "rad/m": "mrad/m", "kg": "kg"}


def quantity_info(name: str) -> tuple[str, str, str, tuple]:
    """(SI unit, display unit, description, admissible check) of a hardware quantity of `AxleHardware.quantities`."""
    spec = (SPRINGS | SWING_ARM | OTHER).get(name)
    if spec is not None:
        return spec.unit, DISPLAY.get(spec.unit, spec.unit), spec.description, spec.check
    point, _, axis = name.rpartition("_")
    if point in (*DOUBLE_WISHBONE_POINTS, *MACPHERSON_POINTS) and axis in ("y", "z"):
        where = "lateral position from the centreline" if axis == "y" else "height above ground"
        return "m", "mm", f"{point.replace('_', ' ')} hardpoint, {where}", ANY
    raise KeyError(name)


def all_quantities() -> tuple[str, ...]:
    """Every name `quantity_info` knows (the hardware quantities a study may vary)."""
    points = dict.fromkeys((*DOUBLE_WISHBONE_POINTS, *MACPHERSON_POINTS))
    return (*SPRINGS, *SWING_ARM, "bump_steer", *(f"{p}_{axis}" for p in points for axis in "yz"))
