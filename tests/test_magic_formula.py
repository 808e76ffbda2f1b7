"""The Magic Formula tyre (docs/tyres.md MF.0-MF.19): an independent numpy evaluation, identities, signs, symmetry.

The numpy functions below are written from the equations of docs/tyres.md, not from the model code:
the SX model must agree with them to 1e-10 N on a grid of (alpha, F_z, gamma).
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import rolldesign as rd
from rolldesign.car.tir import MagicFormulaCoefficients, read_tir
from rolldesign.model import cornering, geometry, load_sensitive, magic_formula, nonlinear, tyre

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "rolldesign" / "examples" / "passenger_205_55R16.tir"

#: An MF 5.2 / PAC2002 tyre with every asymmetry (ply steer, conicity, camber terms) non-zero.
PAC2002 = {
    "FNOMIN": 4500.0,
    "SIDE": 1.0,
    **{"LFZO": 1.05, "LCY": 1.02, "LMUY": 0.95, "LEY": 0.9, "LKY": 1.1, "LHY": 0.8, "LVY": 1.2, "LGAY": 1.1},
    **{"PCY1": 1.35, "PDY1": 0.95, "PDY2": -0.08, "PDY3": 2.5, "PEY1": -0.6, "PEY2": -0.3, "PEY3": 0.1},
    **{"PEY4": -2.0, "PKY1": -16.0, "PKY2": 1.8, "PKY3": 0.4, "PHY1": 0.002, "PHY2": -0.001, "PHY3": 0.04},
    **{"PVY1": 0.03, "PVY2": -0.01, "PVY3": -0.25, "PVY4": -0.1},
}


def example(**changes) -> MagicFormulaCoefficients:
    """The bundled MF 6.1 file, with some coefficients changed."""
    c = read_tir(EXAMPLE)
    return MagicFormulaCoefficients("example", 61, {**c.coefficients, **changes})


#: The bundled tyre made asymmetric, off its nominal pressure and with scaling factors != 1.
MF61_ASYMMETRIC = dict(
    PHY1=0.003, PHY2=0.001, PVY1=0.04, PVY2=-0.02, PVY4=0.05, PKY5=0.5, PPY5=0.2, DPI=0.1,
    LMUY=0.9, LKY=1.05, LKYC=0.9, LEY=1.1, LHY=1.2, LVY=0.8, LFZO=0.97, LCY=1.03,
)  # fmt: skip


# ---- the independent numpy evaluation (docs/tyres.md) --------------------------------------------------


def numpy_fy_52(p, alpha, fz, gamma):
    fz0 = p["FNOMIN"] * p["LFZO"]
    dfz = (fz - fz0) / fz0
    gy = gamma * p["LGAY"]
    shy = (p["PHY1"] + p["PHY2"] * dfz) * p["LHY"] + p["PHY3"] * gy
    svy = fz * ((p["PVY1"] + p["PVY2"] * dfz) * p["LVY"] + (p["PVY3"] + p["PVY4"] * dfz) * gy) * p["LMUY"]
    ay = np.tan(alpha) + shy
    cy = p["PCY1"] * p["LCY"]
    dy = (p["PDY1"] + p["PDY2"] * dfz) * (1 - p["PDY3"] * gy**2) * p["LMUY"] * fz
    ey = np.minimum((p["PEY1"] + p["PEY2"] * dfz) * (1 - (p["PEY3"] + p["PEY4"] * gy) * np.sign(ay)) * p["LEY"], 1)
    kya = p["PKY1"] * fz0 * np.sin(2 * np.arctan(fz / (p["PKY2"] * fz0))) * (1 - p["PKY3"] * abs(gy)) * p["LKY"]
    by = kya / (cy * dy)
    return dy * np.sin(cy * np.arctan(by * ay - ey * (by * ay - np.arctan(by * ay)))) + svy, kya


def numpy_fy_61(p, alpha, fz, gamma):
    fz0 = p["FNOMIN"] * p["LFZO"]
    dfz = (fz - fz0) / fz0
    dpi = p["DPI"]
    gs = np.sin(gamma)
    lmu = 10 * p["LMUY"] / (1 + 9 * p["LMUY"])
    kyg0 = fz * (p["PKY6"] + p["PKY7"] * dfz) * (1 + p["PPY5"] * dpi) * p["LKYC"]
    svyg = fz * (p["PVY3"] + p["PVY4"] * dfz) * gs * p["LKYC"] * lmu
    svy = fz * (p["PVY1"] + p["PVY2"] * dfz) * p["LVY"] * lmu + svyg
    kya = (
        p["PKY1"] * fz0 * (1 + p["PPY1"] * dpi) * (1 - p["PKY3"] * abs(gs))
        * np.sin(p["PKY4"] * np.arctan(fz / fz0 / ((p["PKY2"] + p["PKY5"] * gs**2) * (1 + p["PPY2"] * dpi))))
        * p["LKY"]
    )  # fmt: skip
    shy = (p["PHY1"] + p["PHY2"] * dfz) * p["LHY"] + (kyg0 * gs - svyg) / kya
    ay = np.tan(alpha) + shy
    cy = p["PCY1"] * p["LCY"]
    mu = (p["PDY1"] + p["PDY2"] * dfz) * (1 + p["PPY3"] * dpi + p["PPY4"] * dpi**2) * (1 - p["PDY3"] * gs**2)
    dy = mu * p["LMUY"] * fz
    ey = (p["PEY1"] + p["PEY2"] * dfz) * (1 + p["PEY5"] * gs**2 - (p["PEY3"] + p["PEY4"] * gs) * np.sign(ay))
    ey = np.minimum(ey * p["LEY"], 1)
    by = kya / (cy * dy)
    return dy * np.sin(cy * np.arctan(by * ay - ey * (by * ay - np.arctan(by * ay)))) + svy, kya, kyg0


NUMPY = {"5.2": lambda p, a, f, g: numpy_fy_52(p, a, f, g)[0], "6.1": lambda p, a, f, g: numpy_fy_61(p, a, f, g)[0]}
MODEL = {"5.2": magic_formula.lateral_force_52, "6.1": magic_formula.lateral_force_61}


def cases():
    return [
        ("5.2", MagicFormulaCoefficients("pac2002", 6, PAC2002)),
        ("6.1", read_tir(EXAMPLE)),
        ("6.1", example(**MF61_ASYMMETRIC)),
    ]


def symbolic(family: str):
    """casadi Function (alpha, F_z, gamma, parameters) -> F_y0 of the model, all symbolic."""
    kind = magic_formula.MAGIC_FORMULA_52 if family == "5.2" else magic_formula.MAGIC_FORMULA_61
    syms = {name: ca.SX.sym(name) for name in kind.parameter_names()}
    alpha, fz, gamma = ca.SX.sym("alpha"), ca.SX.sym("fz"), ca.SX.sym("gamma")
    force = MODEL[family](syms, alpha, fz, gamma)
    return ca.Function("fy", [alpha, fz, gamma, ca.vertcat(*syms.values())], [force]), alpha, fz, gamma, syms, force


@pytest.mark.parametrize("family, c", cases())
def test_fy0_agrees_with_an_independent_numpy_evaluation_on_a_grid(family, c):
    f = symbolic(family)[0]
    alpha, fz, gamma = np.meshgrid(
        np.concatenate([np.linspace(-0.45, 0.45, 37), [0.0, 1e-4, -1e-4]]),
        [300.0, 2000.0, 4000.0, 6500.0, 9000.0],
        [-0.1, -0.03, 0.0, 0.02, 0.08],
        indexing="ij",
    )
    model = np.asarray(f.map(alpha.size)(alpha.ravel(), fz.ravel(), gamma.ravel(), c.values())).ravel()
    reference = NUMPY[family](c.coefficients, alpha.ravel(), fz.ravel(), gamma.ravel())
    assert np.abs(model - reference).max() <= 1e-10
    assert np.abs(reference).max() > 0.9 * 9000 * 0.8  # the grid reaches the saturated part of the curves


@pytest.mark.parametrize("family, c", cases())
@pytest.mark.parametrize("fz", [1500.0, 4000.0, 8000.0])
@pytest.mark.parametrize("gamma", [-0.05, 0.0, 0.04])
def test_cornering_stiffness_identity_bcd(family, c, fz, gamma):
    """dF_y0 / d(tan alpha) at alpha_y = 0 is B C D = K_ya of the version's closed form (numpy)."""
    _, alpha, fz_sym, gamma_sym, syms, force = symbolic(family)
    slope = ca.jacobian(force, alpha) * ca.cos(alpha) ** 2  # d/d(tan alpha) = cos^2 alpha d/d alpha
    shift = magic_formula.COEFFICIENTS[family](syms, fz_sym, gamma_sym)["SH"]
    g = ca.Function("g", [fz_sym, gamma_sym, ca.vertcat(*syms.values())], [shift])
    shift_value = float(g(fz, gamma, c.values()))
    at = ca.Function("s", [alpha, fz_sym, gamma_sym, ca.vertcat(*syms.values())], [slope])
    value = float(at(np.arctan(-shift_value), fz, gamma, c.values()))
    kya = (numpy_fy_52 if family == "5.2" else numpy_fy_61)(c.coefficients, 0.0, fz, gamma)[1]
    assert value == pytest.approx(kya, rel=1e-11)
    assert value == pytest.approx(float(magic_formula.cornering_stiffness_closed_form(family, c, fz, gamma)), rel=1e-12)


@pytest.mark.parametrize("fz", [1500.0, 4000.0, 8000.0])
def test_mf61_camber_stiffness_is_kyg0_and_cornering_stiffness_is_minus_kya(fz):
    """Without ply steer (PHY1 = PHY2 = 0) the sheet's K and K_c at zero slip are -K_ya and -K_yg0 exactly."""
    c = example(PVY1=0.04, PVY4=0.05, PKY7=-0.3, DPI=-0.05, PPY5=0.2, LKYC=0.9)
    t = magic_formula.MagicFormulaTyre("6.1", c.coefficients)
    _, kya, kyg0 = numpy_fy_61(c.coefficients, 0.0, fz, 0.0)
    contact = float(tyre.contact_load(fz, c.nominal_load))  # the model evaluates at the smooth contact load
    _, kya_c, kyg0_c = numpy_fy_61(c.coefficients, 0.0, contact, 0.0)
    assert t.cornering_stiffness(fz) == pytest.approx(-kya_c, rel=1e-12)
    assert t.camber_stiffness(fz) == pytest.approx(-kyg0_c, rel=1e-10)
    # the contact load is the load to (1e-3 F_z0 / F_z)^2 / 4 relative: 2e-6 at 1.5 kN
    assert (kya_c, kyg0_c) == pytest.approx((kya, kyg0), rel=5e-6)


@pytest.mark.parametrize("family, c", cases())
def test_interface_stiffnesses_are_the_numpy_slopes_at_zero_slip(family, c):
    """K = -dF_y0/d alpha, K_c = -dF_y0/d gamma at alpha = gamma = 0 (MF.0), by central differences of numpy."""
    t = magic_formula.kind_of(c).axle_tyre(c.coefficients, None, "front")
    for fz in (2000.0, 4300.0, 7000.0):
        load = float(tyre.contact_load(fz, c.nominal_load))
        h = 1e-6
        k = -(NUMPY[family](c.coefficients, h, load, 0.0) - NUMPY[family](c.coefficients, -h, load, 0.0)) / (2 * h)
        kc = -(NUMPY[family](c.coefficients, 0.0, load, h) - NUMPY[family](c.coefficients, 0.0, load, -h)) / (2 * h)
        assert t.cornering_stiffness(fz) == pytest.approx(k, rel=1e-7)
        assert t.camber_stiffness(fz) == pytest.approx(kc, rel=1e-6)
        assert t.cornering_stiffness(fz) > 0 and t.camber_stiffness(fz) > 0  # the sheet's signs


@pytest.mark.parametrize("family, c", cases())
def test_sheet_signs_positive_slip_left_force_positive_camber_right_thrust(family, c):
    t = magic_formula.kind_of(c).axle_tyre(c.coefficients, None, "front")
    for fz in (2000.0, 5000.0):
        zero = t.lateral_force(fz, 0.0, 0.0)
        assert t.lateral_force(fz, 0.05, 0.0) > zero + 0.04 * 0.5 * t.cornering_stiffness(fz)
        assert t.lateral_force(fz, 0.0, 0.05) < zero  # thrust toward the side the wheel leans (-K_c gamma)
        # the sheet's force is the file's at alpha = -beta (MF.0)
        assert t.lateral_force(fz, 0.1, 0.03) == pytest.approx(
            NUMPY[family](c.coefficients, -0.1, float(tyre.contact_load(fz, c.nominal_load)), 0.03), rel=1e-13
        )


@pytest.mark.parametrize("family, c", cases())
def test_a_right_side_file_is_the_mirror_image_of_the_left_one(family, c):
    left = magic_formula.MagicFormulaTyre(family, c.coefficients)
    right = magic_formula.MagicFormulaTyre(family, {**c.coefficients, "SIDE": -1.0})
    mirrored = tyre.MirroredTyre(left)
    for slip, camber in [(0.07, 0.02), (-0.2, 0.05), (0.3, -0.04), (0.0, 0.0)]:
        assert right.lateral_force(4000.0, slip, camber) == pytest.approx(-left.lateral_force(4000.0, -slip, -camber))
        assert mirrored.lateral_force(4000.0, slip, camber) == pytest.approx(right.lateral_force(4000.0, slip, camber))


def tyre_functions(family: str, mirrored: bool) -> tuple[ca.Function, ca.Function]:
    """(F_z, slip, camber, parameters) -> force, and (F_z, camber, direction, parameters) -> (peak, slip)."""
    kind = magic_formula.MAGIC_FORMULA_52 if family == "5.2" else magic_formula.MAGIC_FORMULA_61
    syms, vector = kind.symbols("p")
    t = kind.axle_tyre(syms, None, "front")
    t = tyre.MirroredTyre(t) if mirrored else t
    fz, slip, camber = ca.SX.sym("fz"), ca.SX.sym("slip"), ca.SX.sym("camber")
    force = ca.Function("f", [fz, slip, camber, vector], [t.lateral_force(fz, slip, camber)])
    peaks = [ca.vertcat(t.peak_force(fz, camber, d), t.peak_slip(fz, camber, d)) for d in (1, -1)]
    return force, ca.Function("p", [fz, camber, vector], peaks)


@pytest.mark.parametrize("family, c", cases())
@pytest.mark.parametrize("mirrored", [False, True])
def test_peak_force_and_slip_are_the_curve_extremes(family, c, mirrored):
    force, peaks = tyre_functions(family, mirrored)
    coarse = np.linspace(-0.6, 0.6, 1201)  # 1e-3 rad
    fine = np.linspace(-2e-3, 2e-3, 401)  # 1e-5 rad about the located peak
    for side in (1.0, -1.0):
        values = [*c.values()]
        values[1] = side  # SIDE
        for camber in (-0.04, 0.0, 0.05):
            for fz in (1500.0, 4000.0, 8000.0):
                curve = np.asarray(force.map(coarse.size)(fz, coarse, camber, values)).ravel()
                for direction, out in zip((1, -1), peaks(fz, camber, values)):
                    peak, slip = np.asarray(out).ravel()
                    assert direction * float(force(fz, slip, camber, values)) == pytest.approx(peak, rel=1e-12)
                    located = coarse[np.argmax(direction * curve)]
                    assert slip == pytest.approx(located, abs=1e-3)
                    near = np.asarray(force.map(fine.size)(fz, located + fine, camber, values)).ravel()
                    extreme = (direction * near).max()
                    assert extreme <= peak * (1 + 1e-13) and extreme == pytest.approx(peak, rel=1e-8)


def sedan_with(coefficients: MagicFormulaCoefficients):
    vehicle, design = rd.load(ROOT / "rolldesign" / "examples" / "sedan.toml")
    kind = magic_formula.kind_of(coefficients)
    return vehicle, design, tyre.CarTyres(kind, coefficients.coefficients, kind, coefficients.coefficients)


def linear_car(vehicle, tyres):
    """The vehicle with K, K_c of each axle from the tyre at its static load."""
    changes = {}
    for axle in ("front", "rear"):
        t = tyres.axle_tyre(vehicle, axle)
        static = getattr(geometry, f"static_wheel_load_{axle}")(vehicle)
        changes[f"cornering_stiffness_{axle}"] = float(t.cornering_stiffness(static))
        changes[f"camber_stiffness_{axle}"] = float(t.camber_stiffness(static))
    return vehicle.replace(**changes)


def understeer_slope(vehicle, design, tyres, a_y=0.0) -> float:
    a = ca.SX.sym("a")
    steady = nonlinear.SteadyState(vehicle, design, tyres, a)
    return float(ca.evalf(ca.substitute(ca.jacobian(steady.understeer_angle, a), a, ca.SX(a_y))))


def test_nonlinear_steady_state_with_a_symmetric_file_at_zero_a_y_is_the_linear_car_from_the_file():
    vehicle, design, tyres = sedan_with(read_tir(EXAMPLE))
    linear = rd.evaluate(linear_car(vehicle, tyres), design, 30.0, metrics=["understeer_gradient"])
    assert understeer_slope(vehicle, design, tyres) == pytest.approx(linear["understeer_gradient"], rel=1e-10)


def test_ply_steer_and_conicity_add_a_load_transfer_term_at_zero_a_y():
    """With F_y(0, F_z, 0) != 0 the load transfer makes force at zero slip: per axle the slip gains
    Delta W dF_y(0)/dF_z / K per a_y (docs/tyres.md), beyond the linear car's (sections 5-8)."""
    c = example(**MF61_ASYMMETRIC)
    vehicle, design, tyres = sedan_with(c)
    linear = rd.evaluate(linear_car(vehicle, tyres), design, 30.0, metrics=["understeer_gradient"])[
        "understeer_gradient"
    ]
    extra = []
    for axle in ("front", "rear"):
        t = tyres.axle_tyre(vehicle, axle)
        static = float(getattr(geometry, f"static_wheel_load_{axle}")(vehicle))
        h = 1e-3
        dfdz = (float(t.lateral_force(static + h, 0.0, 0.0)) - float(t.lateral_force(static - h, 0.0, 0.0))) / (2 * h)
        transfer = float(getattr(geometry, f"load_transfer_{axle}")(vehicle, design))
        extra.append(transfer * dfdz / float(t.cornering_stiffness(static)))
    assert abs(extra[0] - extra[1]) > 1e-3 * abs(linear)  # a visible effect
    assert understeer_slope(vehicle, design, tyres) == pytest.approx(linear + extra[0] - extra[1], rel=1e-6)


@pytest.mark.parametrize("family, c", cases())
def test_left_and_right_turns_mirror_with_an_asymmetric_tyre(family, c):
    vehicle, design, tyres = sedan_with(c)
    for a_y in (2.0, 5.0):
        for axle in ("front", "rear"):
            plus = float(nonlinear.slip_angle(vehicle, design, tyres, axle, a_y))
            minus = float(nonlinear.slip_angle(vehicle, design, tyres, axle, -a_y))
            assert minus == pytest.approx(-plus, rel=1e-12)
            assert plus > 0  # a left turn needs leftward force: positive slip


@pytest.mark.parametrize("family, c", cases())
def test_limit_is_the_largest_axle_force_by_brute_force(family, c):
    vehicle, design, tyres = sedan_with(c)
    for axle in ("front", "rear"):
        slip, a_star = (float(x) for x in nonlinear.axle_limit(vehicle, design, tyres, axle))
        residual = np.asarray(ca.evalf(nonlinear.limit_residual(vehicle, design, tyres, axle, slip, a_star))).ravel()
        assert np.abs(residual).max() < 1e-9
        state = nonlinear.axle_state(vehicle, design, tyres, axle, a_star)
        slips = np.linspace(0.0, 0.6, 6001)
        best = max(float(state.force(s)) for s in slips)
        required = float(2 * getattr(cornering, f"tyre_lateral_force_{axle}")(vehicle, a_star))
        assert best == pytest.approx(required, rel=1e-6)
        assert 0.6 * 9.81 < a_star < 1.3 * 9.81


def test_the_load_sensitive_kind_behind_the_interface_keeps_its_closed_forms():
    """The interface's generic stiffnesses (dF/dbeta, -dF/dgamma at zero slip) are the closed forms."""
    vehicle, _ = rd.load(ROOT / "rolldesign" / "examples" / "sedan_tyres.toml")
    kind = load_sensitive.LOAD_SENSITIVE
    for axle in ("front", "rear"):
        parameters = getattr(vehicle.tyre, axle).to_dict()
        t = kind.axle_tyre(parameters, vehicle, axle)
        for load in (1500.0, 3500.0, 6000.0):
            assert tyre.AxleTyre.cornering_stiffness(t, load) == pytest.approx(t.cornering_stiffness(load), rel=1e-12)
            assert tyre.AxleTyre.camber_stiffness(t, load) == pytest.approx(t.camber_stiffness(load), rel=1e-12)
            for direction in (1, -1):
                slip = t.peak_slip(load, 0.03, direction)
                assert direction * t.lateral_force(load, slip, 0.03) == pytest.approx(
                    t.peak_force(load, 0.03), rel=1e-12
                )
        static = getattr(geometry, f"static_wheel_load_{axle}")(vehicle)
        assert t.cornering_stiffness(static) == pytest.approx(getattr(vehicle, f"cornering_stiffness_{axle}"))
