"""The load-sensitive lateral tyre (theory section 9, docs/tyres.md): one tyre, one axle's parameters.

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
side (-K_c gamma), as in section 5.
"""

from __future__ import annotations

import math

import casadi as ca

from .geometry import Expr

#: Width of the smooth positive part of the tyre load, relative to the static tyre load.
LOAD_SMOOTHING = 1e-3


def contact_load(load, static_load) -> Expr:
    """Smooth positive part of a tyre load, (F_z + sqrt(F_z^2 + eps^2)) / 2 [N]; eps = 1e-3 F_z,static.

    A tyre whose load computed from section 4 is negative (wheel lift) carries no load and makes no force.
    """
    return _positive_part(load, LOAD_SMOOTHING * static_load)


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
