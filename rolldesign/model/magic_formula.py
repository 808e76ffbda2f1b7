"""The Magic Formula tyre of a ``.tir`` file: pure-slip lateral force F_y0(alpha, F_z, gamma) (docs/tyres.md).

`lateral_force_52` (MF 5.2 / PAC2002) and `lateral_force_61` (MF 6.1 / 6.2) are the file's equations
(MF.1)-(MF.19) in its TYDEX/ISO signs, written once with casadi functions: they take SX expressions
or floats and are differentiable. ``p`` maps the parameter names of `rolldesign.car.tir.parameter_names`
(FNOMIN, SIDE, DPI, the scaling factors, the lateral coefficients) to SX symbols or numbers.

`MagicFormulaTyre` puts them behind the `tyre.AxleTyre` interface in the theory sheet's signs (MF.0),
(MF.0'): beta = -alpha, the file's tyre on the left (mirrored first when TYRESIDE is RIGHT), the load
the smooth contact load. `MAGIC_FORMULA_52` and `MAGIC_FORMULA_61` are the two kinds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import cache
from typing import Any

import casadi as ca
import numpy as np

from ..car.tir import MagicFormulaCoefficients, parameter_names
from .geometry import Expr
from .tyre import AxleTyre, TyreKind, contact_load

#: A_mu of the degressive friction scaling lambda'_mu (MF.12).
A_MU = 10.0
#: Unrolled Newton steps for the peak-slip location (a start value of the limit solve).
PEAK_SLIP_ITERATIONS = 5


def _load_terms(p, load) -> tuple[Expr, Expr]:
    """F'_z0 = F_z0 lambda_Fz0 and df_z = (F_z - F'_z0) / F'_z0 (MF.1)."""
    nominal = p["FNOMIN"] * p["LFZO"]
    return nominal, (load - nominal) / nominal


def _curve(alpha_y, b, c, d, e, shift_v) -> Expr:
    """D sin[C atan{B alpha_y - E (B alpha_y - atan(B alpha_y))}] + S_V (MF.3)."""
    x = b * alpha_y
    return d * ca.sin(c * ca.atan(x - e * (x - ca.atan(x)))) + shift_v


def coefficients_52(p, load, camber) -> dict[str, Expr]:
    """MF 5.2 / PAC2002 curve coefficients at (F_z, gamma): C, D, K_ya, S_Hy, S_Vy and E_y's parts.

    (MF.6)-(MF.11); ``E0`` and ``E_sign`` give E_y = (E0 - E_sign sgn alpha_y) (MF.10) before min(E, 1).
    """
    nominal, dfz = _load_terms(p, load)
    gamma = camber * p["LGAY"]  # (MF.6)
    friction = (p["PDY1"] + p["PDY2"] * dfz) * (1 - p["PDY3"] * gamma**2) * p["LMUY"]  # (MF.9)
    stiffness = (
        p["PKY1"] * nominal * ca.sin(2 * ca.atan(load / (p["PKY2"] * nominal))) * (1 - p["PKY3"] * ca.fabs(gamma))
    ) * p["LKY"]  # (MF.11)
    base = (p["PEY1"] + p["PEY2"] * dfz) * p["LEY"]
    return {
        "C": p["PCY1"] * p["LCY"],  # (MF.4)
        "D": friction * load,
        "K": stiffness,
        "SH": (p["PHY1"] + p["PHY2"] * dfz) * p["LHY"] + p["PHY3"] * gamma,  # (MF.7)
        "SV": load * ((p["PVY1"] + p["PVY2"] * dfz) * p["LVY"] + (p["PVY3"] + p["PVY4"] * dfz) * gamma) * p["LMUY"],
        "E0": base,  # (MF.10)
        "E_sign": base * (p["PEY3"] + p["PEY4"] * gamma),
    }


def coefficients_61(p, load, camber) -> dict[str, Expr]:
    """MF 6.1 / 6.2 curve coefficients at (F_z, gamma): C, D, K_ya, S_Hy, S_Vy and E_y's parts (MF.12)-(MF.19)."""
    nominal, dfz = _load_terms(p, load)
    dpi = p["DPI"]
    gamma = ca.sin(camber)  # (MF.12)
    mu_scale = A_MU * p["LMUY"] / (1 + (A_MU - 1) * p["LMUY"])  # lambda'_mu (MF.12)
    camber_stiffness = load * (p["PKY6"] + p["PKY7"] * dfz) * (1 + p["PPY5"] * dpi) * p["LKYC"]  # (MF.13)
    shift_camber = load * (p["PVY3"] + p["PVY4"] * dfz) * gamma * p["LKYC"] * mu_scale  # (MF.14)
    stiffness = (
        p["PKY1"]
        * nominal
        * (1 + p["PPY1"] * dpi)
        * (1 - p["PKY3"] * ca.fabs(gamma))
        * ca.sin(p["PKY4"] * ca.atan((load / nominal) / ((p["PKY2"] + p["PKY5"] * gamma**2) * (1 + p["PPY2"] * dpi))))
        * p["LKY"]
    )  # (MF.16)
    friction = (
        (p["PDY1"] + p["PDY2"] * dfz)
        * (1 + p["PPY3"] * dpi + p["PPY4"] * dpi**2)
        * (1 - p["PDY3"] * gamma**2)
        * p["LMUY"]
    )  # (MF.18)
    base = (p["PEY1"] + p["PEY2"] * dfz) * p["LEY"]
    return {
        "C": p["PCY1"] * p["LCY"],  # (MF.4)
        "D": friction * load,
        "K": stiffness,
        "SH": (p["PHY1"] + p["PHY2"] * dfz) * p["LHY"] + (camber_stiffness * gamma - shift_camber) / stiffness,
        "SV": load * (p["PVY1"] + p["PVY2"] * dfz) * p["LVY"] * mu_scale + shift_camber,  # (MF.15)
        "E0": base * (1 + p["PEY5"] * gamma**2),  # (MF.19)
        "E_sign": base * (p["PEY3"] + p["PEY4"] * gamma),
        "K_camber": camber_stiffness,
    }


COEFFICIENTS = {"5.2": coefficients_52, "6.1": coefficients_61}


def _force(family: str, p, slip_angle, load, camber) -> Expr:
    k = COEFFICIENTS[family](p, load, camber)
    alpha_y = ca.tan(slip_angle) + k["SH"]  # (MF.2), (MF.3)
    e = ca.fmin(k["E0"] - k["E_sign"] * ca.sign(alpha_y), 1.0)  # (MF.10)/(MF.19), (MF.5)
    b = k["K"] / (k["C"] * k["D"])  # (MF.4)
    return _curve(alpha_y, b, k["C"], k["D"], e, k["SV"])


def lateral_force_52(p, slip_angle, load, camber) -> Expr:
    """MF 5.2 / PAC2002 pure-slip lateral force F_y0 [N] (MF.1)-(MF.11), TYDEX/ISO signs.

    Parameters
    ----------
    p
        Parameter name -> value (`rolldesign.car.tir.parameter_names("5.2")`).
    slip_angle
        ISO slip angle alpha [rad] (positive: the tyre slides to the left; F_y0 < 0).
    load
        Vertical load F_z [N], > 0.
    camber
        ISO inclination angle gamma [rad] (positive: the top of the wheel leans to the right).
    """
    return _force("5.2", p, slip_angle, load, camber)


def lateral_force_61(p, slip_angle, load, camber) -> Expr:
    """MF 6.1 / 6.2 pure-slip lateral force F_y0 [N] (MF.1)-(MF.5), (MF.12)-(MF.19), TYDEX/ISO signs.

    Arguments as `lateral_force_52` (``p`` with the names of `rolldesign.car.tir.parameter_names("6.1")`).
    """
    return _force("6.1", p, slip_angle, load, camber)


def cornering_stiffness_closed_form(family: str, p, load, camber) -> Expr:
    """K_ya = B_y C_y D_y of (MF.11) / (MF.16) [N/rad]: dF_y0/d(tan alpha) at alpha_y = 0 (ISO sign, < 0)."""
    return COEFFICIENTS[family](p, load, camber)["K"]


class MagicFormulaTyre(AxleTyre):
    """The tyre of a ``.tir`` file behind the `AxleTyre` interface (sheet signs, left of the car).

    F_left(beta, F_z, gamma) = s F_y0(-s beta, F_z+, s gamma) with s = SIDE (MF.0), (MF.0') and
    F_z+ the contact load of width 1e-3 F_z0.
    """

    def __init__(self, family: str, p: Mapping[str, Expr]) -> None:
        self.family, self.p = family, p

    def _contact(self, load) -> Expr:
        return contact_load(load, self.p["FNOMIN"])

    def lateral_force(self, load, slip, camber) -> Expr:
        side = self.p["SIDE"]
        return side * _force(self.family, self.p, -side * slip, self._contact(load), side * camber)

    def _extreme(self, load, camber, direction: int) -> tuple[Expr, Expr]:
        """(signed force, slip) of the extreme of F_left in ``direction`` (+1 max, -1 min) at (F_z, gamma).

        The sine of (MF.3) is +/-1 where w(u) = u - E (u - atan u) = +/-tan(pi / (2C)), u = B alpha_y,
        w increasing (E <= 1): solved by unrolled Newton steps from u = +/-tan(pi / (2C)).
        """
        side = self.p["SIDE"]
        load = self._contact(load)
        k = COEFFICIENTS[self.family](self.p, load, side * camber)
        # F_left = s F_y0(-s beta): its extreme in `direction` is F_y0's extreme in e = direction * s
        e = direction * side
        b = k["K"] / (k["C"] * k["D"])
        sign_alpha = e * ca.sign(b)  # sgn alpha_y at that extreme (u has the sign e)
        curvature = ca.fmin(k["E0"] - k["E_sign"] * sign_alpha, 1.0)
        target = e * ca.tan(math.pi / 2 / k["C"])
        u = target
        for _ in range(PEAK_SLIP_ITERATIONS):
            u = u - (u - curvature * (u - ca.atan(u)) - target) / (1 - curvature * u**2 / (1 + u**2))
        slip_angle = ca.atan(u / b - k["SH"])
        return side * (e * k["D"] + k["SV"]), -side * slip_angle

    def peak_force(self, load, camber, direction: int = 1) -> Expr:
        """|D_y +/- S_Vy| at the extreme in ``direction`` [N] (exact for C_y > 1)."""
        return direction * self._extreme(load, camber, direction)[0]

    def peak_slip(self, load, camber, direction: int = 1) -> Expr:
        return self._extreme(load, camber, direction)[1]


class MagicFormulaKind(TyreKind):
    """The Magic Formula tyre of one equation family (``"5.2"`` or ``"6.1"``, which MF 6.2 shares)."""

    def __init__(self, family: str) -> None:
        if family not in COEFFICIENTS:
            raise ValueError(f"family = {family!r}: expected '5.2' or '6.1'")
        self.family = family
        self.name = "magic_formula_" + family.replace(".", "")
        self.defines_stiffness = True

    def parameter_names(self) -> tuple[str, ...]:
        return parameter_names(self.family)

    def axle_tyre(self, parameters: Mapping[str, Expr], vehicle, axle: str) -> MagicFormulaTyre:
        """The file's tyre (it does not depend on the vehicle)."""
        return MagicFormulaTyre(self.family, parameters)


MAGIC_FORMULA_52 = MagicFormulaKind("5.2")
MAGIC_FORMULA_61 = MagicFormulaKind("6.1")


def kind_of(coefficients: MagicFormulaCoefficients) -> MagicFormulaKind:
    """The kind that evaluates a file's coefficients."""
    return MAGIC_FORMULA_52 if coefficients.family == "5.2" else MAGIC_FORMULA_61


@cache
def _stiffness_function(family: str) -> ca.Function:
    """(F_z, parameters) -> (K, K_c) of one tyre at zero slip and camber, sheet signs (MF.0)."""
    kind = MAGIC_FORMULA_52 if family == "5.2" else MAGIC_FORMULA_61
    syms, vector = kind.symbols("p")
    t = kind.axle_tyre(syms, None, "front")
    load = ca.SX.sym("load")
    return ca.Function("mf_stiffness", [load, vector], [t.cornering_stiffness(load), t.camber_stiffness(load)])


def stiffnesses(coefficients: MagicFormulaCoefficients, load) -> tuple[Any, Any]:
    """Cornering and camber stiffness K(F_z) = dF_y/dbeta, K_c(F_z) = -dF_y/dgamma at zero slip and camber
    [N/rad] of a ``.tir`` tyre at the tyre load(s) ``load`` [N] (a float or a numpy array: same shape).

    The linear car of a Magic Formula tyre has these at each axle's static tyre load; a load case takes
    them at its own loads from the same curve.
    """
    function = _stiffness_function(coefficients.family)
    loads = np.asarray(load, dtype=float)
    flat = loads.ravel()
    k, kc = (np.asarray(x).ravel() for x in function.map(max(flat.size, 1))(flat, coefficients.values()))
    if loads.ndim == 0:
        return float(k[0]), float(kc[0])
    return k.reshape(loads.shape), kc.reshape(loads.shape)
