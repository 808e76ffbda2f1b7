"""The hardware layer (theory section 12): hand calculations, a numerical front-view linkage solve,
the limit cases, the unsprung load transfer, and a car given through hardware or through the roll
parameters its hardware implies."""

from __future__ import annotations

import json
import math

import casadi as ca
import numpy as np
import pytest
from conftest import EXAMPLES, SEDAN
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import root

import rolldesign as rd
from rolldesign.car import suspension as sus
from rolldesign.car.files import load_with_suspension

SEDAN_HARDWARE = EXAMPLES / "sedan_hardware.toml"


# --- hand calculations ---------------------------------------------------------------------------


def test_wheel_rates_and_roll_stiffness_by_hand():
    assert sus.wheel_rate_of_spring(45e3, 0.95) == pytest.approx(40612.5, rel=1e-15)
    # a 1580 N m/rad bar, 200 mm levers, drop links moving 0.6 x the wheel: 2 * 1580 * 0.36 / 0.04
    assert sus.anti_roll_bar_wheel_rate(1580.0, 0.2, 0.6) == pytest.approx(28440.0, rel=1e-15)
    # 30 + 10 kN/m on a 1.5 m track: 40e3 * 2.25 / 2 = 45 kN m/rad; tyres 200 kN/m: 225 kN m/rad
    assert sus.suspension_roll_stiffness(30e3, 10e3, 1.5) == pytest.approx(45e3, rel=1e-15)
    assert sus.tyre_roll_stiffness(200e3, 1.5) == pytest.approx(225e3, rel=1e-15)
    # in series: 45 * 225 / 270 = 37.5 kN m/rad, sigma = 225 / 270
    springs = sus.Springs(30e3, 10e3, 200e3)
    assert springs.roll_stiffness(1.5) == pytest.approx(37.5e3, rel=1e-14)
    assert springs.roll_share(1.5) == pytest.approx(225 / 270, rel=1e-14)
    assert sus.Springs(30e3, 10e3).roll_stiffness(1.5) == 45e3  # rigid tyres


def test_roll_centre_camber_and_roll_steer_by_hand():
    # IC 200 mm high, 2 m inboard of the contact point, 1.5 m track: h = 0.2 * 0.75 / 2 = 75 mm
    assert sus.roll_centre_height(0.2, 2.0, 1.5) == pytest.approx(0.075, rel=1e-15)
    assert sus.camber_rate(2.0, 1.5) == pytest.approx(0.625, rel=1e-15)
    assert sus.camber_rate(2.0, 1.5, share=0.8) == pytest.approx(1 - 0.8 * 0.375, rel=1e-15)
    # 0.05 rad/m of toe-in in bump on a 1.5 m track: 0.0375 rad of steer per rad of roll
    assert sus.roll_steer(0.05, 1.5) == pytest.approx(0.0375, rel=1e-15)
    assert sus.roll_steer(0.05, 1.5, share=0.8) == pytest.approx(0.03, rel=1e-15)


def test_double_wishbone_instant_centre_by_hand():
    # upper arm along z = 0.5 (horizontal), lower arm through (0.3, 0.1) and (0.7, 0.2): slope 1/4,
    # meeting z = 0.5 at y = 0.3 + 0.4 / 0.25 = 1.9: the instant centre is outboard of a 1.4 m track
    linkage = sus.DoubleWishbone((0.4, 0.5), (0.65, 0.5), (0.3, 0.1), (0.7, 0.2))
    y, z, w = linkage.centre()
    assert (y / w, z / w) == pytest.approx((1.9, 0.5), rel=1e-14)
    length, height = linkage.swing_arm(1.4)
    assert (length, height) == pytest.approx((0.7 - 1.9, 0.5), rel=1e-14)
    assert linkage.roll_centre_height(1.4) == pytest.approx(0.5 * 0.7 / -1.2, rel=1e-14)
    assert linkage.camber_rate(1.4) == pytest.approx(1 - 0.7 / -1.2, rel=1e-14)


def test_macpherson_instant_centre_by_hand():
    # a vertical strut through the top mount (0.6, 0.7): the IC lies on z = 0.7; the lower arm
    # from (0.2, 0.3) to (0.7, 0.2) (slope -1/5) reaches z = 0.7 at y = 0.2 - 0.4 * 5 = -1.8
    strut = sus.MacPherson((0.6, 0.7), (0.2, 0.3), (0.7, 0.2), strut_point=(0.6, 0.2))
    y, z, w = strut.centre()
    assert (y / w, z / w) == pytest.approx((-1.8, 0.7), rel=1e-14)
    assert strut.swing_arm(1.5) == pytest.approx((0.75 + 1.8, 0.7), rel=1e-14)


def test_the_equations_run_on_numpy_arrays_and_casadi_sx():
    x = ca.SX.sym("x", 6)
    sx = [
        sus.roll_stiffness(sus.suspension_roll_stiffness(x[0], x[1], 1.5), sus.tyre_roll_stiffness(x[2], 1.5)),
        sus.roll_centre_height(x[3], x[4], 1.5),
        sus.camber_rate(x[4], 1.5, sus.suspension_roll_share(45e3, 225e3)),
        sus.roll_steer(x[5], 1.5),
        sus.roll_centre_height_of_centre(
            sus.double_wishbone_centre((0.4, x[3]), (0.65, 0.5), (0.3, 0.1), (0.7, 0.2)), 1.4
        ),
        sus.camber_rate_of_centre(sus.macpherson_centre((0.6, x[3]), (0.62, 0.2), (0.2, 0.3), (0.7, 0.2)), 1.5),
    ]
    f = ca.Function("f", [x], [ca.vertcat(*sx)])
    values = np.array([[30e3, 35e3], [10e3, 0.0], [200e3, 250e3], [0.2, 0.5], [2.0, -3.0], [0.05, -0.02]])
    got = np.hstack([np.asarray(f(values[:, k])) for k in range(2)])
    a = values
    want = np.vstack(
        [
            sus.roll_stiffness(sus.suspension_roll_stiffness(a[0], a[1], 1.5), sus.tyre_roll_stiffness(a[2], 1.5)),
            sus.roll_centre_height(a[3], a[4], 1.5),
            sus.camber_rate(a[4], 1.5, 225 / 270),
            sus.roll_steer(a[5], 1.5),
            [sus.DoubleWishbone((0.4, z), (0.65, 0.5), (0.3, 0.1), (0.7, 0.2)).roll_centre_height(1.4) for z in a[3]],
            [sus.MacPherson((0.6, z), (0.2, 0.3), (0.7, 0.2), (0.62, 0.2)).camber_rate(1.5) for z in a[3]],
        ]
    )
    assert got == pytest.approx(want, rel=1e-13)


# --- an independent front-view linkage solve -----------------------------------------------------


def _rotate(angle, point):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])


def _constraints(kind, p, contact, angle, roll, translation):
    """The closure equations of one side: arm lengths kept, a strut's top mount on its axis."""

    def body(q):
        return _rotate(roll, q) + translation

    def wheel(q):  # the carrier turns by ``angle`` about its contact point
        return contact + _rotate(angle, q - np.array([contact[0], 0.0]))

    arms = [("lower_inner", "lower_outer")]
    if kind == "double_wishbone":
        arms.append(("upper_inner", "upper_outer"))
    out = [
        np.linalg.norm(body(p[inner]) - wheel(p[outer])) - np.linalg.norm(p[inner] - p[outer]) for inner, outer in arms
    ]
    if kind == "macpherson":
        axis = wheel(p["strut_point"]) - wheel(p["top_mount"])
        offset = body(p["top_mount"]) - wheel(p["top_mount"])
        out.append((axis[0] * offset[1] - axis[1] * offset[0]) / np.linalg.norm(axis))
    return out


def linkage_motion(kind, points, track, roll, tyre_roll=0.0):
    """Body translation (y, z) and the wheel rotations (left, right) at body roll ``roll``.

    The two wheel carriers are rigid bodies pinned at their tyre contact points (each lowered or
    raised by its tyre's deflection, ``tyre_roll`` d/2: the right, outer tyre is compressed), joined
    to the rigidly rolling body by the arms (constant length) or, for a strut, by the top mount
    sliding on the strut axis. Four unknowns, four constraint equations, solved with scipy.
    """
    half, deflection = track / 2, tyre_roll * track / 2
    sides = []
    for sign in (1.0, -1.0):  # left (y > 0) then its mirror image, the right wheel
        mirrored = {name: np.array([sign * p[0], p[1]]) for name, p in points.items()}
        contact = np.array([sign * half, sign * deflection])  # left tyre extended, right compressed
        sides.append((mirrored, contact))

    def residual(unknown):
        translation, wheel_angles = unknown[:2], unknown[2:]
        out = []
        for (p, contact), angle in zip(sides, wheel_angles):
            out += _constraints(kind, p, contact, angle, roll, translation)
        return out

    solution = root(residual, np.zeros(4), method="hybr", options={"xtol": 1e-13}).x
    for _ in range(3):  # polish with Newton steps (the solve's own tolerance is relative to |x| ~ 1e-5)
        f = np.array(residual(solution))
        jacobian = np.column_stack([(np.array(residual(solution + e)) - f) / 1e-9 for e in 1e-9 * np.eye(4)])
        solution = solution - np.linalg.solve(jacobian, f)
    assert np.max(np.abs(residual(solution))) < 1e-15  # the linkage closes
    return solution


def kinematic_roll_centre_and_camber_rate(kind, points, track, tyre_share=1.0, step=1e-5):
    """Roll-centre height and camber rates (left, right) from central differences of the linkage solve."""
    plus = linkage_motion(kind, points, track, step, (1 - tyre_share) * step)
    minus = linkage_motion(kind, points, track, -step, -(1 - tyre_share) * step)
    rate = (plus - minus) / (2 * step)
    # the body's velocity per unit roll is J (p - c) + ...: its origin moves sideways by h per radian
    return rate[0], rate[2], rate[3]


LINKAGES = [
    (
        "double_wishbone",
        dict(upper_inner=(0.40, 0.436), upper_outer=(0.66, 0.50), lower_inner=(0.28, 0.145), lower_outer=(0.70, 0.14)),
    ),
    (
        "double_wishbone",
        dict(upper_inner=(0.35, 0.60), upper_outer=(0.68, 0.55), lower_inner=(0.25, 0.12), lower_outer=(0.74, 0.17)),
    ),
    (
        "double_wishbone",
        dict(upper_inner=(0.42, 0.52), upper_outer=(0.66, 0.49), lower_inner=(0.20, 0.18), lower_outer=(0.72, 0.13)),
    ),
    ("macpherson", dict(top_mount=(0.58, 0.66), lower_inner=(0.30, 0.175), lower_outer=(0.657, 0.14))),
    (
        "macpherson",
        dict(top_mount=(0.60, 0.72), lower_inner=(0.25, 0.20), lower_outer=(0.70, 0.12), strut_point=(0.66, 0.25)),
    ),
]


def _hardware(kind, points):
    if kind == "double_wishbone":
        return sus.DoubleWishbone(**points)
    return sus.MacPherson(**points)


@pytest.mark.parametrize(("kind", "points"), LINKAGES)
def test_roll_centre_and_camber_rate_agree_with_a_numerical_linkage_solve(kind, points):
    track = 1.54
    hardware = _hardware(kind, points)
    solve_points = dict(points)
    if kind == "macpherson":
        solve_points.setdefault("strut_point", points["lower_outer"])
    height, camber_left, camber_right = kinematic_roll_centre_and_camber_rate(kind, solve_points, track)
    assert camber_left == pytest.approx(camber_right, abs=1e-8)  # a symmetric axle
    assert hardware.roll_centre_height(track) == pytest.approx(height, rel=1e-7, abs=1e-9)
    assert hardware.camber_rate(track) == pytest.approx(camber_right, rel=1e-7, abs=1e-9)


@pytest.mark.parametrize(("kind", "points"), LINKAGES[:1] + LINKAGES[3:4])
def test_tyre_compliance_share_of_the_camber_rate_agrees_with_the_linkage_solve(kind, points):
    # the tyres take (1 - sigma) of the roll: the solve moves the contact points by that deflection
    track, share = 1.55, 0.78
    solve_points = {"strut_point": points.get("lower_outer"), **points} if kind == "macpherson" else points
    _, _, camber = kinematic_roll_centre_and_camber_rate(kind, solve_points, track, tyre_share=share)
    assert _hardware(kind, points).camber_rate(track, share) == pytest.approx(camber, rel=1e-7)


# --- limit cases ---------------------------------------------------------------------------------


def test_swing_axle_camber_rate_zero_and_roll_centre_at_the_pivot():
    # both arm lines through a pivot on the centreline, 300 mm up: the wheel swings about it
    pivot, track = (0.0, 0.3), 1.5
    points = dict(
        upper_inner=(0.3, 0.3 + 0.3 * 0.5 / 0.7),
        upper_outer=(0.7, 0.8),
        lower_inner=(0.2, 0.3 - 0.2 * 0.2 / 0.7),
        lower_outer=(0.7, 0.1),
    )
    hardware = sus.DoubleWishbone(**points)
    y, z, w = hardware.centre()
    assert (y / w, z / w) == pytest.approx(pivot, abs=1e-14)
    assert hardware.camber_rate(track) == pytest.approx(0.0, abs=1e-14)
    assert hardware.roll_centre_height(track) == pytest.approx(0.3, rel=1e-14)
    height, _, camber = kinematic_roll_centre_and_camber_rate("double_wishbone", points, track)
    assert (height, camber) == pytest.approx((0.3, 0.0), abs=1e-8)
    assert sus.camber_rate(track / 2, track) == 0.0 and sus.roll_centre_height(0.3, track / 2, track) == 0.3
    # with tyre compliance the axle's own roll on its tyres cambers the wheel with the body: 1 - sigma
    assert sus.camber_rate(track / 2, track, 0.8) == pytest.approx(0.2, rel=1e-14)


def test_parallel_equal_arms_camber_rate_one_and_roll_centre_on_the_ground():
    track = 1.5
    points = dict(upper_inner=(0.4, 0.5), upper_outer=(0.65, 0.5), lower_inner=(0.3, 0.15), lower_outer=(0.55, 0.15))
    hardware = sus.DoubleWishbone(**points)
    assert hardware.centre()[2] == 0.0  # parallel: the instant centre at infinity, no division by zero
    assert hardware.camber_rate(track) == 1.0
    assert hardware.roll_centre_height(track) == 0.0
    assert hardware.swing_arm(track) == (math.inf, 0.0)
    # (no linkage solve here: with horizontal parallel arms body heave is a free first-order motion of
    # the pinned linkage; the inclined parallel arms below are its limit)
    arm = sus.SwingArm(math.inf, 0.2)  # the swing-arm form's limit
    assert (arm.camber_rate(track), arm.roll_centre_height(track)) == (1.0, 0.0)


@pytest.mark.parametrize("slope", [0.1, 0.01, -0.05])
def test_parallel_inclined_arms_roll_centre_where_the_parallel_through_the_contact_point_meets_the_centreline(slope):
    # arms rising outward by ``slope``: the line through C parallel to them meets the centreline at -slope d/2
    track = 1.5
    points = dict(
        upper_inner=(0.4, 0.5),
        upper_outer=(0.65, 0.5 + 0.25 * slope),
        lower_inner=(0.3, 0.15),
        lower_outer=(0.55, 0.15 + 0.25 * slope),
    )
    hardware = sus.DoubleWishbone(**points)
    assert hardware.roll_centre_height(track) == pytest.approx(-slope * track / 2, rel=1e-12)
    assert hardware.camber_rate(track) == pytest.approx(1.0, abs=1e-15)
    height, _, camber = kinematic_roll_centre_and_camber_rate("double_wishbone", points, track)
    # (the nearly free heave of nearly horizontal arms makes the solve less sharp: 2e-6 relative at 1 %)
    assert (height, camber) == pytest.approx((-slope * track / 2, 1.0), rel=1e-5, abs=1e-9)


# --- unsprung mass -------------------------------------------------------------------------------


def _sedan_with_unsprung(front=(80.0, 0.3), rear=(70.0, 0.29)):
    vehicle, design = rd.load(SEDAN)
    return vehicle.replace(
        sprung_mass=vehicle.mass - front[0] - rear[0],
        unsprung_mass_front=front[0],
        unsprung_cg_height_front=front[1],
        unsprung_mass_rear=rear[0],
        unsprung_cg_height_rear=rear[1],
    ), design


def test_unsprung_load_transfer_by_hand():
    vehicle, design = _sedan_with_unsprung()
    m = rd.evaluate(vehicle, design, 20.0)
    ms, h, lf, lr, df, dr = 1350.0, 0.55, 1.10, 1.60, 1.55, 1.54
    hs = h - (0.08 * lr + 0.12 * lf) / (lf + lr)
    k_eff = 100e3 - ms * 9.81 * hs
    front = ms / df * (65e3 * hs / k_eff + lr * 0.08 / (lf + lr)) + 80.0 * 0.3 / df
    rear = ms / dr * (35e3 * hs / k_eff + lf * 0.12 / (lf + lr)) + 70.0 * 0.29 / dr
    assert m["load_transfer_front"] == pytest.approx(front, rel=1e-13)
    assert m["load_transfer_rear"] == pytest.approx(rear, rel=1e-13)


def test_unsprung_load_transfer_closes_the_overturning_moment_of_the_whole_car():
    # per unit a_y, the tyres' load transfer moment = sprung m_S h + its lateral CG shift under roll
    # m_S g h_s phi/a_y + the unsprung masses' m_u h_u: the overturning moment of every mass
    vehicle, design = _sedan_with_unsprung()
    m = rd.evaluate(vehicle, design, 20.0)
    moment = m["load_transfer_front"] * vehicle.track_front + m["load_transfer_rear"] * vehicle.track_rear
    hs = m["roll_arm"]
    want = vehicle.sprung_mass * (vehicle.cg_height + vehicle.gravity * hs * m["roll_gradient"]) + 80 * 0.3 + 70 * 0.29
    assert moment == pytest.approx(want, rel=1e-13)


def test_without_unsprung_fields_every_metric_is_unchanged():
    vehicle, design = rd.load(SEDAN)
    explicit = vehicle.replace(unsprung_mass_front=0.0, unsprung_cg_height_front=0.3)
    assert rd.evaluate(vehicle, design, 25.0) == rd.evaluate(explicit, design, 25.0)


def test_sprung_plus_unsprung_mass_cannot_exceed_the_mass():
    vehicle, _ = rd.load(SEDAN)
    with pytest.raises(rd.InputError, match=r"vehicle.sprung_mass \+ unsprung_mass_front \+ unsprung_mass_rear = 1510"):
        vehicle.replace(unsprung_mass_front=90.0, unsprung_mass_rear=70.0)


# --- car files -----------------------------------------------------------------------------------


def test_sedan_hardware_implies_the_sedan_roll_parameters():
    vehicle, design, suspension = load_with_suspension(SEDAN_HARDWARE)
    _, sedan = rd.load(SEDAN)
    for name in rd.Design.field_names():
        assert getattr(design, name) == pytest.approx(getattr(sedan, name), rel=0.01), name
    assert vehicle.sprung_mass == 1350.0
    assert (vehicle.unsprung_mass_front, vehicle.unsprung_cg_height_rear) == (80.0, 0.3)
    assert isinstance(suspension.front.geometry, sus.DoubleWishbone)
    assert isinstance(suspension.rear.geometry, sus.MacPherson)
    assert suspension.front.springs.wheel_rate == pytest.approx(45e3 * 0.95**2)
    assert suspension.front.springs.anti_roll_bar_wheel_rate == pytest.approx(2 * 1815 * 0.36 / 0.04)


def test_a_car_through_its_hardware_and_through_the_roll_parameters_it_implies_has_identical_metrics(tmp_path):
    vehicle, design = rd.load(SEDAN_HARDWARE)
    text = SEDAN_HARDWARE.read_text()
    head = text[: text.index("\n[design]") + 1].replace(
        'mass = "1500 kg"', 'mass = "1500 kg"\nsprung_mass = "1350 kg"', 1
    )
    implied = "\n".join(f"{name} = {getattr(design, name)!r}" for name in rd.Design.field_names())
    unsprung = "".join(
        f"\n[suspension.{axle}]\nunsprung_mass = {getattr(vehicle, f'unsprung_mass_{axle}')}\n"
        f"unsprung_cg_height = {getattr(vehicle, f'unsprung_cg_height_{axle}')}\n"
        for axle in ("front", "rear")
    )
    path = tmp_path / "implied.toml"
    path.write_text(f"{head}[design]\n{implied}\n{unsprung}")
    again = rd.load(path)
    assert again == (vehicle, design)
    for speed, a_y in ((15.0, 0.0), (30.0, 4.0)):
        assert rd.evaluate(*again, speed, a_y) == rd.evaluate(vehicle, design, speed, a_y)


def _write(tmp_path, suspension: str = "", design: str | None = None, vehicle_extra: str = ""):
    """The sedan file with ``vehicle_extra`` in [vehicle], ``design`` as [design] (None: the sedan's) and
    ``suspension`` tables."""
    head, tail = SEDAN.read_text().split("[design]")
    path = tmp_path / "car.toml"
    path.write_text(f"{head}{vehicle_extra}\n[design]{tail if design is None else chr(10) + design}\n{suspension}")
    return path


FULL_DESIGN_REAR = "roll_stiffness_rear = 35e3\nroll_centre_height_rear = 0.12\n"
FRONT = """[suspension.front]
wheel_rate = "40 kN/m"
anti_roll_bar_wheel_rate = "15 kN/m"
swing_arm_length = "2 m"
instant_centre_height = "200 mm"
bump_steer = "-0.02 rad/m"
"""


def test_swing_arm_table_gives_the_roll_parameters(tmp_path):
    _, design = rd.load(_write(tmp_path, FRONT, FULL_DESIGN_REAR))
    assert design.roll_stiffness_front == pytest.approx(55e3 * 1.55**2 / 2)
    assert design.roll_centre_height_front == pytest.approx(0.2 * 0.775 / 2)
    assert design.camber_rate_front == pytest.approx(1 - 0.775 / 2)
    assert design.roll_steer_front == pytest.approx(-0.02 * 0.775)
    assert design.roll_stiffness_rear == 35e3 and design.camber_rate_rear == 0.0


def test_parallel_arms_swing_arm_length_inf(tmp_path):
    front = "[suspension.front]\nswing_arm_length = inf\n"
    _, design = rd.load(_write(tmp_path, front, "roll_stiffness_front = 6e4\n" + FULL_DESIGN_REAR))
    assert (design.camber_rate_front, design.roll_centre_height_front) == (1.0, 0.0)


@pytest.mark.parametrize(
    ("suspension", "design", "message"),
    [
        (
            FRONT,
            "roll_stiffness_front = 6e4\n" + FULL_DESIGN_REAR,
            r"\[design\]: roll_stiffness_front follows from the springs of \[suspension.front\]",
        ),
        (FRONT, "camber_rate_front = 0.5\n" + FULL_DESIGN_REAR, "camber_rate_front follows from the geometry"),
        (FRONT, "roll_steer_front = 0.5\n" + FULL_DESIGN_REAR, "roll_steer_front follows from the bump steer"),
        (
            FRONT + "wheel_rat = 1\n",
            FULL_DESIGN_REAR,
            r"\[suspension.front\]: unknown key 'wheel_rat' \(did you mean 'wheel_rate'\?\)",
        ),
        (
            '[suspension.front]\nspring_rate = "40 kN/m"\n',
            FULL_DESIGN_REAR,
            "gives spring_rate without spring_motion_ratio",
        ),
        (
            FRONT + 'spring_rate = "40 kN/m"\nspring_motion_ratio = 0.9\n',
            FULL_DESIGN_REAR,
            "gives both wheel_rate and spring_rate",
        ),
        (FRONT + "top_mount = [0.6, 0.7]\n", FULL_DESIGN_REAR, "expected one front-view geometry"),
        (
            "[suspension.front]\nupper_inner = [0.4, 0.5]\nupper_outer = [0.6, 0.5]\nlower_inner = [0.3, 0.1]\n",
            FULL_DESIGN_REAR,
            "is missing 'lower_outer' of the double wishbone",
        ),
        (
            '[suspension.front]\ntop_mount = [0.6, "70 cm"]\nlower_inner = [0.3, 0.1]\nlower_outer = 0.7\n',
            FULL_DESIGN_REAR,
            r"suspension.front.lower_outer = 0.7: expected a front-view point \[y, z\]",
        ),
        (
            '[suspension.front]\nwheel_rate = "-4 kN/m"\n',
            FULL_DESIGN_REAR,
            "suspension.front.wheel_rate = '-4 kN/m': expected a value >= 0",
        ),
        (
            '[suspension.front]\nswing_arm_length = "0 m"\ninstant_centre_height = 0.1\n',
            FULL_DESIGN_REAR,
            "suspension.front.swing_arm_length = .0 m.: expected a length != 0",
        ),
        (
            '[suspension.front]\nunsprung_mass = "80 kg"\n',
            FULL_DESIGN_REAR,
            "gives unsprung_mass without unsprung_cg_height",
        ),
        (
            '[suspension.front]\nunsprung_mass = "80 kg"\nunsprung_cg_height = 0.3\n',
            None,
            r"vehicle.sprung_mass = 1350 kg: expected mass - unsprung masses = 1420 kg",
        ),
        ("[suspension.middle]\nwheel_rate = 1\n", FULL_DESIGN_REAR, r"\[suspension\]: unknown key 'middle'"),
    ],
)
def test_bad_suspension_tables_are_one_line_errors(tmp_path, suspension, design, message):
    with pytest.raises(rd.InputError, match=message) as info:
        rd.load(_write(tmp_path, suspension, design))
    assert "\n" not in str(info.value)


def test_unsprung_masses_in_vehicle_or_in_suspension_but_not_both(tmp_path):
    # [vehicle] takes the Vehicle fields (a to_dict() round trip); sprung_mass is then as given
    extra = "unsprung_mass_front = 80\nunsprung_cg_height_front = 0.3\n"
    vehicle, _ = rd.load(_write(tmp_path, vehicle_extra=extra))
    assert (vehicle.unsprung_mass_front, vehicle.sprung_mass) == (80.0, 1350.0)
    both = "[suspension.front]\nunsprung_mass = 80\nunsprung_cg_height = 0.3\n"
    with pytest.raises(
        rd.InputError, match=r"unsprung_mass_front is also given as unsprung_mass in \[suspension.front\]"
    ):
        rd.load(_write(tmp_path, both, vehicle_extra=extra))


def test_sprung_mass_given_and_agreeing_is_accepted(tmp_path):
    tables = "[suspension.front]\nunsprung_mass = 80.3\nunsprung_cg_height = 0.3\n"
    tables += "[suspension.rear]\nunsprung_mass = 70\nunsprung_cg_height = 0.3\n"
    vehicle, _ = rd.load(_write(tmp_path, tables))
    assert vehicle.sprung_mass == pytest.approx(1500 - 150.3)  # (12.14), within rounding of the 1350 given


def test_a_study_may_not_override_what_the_hardware_determines(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(f'car = "{SEDAN_HARDWARE}"\n[design]\nroll_stiffness_front = 6e4\n')
    with pytest.raises(rd.InputError, match="roll_stiffness_front follows from the springs of"):
        rd.load(study)
    study.write_text(f'car = "{SEDAN_HARDWARE}"\n[suspension.front]\nwheel_rate = 1\n')
    with pytest.raises(rd.InputError, match=r"give the suspension in the car file .*, not next to car = \.\.\."):
        rd.load(study)


@pytest.mark.parametrize(
    ("points", "message"),
    [
        (
            "upper_inner = [0.4, 0.5]\nupper_outer = [0.6, 0.5]\nlower_inner = [0.2, 0.5]\nlower_outer = [0.7, 0.5]\n",
            "the two arm lines are one line",
        ),
        (
            "upper_inner = [0.4, 0.4]\nupper_outer = [0.6, 0.2]\nlower_inner = [0.2, 0.2]\nlower_outer = [0.5, 0.1]\n",
            "the instant centre is at the tyre contact point",
        ),
    ],
)
def test_degenerate_hardpoints_are_one_line_errors(tmp_path, points, message):
    # a 1.6 m track puts the contact point at y = 0.8: both arm lines of the second case pass through it
    path = _write(tmp_path, "[suspension.front]\n" + points, "roll_stiffness_front = 6e4\n" + FULL_DESIGN_REAR)
    path.write_text(path.read_text().replace('track_front = "1.55 m"', 'track_front = "1.6 m"'))
    with pytest.raises(rd.InputError, match=rf"\[suspension.front\]: doublewishbone: {message}"):
        rd.load(path)


_VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**6), 10**6),
    st.sampled_from(["40 kN/m", "0.3 m", "300 mm", "1 kg", "-2 m", "furlong", "", "0.02 rad/m", "inf m"]),
    st.booleans(),
    st.lists(st.one_of(st.floats(-2, 2), st.sampled_from(["0.4 m", "5 kg", "x"])), max_size=3),
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(table=st.dictionaries(st.sampled_from([*sus.KEYS, "wheel_rat", "front"]), _VALUES, max_size=6))
def test_any_suspension_table_loads_or_is_a_one_line_input_error(tmp_path, table):
    lines = "".join(f"{key} = {_toml(value)}\n" for key, value in table.items())
    path = _write(tmp_path, "[suspension.front]\n" + lines)
    try:
        vehicle, design = rd.load(path)
    except rd.InputError as exc:
        assert "\n" not in str(exc)
    else:
        assert math.isfinite(design.roll_stiffness_front) and vehicle.sprung_mass <= vehicle.mass


def _toml(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if not isinstance(value, float):
        return json.dumps(value)
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


def test_hardware_quantities_as_casadi_variables_give_the_roll_parameters_of_the_changed_hardware():
    _, _, suspension = load_with_suspension(SEDAN_HARDWARE)
    front = suspension.front
    names = ("anti_roll_bar_wheel_rate", "upper_inner_z", "lower_inner_y", "bump_steer")
    x = ca.SX.sym("x", len(names))
    exprs = front.roll_parameters(1.55, dict(zip(names, ca.vertsplit(x))))
    f = ca.Function("f", [x], [ca.vertcat(*exprs.values())])
    new = (20e3, 0.45, 0.25, -0.01)
    springs = sus.Springs(front.springs.wheel_rate, new[0], front.springs.tyre_vertical_stiffness)
    g = front.geometry
    geometry = sus.DoubleWishbone((0.40, new[1]), g.upper_outer, (new[2], g.lower_inner[1]), g.lower_outer)
    changed = sus.AxleHardware(springs, geometry, new[3]).roll_parameters(1.55)
    assert list(changed) == list(exprs)
    assert np.asarray(f(new)).ravel() == pytest.approx(list(changed.values()), rel=1e-14)
    with pytest.raises(rd.InputError, match=r"'top_mount_y' is not a quantity of this axle's hardware"):
        front.roll_parameters(1.55, {"top_mount_y": 0.5})


def test_changed_hardware_quantities_give_a_validated_copy():
    _, _, suspension = load_with_suspension(SEDAN_HARDWARE)
    names = suspension.variable_names()
    assert "suspension.front.upper_inner_z" in names and "suspension.rear.top_mount_y" in names
    assert "suspension.rear.strut_point_z" in names and "suspension.front.tyre_vertical_stiffness" in names
    changed = suspension.with_quantities({"suspension.front.upper_inner_z": 0.45, "suspension.rear.wheel_rate": 3e4})
    assert changed.front.geometry.upper_inner == (0.40, 0.45) and changed.rear.springs.wheel_rate == 3e4
    assert changed.rear.geometry == suspension.rear.geometry and changed.front.unsprung_mass == 80.0
    assert changed.value("suspension.rear.wheel_rate") == 3e4
    with pytest.raises(rd.InputError, match=r"suspension.front.wheel_rate = -1 N/m|springs.wheel_rate = -1"):
        suspension.with_quantities({"suspension.front.wheel_rate": -1.0})
    with pytest.raises(rd.InputError, match="expected a hardware quantity named suspension.front"):
        suspension.with_quantities({"front.wheel_rate": 1.0})
    assert sus.quantity_info("lower_inner_z")[:2] == ("m", "mm")
    assert sus.quantity_info("anti_roll_bar_wheel_rate")[:2] == ("N/m", "kN/m")


def test_a_variant_of_a_hardware_car_keeps_its_hardware_consistent(tmp_path):
    # car = ... overrides: new treads move the implied roll parameters, a new mass moves m_S (12.14)
    variant = tmp_path / "variant.toml"
    variant.write_text(f'car = "{SEDAN_HARDWARE}"\n[vehicle]\nmass = "1600 kg"\ntrack_front = "1.60 m"\n')
    vehicle, design = rd.load(variant)
    _, _, suspension = load_with_suspension(SEDAN_HARDWARE)
    assert vehicle.sprung_mass == 1600.0 - 150.0
    # the whole car's roll on its tyres (12.19-12.21) at the variant's mass and tread
    share = suspension.shares(vehicle, design)["front"]
    k_s = sus.suspension_roll_stiffness(suspension.front.springs.wheel_rate, 32670.0, 1.60)
    assert design.roll_stiffness_front == pytest.approx(share * k_s, rel=1e-12)
    assert share < suspension.front.springs.roll_share(1.60)  # below the series factor of (12.5)
    assert design.roll_centre_height_front == pytest.approx(suspension.front.geometry.roll_centre_height(1.60))
    variant.write_text(f'car = "{SEDAN_HARDWARE}"\n[vehicle]\nsprung_mass = "1400 kg"\n')
    with pytest.raises(rd.InputError, match="vehicle.sprung_mass = 1400 kg: expected mass - unsprung masses = 1350 kg"):
        rd.load(variant)
    variant.write_text(f'car = "{SEDAN_HARDWARE}"\n[vehicle]\nunsprung_mass_rear = 60\n')
    with pytest.raises(
        rd.InputError, match=r"unsprung_mass_rear is also given as unsprung_mass in \[suspension.rear\]"
    ):
        rd.load(variant)
