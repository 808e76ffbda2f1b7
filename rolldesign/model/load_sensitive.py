"""The load-sensitive lateral tyre (theory section 9, docs/tyres.md): one tyre kind, one axle's parameters.

``t`` carries the `rolldesign.params.Tyre` fields by name (SX symbols or floats). Every function is
smooth in all its arguments, so IPOPT can differentiate through it:

- contact load      F = (F_z + sqrt(F_z^2 + eps^2)) / 2, eps = 1e-3 F_z,static (a tyre without load
                    makes no force; `axle_contact_loads` keeps an axle's loads >= 0 past wheel lift)
- cornering stiff.  K(F)   = K_static g(F / F_p) / g(F_static / F_p),  g(x) = 2x / (1 + x^2) = sin(2 atan x)
                    (Pacejka's p1 F_z0 sin(2 atan(F_z / (p2 F_z0))) with p2 F_z0 = F_p, normalised)
- camber stiffness  K_c(F) = K_c,static F / F_static
- friction          mu(F)  = mu_0 (1 - k (F / F_static - 1)),   peak force D = mu(F) F
- lateral force     F_y    = D sin(C atan(B (beta - K_c gamma / K))),   B = K / (C D)

so that F_y = K beta - K_c gamma for small slip and camber, with K = K_static and K_c = K_c,static at
the static load: the linear tyre of sections 5-8 is this tyre's tangent at the static load. Positive
slip beta makes positive (leftward) force; positive camber gamma gives thrust toward the centrifugal
side (-K_c gamma), as in section 5. `LOAD_SENSITIVE` is the kind (`rolldesign.model.tyre.TyreKind`);
the functions below are its equations.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import SimpleNamespace

import casadi as ca

from ..params import Tyre
from . import geometry
from .geometry import Expr
from .tyre import AxleTyre, TyreKind, contact_load


def stiffness_shape(t, load) -> Expr:
    """g(F / F_p) = sin(2 atan(F / F_p)) = 2 x / (1 + x^2), x = F / F_p [-]: peaks (= 1) at F = F_p."""
    x = load / t.stiffness_peak_load
    return 2 * x / (1 + x**2)


def cornering_stiffness(t, static_stiffness, static_load, load) -> Expr:
    """K(F_z) = K_static g(F / F_p) / g(F_static / F_p) [N/rad]: equals K_static at the static load."""
    reference = contact_load(static_load, static_load)
    return static_stiffness * stiffness_shape(t, contact_load(load, static_load)) / stiffness_shape(t, reference)


def camber_stiffness(static_camber_stiffness, static_load, load) -> Expr:
    """K_c(F_z) = K_c,static F / F_static [N/rad]: camber thrust proportional to load."""
    return static_camber_stiffness * contact_load(load, static_load) / contact_load(static_load, static_load)


def friction_coefficient(t, static_load, load) -> Expr:
    """mu(F_z) = mu_0 (1 - k (F / F_static - 1)) [-] (Pacejka's linear friction load sensitivity)."""
    ratio = contact_load(load, static_load) / contact_load(static_load, static_load)
    return t.peak_friction * (1 - t.friction_load_sensitivity * (ratio - 1))


def peak_force(t, static_load, load) -> Expr:
    """D = mu(F_z) F [N]: the largest lateral force the tyre makes at this load."""
    return friction_coefficient(t, static_load, load) * contact_load(load, static_load)


def camber_slip(t, static_stiffness, static_camber_stiffness, static_load, load, camber) -> Expr:
    """K_c gamma / K [rad]: the slip at which the tyre's camber thrust is cancelled."""
    stiffness = cornering_stiffness(t, static_stiffness, static_load, load)
    return camber_stiffness(static_camber_stiffness, static_load, load) * camber / stiffness


def lateral_force(t, static_stiffness, static_camber_stiffness, static_load, load, slip, camber) -> Expr:
    """F_y = D sin(C atan(B (beta - K_c gamma / K))), B = K / (C D) [N], one tyre.

    Parameters
    ----------
    t
        Tyre parameters (fields of `rolldesign.params.Tyre`).
    static_stiffness, static_camber_stiffness
        The vehicle's K and K_c of this axle [N/rad], reached at the static load.
    static_load
        Static tyre load of the axle [N].
    load
        This tyre's load F_z [N] (may be <= 0: then the force is ~0).
    slip, camber
        Tyre slip angle beta and camber to ground gamma [rad].
    """
    stiffness = cornering_stiffness(t, static_stiffness, static_load, load)
    peak = peak_force(t, static_load, load)
    shape = t.shape_factor
    b = stiffness / (shape * peak)
    shift = camber_slip(t, static_stiffness, static_camber_stiffness, static_load, load, camber)
    return peak * ca.sin(shape * ca.atan(b * (slip - shift)))


def peak_slip(t, static_stiffness, static_camber_stiffness, static_load, load, camber) -> Expr:
    """The slip beta at which this tyre's force peaks (= D): K_c gamma / K + tan(pi / (2C)) / B [rad]."""
    stiffness = cornering_stiffness(t, static_stiffness, static_load, load)
    b = stiffness / (t.shape_factor * peak_force(t, static_load, load))
    shift = camber_slip(t, static_stiffness, static_camber_stiffness, static_load, load, camber)
    return shift + ca.tan(math.pi / (2 * t.shape_factor)) / b


class LoadSensitiveTyre(AxleTyre):
    """The load-sensitive tyre of one axle behind the `AxleTyre` interface (odd in (slip, camber))."""

    def __init__(self, t, static_stiffness, static_camber_stiffness, static_load) -> None:
        self.t, self.static_load = t, static_load
        self.static_stiffness, self.static_camber_stiffness = static_stiffness, static_camber_stiffness

    def lateral_force(self, load, slip, camber) -> Expr:
        return lateral_force(
            self.t, self.static_stiffness, self.static_camber_stiffness, self.static_load, load, slip, camber
        )

    def cornering_stiffness(self, load) -> Expr:
        """K(F_z), closed form (equals dF_y/dbeta at zero slip and camber)."""
        return cornering_stiffness(self.t, self.static_stiffness, self.static_load, load)

    def camber_stiffness(self, load) -> Expr:
        """K_c(F_z), closed form (equals -dF_y/dgamma at zero slip and camber)."""
        return camber_stiffness(self.static_camber_stiffness, self.static_load, load)

    def peak_force(self, load, camber, direction: int = 1) -> Expr:
        """D(F_z), in either direction (camber shifts the curve, it does not raise the peak)."""
        return peak_force(self.t, self.static_load, load)

    def peak_slip(self, load, camber, direction: int = 1) -> Expr:
        """K_c gamma / K +/- tan(pi / (2C)) / B (the curve is odd about the camber slip)."""
        shift = camber_slip(self.t, self.static_stiffness, self.static_camber_stiffness, self.static_load, load, camber)
        return shift + direction * (peak_slip(self.t, self.static_stiffness, 0.0, self.static_load, load, 0.0))


class LoadSensitiveKind(TyreKind):
    """The simplified load-sensitive tyre (``[tyre]`` table of `rolldesign.params.Tyre` fields)."""

    name = "load_sensitive"

    def parameter_names(self) -> tuple[str, ...]:
        return Tyre.field_names()

    def axle_tyre(self, parameters: Mapping[str, Expr], vehicle, axle: str) -> LoadSensitiveTyre:
        """Normalised to the vehicle's K and K_c of ``axle`` at its static tyre load."""
        return LoadSensitiveTyre(
            SimpleNamespace(**parameters),
            getattr(vehicle, f"cornering_stiffness_{axle}"),
            getattr(vehicle, f"camber_stiffness_{axle}"),
            getattr(geometry, f"static_wheel_load_{axle}")(vehicle),
        )


#: The load-sensitive tyre kind.
LOAD_SENSITIVE = LoadSensitiveKind()
