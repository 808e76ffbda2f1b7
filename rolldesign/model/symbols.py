"""The symbolic parameters every model expression is written in.

One CasADi SX scalar per `Vehicle` and `Design` field, plus the operating point (speed V and
steady lateral acceleration a_y). Equations read them by field name (``v.cg_height``,
``d.roll_stiffness_front``), so the same equation code also runs on plain floats or on any
object with those attributes.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, lru_cache
from types import SimpleNamespace

import casadi as ca

from ..params import Design, Tyre, Vehicle
from .magic_formula import MAGIC_FORMULA_52, MAGIC_FORMULA_61
from .tyre import CarTyres


@dataclass(frozen=True)
class Symbols:
    """SX symbols: ``vehicle`` and ``design`` namespaces and their stacked vectors."""

    vehicle: SimpleNamespace
    design: SimpleNamespace
    vehicle_vector: ca.SX
    design_vector: ca.SX
    speed: ca.SX
    lateral_acceleration: ca.SX


def _namespace(names: tuple[str, ...]) -> tuple[SimpleNamespace, ca.SX]:
    syms = [ca.SX.sym(name) for name in names]
    return SimpleNamespace(**dict(zip(names, syms))), ca.vertcat(*syms)


@lru_cache(maxsize=1)
def symbols() -> Symbols:
    """The one set of model symbols (built once per process)."""
    vehicle, vehicle_vector = _namespace(Vehicle.field_names())
    design, design_vector = _namespace(Design.field_names())
    speed, lateral_acceleration = ca.SX.sym("speed"), ca.SX.sym("lateral_acceleration")
    return Symbols(vehicle, design, vehicle_vector, design_vector, speed, lateral_acceleration)


def vehicle_values(vehicle: Vehicle) -> list[float]:
    """Numeric values in the order of ``symbols().vehicle_vector``."""
    return vehicle.values()


def design_values(design: Design) -> list[float]:
    """Numeric values in the order of ``symbols().design_vector``."""
    return design.values()


@lru_cache(maxsize=1)
def tyre_symbols() -> tuple[SimpleNamespace, ca.SX]:
    """SX symbols of the load-sensitive tyres: namespace ``(front=..., rear=...)`` and the stacked vector.

    The vector is the front `Tyre` fields then the rear ones, in `Tyre.field_names` order
    (`rolldesign.params.TyreModel.values`).
    """
    axles, vectors = {}, []
    for axle in ("front", "rear"):
        names = Tyre.field_names()
        syms = [ca.SX.sym(f"tyre_{axle}_{name}") for name in names]
        axles[axle] = SimpleNamespace(**dict(zip(names, syms)))
        vectors.extend(syms)
    return SimpleNamespace(**axles), ca.vertcat(*vectors)


#: The Magic Formula tyre kinds: name -> equation families of the front and the rear ``.tir`` file.
MAGIC_FORMULA_KINDS = {
    "magic_formula_52": ("5.2", "5.2"),
    "magic_formula_61": ("6.1", "6.1"),
    "magic_formula_52_61": ("5.2", "6.1"),
    "magic_formula_61_52": ("6.1", "5.2"),
}
_FAMILY_KINDS = {"5.2": MAGIC_FORMULA_52, "6.1": MAGIC_FORMULA_61}


def magic_formula_kind(front_family: str, rear_family: str) -> str:
    """The kind name of a car whose front and rear ``.tir`` files are of these families."""
    return next(name for name, families in MAGIC_FORMULA_KINDS.items() if families == (front_family, rear_family))


@cache
def tyre_inputs(kind: str) -> tuple[object, ca.SX]:
    """The tyres of a kind in symbols and their stacked vector (the compiled model's ``tyre`` input).

    ``"linear"``: (None, an empty 0x1 vector); ``"load_sensitive"``: `tyre_symbols`; a Magic Formula
    kind: a `tyre.CarTyres` of the two axles' `rolldesign.car.mf_coefficients.parameter_names` (front, then rear).
    """
    if kind == "linear":
        return None, ca.SX(0, 1)
    if kind == "load_sensitive":
        return tyre_symbols()
    front, rear = MAGIC_FORMULA_KINDS[kind]
    return CarTyres.symbolic(_FAMILY_KINDS[front], _FAMILY_KINDS[rear])
