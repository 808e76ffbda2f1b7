"""Payload point masses (theory section 11): hand calculations, the lever rule, and an independent
point-cloud implementation of the inertia sums."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SEDAN

import rolldesign as rd
from rolldesign.car.payload import PointMass, laden, payload_from_toml, roll_axis_height

BOOT = [{"mass": "350 kg", "x": "2.9 m", "z": "0.6 m"}]


def test_the_worked_number_of_section_11():
    vehicle, design = rd.load(SEDAN)
    car = laden(vehicle, design, payload_from_toml(BOOT))
    # by hand (docs/theory.md section 11), sedan.toml + 350 kg 0.2 m behind the rear axle, 0.6 m up
    assert car.mass == 1850.0 and car.sprung_mass == 1700.0
    assert car.cg_to_front_axle == pytest.approx(2665.0 / 1850.0, rel=1e-15)
    assert car.cg_to_rear_axle == pytest.approx(2.7 - 2665.0 / 1850.0, rel=1e-15)
    assert car.cg_height == pytest.approx(952.5 / 1700.0, rel=1e-15)
    shift = 2665.0 / 1850.0 - 1.1
    assert car.yaw_inertia == pytest.approx(2500 + 1500 * shift**2 + 350 * (2.9 - 2665.0 / 1850.0) ** 2, rel=1e-14)
    assert car.yaw_inertia == pytest.approx(3419.46, abs=0.005)
    above = 0.6 - (0.08 + 0.04 * 2.9 / 2.7)
    assert car.roll_inertia == pytest.approx(650 + 350 * above**2, rel=1e-14)
    assert car.roll_inertia == pytest.approx(729.648, abs=5e-4)
    h_s = 0.55 - (0.08 + 0.04 * 1.1 / 2.7)
    assert car.roll_yaw_product == pytest.approx(1350 * h_s * shift + 350 * (1.1 + shift - 2.9) * above, rel=1e-13)
    assert car.roll_yaw_product == pytest.approx(-35.09, abs=0.005)
    # what the payload does not touch
    same = ("track_front", "cornering_stiffness_rear", "roll_damping", "gravity", "tyre")
    assert all(getattr(car, name) == getattr(vehicle, name) for name in same)
    assert car.mass - car.sprung_mass == vehicle.mass - vehicle.sprung_mass  # the payload is sprung


def test_static_axle_loads_follow_the_lever_rule():
    vehicle, design = rd.load(SEDAN)
    masses = payload_from_toml([*BOOT, {"mass": 80, "x": 1.3, "z": 0.5}, {"mass": 20, "x": -0.3, "z": 0.4}])
    car = laden(vehicle, design, masses)
    g, l = vehicle.gravity, vehicle.wheelbase
    front = vehicle.mass * g * vehicle.cg_to_rear_axle / l + sum(p.mass * g * (l - p.x) / l for p in masses)
    rear = vehicle.mass * g * vehicle.cg_to_front_axle / l + sum(p.mass * g * p.x / l for p in masses)
    assert car.mass * g * car.cg_to_rear_axle / l == pytest.approx(front, rel=1e-13)
    assert car.mass * g * car.cg_to_front_axle / l == pytest.approx(rear, rel=1e-13)
    assert car.wheelbase == pytest.approx(l, rel=1e-15)


def test_payload_at_the_cg_on_the_roll_axis_changes_only_the_masses():
    vehicle, design = rd.load(SEDAN)
    x = vehicle.cg_to_front_axle
    on_axis = PointMass(100.0, x, roll_axis_height(design, vehicle.wheelbase, x))
    car = laden(vehicle, design, [on_axis])
    assert car.cg_to_front_axle == pytest.approx(x, rel=1e-15)
    assert car.yaw_inertia == pytest.approx(vehicle.yaw_inertia, rel=1e-15)
    assert car.roll_inertia == pytest.approx(vehicle.roll_inertia, rel=1e-15)
    assert car.roll_yaw_product == pytest.approx(0.0, abs=1e-12)
    assert car.cg_height < vehicle.cg_height  # the mass sits below the body's CG


def test_two_payloads_at_once_equal_one_after_the_other():
    vehicle, design = rd.load(SEDAN)
    a, b = PointMass(350.0, 2.9, 0.6), PointMass(75.0, 1.9, 0.45)
    together = laden(vehicle, design, [a, b])
    stepwise = laden(laden(vehicle, design, [a]), design, [b])
    for name in rd.Vehicle.field_names():
        if name != "roll_yaw_product":
            assert getattr(together, name) == pytest.approx(getattr(stepwise, name), rel=1e-12, abs=1e-9), name
    # I_xz composes only up to the model's single CG x (section 11): after the first payload the sprung
    # mass's own CG lies off l_f', so its first moment about the roll axis is m_S' (h' - h_ra(x_S')), not
    # m_S' (h' - h_ra(l_f')); the second step's transfer term is off by exactly that difference
    first = laden(vehicle, design, [a])
    x_s = (vehicle.sprung_mass * vehicle.cg_to_front_axle + a.mass * a.x) / first.sprung_mass
    slope = (design.roll_centre_height_rear - design.roll_centre_height_front) / vehicle.wheelbase
    error = (
        first.sprung_mass
        * slope
        * (x_s - first.cg_to_front_axle)
        * (together.cg_to_front_axle - first.cg_to_front_axle)
    )
    assert stepwise.roll_yaw_product - together.roll_yaw_product == pytest.approx(error, rel=1e-9)


def _cloud_properties(points: np.ndarray, sprung: np.ndarray, h_f: float, h_r: float, l: float) -> dict:
    """Vehicle fields of a cloud of point masses (columns mass, x behind the front axle, y, z), by direct sums."""
    m, x, y, z = points.T
    total = m.sum()
    x_g = (m * x).sum() / total
    ms, xs, ys, zs = points[sprung].T
    h_ra = h_f + (h_r - h_f) * xs / l
    return {
        "mass": total,
        "sprung_mass": ms.sum(),
        "cg_to_front_axle": x_g,
        "cg_to_rear_axle": l - x_g,
        "cg_height": (ms * zs).sum() / ms.sum(),
        "yaw_inertia": (m * ((x - x_g) ** 2 + y**2)).sum(),
        "roll_inertia": (ms * ((zs - h_ra) ** 2 + ys**2)).sum(),
        "roll_yaw_product": (ms * (x_g - xs) * (zs - h_ra)).sum(),
        "sprung_cg_x": (ms * xs).sum() / ms.sum(),
    }


def test_against_an_independent_point_cloud_sum():
    rng = np.random.default_rng(14)
    l, h_f, h_r = 2.7, 0.08, 0.12
    # a body of 400 point masses, mirrored in y (centreline CG, no x-y or y-z products)
    n = 200  # columns: mass, x, y, z
    half = np.column_stack(
        [rng.uniform(1, 5, n), rng.uniform(-0.4, 3.2, n), rng.uniform(0, 0.8, n), rng.uniform(0.25, 1.2, n)]
    )
    body = np.vstack([half, half * [1, 1, -1, 1]])
    x_s = (body[:, 0] * body[:, 1]).sum() / body[:, 0].sum()
    # unsprung masses at the axles, shared so that their CG x is the body's (the model's single l_f)
    unsprung = 180.0
    rear_share = x_s / l
    wheels = np.array(
        [[unsprung * (1 - rear_share) / 2, 0.0, s * 0.77, 0.3] for s in (1, -1)]
        + [[unsprung * rear_share / 2, l, s * 0.77, 0.3] for s in (1, -1)]
    )
    cloud = np.vstack([body, wheels])
    sprung = np.r_[np.ones(len(body), bool), np.zeros(4, bool)]
    base = _cloud_properties(cloud, sprung, h_f, h_r, l)
    assert base["sprung_cg_x"] == pytest.approx(base["cg_to_front_axle"], rel=1e-12)
    base.pop("sprung_cg_x")
    vehicle, design = rd.load(SEDAN)
    vehicle = vehicle.replace(**base)
    design = design.replace(roll_centre_height_front=h_f, roll_centre_height_rear=h_r)
    payload = [PointMass(350.0, 2.9, 0.6), PointMass(90.0, 1.2, 0.5), PointMass(15.0, -0.5, 0.7)]
    laden_cloud = np.vstack([cloud, [[p.mass, p.x, 0.0, p.z] for p in payload]])
    expected = _cloud_properties(laden_cloud, np.r_[sprung, np.ones(3, bool)], h_f, h_r, l)
    expected.pop("sprung_cg_x")
    car = laden(vehicle, design, payload)
    for name, value in expected.items():
        assert getattr(car, name) == pytest.approx(value, rel=1e-11, abs=1e-9), name


@pytest.mark.parametrize(
    ("items", "message"),
    [
        ([{"mass": "350 kg", "x": "2.9 m"}], r"payload\[1\]: missing 'z' \(its height\)"),
        ([{"mass": -1, "x": 1, "z": 1}], r"payload\[1\]\.mass = -1: expected a value > 0"),
        ([{"mass": 1, "x": 1, "z": 1}, {"mass": 1, "x": 1, "z": "1 kg"}], r"payload\[2\]\.z = '1 kg': wrong unit"),
        ([{"mass": 1, "x": 1, "z": -0.1}], r"payload\[1\]\.z = -0.1: expected a value >= 0"),
        ([{"mass": 1, "x": 1, "z": 1, "y": 0.3}], r"payload\[1\]: unknown key 'y' .*centreline"),
        ([{"mas": 1, "x": 1, "z": 1}], r"payload\[1\]: unknown key 'mas' \(did you mean 'mass'\?\)"),
        ("350 kg", r"payload = '350 kg': expected an array of"),
        ([3], r"payload\[1\] = 3: expected a table"),
    ],
)
def test_bad_payloads_are_one_line_errors(items, message):
    with pytest.raises(rd.InputError, match=message):
        payload_from_toml(items)


def test_a_payload_that_moves_the_cg_off_the_wheelbase_is_refused():
    vehicle, design = rd.load(SEDAN)
    with pytest.raises(rd.InputError, match=r"vehicle.cg_to_rear_axle = -?[0-9.e-]+: expected a value > 0"):
        laden(vehicle, design, [PointMass(5000.0, 4.0, 0.5)])
