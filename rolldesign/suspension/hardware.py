"""Validated suspension hardware of one car (theory section 12) and the roll parameters it implies.

Frozen dataclasses; their values are SI floats (or numpy arrays), checked on construction. The
arithmetic is that of `rolldesign.suspension.equations`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ..errors import InputError, suggest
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


@dataclass(frozen=True)
class Springs:
    """The stiffness of one axle (12.1-12.5). SI: N/m per wheel; ``tyre_vertical_stiffness`` None = rigid."""

    wheel_rate: float
    anti_roll_bar_wheel_rate: float = 0.0
    tyre_vertical_stiffness: float | None = None

    def __post_init__(self) -> None:
        _validate(self, SPRINGS, "springs")

    def quantities(self) -> dict[str, float]:
        """The scalar quantities by name (`SPRINGS` keys; the tyres' only when given)."""
        return {name: getattr(self, name) for name in SPRINGS if getattr(self, name) is not None}

    @staticmethod
    def roll_stiffness_and_share(q: Mapping[str, Expr], track: Expr) -> tuple[Expr, Expr]:
        """(K_phi, sigma) of (12.3-12.5) from the quantities ``q`` (floats or SX)."""
        suspension = suspension_roll_stiffness(q["wheel_rate"], q["anti_roll_bar_wheel_rate"], track)
        tyres = q.get("tyre_vertical_stiffness")
        tyres = None if tyres is None else tyre_roll_stiffness(tyres, track)
        return roll_stiffness(suspension, tyres), suspension_roll_share(suspension, tyres)

    def roll_share(self, track: Expr) -> Expr:
        """sigma of (12.5) [-]."""
        return self.roll_stiffness_and_share(self.quantities(), track)[1]

    def roll_stiffness(self, track: Expr) -> Expr:
        """K_phi of (12.5) [N m/rad]."""
        return self.roll_stiffness_and_share(self.quantities(), track)[0]


class _Linkage:
    """A front-view geometry: its scalar quantities and the roll centre and camber rate they give."""

    def quantities(self) -> dict[str, float]:
        raise NotImplementedError

    def roll_centre_and_camber(self, q: Mapping[str, Expr], track: Expr, share: Expr = 1.0) -> tuple[Expr, Expr]:
        """(h [m], dgamma/dphi [rad/rad]) from the quantities ``q`` (floats or SX) and the roll share sigma."""
        raise NotImplementedError

    def roll_centre_height(self, track: Expr) -> Expr:
        """The roll-centre height h [m]."""
        return self.roll_centre_and_camber(self.quantities(), track)[0]

    def camber_rate(self, track: Expr, share: Expr = 1.0) -> Expr:
        """The camber rate dgamma/dphi [rad/rad], + = with the roll."""
        return self.roll_centre_and_camber(self.quantities(), track, share)[1]


@dataclass(frozen=True)
class SwingArm(_Linkage):
    """Front-view swing arm: ``swing_arm_length`` L [m] (+ inboard; +-inf: parallel arms) and
    ``instant_centre_height`` h_ic [m] (12.6-12.7)."""

    swing_arm_length: float
    instant_centre_height: float = 0.0

    def __post_init__(self) -> None:
        length = self.swing_arm_length
        if isinstance(length, (int, float)) and not isinstance(length, bool) and math.isinf(length):
            _validate(self, {"instant_centre_height": SWING_ARM["instant_centre_height"]}, "swingarm")
            return
        _validate(self, SWING_ARM, "swingarm")

    def quantities(self) -> dict[str, float]:
        """``swing_arm_length`` and ``instant_centre_height``."""
        return {name: getattr(self, name) for name in SWING_ARM}

    def roll_centre_and_camber(self, q: Mapping[str, Expr], track: Expr, share: Expr = 1.0) -> tuple[Expr, Expr]:
        """(12.6) and (12.7); L = inf gives (0, 1 - 0)."""
        length = q["swing_arm_length"]
        return roll_centre_height(q["instant_centre_height"], length, track), camber_rate(length, track, share)

    def swing_arm(self, track: float) -> tuple[float, float]:
        """(L, h_ic) [m]."""
        return self.swing_arm_length, self.instant_centre_height


class _Hardpoints(_Linkage):
    """A linkage given by front-view points, through its homogeneous instant centre (12.8-12.10)."""

    POINTS: tuple[str, ...] = ()

    def quantities(self) -> dict[str, float]:
        """``<point>_y`` and ``<point>_z`` of every hardpoint [m]."""
        return {f"{name}_{axis}": getattr(self, name)[i] for name in self.POINTS for i, axis in enumerate("yz")}

    def centre_of(self, q: Mapping[str, Expr]) -> tuple[Expr, Expr, Expr]:
        """The homogeneous instant centre (Y, Z, W) from the quantities ``q``."""
        raise NotImplementedError

    def centre(self) -> tuple[Expr, Expr, Expr]:
        """The homogeneous instant centre (Y, Z, W) of (12.8)."""
        return self.centre_of(self.quantities())

    def roll_centre_and_camber(self, q: Mapping[str, Expr], track: Expr, share: Expr = 1.0) -> tuple[Expr, Expr]:
        """(12.10)."""
        centre = self._checked(self.centre_of(q), track)
        return roll_centre_height_of_centre(centre, track), camber_rate_of_centre(centre, track, share)

    def swing_arm(self, track: float) -> tuple[float, float]:
        """(L, h_ic) [m] of (12.9) (L = inf for parallel arms)."""
        return swing_arm_of_centre(self._checked(self.centre(), track), track)

    def _checked(self, centre: tuple[Expr, Expr, Expr], track: Expr) -> tuple[Expr, Expr, Expr]:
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

    @staticmethod
    def _points(q: Mapping[str, Expr], *names: str) -> list[tuple[Expr, Expr]]:
        return [(q[f"{name}_y"], q[f"{name}_z"]) for name in names]


@dataclass(frozen=True)
class DoubleWishbone(_Hardpoints):
    """Front-view hardpoints [y, z] of a double wishbone (left wheel, static ride height) [m]."""

    upper_inner: Point
    upper_outer: Point
    lower_inner: Point
    lower_outer: Point

    POINTS: ClassVar[tuple[str, ...]] = DOUBLE_WISHBONE_POINTS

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

    def centre_of(self, q: Mapping[str, Expr]) -> tuple[Expr, Expr, Expr]:
        """(12.8): where the two arm lines meet."""
        return double_wishbone_centre(*self._points(q, *DOUBLE_WISHBONE_POINTS))


@dataclass(frozen=True)
class MacPherson(_Hardpoints):
    """Front-view points [y, z] of a MacPherson strut (left wheel) [m]; ``strut_point`` None = the ball joint."""

    top_mount: Point
    lower_inner: Point
    lower_outer: Point
    strut_point: Point | None = None

    POINTS: ClassVar[tuple[str, ...]] = MACPHERSON_POINTS

    def __post_init__(self) -> None:
        if self.strut_point is None:
            object.__setattr__(self, "strut_point", self.lower_outer)
        for name in MACPHERSON_POINTS:
            object.__setattr__(self, name, _point(getattr(self, name), f"macpherson.{name}"))
        if self.lower_inner == self.lower_outer:
            raise InputError(f"macpherson.lower_outer = {self.lower_outer}: expected a point other than lower_inner")
        if self.strut_point == self.top_mount:
            raise InputError(f"macpherson.strut_point = {self.strut_point}: expected a point other than top_mount")

    def centre_of(self, q: Mapping[str, Expr]) -> tuple[Expr, Expr, Expr]:
        """Section 12.2: the normal to the strut at the top mount meets the lower arm's line."""
        return macpherson_centre(*self._points(q, *MACPHERSON_POINTS))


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

    ``springs`` gives the roll stiffness (12.5); ``geometry`` the roll-centre height and camber rate
    (12.6-12.10); ``bump_steer`` [rad/m] the roll steer (12.11); ``unsprung_mass`` [kg] and
    ``unsprung_cg_height`` [m] the unsprung load transfer (12.12-12.13), given together.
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

    def quantities(self) -> dict[str, float]:
        """Every scalar hardware quantity that sets a roll parameter, by name (SI).

        The names are the study variables of this axle (``wheel_rate``, ``swing_arm_length``,
        ``upper_inner_z``, ``bump_steer``, ...); `roll_parameters` accepts replacements for them.
        """
        q: dict[str, float] = {}
        for part in (self.springs, self.geometry):
            if part is not None:
                q.update(part.quantities())
        if self.bump_steer is not None:
            q["bump_steer"] = self.bump_steer
        return q

    def with_quantities(self, values: Mapping[str, float]) -> AxleHardware:
        """A copy with some of `quantities` changed (floats, SI; validated again)."""
        q = self.quantities()
        unknown = set(values) - set(q)
        if unknown:
            name = sorted(unknown)[0]
            raise InputError(f"{name!r} is not a quantity of this axle's hardware{suggest(name, q)}")
        q.update(values)
        springs, geometry = self.springs, self.geometry
        if springs is not None:
            springs = Springs(**{name: q[name] for name in springs.quantities()})
        if isinstance(geometry, SwingArm):
            geometry = SwingArm(**{name: q[name] for name in SWING_ARM})
        elif geometry is not None:
            geometry = type(geometry)(**{name: (q[f"{name}_y"], q[f"{name}_z"]) for name in geometry.POINTS})
        bump_steer = q.get("bump_steer")
        return AxleHardware(springs, geometry, bump_steer, self.unsprung_mass, self.unsprung_cg_height)

    def roll_parameters(self, track: Expr, values: Mapping[str, Expr] | None = None) -> dict[str, Expr]:
        """The axle's roll parameters that its hardware determines (keys of `DERIVED`), SI.

        ``track`` is the axle's tread d [m]; ``values`` replace some of `quantities` (floats, numpy
        arrays or CasADi SX: the optimiser's variables).
        """
        q = self.quantities()
        unknown = set(values or ()) - set(q)
        if unknown:
            name = sorted(unknown)[0]
            raise InputError(f"{name!r} is not a quantity of this axle's hardware{suggest(name, q)}")
        q.update(values or {})
        share: Expr = 1.0
        out: dict[str, Expr] = {}
        if self.springs is not None:
            out["roll_stiffness"], share = Springs.roll_stiffness_and_share(q, track)
        if self.geometry is not None:
            out["roll_centre_height"], out["camber_rate"] = self.geometry.roll_centre_and_camber(q, track, share)
        if self.bump_steer is not None:
            out["roll_steer"] = roll_steer(q["bump_steer"], track, share)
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

    def design_fields(self, vehicle: Any, values: Mapping[str, Expr] | None = None) -> dict[str, Expr]:
        """`Design` field name -> value for every roll parameter the hardware determines (SI).

        ``vehicle`` supplies the treads (``track_front``, ``track_rear``: numbers or SX); ``values``
        replace hardware quantities by `variable_name` (floats or CasADi SX: the optimiser's variables).
        """
        changes: dict[str, dict[str, Expr]] = {}
        for name, value in (values or {}).items():
            axle, quantity = split_variable_name(name)
            if axle not in self.axles():
                raise InputError(f"{name!r}: the car has no [suspension.{axle}] hardware")
            changes.setdefault(axle, {})[quantity] = value
        out = {}
        for axle, hardware in self.axles().items():
            try:
                parameters = hardware.roll_parameters(getattr(vehicle, f"track_{axle}"), changes.get(axle))
            except InputError as exc:
                raise InputError(f"[suspension.{axle}]: {exc}") from None
            out.update({f"{name}_{axle}": value for name, value in parameters.items()})
        return out

    def with_quantities(self, values: Mapping[str, float]) -> Suspension:
        """A copy with some hardware quantities changed, by `variable_name` (``"suspension.front.wheel_rate"``)."""
        changes: dict[str, dict[str, float]] = {}
        for name, value in values.items():
            axle, quantity = split_variable_name(name)
            changes.setdefault(axle, {})[quantity] = value
        return Suspension(
            **{
                axle: (hw.with_quantities(changes[axle]) if axle in changes else hw)
                for axle, hw in self.axles().items()
            }
        )

    def variable_names(self) -> tuple[str, ...]:
        """Every hardware quantity of the car as a study variable name (`variable_name`)."""
        return tuple(variable_name(axle, q) for axle, hw in self.axles().items() for q in hw.quantities())

    def value(self, name: str) -> float:
        """The value of a hardware quantity by its `variable_name` (SI)."""
        axle, quantity = split_variable_name(name)
        hardware = self.axles().get(axle)
        if hardware is None or quantity not in hardware.quantities():
            raise InputError(f"{name!r} is not a quantity of the car's hardware{suggest(name, self.variable_names())}")
        return hardware.quantities()[quantity]

    def vehicle_fields(self) -> dict[str, float]:
        """`Vehicle` unsprung fields (``unsprung_mass_front``, ...) of the axles that give them."""
        out = {}
        for axle, hardware in self.axles().items():
            if hardware.unsprung_mass is not None:
                out[f"unsprung_mass_{axle}"] = hardware.unsprung_mass
                out[f"unsprung_cg_height_{axle}"] = hardware.unsprung_cg_height
        return out


#: Prefix of a hardware quantity's study-variable name: ``suspension.<axle>.<quantity>``.
VARIABLE_PREFIX = "suspension."


def variable_name(axle: str, quantity: str) -> str:
    """``"suspension.<axle>.<quantity>"``, the study-variable name of a hardware quantity."""
    return f"{VARIABLE_PREFIX}{axle}.{quantity}"


def split_variable_name(name: str) -> tuple[str, str]:
    """(axle, quantity) of ``"suspension.<axle>.<quantity>"``.

    Raises
    ------
    InputError
        When ``name`` is not of that form with axle ``front`` or ``rear``.
    """
    parts = name.split(".") if isinstance(name, str) else []
    if len(parts) != 3 or parts[0] != VARIABLE_PREFIX[:-1] or parts[1] not in AXLES:
        raise InputError(
            f"{name!r}: expected a hardware quantity named suspension.front.<name> or suspension.rear.<name>"
        )
    return parts[1], parts[2]
