"""Load-sensitive tyres: the nonlinear steady state, its a_y -> 0 limit, symmetry and the limit (sections 4, 5, 9)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from conftest import SEDAN, SEDAN_TYRES, random_cars, textbook_car
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

import rolldesign as rd
from rolldesign import model as metrics
from rolldesign.model import load_sensitive, tyre
from rolldesign.model.geometry import effective_roll_stiffness
from rolldesign.model.symbols import design_values, symbols, vehicle_values
from rolldesign.report import metrics_report

G = 9.80665
PER_A_Y = ("steer_angle", "front_slip_angle", "rear_slip_angle", "side_slip_angle", "roll_angle")


def tyres(**kw) -> rd.TyreModel:
    params = dict(peak_friction=1.0, stiffness_peak_load=7000.0, friction_load_sensitivity=0.15) | kw
    return rd.TyreModel(rd.Tyre(**params), rd.Tyre(**params))


@st.composite
def tyred_cars(draw):
    f = lambda lo, hi: draw(st.floats(lo, hi, allow_nan=False))
    axle = lambda static_load: rd.Tyre(
        peak_friction=f(0.6, 1.4),
        stiffness_peak_load=static_load * f(0.8, 4.0),  # tyres sized for the car: K peaks near 1-4 x its load
        friction_load_sensitivity=f(0, 0.4),
        shape_factor=f(1.1, 1.9),
    )
    vehicle, design = draw(random_cars())
    g_l = vehicle.mass * vehicle.gravity / (2 * vehicle.wheelbase)
    statics = g_l * vehicle.cg_to_rear_axle, g_l * vehicle.cg_to_front_axle
    vehicle = vehicle.replace(tyre=rd.TyreModel(axle(statics[0]), axle(statics[1])))
    assume(effective_roll_stiffness(vehicle, design) > 0.05 * design.roll_stiffness_total)
    return vehicle, design, f(5.0, 50.0)


# --- the tyre itself -----------------------------------------------------------------------------------


def test_tyre_is_normalised_to_the_vehicle_stiffnesses_at_the_static_load():
    t = tyres().front
    slip, camber = ca.SX.sym("slip"), ca.SX.sym("camber")
    static = 4300.0
    force = load_sensitive.lateral_force(t, 55e3, 5.5e3, static, static, slip, camber)
    gradient = ca.Function("g", [slip, camber], [ca.gradient(force, ca.vertcat(slip, camber))])
    k, minus_kc = np.asarray(gradient(0, 0)).ravel()
    assert k == pytest.approx(55e3, rel=1e-12)
    assert minus_kc == pytest.approx(-5.5e3, rel=1e-12)  # camber thrust -K_c gamma (section 5)


def test_tyre_saturates_at_mu_fz_and_loses_stiffness_beyond_the_peak_load():
    t = tyres(friction_load_sensitivity=0.2).front
    static = 4000.0
    slips = np.linspace(0, 1.5, 3001)
    curve = np.array([load_sensitive.lateral_force(t, 55e3, 0.0, static, static, s, 0.0) for s in slips])
    assert curve.max() == pytest.approx(1.0 * static, rel=1e-6)  # D = mu_0 F_static at the static load
    heavy = 2 * static
    heavy_curve = [load_sensitive.lateral_force(t, 55e3, 0.0, static, heavy, s, 0.0) for s in slips]
    assert max(heavy_curve) == pytest.approx(1.0 * (1 - 0.2) * heavy, rel=1e-6)  # mu falls with load
    stiffness = [load_sensitive.cornering_stiffness(t, 55e3, static, load) for load in (3000, 7000, 11000)]
    assert stiffness[1] > stiffness[0] and stiffness[1] > stiffness[2]  # peaks at stiffness_peak_load
    # Pacejka's form, normalised: K = K_static sin(2 atan(F/F_p)) / sin(2 atan(F_s/F_p))
    expected = 55e3 * math.sin(2 * math.atan(11000 / 7000)) / math.sin(2 * math.atan(static / 7000))
    assert stiffness[2] == pytest.approx(expected, rel=1e-5)


def test_a_tyre_without_load_makes_no_force():
    t = tyres().front
    static = 4000.0
    for load in (0.0, -1000.0, -static):
        force = load_sensitive.lateral_force(t, 55e3, 5e3, static, load, 0.3, 0.05)
        assert abs(force) <= 1e-3 * static  # the smooth positive part of the load: at most eps/2 = 2 N


# --- the a_y -> 0 limit and the linear tyre ----------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(tyred_cars())
def test_understeer_gradient_at_zero_a_y_is_a_prime_l(car):
    vehicle, design, speed = car
    nonlinear = rd.evaluate(vehicle, design, speed)
    linear = rd.evaluate(vehicle.replace(tyre=None), design, speed)
    assert nonlinear["understeer_gradient"] == pytest.approx(linear["understeer_gradient"], rel=1e-11, abs=1e-15)
    assert nonlinear["equivalent_cornering_stiffness_front"] == pytest.approx(vehicle.cornering_stiffness_front)
    for name in PER_A_Y:
        assert nonlinear[name] == 0.0


def test_understeer_gradient_is_the_local_slope_of_the_handling_diagram(sedan):
    vehicle = sedan[0].replace(tyre=tyres())
    a, h = 0.5 * G, 1e-4
    at = rd.evaluate(vehicle, sedan[1], 25.0, a)
    angle = lambda x: rd.evaluate(vehicle, sedan[1], 25.0, x)["understeer_angle"]
    slope = (angle(a + h) - angle(a - h)) / (2 * h)
    assert at["understeer_gradient"] == pytest.approx(slope, rel=1e-6)
    assert at["understeer_gradient"] > 1.2 * rd.evaluate(vehicle, sedan[1], 25.0)["understeer_gradient"]
    assert at["understeer_angle"] == pytest.approx(at["steer_angle"] - vehicle.wheelbase * a / 25.0**2, abs=1e-15)


@pytest.mark.parametrize("a_g", [-0.9, -0.3, 0.2, 0.5, 0.8, 1.2])
def test_linear_tyre_keeps_the_foundation_metrics_at_every_a_y(sedan, a_g):
    vehicle, design = sedan
    result = rd.evaluate(vehicle, design, 30.0, a_g * G)
    at_zero = rd.evaluate(vehicle, design, 30.0)
    assert metrics.tyre_kind(vehicle) == "linear" and "lateral_acceleration_limit" not in result
    # the linear steer angle is a straight line of slope l/V^2 + A' l through the origin
    slope = vehicle.wheelbase / 30.0**2 + at_zero["understeer_gradient"]
    assert result["steer_angle"] == pytest.approx(slope * a_g * G, rel=1e-12)
    assert result["understeer_gradient"] == at_zero["understeer_gradient"]


@pytest.mark.parametrize("a_g", [-0.6, -0.2, 0.1, 0.4, 0.6])
def test_a_load_sensitive_tyre_that_is_linear_reproduces_the_linear_model(sedan, a_g):
    """K proportional to load (peak load far away) and no saturation (huge mu): the axle is linear."""
    vehicle, design = sedan
    straight = vehicle.replace(tyre=tyres(stiffness_peak_load=1e9, peak_friction=1e4, friction_load_sensitivity=0.0))
    nonlinear = rd.evaluate(straight, design, 30.0, a_g * G)
    linear = rd.evaluate(vehicle, design, 30.0, a_g * G)
    for name in (*PER_A_Y, "understeer_gradient", "inner_wheel_load_front", "inner_wheel_load_rear"):
        assert nonlinear[name] == pytest.approx(linear[name], rel=2e-6, abs=1e-12), name


# --- the roll-stiffness split now acts -------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["linear", "load_sensitive"])
def test_front_biased_split_raises_understeer_at_half_g_only_with_load_sensitive_tyres(sedan, kind):
    vehicle, design = sedan
    if kind == "load_sensitive":
        vehicle = vehicle.replace(tyre=tyres())
    total = design.roll_stiffness_total

    def at_half_g(split):
        split_design = design.replace(roll_stiffness_front=split * total, roll_stiffness_rear=(1 - split) * total)
        return rd.evaluate(vehicle, split_design, 27.0, 0.5 * G)

    rear_biased, front_biased = at_half_g(0.4), at_half_g(0.7)
    assert front_biased["load_transfer_distribution_front"] > rear_biased["load_transfer_distribution_front"]
    if kind == "linear":
        assert front_biased["understeer_gradient"] == pytest.approx(rear_biased["understeer_gradient"], rel=1e-12)
        assert front_biased["steer_angle"] == pytest.approx(rear_biased["steer_angle"], rel=1e-12)
    else:
        gain = convert_deg_per_g(front_biased["understeer_gradient"] - rear_biased["understeer_gradient"])
        assert gain > 0.5  # deg/g more understeer at 0.5 g from moving 30 % of the roll stiffness forward
        assert front_biased["steer_angle"] > rear_biased["steer_angle"]
        assert front_biased["limit_balance"] > rear_biased["limit_balance"]


def convert_deg_per_g(value: float) -> float:
    return math.degrees(value) * G


def test_split_moves_understeer_symbolically_for_the_optimiser(sedan):
    """d(understeer gradient at 0.6 g)/dK_phi_f through the SX graph: nonzero, equal to a central difference."""
    vehicle = sedan[0].replace(tyre=tyres())
    model = metrics.model_for(vehicle)
    x = ca.SX.sym("design", len(rd.Design.field_names()))
    out = model.function(vehicle_values(vehicle), x, 27.0, 0.6 * G, metrics.tyre_values(vehicle))
    names = ("understeer_gradient", "lateral_acceleration_limit_front", "inner_wheel_load_rear")
    picked = ca.vertcat(*(out[model.index(n)] for n in names))
    jac = ca.Function("j", [x], [picked, ca.jacobian(picked, x)])
    x0 = np.array(design_values(sedan[1]))
    value, jacobian = (np.asarray(m) for m in jac(x0))
    h = 50.0
    for j, _ in enumerate(names):
        up, down = x0.copy(), x0.copy()
        up[0] += h
        down[0] -= h
        central = (np.asarray(jac(up)[0])[j, 0] - np.asarray(jac(down)[0])[j, 0]) / (2 * h)
        assert jacobian[j, 0] == pytest.approx(central, rel=1e-5)
    # moving roll stiffness from rear to front at a constant total (the split alone)
    split = np.zeros(len(x0))
    split[:2] = 1.0, -1.0
    assert float(jacobian[0] @ split) > 0  # more front share: more understeer at 0.6 g
    linear = metrics.compiled_model("linear")
    out = linear.function(vehicle_values(sedan[0]), x, 27.0, 0.6 * G, ca.DM(0, 1))
    d_linear = np.asarray(ca.Function("jl", [x], [ca.jacobian(out[linear.index("understeer_gradient")], x)])(x0))
    assert float(d_linear[0] @ split) == pytest.approx(0.0, abs=1e-18)  # linear: K_phi enters only as a total


# --- symmetry --------------------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(tyred_cars(), st.floats(0.05, 0.95))
def test_negative_lateral_acceleration_mirrors_everything(car, fraction):
    vehicle, design, speed = car
    limit = rd.evaluate(vehicle, design, speed)["lateral_acceleration_limit"]
    a = fraction * limit
    left, right = rd.evaluate(vehicle, design, speed, a), rd.evaluate(vehicle, design, speed, -a)
    for name in (*PER_A_Y, "understeer_angle"):
        assert right[name] == pytest.approx(-left[name], rel=1e-9, abs=1e-14), name
    for name in (
        "understeer_gradient",
        "lateral_acceleration_limit",
        "limit_balance",
        "equivalent_cornering_stiffness_front",
    ):
        assert right[name] == pytest.approx(left[name], rel=1e-9, abs=1e-14), name
    for axle in ("front", "rear"):
        assert right[f"inner_wheel_load_{axle}"] == pytest.approx(left[f"outer_wheel_load_{axle}"], rel=1e-12)


# --- the limit -------------------------------------------------------------------------------------------


def axle_capacity(vehicle, design, axle, a_y) -> tuple[float, float]:
    """Independent: (largest force of the axle's two tyres, required force) at a_y, from section 4 and the curve."""
    l, m, g = vehicle.wheelbase, vehicle.mass, vehicle.gravity
    front = axle == "front"
    static = m * g * (vehicle.cg_to_rear_axle if front else vehicle.cg_to_front_axle) / (2 * l)
    h_s = (
        vehicle.cg_height
        - (
            design.roll_centre_height_front * vehicle.cg_to_rear_axle
            + design.roll_centre_height_rear * vehicle.cg_to_front_axle
        )
        / l
    )
    k_eff = design.roll_stiffness_total - vehicle.sprung_mass * g * h_s
    k_axle = design.roll_stiffness_front if front else design.roll_stiffness_rear
    h_axle = design.roll_centre_height_front if front else design.roll_centre_height_rear
    arm = vehicle.cg_to_rear_axle if front else vehicle.cg_to_front_axle
    track = vehicle.track_front if front else vehicle.track_rear
    transfer = vehicle.sprung_mass / track * (k_axle * h_s / k_eff + arm * h_axle / l) * a_y
    camber = (design.camber_rate_front if front else design.camber_rate_rear) * vehicle.sprung_mass * h_s / k_eff * a_y
    t = vehicle.tyre.front if front else vehicle.tyre.rear
    k = vehicle.cornering_stiffness_front if front else vehicle.cornering_stiffness_rear
    kc = vehicle.camber_stiffness_front if front else vehicle.camber_stiffness_rear

    loads = tyre.axle_contact_loads(static, static - transfer, static + transfer)  # >= 0 past wheel lift

    def force(slip):
        return sum(load_sensitive.lateral_force(t, k, kc, static, load, slip, camber) for load in loads)

    # peak slips of heavily loaded, low-C tyres exceed 1 rad (C = 1.1: B alpha* = tan(pi / 2.2) ~ 7),
    # beyond 3 rad in the hypothesis sample; a grid ending at 3 rad missed them by 1e-5 of the force
    grid = np.linspace(-0.5, 6.0, 1301)
    values = np.array([force(s) for s in grid])
    # refine every local maximum of the grid (the two tyres' curves can add up to two peaks)
    peaks = [i for i in range(1, len(grid) - 1) if values[i] >= values[i - 1] and values[i] >= values[i + 1]]
    refined = min(
        (
            minimize_scalar(
                lambda s: -force(s), bounds=(grid[i - 1], grid[i + 1]), method="bounded", options={"xatol": 1e-10}
            )
            for i in peaks
        ),
        key=lambda r: r.fun,
    )
    return -refined.fun, m * a_y * arm / l


def bisection_limit(vehicle, design, axle) -> float:
    low, high = 0.01, 3.0 * G
    for _ in range(36):
        middle = (low + high) / 2
        capacity, required = axle_capacity(vehicle, design, axle, middle)
        low, high = (middle, high) if capacity > required else (low, middle)
    return (low + high) / 2


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"roll_stiffness_front": 30e3, "roll_stiffness_rear": 70e3},
        {"camber_rate_front": -0.8, "roll_centre_height_rear": 0.25},
    ],
)
def test_limit_agrees_with_an_independent_bisection_on_the_same_curves(sedan, changes):
    vehicle = sedan[0].replace(tyre=rd.TyreModel(tyres().front, tyres(peak_friction=0.95, shape_factor=1.6).rear))
    design = sedan[1].replace(**changes)
    result = rd.evaluate(vehicle, design, 30.0)
    for axle in ("front", "rear"):
        assert result[f"lateral_acceleration_limit_{axle}"] == pytest.approx(
            bisection_limit(vehicle, design, axle), rel=1e-8
        ), axle
    expected = min(result["lateral_acceleration_limit_front"], result["lateral_acceleration_limit_rear"])
    assert result["lateral_acceleration_limit"] == expected
    assert (result["limit_balance"] > 0) == (
        result["lateral_acceleration_limit_front"] < result["lateral_acceleration_limit_rear"]
    )


@settings(max_examples=25, deadline=None)
@given(tyred_cars())
def test_steady_state_holds_up_to_the_limit_and_not_beyond(car):
    vehicle, design, speed = car
    limit = rd.evaluate(vehicle, design, speed)["lateral_acceleration_limit"]
    near = rd.evaluate(vehicle, design, speed, 0.99 * limit)  # solved: evaluate checks the residuals
    assert math.isfinite(near["steer_angle"]) and math.isfinite(near["understeer_gradient"])
    axle = "front" if near["limit_balance"] > 0 else "rear"
    capacity, required = axle_capacity(vehicle, design, axle, limit)
    assert capacity == pytest.approx(required, rel=1e-5)  # the saturating axle is at its peak force
    other = "rear" if axle == "front" else "front"
    capacity, required = axle_capacity(vehicle, design, other, limit)
    assert capacity >= required * (1 - 1e-5)
    with pytest.raises(rd.LimitExceededError, match="beyond the steady-state limit"):
        rd.evaluate(vehicle, design, speed, 1.001 * limit)
    with pytest.raises(rd.LimitExceededError):
        rd.evaluate(vehicle, design, speed, -1.001 * limit)


# --- wheel lift ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("transfer", [0.0, 0.3, 0.9, 0.999, 1.0, 1.001, 1.5, 4.0, -0.7, -2.0])
def test_axle_loads_stay_in_vertical_equilibrium_past_wheel_lift(transfer):
    static = 4000.0
    inner, outer = tyre.axle_contact_loads(static, static * (1 - transfer), static * (1 + transfer))
    assert inner + outer == pytest.approx(2 * static, rel=1e-14)
    exact = min(max(transfer, -1.0), 1.0)  # section 4 until a tyre lifts, then the other carries the axle
    assert inner == pytest.approx(static * (1 - exact), abs=5e-4 * static)
    assert outer == pytest.approx(static * (1 + exact), abs=5e-4 * static)
    if abs(transfer) < 0.9:
        assert inner == pytest.approx(static * (1 - transfer), rel=1e-6)


def test_inner_wheel_load_reaches_zero_at_the_section_4_wheel_lift_a_y():
    vehicle, design = textbook_car(cg_height=0.75, track_rear=1.3, roll_stiffness_rear=90e3)
    vehicle = vehicle.replace(tyre=tyres(peak_friction=1.6))
    at_zero = rd.evaluate(vehicle, design, 25.0)
    # section 4 by hand: Delta W_r / a_y = (m_S/d_r) [K_phi_r h_s / K_phi' + l_f h_r / l], roll axis on the ground
    k_eff = 155e3 - 1400 * 9.81 * 0.75
    per_a_y = 1400 / 1.3 * (90e3 * 0.75 / k_eff)
    static = 1500 * 9.81 * 1.1 / (2 * 2.7)
    lift = static / per_a_y
    assert at_zero["wheel_lift_lateral_acceleration_rear"] == pytest.approx(lift, rel=1e-12)
    assert lift < at_zero["lateral_acceleration_limit"]  # this car lifts its inner rear wheel before the limit
    at_lift = rd.evaluate(vehicle, design, 25.0, lift)
    assert at_lift["inner_wheel_load_rear"] == pytest.approx(0.0, abs=1e-9 * static)
    assert at_lift["outer_wheel_load_rear"] == pytest.approx(2 * static, rel=1e-12)
    assert at_lift["wheel_lift_rear"] == 1.0 and at_lift["wheel_lift_front"] == 0.0
    assert rd.evaluate(vehicle, design, 25.0, 0.99 * lift)["wheel_lift_rear"] == 0.0
    beyond = rd.evaluate(vehicle, design, 25.0, 1.05 * lift)
    assert beyond["inner_wheel_load_rear"] < 0 and beyond["wheel_lift_rear"] == 1.0
    assert "note: the inner rear wheel has lifted" in metrics_report(beyond, 25.0, 1.05 * lift)
    # the lifted tyre makes no force, the outer tyre carries the whole axle (2 F_static): the axle's stiffness
    # is that tyre's alone (to the lifted tyre's residual ~1e-3 of the load from the smooth positive part)
    outer = load_sensitive.cornering_stiffness(vehicle.tyre.rear, 60e3, static, 2 * static)
    assert beyond["equivalent_cornering_stiffness_rear"] == pytest.approx(outer / 2, rel=2e-3)


# --- the interface the optimiser uses --------------------------------------------------------------------


def test_compiled_load_sensitive_model_extends_the_linear_one():
    linear, nonlinear = metrics.compiled_model("linear"), metrics.compiled_model("load_sensitive")
    assert nonlinear.names[: len(linear.names)] == linear.names
    new = set(nonlinear.names) - set(linear.names)
    assert {"lateral_acceleration_limit", "limit_balance", "understeer_angle", "outer_wheel_load_front"} <= new
    assert nonlinear.function.size_in("tyre") == (2 * len(rd.Tyre.field_names()), 1)
    assert linear.function.size_in("tyre") == (0, 1)
    assert nonlinear.function.is_a("SXFunction")
    s = symbols()
    assert not ca.depends_on(metrics.expressions("load_sensitive")["understeer_gradient"], s.speed)
    assert metrics.TYRE_METRICS["understeer_gradient"].needs_lateral_acceleration
    assert not metrics.METRICS["understeer_gradient"].needs_lateral_acceleration


def test_sedan_tyres_is_the_sedan_with_a_tyre_table():
    plain, design = rd.load(SEDAN)
    vehicle, same_design = rd.load(SEDAN_TYRES)
    assert design == same_design and vehicle.replace(tyre=None) == plain
    assert metrics.tyre_kind(vehicle) == "load_sensitive" and metrics.tyre_kind(plain) == "linear"
    assert metrics.tyre_values(vehicle) == [1.0, 7000.0, 0.15, 1.3] * 2
    assert "tyre" not in rd.Vehicle.field_names() and "tyre" not in vehicle.to_dict()
