"""Validated suspension hardware of one car (theory section 11) and the roll parameters it implies.

Frozen dataclasses; their values are SI floats (or numpy arrays), checked on construction. The
arithmetic is that of `rolldesign.suspension.equations`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..params import ANY, NON_NEGATIVE, POSITIVE, checked
from .equations import (
    Expr,
    Point,
    camber_rate,
    camber_rate_of_centre,
    centre_denominator,
    double_wishbone_centre,
    macpherson_centre,
    roll_centre_height,
    roll_centre_height_of_centre,
    roll_steer,
    roll_stiffness,
    suspension_roll_share,
    suspension_roll_stiffness,
    swing_arm_of_centre,
    tyre_roll_stiffness,
)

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


@dataclass(frozen=True)
class Springs:
    """The stiffness of one axle (11.1-11.5). SI: N/m per wheel; ``tyre_vertical_stiffness`` None = rigid."""

    wheel_rate: float
    anti_roll_bar_wheel_rate: float = 0.0
    tyre_vertical_stiffness: float | None = None

    def __post_init__(self) -> None:
        _validate(self, SPRINGS, "springs")

    def roll_share(self, track: Expr) -> Expr:
        """sigma of (11.5) [-]."""
        return suspension_roll_share(*self._roll_stiffnesses(track))

    def roll_stiffness(self, track: Expr) -> Expr:
        """K_phi of (11.5) [N m/rad]."""
        return roll_stiffness(*self._roll_stiffnesses(track))

    def _roll_stiffnesses(self, track: Expr) -> tuple[Expr, Expr | None]:
        tyres = self.tyre_vertical_stiffness
        return (
            suspension_roll_stiffness(self.wheel_rate, self.anti_roll_bar_wheel_rate, track),
            None if tyres is None else tyre_roll_stiffness(tyres, track),
        )


@dataclass(frozen=True)
class SwingArm:
    """Front-view swing arm: ``swing_arm_length`` L [m] (+ inboard; +-inf: parallel arms) and
    ``instant_centre_height`` h_ic [m] (11.6-11.7)."""

    swing_arm_length: float
    instant_centre_height: float = 0.0

    def __post_init__(self) -> None:
        length = self.swing_arm_length
        if isinstance(length, (int, float)) and not isinstance(length, bool) and math.isinf(length):
            _validate(self, {"instant_centre_height": SWING_ARM["instant_centre_height"]}, "swingarm")
            return
        _validate(self, SWING_ARM, "swingarm")

    def roll_centre_height(self, track: Expr) -> Expr:
        """h of (11.6) [m] (0 for parallel arms)."""
        return roll_centre_height(self.instant_centre_height, self.swing_arm_length, track)

    def camber_rate(self, track: Expr, share: Expr = 1.0) -> Expr:
        """dgamma/dphi of (11.7) [rad/rad] (1 for parallel arms and rigid tyres)."""
        return camber_rate(self.swing_arm_length, track, share)

    def swing_arm(self, track: float) -> tuple[float, float]:
        """(L, h_ic) [m]."""
        return self.swing_arm_length, self.instant_centre_height


class _Hardpoints:
    """Roll centre and camber rate of a linkage given by its homogeneous instant centre (11.10)."""

    def centre(self) -> tuple[Expr, Expr, Expr]:
        raise NotImplementedError

    def roll_centre_height(self, track: Expr) -> Expr:
        """h of (11.10) [m]."""
        return roll_centre_height_of_centre(self._checked_centre(track), track)

    def camber_rate(self, track: Expr, share: Expr = 1.0) -> Expr:
        """dgamma/dphi of (11.10) [rad/rad]."""
        return camber_rate_of_centre(self._checked_centre(track), track, share)

    def swing_arm(self, track: float) -> tuple[float, float]:
        """(L, h_ic) [m] of (11.9) (+-inf for parallel arms)."""
        return swing_arm_of_centre(self._checked_centre(track), track)

    def _checked_centre(self, track: Expr) -> tuple[Expr, Expr, Expr]:
        centre = self.centre()
        if all(isinstance(x, (int, float)) for x in (*centre, track)):
            name = type(self).__name__.lower()
            y, z, w = centre
            if max(abs(y), abs(z), abs(w)) == 0:
                raise InputError(
                    f"{name}: the two arm lines are one line: expected lines that meet once or are parallel"
                )
            if abs(centre_denominator(centre, track)) <= 1e-12 * (abs(y) + abs(w) * abs(track)):
                raise InputError(
                    f"{name}: the instant centre is at the tyre contact point (d/2, 0): expected it elsewhere"
                )
        return centre


@dataclass(frozen=True)
class DoubleWishbone(_Hardpoints):
    """Front-view hardpoints [y, z] of a double wishbone (left wheel, static ride height) [m]."""

    upper_inner: Point
    upper_outer: Point
    lower_inner: Point
    lower_outer: Point

    def __post_init__(self) -> None:
        for name in DOUBLE_WISHBONE_POINTS:
            object.__setattr__(self, name, _point(getattr(self, name), f"doublewishbone.{name}"))
        for arm in ("upper", "lower"):
            inner, outer = getattr(self, f"{arm}_inner"), getattr(self, f"{arm}_outer")
            if inner == outer:
                raise InputError(
                    f"doublewishbone.{arm}_outer = {list(outer)}: "
                    f"expected a point other than {arm}_inner (an arm of length 0)"
                )

    def centre(self) -> tuple[Expr, Expr, Expr]:
        """The homogeneous instant centre (11.8)."""
        return double_wishbone_centre(self.upper_inner, self.upper_outer, self.lower_inner, self.lower_outer)


@dataclass(frozen=True)
class MacPherson(_Hardpoints):
    """Front-view points [y, z] of a MacPherson strut (left wheel) [m]; ``strut_point`` None = the ball joint."""

    top_mount: Point
    lower_inner: Point
    lower_outer: Point
    strut_point: Point | None = None

    def __post_init__(self) -> None:
        if self.strut_point is None:
            object.__setattr__(self, "strut_point", self.lower_outer)
        for name in MACPHERSON_POINTS:
            object.__setattr__(self, name, _point(getattr(self, name), f"macpherson.{name}"))
        if self.lower_inner == self.lower_outer:
            raise InputError(f"macpherson.lower_outer = {self.lower_outer}: expected a point other than lower_inner")
        if self.strut_point == self.top_mount:
            raise InputError(f"macpherson.strut_point = {self.strut_point}: expected a point other than top_mount")

    def centre(self) -> tuple[Expr, Expr, Expr]:
        """The homogeneous instant centre (section 11.2)."""
        return macpherson_centre(self.top_mount, self.strut_point, self.lower_inner, self.lower_outer)


Geometry = SwingArm | DoubleWishbone | MacPherson


#: Design field (without its _front/_rear) -> the hardware keys it follows from.
DERIVED = {
    "roll_stiffness": "springs",
    "roll_centre_height": "geometry",
    "camber_rate": "geometry",
    "roll_steer": "bump_steer",
}


@dataclass(frozen=True)
class AxleHardware:
    """The hardware of one axle; each part optional (None: that roll parameter stays in ``[design]``).

    ``springs`` gives the roll stiffness (11.5); ``geometry`` the roll-centre height and camber rate
    (11.6-11.10); ``bump_steer`` [rad/m] the roll steer (11.11); ``unsprung_mass`` [kg] and
    ``unsprung_cg_height`` [m] the unsprung load transfer (11.12-11.13), given together.
    """

    springs: Springs | None = None
    geometry: Geometry | None = None
    bump_steer: float | None = None
    unsprung_mass: float | None = None
    unsprung_cg_height: float | None = None

    def __post_init__(self) -> None:
        if self.springs is not None and not isinstance(self.springs, Springs):
            raise InputError(f"axlehardware.springs = {self.springs!r}: expected Springs or None")
        if self.geometry is not None and not isinstance(self.geometry, (SwingArm, DoubleWishbone, MacPherson)):
            raise InputError(
                f"axlehardware.geometry = {self.geometry!r}: expected SwingArm, DoubleWishbone, MacPherson or None"
            )
        _validate(self, OTHER, "axlehardware")
        if (self.unsprung_mass is None) != (self.unsprung_cg_height is None):
            given, missing = (
                ("unsprung_mass", "unsprung_cg_height")
                if self.unsprung_cg_height is None
                else ("unsprung_cg_height", "unsprung_mass")
            )
            raise InputError(f"axlehardware.{given} is given without {missing}: expected both or neither")

    def determines(self) -> tuple[str, ...]:
        """The roll parameters (keys of `DERIVED`) this hardware determines."""
        given = {"springs": self.springs, "geometry": self.geometry, "bump_steer": self.bump_steer}
        return tuple(name for name, part in DERIVED.items() if given[part] is not None)

    def roll_parameters(self, track: Expr) -> dict[str, Expr]:
        """The axle's roll parameters that its hardware determines (keys of `DERIVED`), SI.

        ``track`` is the axle's tread d [m].
        """
        share = 1.0 if self.springs is None else self.springs.roll_share(track)
        out: dict[str, Expr] = {}
        if self.springs is not None:
            out["roll_stiffness"] = self.springs.roll_stiffness(track)
        if self.geometry is not None:
            out["roll_centre_height"] = self.geometry.roll_centre_height(track)
            out["camber_rate"] = self.geometry.camber_rate(track, share)
        if self.bump_steer is not None:
            out["roll_steer"] = roll_steer(self.bump_steer, track, share)
        return out


@dataclass(frozen=True)
class Suspension:
    """The hardware of both axles (``[suspension.front]``, ``[suspension.rear]``); None = not given."""

    front: AxleHardware | None = None
    rear: AxleHardware | None = None

    def __post_init__(self) -> None:
        for axle in AXLES:
            value = getattr(self, axle)
            if value is not None and not isinstance(value, AxleHardware):
                raise InputError(f"suspension.{axle} = {value!r}: expected AxleHardware or None")

    def axles(self) -> dict[str, AxleHardware]:
        """Axle name -> its hardware, for the axles that have some."""
        return {axle: getattr(self, axle) for axle in AXLES if getattr(self, axle) is not None}

    def design_fields(self, vehicle: Any) -> dict[str, Expr]:
        """`Design` field name -> value for every roll parameter the hardware determines (SI).

        ``vehicle`` supplies the treads (``track_front``, ``track_rear``).
        """
        out = {}
        for axle, hardware in self.axles().items():
            try:
                parameters = hardware.roll_parameters(getattr(vehicle, f"track_{axle}"))
            except InputError as exc:
                raise InputError(f"[suspension.{axle}]: {exc}") from None
            out.update({f"{name}_{axle}": value for name, value in parameters.items()})
        return out

    def vehicle_fields(self) -> dict[str, float]:
        """`Vehicle` unsprung fields (``unsprung_mass_front``, ...) of the axles that give them."""
        out = {}
        for axle, hardware in self.axles().items():
            if hardware.unsprung_mass is not None:
                out[f"unsprung_mass_{axle}"] = hardware.unsprung_mass
                out[f"unsprung_cg_height_{axle}"] = hardware.unsprung_cg_height
        return out
