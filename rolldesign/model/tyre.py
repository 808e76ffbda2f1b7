"""The tyre interface of the nonlinear model: every tyre kind is one module behind it (docs/tyres.md).

A `TyreKind` (the simplified load-sensitive tyre of `load_sensitive`, the Magic Formula tyre of
`magic_formula`) names one axle's parameter vector and builds, from those parameters (SX symbols or
numbers) and the vehicle, the `AxleTyre` of an axle: the lateral force of one tyre as a function of
its load, slip and camber, in the theory sheet's signs (positive slip beta gives positive, leftward
force; camber thrust is -K_c gamma, section 5), for the tyre on the *left* of the car. The right tyre
is its mirror image (`MirroredTyre`), so a car is exactly symmetric whatever asymmetries (ply steer,
conicity) a tyre curve has. `CarTyres` holds the kinds and parameters of both axles: it is the ``t``
of `nonlinear`.

Also here, shared by every kind: the smooth contact load and the axle loads past wheel lift.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import casadi as ca

from .geometry import Expr

#: Width of the smooth positive part of the tyre load, relative to a reference load of the tyre.
LOAD_SMOOTHING = 1e-3
AXLES = ("front", "rear")


def contact_load(load, reference_load) -> Expr:
    """Smooth positive part of a tyre load, (F_z + sqrt(F_z^2 + eps^2)) / 2 [N]; eps = 1e-3 F_ref.

    A tyre whose load computed from section 4 is negative (wheel lift) carries no load and makes no force.
    """
    return _positive_part(load, LOAD_SMOOTHING * reference_load)


def _positive_part(x, width) -> Expr:
    """Smooth max(x, 0): p_w(x) = (x + sqrt(x^2 + w^2)) / 2, w = ``width`` (docs/tyres.md (T1))."""
    return (x + ca.sqrt(x**2 + width**2)) / 2


def axle_contact_loads(static_load, inner_load, outer_load) -> tuple[Expr, Expr]:
    """Tyre loads of an axle that respect its vertical equilibrium past wheel lift [N].

    Section 4 gives F_static -/+ Delta W a_y; once Delta W a_y exceeds the static load the inner tyre
    has lifted and the outer one carries the whole axle, 2 F_static. With x = Delta W a_y / F_static the
    transfer is saturated smoothly and oddly, sat(x) = x - p(x - 1) + p(-x - 1), p a smooth positive part
    of width 1e-3 (docs/tyres.md (T1), (T2)), so the loads F_static (1 -/+ sat(x)) sum to 2 F_static and
    differ from section 4's by F_static [p(x - 1) - p(-x - 1)]: less than 2.5e-7 F_static / (1 - |x|)
    before lift, 5e-4 F_static at lift; their derivative at a_y = 0 is section 4's times 1 - 5e-7. The
    roll moment the lifted axle can no longer carry is not moved to the other axle (section 4 has no
    such term).
    """
    x = (outer_load - inner_load) / (2 * static_load)
    saturated = x - _positive_part(x - 1, LOAD_SMOOTHING) + _positive_part(-x - 1, LOAD_SMOOTHING)
    return static_load * (1 - saturated), static_load * (1 + saturated)


def _at_zero(expression: Expr, symbol: ca.SX) -> Expr:
    """``expression`` with ``symbol`` set to 0 (a float when nothing symbolic is left)."""
    value = ca.substitute(ca.SX(expression), symbol, ca.SX(0))
    return float(ca.evalf(value)) if value.is_constant() else value


class AxleTyre(ABC):
    """One tyre of an axle, on the left of the car: F_y(load, slip, camber) in the sheet's signs.

    Arguments are SX expressions or floats: ``load`` F_z [N] (may be <= 0: then the force is ~0),
    ``slip`` beta [rad] (positive makes positive, leftward force), ``camber`` gamma to ground [rad]
    (positive = the wheel leans the way positive roll leans the body, to the right).
    """

    @abstractmethod
    def lateral_force(self, load, slip, camber) -> Expr:
        """F_y of one tyre [N]."""

    def cornering_stiffness(self, load) -> Expr:
        """K(F_z) = dF_y/dbeta at zero slip and camber [N/rad]."""
        beta = ca.SX.sym("beta")
        return _at_zero(ca.jacobian(self.lateral_force(load, beta, 0.0), beta), beta)

    def camber_stiffness(self, load) -> Expr:
        """K_c(F_z) = -dF_y/dgamma at zero slip and camber [N/rad] (camber thrust is -K_c gamma)."""
        gamma = ca.SX.sym("gamma")
        return _at_zero(-ca.jacobian(self.lateral_force(load, 0.0, gamma), gamma), gamma)

    @abstractmethod
    def peak_force(self, load, camber, direction: int = 1) -> Expr:
        """The largest |F_y| the tyre makes at this load and camber in ``direction`` (+1 leftward, -1) [N]."""

    @abstractmethod
    def peak_slip(self, load, camber, direction: int = 1) -> Expr:
        """The slip at which the force peaks in ``direction`` [rad] (exact or close: a Newton start)."""


class MirroredTyre(AxleTyre):
    """The mirror image of a left tyre, mounted on the right: F_R(beta, gamma) = -F_L(-beta, -gamma)."""

    def __init__(self, left: AxleTyre) -> None:
        self.left = left

    def lateral_force(self, load, slip, camber) -> Expr:
        return -self.left.lateral_force(load, -slip, -camber)

    def cornering_stiffness(self, load) -> Expr:
        """dF_R/dbeta at zero slip and camber is the left tyre's."""
        return self.left.cornering_stiffness(load)

    def camber_stiffness(self, load) -> Expr:
        """-dF_R/dgamma at zero slip and camber is the left tyre's."""
        return self.left.camber_stiffness(load)

    def peak_force(self, load, camber, direction: int = 1) -> Expr:
        return self.left.peak_force(load, -camber, -direction)

    def peak_slip(self, load, camber, direction: int = 1) -> Expr:
        return -self.left.peak_slip(load, -camber, -direction)


class TyreKind(ABC):
    """A tyre model: one axle's parameter vector and the `AxleTyre` it describes."""

    #: The kind's name (the compiled model's kind).
    name: str
    #: True when the tyre defines the car's linear stiffnesses (a ``.tir`` file: K, K_c at the static
    #: load are the curve's); False when the curve is normalised to the vehicle's K, K_c.
    defines_stiffness: bool = False

    @abstractmethod
    def parameter_names(self) -> tuple[str, ...]:
        """Names of one axle's parameters, in the order of the model's tyre vector."""

    @abstractmethod
    def axle_tyre(self, parameters: Mapping[str, Expr], vehicle, axle: str) -> AxleTyre:
        """The left tyre of ``axle`` (``"front"``/``"rear"``) of ``vehicle`` with these parameters."""

    def symbols(self, prefix: str) -> tuple[dict[str, ca.SX], ca.SX]:
        """SX symbols of one axle's parameters (named ``<prefix>_<name>``) and their stacked vector."""
        syms = {name: ca.SX.sym(f"{prefix}_{name}") for name in self.parameter_names()}
        return syms, ca.vertcat(*syms.values())

    def __repr__(self) -> str:
        return f"<tyre kind {self.name}>"


@dataclass(frozen=True)
class CarTyres:
    """The tyres of a car for the model: each axle's kind and parameters (SX symbols or numbers)."""

    front_kind: TyreKind
    front: Mapping[str, Any]
    rear_kind: TyreKind
    rear: Mapping[str, Any]

    def axle_tyre(self, vehicle, axle: str) -> AxleTyre:
        """The left tyre of ``axle`` of ``vehicle``."""
        if axle not in AXLES:
            raise ValueError(f"axle = {axle!r}: expected 'front' or 'rear'")
        return getattr(self, f"{axle}_kind").axle_tyre(getattr(self, axle), vehicle, axle)

    @classmethod
    def symbolic(cls, front_kind: TyreKind, rear_kind: TyreKind) -> tuple[CarTyres, ca.SX]:
        """SX symbols of both axles and the stacked tyre vector (front parameters, then rear)."""
        front, front_vector = front_kind.symbols("tyre_front")
        rear, rear_vector = rear_kind.symbols("tyre_rear")
        return cls(front_kind, front, rear_kind, rear), ca.vertcat(front_vector, rear_vector)
