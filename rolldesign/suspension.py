"""Suspension hardware behind an axle's roll parameters (theory section 11).

The input layer between the car files and the model: springs and anti-roll bars give the roll
stiffness, the front-view linkage (a swing arm, double-wishbone hardpoints or a MacPherson strut)
gives the roll-centre height and the camber rate, the toe curve gives the roll steer. Every
equation is one function written for floats, numpy arrays and CasADi SX alike (plain arithmetic,
no numpy ufuncs), so that the optimiser can make hardware quantities NLP variables; the frozen
dataclasses below hold validated hardware of one car and turn it into `Design` fields.

Conventions (theory section 11): front view of the axle's left wheel, y to the left from the
centreline, z up from the ground, the tyre contact point at (d/2, 0); all values SI.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .errors import InputError, suggest
from .params import ANY, NON_NEGATIVE, POSITIVE, checked

Expr = Any  # a float, numpy array or CasADi SX expression
Point = tuple[float, float]

AXLES = ("front", "rear")


# --- the equations (floats, numpy arrays, CasADi SX) -------------------------------------------


def wheel_rate_of_spring(spring_rate: Expr, motion_ratio: Expr) -> Expr:
    """k_w = k_s i_s^2 [N/m]: a spring's rate at the wheel, i_s = spring travel per wheel travel (11.1)."""
    return spring_rate * motion_ratio**2


def anti_roll_bar_wheel_rate(torsional_rate: Expr, lever_arm: Expr, motion_ratio: Expr) -> Expr:
    """k_b = 2 k_theta i_b^2 / a^2 [N/m]: a U-bar's rate at each wheel in opposite wheel travel (11.2).

    ``torsional_rate`` k_theta [N m/rad] per radian of relative twist of the two ends, ``lever_arm`` a
    [m] the length of each lever, ``motion_ratio`` i_b the drop-link travel per wheel travel.
    """
    return 2 * torsional_rate * motion_ratio**2 / lever_arm**2


def suspension_roll_stiffness(wheel_rate: Expr, bar_wheel_rate: Expr, track: Expr) -> Expr:
    """K_phi_s = (k_w + k_b) d^2 / 2 [N m/rad], the springs' and bar's roll stiffness (11.3)."""
    return (wheel_rate + bar_wheel_rate) * track**2 / 2


def tyre_roll_stiffness(tyre_vertical_stiffness: Expr, track: Expr) -> Expr:
    """K_phi_t = k_t d^2 / 2 [N m/rad], the two tyres' vertical stiffness as a roll stiffness (11.4)."""
    return tyre_vertical_stiffness * track**2 / 2


def suspension_roll_share(suspension: Expr, tyres: Expr | None) -> Expr:
    """sigma = 1 / (1 + K_phi_s / K_phi_t) [-], the body roll's share taken by the suspension (11.5).

    ``tyres`` None: rigid tyres, sigma = 1.
    """
    return 1.0 if tyres is None else 1 / (1 + suspension / tyres)


def roll_stiffness(suspension: Expr, tyres: Expr | None) -> Expr:
    """K_phi = sigma K_phi_s [N m/rad], the suspension in series with the tyres (11.5)."""
    return suspension_roll_share(suspension, tyres) * suspension


def roll_centre_height(instant_centre_height: Expr, swing_arm_length: Expr, track: Expr) -> Expr:
    """h = h_ic (d/2) / L [m], the kinematic roll-centre height (11.6); L = inf gives 0."""
    return instant_centre_height * (track / 2) / swing_arm_length


def camber_rate(swing_arm_length: Expr, track: Expr, share: Expr = 1.0) -> Expr:
    """dgamma/dphi = 1 - sigma d / (2 L) [rad/rad], + = with the roll (11.7); L = inf gives 1."""
    return 1 - share * track / (2 * swing_arm_length)


def roll_steer(bump_steer: Expr, track: Expr, share: Expr = 1.0) -> Expr:
    """dalpha/dphi = sigma b d / 2 [rad/rad] from the toe curve, b + = toe-in in bump [rad/m] (11.11)."""
    return share * bump_steer * track / 2


def _cross(p: tuple[Expr, Expr], q: tuple[Expr, Expr]) -> Expr:
    """p x q = p_y q_z - p_z q_y (front-view points and directions as (y, z))."""
    return p[0] * q[1] - p[1] * q[0]


def intersection(point_1: Point, direction_1: Point, point_2: Point, direction_2: Point) -> tuple[Expr, Expr, Expr]:
    """Homogeneous (Y, Z, W) of the meeting point of two front-view lines (11.8); W = 0: parallel."""
    c1, c2 = _cross(direction_1, point_1), _cross(direction_2, point_2)
    return (
        direction_2[0] * c1 - direction_1[0] * c2,
        direction_2[1] * c1 - direction_1[1] * c2,
        _cross(direction_1, direction_2),
    )


def double_wishbone_centre(
    upper_inner: Point, upper_outer: Point, lower_inner: Point, lower_outer: Point
) -> tuple[Expr, Expr, Expr]:
    """Homogeneous instant centre of a double wishbone: where its two arm lines meet (11.8)."""
    upper = (upper_outer[0] - upper_inner[0], upper_outer[1] - upper_inner[1])
    lower = (lower_outer[0] - lower_inner[0], lower_outer[1] - lower_inner[1])
    return intersection(upper_inner, upper, lower_inner, lower)


def macpherson_centre(
    top_mount: Point, strut_point: Point, lower_inner: Point, lower_outer: Point
) -> tuple[Expr, Expr, Expr]:
    """Homogeneous instant centre of a MacPherson strut (section 11.2).

    The line through the top mount at right angles to the strut axis (top mount to ``strut_point``)
    meets the lower arm's line.
    """
    strut = (strut_point[0] - top_mount[0], strut_point[1] - top_mount[1])
    lower = (lower_outer[0] - lower_inner[0], lower_outer[1] - lower_inner[1])
    return intersection(top_mount, (-strut[1], strut[0]), lower_inner, lower)


def centre_denominator(centre: tuple[Expr, Expr, Expr], track: Expr) -> Expr:
    """N = W d/2 - Y of (11.10): zero when the instant centre is at the contact point."""
    y, _, w = centre
    return w * track / 2 - y


def roll_centre_height_of_centre(centre: tuple[Expr, Expr, Expr], track: Expr) -> Expr:
    """h = Z (d/2) / N [m] from a homogeneous instant centre (11.10)."""
    return centre[1] * (track / 2) / centre_denominator(centre, track)


def camber_rate_of_centre(centre: tuple[Expr, Expr, Expr], track: Expr, share: Expr = 1.0) -> Expr:
    """dgamma/dphi = 1 - sigma W (d/2) / N [rad/rad] from a homogeneous instant centre (11.10)."""
    return 1 - share * centre[2] * (track / 2) / centre_denominator(centre, track)


def swing_arm_of_centre(centre: tuple[float, float, float], track: float) -> tuple[float, float]:
    """(L, h_ic) [m] of a homogeneous instant centre (11.9), for reports (floats).

    Parallel arms (W = 0) give L = inf and h_ic = +-inf with the sign of the roll-centre height (0 for
    arms parallel to the ground): the limit in which h_ic / L stays the arms' slope.
    """
    y, z, w = (float(x) for x in centre)
    if w == 0:
        height = roll_centre_height_of_centre((y, z, w), track)
        return math.inf, (math.copysign(math.inf, height) if height else 0.0)
    return track / 2 - y / w, z / w


# --- validated hardware --------------------------------------------------------------------------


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
        denominator = centre_denominator(centre, track)
        scale = abs(centre[0]) + abs(centre[2]) * track
        if isinstance(denominator, float) and abs(denominator) <= 1e-12 * scale:
            name = type(self).__name__.lower()
            raise InputError(f"{name}: the instant centre is at the tyre contact point (d/2, 0): expected it elsewhere")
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
        return {
            f"{name}_{axle}": value
            for axle, hardware in self.axles().items()
            for name, value in hardware.roll_parameters(getattr(vehicle, f"track_{axle}")).items()
        }

    def vehicle_fields(self) -> dict[str, float]:
        """`Vehicle` unsprung fields (``unsprung_mass_front``, ...) of the axles that give them."""
        out = {}
        for axle, hardware in self.axles().items():
            if hardware.unsprung_mass is not None:
                out[f"unsprung_mass_{axle}"] = hardware.unsprung_mass
                out[f"unsprung_cg_height_{axle}"] = hardware.unsprung_cg_height
        return out


# --- reading a [suspension.<axle>] table ---------------------------------------------------------


def check_keys(table: Mapping[str, Any], valid: tuple[str, ...], where: str) -> None:
    """Reject a key of ``table`` not in ``valid``, suggesting the nearest (as `rolldesign.files` does)."""
    for key in table:
        if key not in valid:
            raise InputError(f"{where}: unknown key {key!r}{suggest(key, valid)}")


KEYS = (*SPRINGS, *SPRING_PARTS, *SWING_ARM, *DOUBLE_WISHBONE_POINTS, "top_mount", "strut_point", *OTHER)


def key_info(key: str) -> _Spec | None:
    """Unit and description of a scalar ``[suspension.<axle>]`` key (None for a hardpoint)."""
    return (SPRINGS | SPRING_PARTS | SWING_ARM | OTHER).get(key)


def axle_from_table(table: Any, where: str) -> AxleHardware:
    """The `AxleHardware` of one ``[suspension.<axle>]`` table; errors name ``where`` and the key.

    Raises
    ------
    InputError
        Unknown key (with the nearest valid one), a value with a wrong unit or impossible, a part
        given half (``spring_rate`` without ``spring_motion_ratio``), two geometry forms at once.
    """
    if not isinstance(table, Mapping):
        raise InputError(f"[{where}] must be a table of key = value pairs, got {table!r}")
    check_keys(table, KEYS, f"[{where}]")
    values = {}
    for key, value in table.items():
        spec = key_info(key)
        if spec is None:
            values[key] = _point(value, f"{where}.{key}")
        elif key == "swing_arm_length" and isinstance(value, float) and math.isinf(value):
            values[key] = value
        else:
            values[key] = checked(value, spec.unit, spec.check, f"{where}.{key}")
    return AxleHardware(
        springs=_springs(values, where),
        geometry=_geometry(values, where),
        bump_steer=values.get("bump_steer"),
        unsprung_mass=values.get("unsprung_mass"),
        unsprung_cg_height=_unsprung_height(values, where),
    )


def _one_of(values: Mapping[str, Any], direct: str, parts: tuple[str, ...], where: str) -> Any:
    """The value of ``direct`` or the tuple of ``parts`` (all of them), or None; never both."""
    given = [part for part in parts if part in values]
    if direct in values and given:
        raise InputError(f"[{where}] gives both {direct} and {given[0]}: expected one or the other")
    if given and len(given) < len(parts):
        missing = next(part for part in parts if part not in values)
        raise InputError(f"[{where}] gives {given[0]} without {missing}: expected {', '.join(parts)} together")
    if given:
        return tuple(values[part] for part in parts)
    return values.get(direct)


def _springs(values: Mapping[str, Any], where: str) -> Springs | None:
    wheel = _one_of(values, "wheel_rate", ("spring_rate", "spring_motion_ratio"), where)
    bar = _one_of(
        values,
        "anti_roll_bar_wheel_rate",
        ("anti_roll_bar_torsional_rate", "anti_roll_bar_lever_arm", "anti_roll_bar_motion_ratio"),
        where,
    )
    tyres = values.get("tyre_vertical_stiffness")
    if wheel is None:
        extra = next((k for k in (*SPRINGS, *SPRING_PARTS) if k in values), None)
        if extra is not None:
            raise InputError(f"[{where}] gives {extra} without wheel_rate (or spring_rate and spring_motion_ratio)")
        return None
    if isinstance(wheel, tuple):
        wheel = wheel_rate_of_spring(*wheel)
    if isinstance(bar, tuple):
        bar = anti_roll_bar_wheel_rate(*bar)
    return Springs(wheel, 0.0 if bar is None else bar, tyres)


def _geometry(values: Mapping[str, Any], where: str) -> Geometry | None:
    forms = {
        "swing arm (swing_arm_length, instant_centre_height)": [k for k in SWING_ARM if k in values],
        "double wishbone (upper_inner, upper_outer, lower_inner, lower_outer)": [
            k for k in ("upper_inner", "upper_outer") if k in values
        ],
        "MacPherson strut (top_mount, lower_inner, lower_outer, strut_point)": [
            k for k in ("top_mount", "strut_point") if k in values
        ],
    }
    chosen = [form for form, keys in forms.items() if keys]
    lower = [k for k in ("lower_inner", "lower_outer") if k in values]
    if len(chosen) > 1:
        first, second = (forms[form][0] for form in chosen[:2])
        raise InputError(
            f"[{where}] gives {first} and {second}: expected one front-view geometry, a {chosen[0]} or a {chosen[1]}"
        )
    if not chosen:
        if lower:
            raise InputError(f"[{where}] gives {lower[0]} without upper_inner/upper_outer or top_mount")
        return None
    form = chosen[0]
    if form.startswith("swing"):
        if lower:
            raise InputError(f"[{where}] gives {lower[0]} with swing_arm_length: expected a swing arm or hardpoints")
        if "swing_arm_length" not in values:
            raise InputError(f"[{where}] gives instant_centre_height without swing_arm_length")
        length = values["swing_arm_length"]
        if "instant_centre_height" not in values and not math.isinf(length):
            raise InputError(f"[{where}] gives swing_arm_length without instant_centre_height")
        return SwingArm(length, values.get("instant_centre_height", 0.0))
    points = DOUBLE_WISHBONE_POINTS if form.startswith("double") else ("top_mount", "lower_inner", "lower_outer")
    missing = [k for k in points if k not in values]
    if missing:
        raise InputError(f"[{where}] is missing {missing[0]!r} of the {form}")
    try:
        if form.startswith("double"):
            return DoubleWishbone(*(values[k] for k in points))
        return MacPherson(*(values[k] for k in points), strut_point=values.get("strut_point"))
    except InputError as exc:
        raise InputError(f"[{where}]: {exc}") from None


def _unsprung_height(values: Mapping[str, Any], where: str) -> float | None:
    mass, height = values.get("unsprung_mass"), values.get("unsprung_cg_height")
    if (mass is None) != (height is None):
        given, missing = (
            ("unsprung_mass", "unsprung_cg_height") if height is None else ("unsprung_cg_height", "unsprung_mass")
        )
        raise InputError(f"[{where}] gives {given} without {missing}: expected both or neither")
    return height


def suspension_from_table(table: Any) -> Suspension:
    """The `Suspension` of a ``[suspension]`` table (sub-tables ``front`` and/or ``rear``)."""
    if not isinstance(table, Mapping):
        raise InputError(f"[suspension] must hold tables [suspension.front] and/or [suspension.rear], got {table!r}")
    check_keys(table, AXLES, "[suspension]")
    return Suspension(**{axle: axle_from_table(table[axle], f"suspension.{axle}") for axle in AXLES if axle in table})
