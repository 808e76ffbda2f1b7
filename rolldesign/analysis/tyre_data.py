"""A Magic Formula tyre on its own: stiffnesses, friction and the F_y(slip) curves at a few loads.

`tyre_curves` evaluates the tyre of a ``.tir`` file (`rolldesign.car.tir.read_tir`) through the model's
`rolldesign.model.magic_formula.MagicFormulaTyre`, in the theory sheet's signs (docs/tyres.md (MF.0)):
cornering stiffness K = dF_y/dbeta and camber stiffness K_c = -dF_y/dgamma at zero slip and camber,
the peak friction mu_y = D_y / F_z, the slip of the largest force, and the lateral force over slip.
Its figure is `rolldesign.plots.tyre.tyre_figure`; the CLI's ``rolldesign tyre FILE``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from ..car.tir import MagicFormulaCoefficients, describe, read_tir
from ..errors import InputError
from ..model import magic_formula
from ..units import to_si

#: Default loads, as multiples of the file's nominal load FNOMIN.
LOAD_FACTORS = (0.5, 0.75, 1.0, 1.25, 1.5)
#: Default slip range [rad] of the curves: +/- 20 deg.
SLIP_RANGE = math.radians(20.0)


@dataclass(frozen=True)
class TyreCurves:
    """One tyre's figures at some loads (SI; per tyre; the sheet's signs: positive slip, leftward force).

    Attributes
    ----------
    source, version
        The file and its Magic Formula version ("5.2", "6.1", "6.2").
    camber
        Camber gamma of the curves [rad] (the stiffnesses are at zero camber).
    loads
        F_z [N], shape (n,).
    cornering_stiffness, camber_stiffness
        K(F_z), K_c(F_z) [N/rad] at zero slip and camber, shape (n,).
    peak_friction
        mu_y = D_y / F_z [-] at zero camber (the mean of the largest leftward and rightward force per load).
    peak_slip
        The slip of the largest leftward force [rad], shape (n,); NaN for a curve without a peak (C_y <= 1).
    slips, forces
        The curves: slip beta [rad], shape (m,), and F_y [N], shape (n, m).
    zero_slip_force
        F_y at zero slip and zero camber [N], shape (n,): ply steer and conicity (PHY1, PHY2, PVY1, PVY2).
    """

    source: str
    version: str
    camber: float
    loads: np.ndarray
    cornering_stiffness: np.ndarray
    camber_stiffness: np.ndarray
    peak_friction: np.ndarray
    peak_slip: np.ndarray
    slips: np.ndarray
    forces: np.ndarray
    zero_slip_force: np.ndarray

    def table(self) -> str:
        """The per-load figures as an aligned text table in display units (kN, kN/rad, N/deg, deg)."""
        header = ("F_z [kN]", "K [kN/rad]", "K [N/deg]", "K_c [kN/rad]", "mu_y [-]", "peak slip [deg]", "F_y(0) [N]")
        rows = [
            (
                f"{load / 1e3:.2f}",
                f"{k / 1e3:.2f}",
                f"{k * math.pi / 180:.0f}",
                f"{kc / 1e3:.3f}",
                f"{mu:.3f}",
                f"{math.degrees(slip):.2f}" if math.isfinite(slip) else "none",
                f"{f0:.1f}",
            )
            for load, k, kc, mu, slip, f0 in zip(
                self.loads,
                self.cornering_stiffness,
                self.camber_stiffness,
                self.peak_friction,
                self.peak_slip,
                self.zero_slip_force,
            )
        ]
        widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
        lines = ["  ".join(h.rjust(w) for h, w in zip(header, widths))]
        lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in rows]
        return "\n".join(lines)


@cache
def _functions(family: str) -> tuple[ca.Function, ca.Function]:
    """(F_z, parameters) -> (K, K_c, D+, D-, peak slip) and (F_z, slip, camber, parameters) -> F_y."""
    kind = magic_formula.MAGIC_FORMULA_52 if family == "5.2" else magic_formula.MAGIC_FORMULA_61
    syms, vector = kind.symbols("p")
    t = kind.axle_tyre(syms, None, "front")
    load, slip, camber = ca.SX.sym("load"), ca.SX.sym("slip"), ca.SX.sym("camber")
    figures = ca.vertcat(
        t.cornering_stiffness(load),
        t.camber_stiffness(load),
        t.peak_force(load, 0.0, 1),
        t.peak_force(load, 0.0, -1),
        t.peak_slip(load, 0.0, 1),
    )
    return (
        ca.Function("tyre_figures", [load, vector], [figures]),
        ca.Function("tyre_force", [load, slip, camber, vector], [t.lateral_force(load, slip, camber)]),
    )


def tyre_curves(
    coefficients: MagicFormulaCoefficients,
    loads=None,
    slips=None,
    camber: float = 0.0,
) -> TyreCurves:
    """Stiffnesses, peak friction and F_y(slip) of a ``.tir`` tyre at some loads.

    Parameters
    ----------
    coefficients
        The file's coefficients (`rolldesign.car.tir.read_tir`).
    loads
        Tyre loads F_z [N] (> 0); default `LOAD_FACTORS` x FNOMIN.
    slips
        Slip angles beta of the curves [rad]; default 401 values over +/- 20 deg.
    camber
        Camber of the curves [rad] (the stiffnesses and friction are at zero camber).

    Raises
    ------
    InputError
        A load that is not a finite number > 0, or a slip or camber that is not finite.
    """
    if not isinstance(coefficients, MagicFormulaCoefficients):
        raise InputError(f"coefficients = {coefficients!r}: expected the MagicFormulaCoefficients of read_tir")
    nominal = coefficients.nominal_load
    loads = np.array([f * nominal for f in LOAD_FACTORS] if loads is None else loads, dtype=float).ravel()
    slips = np.linspace(-SLIP_RANGE, SLIP_RANGE, 401) if slips is None else np.array(slips, dtype=float).ravel()
    if loads.size == 0 or not (np.isfinite(loads).all() and (loads > 0).all()):
        raise InputError(f"loads = {loads.tolist()}: expected tyre loads > 0 N")
    if slips.size == 0 or not np.isfinite(slips).all():
        raise InputError("slips: expected finite slip angles [rad]")
    if not math.isfinite(camber):
        raise InputError(f"camber = {camber!r}: expected a finite angle [rad]")
    figures_of, force_of = _functions(coefficients.family)
    values = coefficients.values()
    figures = np.asarray(figures_of.map(loads.size)(loads, values))  # rows: K, K_c, D+, D-, peak slip
    grid = force_of.map(loads.size * slips.size)
    forces = np.asarray(grid(np.repeat(loads, slips.size), np.tile(slips, loads.size), camber, values))
    zero_slip = np.asarray(force_of.map(loads.size)(loads, 0.0, 0.0, values)).ravel()
    peak_slip = figures[4] if coefficients.shape_factor > 1 else np.full(loads.size, math.nan)
    return TyreCurves(
        coefficients.source,
        coefficients.version,
        float(camber),
        loads,
        figures[0],
        figures[1],
        (figures[2] + figures[3]) / (2 * loads),
        peak_slip,
        slips,
        forces.reshape(loads.size, slips.size),
        zero_slip,
    )


def tyre_report(path, loads=None) -> tuple[TyreCurves, str]:
    """The curves of the ``.tir`` file ``path`` and their text for people (the ``rolldesign tyre`` command).

    ``loads`` are numbers [N] or unit strings ("4 kN"); default `LOAD_FACTORS` x FNOMIN.
    """
    coefficients = read_tir(path)
    loads = None if loads is None else [to_si(load, "N", "--loads") for load in loads]
    curves = tyre_curves(coefficients, loads)
    header = (
        f"{path}: MF {curves.version} (FITTYP {coefficients.fittyp}), "
        f"FNOMIN = {coefficients.nominal_load / 1e3:.4g} kN"
        + (f", LFZO = {coefficients['LFZO']:g} (F'z0 = {nominal_load_scaled(coefficients) / 1e3:.4g} kN)")
        * (coefficients["LFZO"] != 1.0)
    )
    described = "\n".join(describe(coefficients))
    legend = (
        "per tyre, as the car's left tyre (the file's, mirrored when TYRESIDE = 'RIGHT'), zero camber, "
        "theory-sheet signs: K = dF_y/dbeta "
        "and K_c = -dF_y/dgamma at zero slip, mu_y = D_y/F_z, F_y(0) the force at zero slip and camber "
        "(ply steer, conicity)"
    )
    if coefficients.shape_factor <= 1:
        legend += f"; C_y = {coefficients.shape_factor:g} <= 1: the force has no peak (no limit on a car)"
    return curves, f"{header}\n{described}\n{legend}\n{curves.table()}"


def nominal_load_scaled(coefficients: MagicFormulaCoefficients) -> float:
    """F'z0 = FNOMIN LFZO [N] (MF.1)."""
    return coefficients.nominal_load * coefficients["LFZO"]
