"""Front-view linkages (theory section 12.2): a swing arm, a double wishbone, a MacPherson strut.

Each gives the roll-centre height and the camber rate from its scalar quantities (floats or CasADi
SX), through the equations of `rolldesign.car.suspension.equations`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

from ...errors import InputError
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
    swing_arm_of_centre,
)
from .specs import DOUBLE_WISHBONE_POINTS, MACPHERSON_POINTS, SWING_ARM, _point, _validate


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

    def denominator(self, q: Mapping[str, Expr], track: Expr) -> Expr:
        """N = W d/2 - Y of (12.10) from the quantities ``q``: zero when the instant centre is at the contact point."""
        return centre_denominator(self.centre_of(q), track)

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
