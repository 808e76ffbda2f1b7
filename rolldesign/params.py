"""The car and its roll design as frozen, validated dataclasses (theory section 1).

`Vehicle` holds what a roll design does not change; `Design` holds the quantities users
optimise. Every field is SI. A field may be given as a number (SI) or as a unit string
("65 kN*m/rad"); it is converted and checked on construction, so an existing object is
always physically meaningful.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from typing import Any

import numpy as np

from .car.mf_coefficients import MagicFormulaTyres
from .errors import InputError, suggest
from .units import shown, to_si

#: An admissible-range check: a predicate (elementwise on numpy arrays too) and what it expects.
_Check = tuple[Callable[[Any], Any], str]

POSITIVE: _Check = (lambda x: x > 0, "expected a value > 0")
NON_NEGATIVE: _Check = (lambda x: x >= 0, "expected a value >= 0")
ANY: _Check = (lambda x: True, "")


def _quantity(unit: str, display: str, description: str, check: _Check = POSITIVE, **kw: Any) -> Any:
    return field(metadata={"unit": unit, "display": display, "description": description, "check": check}, **kw)


@cache
def _quantity_fields(cls: type) -> tuple[dataclasses.Field, ...]:
    """The numeric fields of a validated dataclass (those declared with `_quantity`)."""
    return tuple(f for f in dataclasses.fields(cls) if "unit" in f.metadata)


@cache
def _metadata(cls: type) -> dict[str, Any]:
    """Field name -> its `_quantity` metadata (unit, display, description, check)."""
    return {f.name: f.metadata for f in _quantity_fields(cls)}


@cache
def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls))


@cache
def is_required(cls: type, name: str) -> bool:
    """True when field ``name`` of dataclass ``cls`` has no default."""
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def checked(value: object, unit: str, check: _Check, where: str, show_unit: bool = False) -> float | np.ndarray:
    """``value`` in SI ``unit``, checked against ``check``; errors name ``where``.

    A number or unit string gives a float. A numpy array (of SI numbers) gives a read-only float
    array, checked element by element, for bulk evaluation; a 0-d array gives a float.

    Raises
    ------
    InputError
        ``"<where> = <value>: <what was expected>"`` for wrong units or impossible values; for an
        array the message names the first offending element, ``"<where>[i, j] = ..."``.
    """
    suffix = f" {unit}" if show_unit else ""
    if isinstance(value, np.ndarray):
        if value.ndim:
            return _checked_array(value, unit, check, where, suffix)
        value = value[()]  # a 0-d array: its scalar
    number = to_si(value, unit, where)
    ok, expected = check
    if not ok(number):
        raise InputError(f"{where} = {shown(value, number)}{'' if isinstance(value, str) else suffix}: {expected}")
    return number


def _checked_array(value: np.ndarray, unit: str, check: _Check, where: str, suffix: str) -> np.ndarray:
    array = value
    if array.dtype.kind not in "iuf" or array.dtype == np.bool_:
        raise InputError(f"{where} = array of {array.dtype}: expected numbers (SI, {unit})")
    if array.size == 0:
        raise InputError(f"{where} = empty array: expected at least one value (SI, {unit})")
    array = np.array(array, dtype=float)  # a copy: the caller's array may change later
    finite = np.isfinite(array)
    if not finite.all():
        raise InputError(f"{_element(where, array, ~finite)}: expected a finite number")
    ok, expected = check
    good = np.broadcast_to(np.asarray(ok(array), dtype=bool), array.shape)
    if not good.all():
        raise InputError(f"{_element(where, array, ~good)}{suffix}: {expected}")
    array.flags.writeable = False
    return array


def _element(where: str, array: np.ndarray, bad: np.ndarray) -> str:
    """``"<where>[i, j] = <value>"`` of the first element where ``bad`` holds."""
    index, at = _first(bad)
    return f"{where}{at} = {array[index]:g}"


def _first(bad: np.ndarray) -> tuple[tuple[int, ...], str]:
    """The index of the first True of ``bad`` and its label, ``"[i, j]"`` (``""`` for a 0-d mask)."""
    index = np.unravel_index(int(np.argmax(bad)), bad.shape)
    return index, (f"[{', '.join(map(str, index))}]" if bad.ndim else "")


def whole_number(value: object, name: str, minimum: int, or_none: bool = False) -> None:
    """Check an integer argument (an int or numpy integer, not a bool) >= ``minimum``.

    Raises
    ------
    InputError
        ``"<name> = <value>: expected a whole number >= <minimum>"`` (`` (or None)`` when allowed).
    """
    if or_none and value is None:
        return
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise InputError(f"{name} = {value!r}: expected a whole number >= {minimum}{' (or None)' if or_none else ''}")


def checked_value(cls: type, name: str, value: object, where: str) -> float | np.ndarray:
    """``value`` of field ``name`` of ``cls`` in SI, checked (`checked`); errors name ``where``."""
    metadata = _metadata(cls)[name]
    return checked(value, metadata["unit"], metadata["check"], where)


def batch_shape(*values: object, names: tuple[str, ...] | None = None) -> tuple[int, ...]:
    """The numpy broadcast shape of some values (``()`` when all are scalars).

    Raises
    ------
    InputError
        When the arrays do not broadcast together (``names`` label them in the message).
    """
    shapes = [(i, value.shape) for i, value in enumerate(values) if isinstance(value, np.ndarray)]
    if not shapes:
        return ()
    try:
        return np.broadcast_shapes(*(shape for _, shape in shapes))
    except ValueError:
        labels = names or tuple(f"value {i}" for i in range(len(values)))
        listed = ", ".join(f"{labels[i]} {shape}" for i, shape in shapes if shape)
        raise InputError(f"array shapes do not broadcast together: {listed}") from None


@dataclass(frozen=True)
class _Validated:
    """Convert every numeric field to an SI float and check its admissible range."""

    def __new__(cls, *args: Any, **kwargs: Any):
        # Unknown and missing fields as one-line InputErrors (with the nearest valid name) instead of
        # the TypeError of the generated __init__. pickle and copy call __new__ without arguments.
        if args or kwargs:
            section = cls.__name__.lower()
            names = _field_names(cls)
            for key in kwargs:
                if key not in names:
                    raise InputError(f"{section}: unknown field {key!r}{suggest(key, names)}")
            given = set(names[: len(args)]) | set(kwargs)
            missing = [n for n in names if n not in given and is_required(cls, n)]
            if missing and len(args) <= len(names):
                listed = ", ".join(f"{n!r} ({cls.field_info(n)['description']})" for n in missing)
                plural = f"{len(missing)} fields: " if len(missing) > 1 else "field "
                raise InputError(f"{section}: missing {plural}{listed}")
        return super().__new__(cls)

    def __post_init__(self) -> None:
        section = type(self).__name__.lower()
        batch = False
        for name, metadata in _metadata(type(self)).items():
            value = checked(getattr(self, name), metadata["unit"], metadata["check"], f"{section}.{name}")
            batch = batch or isinstance(value, np.ndarray)
            object.__setattr__(self, name, value)
        if batch:
            names = self.field_names()
            batch_shape(*(getattr(self, name) for name in names), names=tuple(f"{section}.{n}" for n in names))
        object.__setattr__(self, "_batch", batch)  # (not a field: equality and hashing ignore it)
        self._check_consistency()

    @property
    def is_batch(self) -> bool:
        """True when a numeric field is a numpy array (many cars at once, for bulk `rolldesign.evaluate`)."""
        return self._batch

    def _check_consistency(self) -> None:
        pass

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the fields given as numpy arrays (``()``: one car, plain floats).

        Array fields describe many cars at once, for bulk `rolldesign.evaluate`; the optimiser and
        the per-car tools need plain floats.
        """
        return batch_shape(*(getattr(self, name) for name in self.field_names()))

    def replace(self, **changes: Any):
        """A copy with some fields changed (validated again; an unknown field is an `InputError`, from
        `__new__`)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, float]:
        """Numeric field name → SI value."""
        return {f.name: getattr(self, f.name) for f in _quantity_fields(type(self))}

    def values(self) -> list[float]:
        """The numeric fields' values in `field_names` order (the model's parameter vector)."""
        return [getattr(self, name) for name in self.field_names()]

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The numeric fields, in the order of the model's parameter vector."""
        return tuple(_metadata(cls))

    @classmethod
    def field_info(cls, name: str) -> dict[str, Any]:
        """Unit, display unit, description of one field."""
        return dict(_metadata(cls)[name])


@dataclass(frozen=True)
class Tyre(_Validated):
    """The load-sensitive lateral tyre of one axle (docs/tyres.md, theory section 9).

    Its cornering and camber stiffness at the axle's static tyre load are the vehicle's
    ``cornering_stiffness_*`` and ``camber_stiffness_*``; these fields shape how the force changes
    with load and saturates with slip. All values SI.
    """

    peak_friction: float = _quantity(
        "dimensionless", "", "peak friction coefficient mu_0 at the axle's static tyre load"
    )
    stiffness_peak_load: float = _quantity(
        "N", "kN", "tyre load at which the cornering stiffness peaks (Pacejka p2 F_z0)"
    )
    friction_load_sensitivity: float = _quantity(
        "dimensionless",
        "",
        "fall of mu per static load of extra load: mu = mu_0 (1 - k (F_z/F_z,static - 1))",
        (lambda x: (0 <= x) & (x < 1), "expected 0 <= value < 1"),
        default=0.0,
    )
    shape_factor: float = _quantity(
        "dimensionless",
        "",
        "Magic-Formula shape factor C of the lateral-force curve",
        (lambda x: (1 < x) & (x < 2), "expected 1 < value < 2"),
        default=1.3,
    )


@dataclass(frozen=True)
class TyreModel:
    """Load-sensitive tyres of both axles (the ``[tyre]`` table with its ``front``/``rear`` overrides)."""

    front: Tyre
    rear: Tyre

    def values(self) -> list[float]:
        """Front then rear parameters, each in `Tyre.field_names` order (the model's tyre vector)."""
        return [*self.front.values(), *self.rear.values()]


@dataclass(frozen=True)
class Vehicle(_Validated):
    """The fixed car (theory section 1). Stiffnesses are per tyre; all values SI."""

    mass: float = _quantity("kg", "kg", "total vehicle mass m")
    sprung_mass: float = _quantity("kg", "kg", "sprung (body) mass m_S, at most the total mass")
    yaw_inertia: float = _quantity("kg*m**2", "kg*m**2", "yaw moment of inertia I of the whole vehicle")
    roll_inertia: float = _quantity(
        "kg*m**2", "kg*m**2", "roll moment of inertia I_phi of the sprung mass about the roll axis"
    )
    cg_to_front_axle: float = _quantity("m", "m", "CG to front axle l_f")
    cg_to_rear_axle: float = _quantity("m", "m", "CG to rear axle l_r")
    cg_height: float = _quantity("m", "mm", "sprung-mass CG height above ground h")
    track_front: float = _quantity("m", "m", "front tread d_f")
    track_rear: float = _quantity("m", "m", "rear tread d_r")
    cornering_stiffness_front: float = _quantity("N/rad", "kN/rad", "front cornering stiffness K_f, per tyre")
    cornering_stiffness_rear: float = _quantity("N/rad", "kN/rad", "rear cornering stiffness K_r, per tyre")
    camber_stiffness_front: float = _quantity(
        "N/rad", "kN/rad", "front camber-thrust coefficient K_cf, per tyre", NON_NEGATIVE
    )
    camber_stiffness_rear: float = _quantity(
        "N/rad", "kN/rad", "rear camber-thrust coefficient K_cr, per tyre", NON_NEGATIVE
    )
    roll_damping: float = _quantity("N*m*s/rad", "N*m*s/rad", "equivalent roll damping C_phi", NON_NEGATIVE)
    roll_yaw_product: float = _quantity("kg*m**2", "kg*m**2", "roll-yaw product of inertia I_xz", ANY, default=0.0)
    compliance_steer_front: float = _quantity(
        "rad/N", "rad/kN", "front lateral-force compliance steer c_f", NON_NEGATIVE, default=0.0
    )
    compliance_steer_rear: float = _quantity(
        "rad/N", "rad/kN", "rear lateral-force compliance steer c_r", NON_NEGATIVE, default=0.0
    )
    gravity: float = _quantity("m/s**2", "m/s**2", "gravitational acceleration g", default=9.81)
    unsprung_mass_front: float = _quantity(
        "kg", "kg", "front axle's unsprung mass m_uf (both wheels; theory 12.12)", NON_NEGATIVE, default=0.0
    )
    unsprung_mass_rear: float = _quantity(
        "kg", "kg", "rear axle's unsprung mass m_ur (both wheels; theory 12.13)", NON_NEGATIVE, default=0.0
    )
    unsprung_cg_height_front: float = _quantity(
        "m", "mm", "front unsprung mass's CG height above ground h_uf", NON_NEGATIVE, default=0.0
    )
    unsprung_cg_height_rear: float = _quantity(
        "m", "mm", "rear unsprung mass's CG height above ground h_ur", NON_NEGATIVE, default=0.0
    )
    #: The nonlinear tyres (``[tyre]`` table, docs/tyres.md): load-sensitive (`TyreModel`) or Magic
    #: Formula ``.tir`` files (`rolldesign.car.tir.MagicFormulaTyres`, whose K, K_c at the static loads
    #: should be the fields above: `rolldesign.car.tyre_input.linear_car`); None = the linear tyre of K, K_c
    #: above. Not part of the numeric vehicle vector (`field_names`).
    tyre: TyreModel | MagicFormulaTyres | None = None

    def _check_consistency(self) -> None:
        if self.tyre is not None and not isinstance(self.tyre, (TyreModel, MagicFormulaTyres)):
            raise InputError(f"vehicle.tyre = {self.tyre!r}: expected a TyreModel, MagicFormulaTyres or None")
        over = np.asarray(self.sprung_mass > self.mass)
        if over.any():
            index, at = _first(over)
            sprung, mass = (np.broadcast_to(x, over.shape)[index] for x in (self.sprung_mass, self.mass))
            raise InputError(f"vehicle.sprung_mass{at} = {sprung:g}: expected at most vehicle.mass{at} = {mass:g}")
        # (12.14): m_S = m - m_uf - m_ur when the unsprung masses are all given; less is mass whose
        # load transfer is not modelled (the sheet's case), more is impossible.
        carried = self.sprung_mass + self.unsprung_mass_front + self.unsprung_mass_rear
        over = np.asarray(carried > self.mass * (1 + 1e-9))
        if over.any():
            index, at = _first(over)
            total, mass = (np.broadcast_to(x, over.shape)[index] for x in (carried, self.mass))
            raise InputError(
                f"vehicle.sprung_mass + unsprung_mass_front + unsprung_mass_rear{at} = {total:g}: "
                f"expected at most vehicle.mass{at} = {mass:g}"
            )

    @property
    def wheelbase(self) -> float:
        """l = l_f + l_r [m]."""
        return self.cg_to_front_axle + self.cg_to_rear_axle


@dataclass(frozen=True)
class Design(_Validated):
    """The roll design (theory section 1): what rolldesign optimises. All values SI."""

    roll_stiffness_front: float = _quantity(
        "N*m/rad", "kN*m/rad", "front suspension roll stiffness K_phi_f", NON_NEGATIVE
    )
    roll_stiffness_rear: float = _quantity(
        "N*m/rad", "kN*m/rad", "rear suspension roll stiffness K_phi_r", NON_NEGATIVE
    )
    roll_centre_height_front: float = _quantity("m", "mm", "front roll-centre height h_f above ground", ANY)
    roll_centre_height_rear: float = _quantity("m", "mm", "rear roll-centre height h_r above ground", ANY)
    camber_rate_front: float = _quantity(
        "rad/rad", "deg/deg", "front camber change per body roll (+ = with the roll)", ANY, default=0.0
    )
    camber_rate_rear: float = _quantity(
        "rad/rad", "deg/deg", "rear camber change per body roll (+ = with the roll)", ANY, default=0.0
    )
    roll_steer_front: float = _quantity(
        "rad/rad", "deg/deg", "front roll steer per body roll (+ = leftward for + roll: oversteer)", ANY, default=0.0
    )
    roll_steer_rear: float = _quantity(
        "rad/rad", "deg/deg", "rear roll steer per body roll (+ = leftward for + roll: understeer)", ANY, default=0.0
    )

    def _check_consistency(self) -> None:
        zero = np.asarray(self.roll_stiffness_total <= 0)
        if zero.any():
            index, at = _first(zero)
            total = np.broadcast_to(self.roll_stiffness_total, zero.shape)[index]
            raise InputError(
                f"design.roll_stiffness_front + roll_stiffness_rear{at} = {total:g}: "
                "expected a total roll stiffness > 0"
            )

    @property
    def roll_stiffness_total(self) -> float:
        """K_phi = K_phi_f + K_phi_r [N m/rad]."""
        return self.roll_stiffness_front + self.roll_stiffness_rear

    @property
    def roll_stiffness_split(self) -> float:
        """lambda = K_phi_f / K_phi, the front share of the roll stiffness [-]."""
        return self.roll_stiffness_front / self.roll_stiffness_total


def car_field_info(name: str) -> dict[str, Any]:
    """Unit, display unit, description of a `Vehicle` or `Design` field, by its name."""
    return (Vehicle if name in Vehicle.field_names() else Design).field_info(name)
