"""Validated suspension hardware of one car (theory section 12) and the roll parameters it implies.

Frozen dataclasses; their values are SI floats (or numpy arrays), checked on construction. The
arithmetic is that of `rolldesign.car.suspension.equations`; any quantity may be replaced by a CasADi SX
expression (`AxleHardware.roll_parameters`), which is how the optimiser varies hardware.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ...errors import InputError, suggest
from .equations import (
    Expr,
    axle_roll_moment,
    body_roll_gradient,
    roll_steer,
    roll_stiffness,
    suspension_roll_share,
    suspension_roll_stiffness,
    suspension_share,
    tyre_roll_stiffness,
)
from .linkages import DoubleWishbone, Geometry, MacPherson, SwingArm
from .specs import AXLES, OTHER, SPRINGS, SWING_ARM, _validate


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

    def linkage_margin(self, track: Expr, values: Mapping[str, Expr]) -> Expr | None:
        """N(values) / N(as built) of (12.10) for hardpoint geometry (None for a swing arm or none).

        Positive while the instant centre stays on the built car's side of the tyre contact point; an
        optimiser moving hardpoints keeps it away from 0, where (12.10) divides by zero.
        """
        if not hasattr(self.geometry, "denominator"):
            return None
        built = self.quantities()
        return self.geometry.denominator({**built, **values}, track) / self.geometry.denominator(built, track)

    def quantities_with(self, values: Mapping[str, Expr] | None) -> dict[str, Expr]:
        """`quantities` with some replaced (floats, numpy arrays or CasADi SX); an unknown name is an error."""
        q: dict[str, Expr] = dict(self.quantities())
        unknown = set(values or ()) - set(q)
        if unknown:
            name = sorted(unknown)[0]
            raise InputError(f"{name!r} is not a quantity of this axle's hardware{suggest(name, q)}")
        q.update(values or {})
        return q

    def roll_parameters(
        self, track: Expr, values: Mapping[str, Expr] | None = None, share: Expr | None = None
    ) -> dict[str, Expr]:
        """The axle's roll parameters that its hardware determines (keys of `DERIVED`), SI.

        ``track`` is the axle's tread d [m]; ``values`` replace some of `quantities` (floats, numpy
        arrays or CasADi SX: the optimiser's variables). ``share`` is the suspension's share s of the
        body roll (12.20), which `Suspension.design_fields` computes for the whole car; None takes the
        series factor sigma of (12.5) (exact for rigid tyres, where s = sigma = 1).
        """
        q = self.quantities_with(values)
        out: dict[str, Expr] = {}
        if self.springs is not None:
            _, sigma = Springs.roll_stiffness_and_share(q, track)
            share = sigma if share is None else share
            out["roll_stiffness"] = share * suspension_roll_stiffness(
                q["wheel_rate"], q["anti_roll_bar_wheel_rate"], track
            )  # (12.21); (12.5) when share = sigma
        share = 1.0 if share is None else share
        if self.geometry is not None:
            out["roll_centre_height"], out["camber_rate"] = self.geometry.roll_centre_and_camber(q, track, share)
        if self.bump_steer is not None:
            out["roll_steer"] = roll_steer(q["bump_steer"], track, share)
        return out

    def tyre_roll_stiffness(self, track: Expr, q: Mapping[str, Expr]) -> Expr | None:
        """K_phi_t of (12.4) [N m/rad] from the quantities ``q``, or None (rigid tyres or no springs)."""
        tyres = q.get("tyre_vertical_stiffness") if self.springs is not None else None
        return None if tyres is None else tyre_roll_stiffness(tyres, track)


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

    def design_fields(
        self, vehicle: Any, values: Mapping[str, Expr] | None = None, design: Any = None, series: bool = False
    ) -> dict[str, Expr]:
        """`Design` field name -> value for every roll parameter the hardware determines (SI).

        ``vehicle`` supplies the treads and, for compliant tyres, the masses and CG of (12.16)-(12.19)
        (a `Vehicle` or a namespace / mapping of its fields: numbers or SX); ``values`` replace hardware
        quantities by `variable_name` (floats or CasADi SX: the optimiser's variables); ``design`` gives
        the roll stiffness and roll-centre height of an axle whose hardware does not (needed only with
        compliant tyres, `shares`). ``series`` True takes the series factor sigma of (12.5) as the share
        (a first pass that needs no ``design``; exact only for rigid tyres).
        """
        changes: dict[str, dict[str, Expr]] = {}
        for name, value in (values or {}).items():
            axle, quantity = split_variable_name(name)
            if axle not in self.axles():
                raise InputError(f"{name!r}: the car has no [suspension.{axle}] hardware")
            changes.setdefault(axle, {})[quantity] = value
        shares = dict.fromkeys(AXLES) if series else self.shares(vehicle, design, changes)
        out = {}
        for axle, hardware in self.axles().items():
            try:
                parameters = hardware.roll_parameters(
                    getattr(vehicle, f"track_{axle}"), changes.get(axle), shares[axle]
                )
            except InputError as exc:
                raise InputError(f"[suspension.{axle}]: {exc}") from None
            out.update({f"{name}_{axle}": value for name, value in parameters.items()})
        return out

    def compliant(self) -> bool:
        """True when an axle's springs are in series with compliant tyres (``tyre_vertical_stiffness``)."""
        springs = [hw.springs for hw in self.axles().values() if hw.springs is not None]
        return any(part.tyre_vertical_stiffness is not None for part in springs)

    def shares(
        self, vehicle: Any, design: Any = None, changes: Mapping[str, Mapping[str, Expr]] | None = None
    ) -> dict[str, Expr | None]:
        """Axle -> the suspension's share s of the body roll (12.20), None for rigid tyres (s = 1).

        The whole car's roll (12.15)-(12.20): ``vehicle`` gives m_S, h, l_f, l_r, g and the unsprung
        masses; an axle without springs (or without geometry) in the hardware takes its roll stiffness
        (roll-centre height) from ``design`` (a `Design` or a mapping / namespace of its fields).
        ``changes`` (axle -> quantity -> value) replace hardware quantities (floats or SX).
        """
        axles = {axle: None for axle in AXLES}
        if not self.compliant():
            return axles
        field = _reader(vehicle)
        given = _reader(design)
        l_f, l_r = field("cg_to_front_axle"), field("cg_to_rear_axle")
        lever = {"front": l_r / (l_f + l_r), "rear": l_f / (l_f + l_r)}
        stiffness, sigma, tyres, moment, height = {}, {}, {}, {}, {}
        for axle in AXLES:
            hardware, track = self.axles().get(axle), field(f"track_{axle}")
            q = hardware.quantities_with((changes or {}).get(axle)) if hardware is not None else {}
            if hardware is not None and hardware.geometry is not None:
                height[axle] = hardware.geometry.roll_centre_and_camber(q, track)[0]
            else:
                height[axle] = given(f"roll_centre_height_{axle}")
            if hardware is not None and hardware.springs is not None:
                stiffness[axle], sigma[axle] = Springs.roll_stiffness_and_share(q, track)
                tyres[axle] = hardware.tyre_roll_stiffness(track, q)
            else:
                stiffness[axle], sigma[axle], tyres[axle] = given(f"roll_stiffness_{axle}"), 1.0, None
            moment[axle] = axle_roll_moment(
                field("sprung_mass"),
                lever[axle],
                height[axle],
                field(f"unsprung_mass_{axle}"),
                field(f"unsprung_cg_height_{axle}"),
            )
        roll_axis = (height["front"] * l_r + height["rear"] * l_f) / (l_f + l_r)
        arm = field("cg_height") - roll_axis
        pair = lambda d: (d["front"], d["rear"])  # noqa: E731
        parts = (field("sprung_mass"), arm, field("gravity"), pair(stiffness), pair(sigma), pair(moment))
        if all(isinstance(x, (int, float)) for x in (*parts[:3], *parts[3], *parts[4], *parts[5])):
            if sum(parts[3]) - parts[0] * parts[2] * parts[1] <= 0:
                # statically unstable in roll: the model reports it (section 2); keep the series shares
                return {axle: (sigma[axle] if tyres[axle] is not None else None) for axle in AXLES}
            if abs(body_roll_gradient(*parts)) < 1e-12:
                raise InputError(
                    "the body does not roll (phi / a_y = 0 of theory 12.19: a roll axis above the CG cancels the "
                    "tyres' roll): the suspension's share of the roll is undefined"
                )
        gradient = body_roll_gradient(*parts)
        for axle in AXLES:
            if tyres[axle] is not None:
                axles[axle] = suspension_share(sigma[axle], moment[axle], tyres[axle], gradient)
        return axles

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


def _reader(source: Any):
    """A function name -> value of ``source`` (an object with attributes, or a mapping)."""

    def read(name: str) -> Expr:
        if source is None:
            raise InputError(f"{name} is needed for the compliant tyres' roll (theory 12.19) but was not given")
        value = source[name] if isinstance(source, Mapping) else getattr(source, name)
        return value

    return read


#: Prefix of a hardware quantity's study-variable name: ``suspension.<axle>.<quantity>``.
VARIABLE_PREFIX = "suspension."


def is_hardware_variable(name: object) -> bool:
    """True for a name of the form ``suspension.<...>`` (a hardware quantity as a study variable)."""
    return isinstance(name, str) and name.startswith(VARIABLE_PREFIX)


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
