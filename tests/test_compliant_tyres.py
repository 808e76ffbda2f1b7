"""Compliant tyres carry the whole load transfer (theory 12.15-12.21): the hardware layer's roll
parameters against a numerical solve of the body-axle-tyre equilibrium written corner by corner,
the rigid-tyre limit, and the parameters following the whole car in a study."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from conftest import EXAMPLES
from scipy.optimize import root

import rolldesign as rd
from rolldesign.car import suspension as sus
from rolldesign.car.files import load_with_suspension

SEDAN_HARDWARE = EXAMPLES / "sedan_hardware.toml"
G = 9.81


def corner_equilibrium(vehicle, suspension, design, a_y, axle_gravity=False):
    """(phi, phi_t_f, phi_t_r, tyre load gain per outer tyre (front, rear)) of the car at a_y, solved
    numerically from the balances of the body and of each axle written with the wheels' forces.

    Unknowns: the body's roll to the ground phi and each axle's roll on its tyres phi_t. Each wheel's
    suspension (spring + bar, opposite travel) deflects by (d/2)(phi - phi_t), each tyre by (d/2) phi_t.
    """
    m_s, h, lf, lr = vehicle.sprung_mass, vehicle.cg_height, vehicle.cg_to_front_axle, vehicle.cg_to_rear_axle
    axles = {}
    for axle, share in (("front", lr / (lf + lr)), ("rear", lf / (lf + lr))):
        hw = getattr(suspension, axle)
        d = getattr(vehicle, f"track_{axle}")
        axles[axle] = dict(
            d=d,
            wheel=hw.springs.wheel_rate + hw.springs.anti_roll_bar_wheel_rate,
            tyre=hw.springs.tyre_vertical_stiffness,
            rc=hw.geometry.roll_centre_height(d),
            share=share,
            m_u=hw.unsprung_mass,
            h_u=hw.unsprung_cg_height,
        )
    h_ra = (axles["front"]["rc"] * lr + axles["rear"]["rc"] * lf) / (lf + lr)
    h_s = h - h_ra

    def residuals(x):
        phi, *tyre_roll = x
        out, body = [], 0.0
        for a, phi_t in zip(axles.values(), tyre_roll):
            half = a["d"] / 2
            spring = a["wheel"] * half * (phi - phi_t)  # outer wheel's suspension force gain
            tyre = a["tyre"] * half * phi_t  # outer tyre's load gain
            body += 2 * spring * half
            # the axle about its ground contact centre: tyre couple = spring couple + sprung lateral force at
            # the roll centre + unsprung lateral force at h_u (+ the weights moved sideways by its roll)
            moment = 2 * spring * half + m_s * a["share"] * a_y * a["rc"] + a["m_u"] * a_y * a["h_u"]
            if axle_gravity:
                moment += (m_s * a["share"] * G * a["rc"] + a["m_u"] * G * a["h_u"]) * phi_t
            out.append(2 * tyre * half - moment)
        out.insert(0, body - m_s * h_s * (a_y + G * phi))  # the body about its roll axis
        return out

    solution = root(residuals, [0.01, 0.001, 0.001], method="lm", tol=1e-15)
    x = solution.x
    assert np.max(np.abs(residuals(x))) < 1e-7
    phi, tf, tr = x
    gains = [a["tyre"] * a["d"] / 2 * t for a, t in zip(axles.values(), (tf, tr))]
    return phi, tf, tr, gains, axles


@pytest.fixture(scope="module")
def sedan():
    return load_with_suspension(SEDAN_HARDWARE)


def test_roll_gradient_and_load_transfer_agree_with_the_corner_equilibrium(sedan):
    vehicle, design, suspension = sedan
    a_y = 1.0
    phi, _, _, gains, _ = corner_equilibrium(vehicle, suspension, design, a_y)
    m = rd.evaluate(vehicle, design, 25.0)
    assert m["roll_gradient"] == pytest.approx(phi / a_y, rel=1e-9)
    assert m["load_transfer_front"] == pytest.approx(gains[0] / a_y, rel=1e-9)
    assert m["load_transfer_rear"] == pytest.approx(gains[1] / a_y, rel=1e-9)


def test_camber_and_roll_steer_act_on_the_suspensions_share_of_the_corner_equilibrium(sedan):
    vehicle, design, suspension = sedan
    phi, tf, tr, _, axles = corner_equilibrium(vehicle, suspension, design, 1.0)
    for axle, phi_t in (("front", tf), ("rear", tr)):
        hw, d = getattr(suspension, axle), axles[axle]["d"]
        length, _ = hw.geometry.swing_arm(d)
        camber = phi - (phi - phi_t) * d / (2 * length)  # to the ground: the axle's roll + the linkage's
        steer = hw.bump_steer * d / 2 * (phi - phi_t)  # the toe curve, on the suspension's travel
        assert getattr(design, f"camber_rate_{axle}") * phi == pytest.approx(camber, rel=1e-9)
        assert getattr(design, f"roll_steer_{axle}") * phi == pytest.approx(steer, rel=1e-9)


def test_the_series_model_of_12_5_misses_the_geometric_and_unsprung_moments(sedan):
    # the tyres' roll under the roll-centre and unsprung moments is a few per cent of the roll gradient
    vehicle, design, suspension = sedan
    phi, *_ = corner_equilibrium(vehicle, suspension, design, 1.0)
    series = {}
    for axle in ("front", "rear"):
        hw = getattr(suspension, axle)
        series.update({f"{k}_{axle}": v for k, v in hw.roll_parameters(getattr(vehicle, f"track_{axle}")).items()})
    old = rd.evaluate(vehicle, design.replace(**series), 25.0)["roll_gradient"]
    assert 0.02 < 1 - old / phi < 0.06


def test_the_weights_on_the_rolled_axles_change_the_roll_gradient_by_less_than_a_tenth_of_a_percent(sedan):
    vehicle, design, suspension = sedan
    with_gravity, *_ = corner_equilibrium(vehicle, suspension, design, 1.0, axle_gravity=True)
    m = rd.evaluate(vehicle, design, 25.0)
    assert abs(m["roll_gradient"] / with_gravity - 1) < 1e-3


def test_roll_gradient_by_hand():
    # both axles: K_phi_s = 45 kN m/rad, K_phi_t = 225 kN m/rad (sigma = 5/6); m_S = 1200 kg, h = 0.5 m,
    # roll centres 0.1 m (h_s = 0.4 m), l_f = l_r, no unsprung mass: mu = 1200 * 0.5 * 0.1 = 60 N m s^2/m
    sigma, mu = 225 / 270, 60.0
    gradient = sus.body_roll_gradient(1200.0, 0.4, G, (sigma * 45e3,) * 2, (sigma,) * 2, (mu,) * 2)
    expected = (1200 * 0.4 + 2 * (1 - sigma) * mu) / (2 * sigma * 45e3 - 1200 * G * 0.4)
    assert gradient == pytest.approx(expected, rel=1e-15)
    assert gradient == pytest.approx(500.0 / 70291.2, rel=1e-12)
    share = sus.suspension_share(sigma, mu, 225e3, gradient)
    assert share == pytest.approx(sigma * (1 - 60 / (225e3 * 500 / 70291.2)), rel=1e-12)
    assert sus.axle_roll_moment(1200.0, 0.5, 0.1, 40.0, 0.3) == pytest.approx(72.0, rel=1e-15)


def test_rigid_tyres_give_exactly_the_series_formulas(sedan, tmp_path):
    # without tyre_vertical_stiffness: s = sigma = 1, every roll parameter that of (12.3), (12.7), (12.11)
    text = SEDAN_HARDWARE.read_text().replace('tyre_vertical_stiffness = "250 kN/m"\n', "")
    car = tmp_path / "rigid.toml"
    car.write_text(text)
    vehicle, design, suspension = load_with_suspension(car)
    assert not suspension.compliant()
    assert suspension.shares(vehicle, design) == {"front": None, "rear": None}
    front = suspension.front
    assert design.roll_stiffness_front == sus.suspension_roll_stiffness(40612.5, 32670.0, 1.55)
    assert design.camber_rate_front == front.geometry.camber_rate(1.55)
    assert design.roll_steer_front == sus.roll_steer(front.bump_steer, 1.55)
    # very stiff tyres tend to it
    stiff = tmp_path / "stiff.toml"
    stiff.write_text(SEDAN_HARDWARE.read_text().replace('"250 kN/m"', '"2.5e9 kN/m"'))
    _, stiff_design, _ = load_with_suspension(stiff)
    for name in rd.Design.field_names():
        assert getattr(stiff_design, name) == pytest.approx(getattr(design, name), rel=1e-6)


def test_the_compliant_roll_parameters_in_casadi_equal_the_floats(sedan):
    vehicle, design, suspension = sedan
    x = ca.SX.sym("x", 2)
    values = {"suspension.front.anti_roll_bar_wheel_rate": x[0], "suspension.rear.tyre_vertical_stiffness": x[1]}
    fields = suspension.design_fields(vehicle, values, design)
    f = ca.Function("f", [x], [ca.vertcat(*fields.values())])
    numbers = np.asarray(f([20e3, 200e3])).ravel()
    changed = suspension.with_quantities(
        {"suspension.front.anti_roll_bar_wheel_rate": 20e3, "suspension.rear.tyre_vertical_stiffness": 200e3}
    )
    expected = changed.design_fields(vehicle, design=design)
    assert numbers == pytest.approx([expected[k] for k in fields], rel=1e-12)


def test_an_axle_without_hardware_springs_enters_the_other_axles_share_through_design(tmp_path):
    # rear roll stiffness and both roll centres from [design]: the front's share reads them
    text = SEDAN_HARDWARE.read_text()
    rear = text[text.index("[suspension.rear]") :]
    front = text[: text.index("[suspension.rear]")]
    front = front.replace(
        "\n[design]", '\n[design]\nroll_stiffness_rear = "35 kN*m/rad"\nroll_centre_height_rear = "150 mm"'
    )
    car = tmp_path / "car.toml"
    car.write_text(front + '[suspension.rear]\nunsprung_mass = "70 kg"\nunsprung_cg_height = "300 mm"\n')
    assert "top_mount" in rear
    vehicle, design, suspension = load_with_suspension(car)
    lf, lr, m_s = 1.1, 1.6, vehicle.sprung_mass
    hw = suspension.front
    k_s = sus.suspension_roll_stiffness(40612.5, 32670.0, 1.55)
    k_t = sus.tyre_roll_stiffness(250e3, 1.55)
    sigma = k_t / (k_s + k_t)
    h_f = hw.geometry.roll_centre_height(1.55)
    mu_f = m_s * lr / 2.7 * h_f + 80 * 0.3
    mu_r = m_s * lf / 2.7 * 0.15 + 70 * 0.3
    h_s = 0.55 - (h_f * lr + 0.15 * lf) / 2.7
    gradient = (m_s * h_s + (1 - sigma) * mu_f) / (sigma * k_s + 35e3 - m_s * G * h_s)
    assert mu_r > 0  # the rear's own moment is on rigid tyres: it does not roll the rear axle
    assert design.roll_stiffness_front == pytest.approx(sigma * (1 - mu_f / (k_t * gradient)) * k_s, rel=1e-12)
    assert rd.evaluate(vehicle, design, 25.0)["roll_gradient"] == pytest.approx(gradient, rel=1e-12)


def test_a_study_moving_a_design_roll_centre_keeps_the_compliant_roll_stiffness_consistent(tmp_path):
    text = SEDAN_HARDWARE.read_text()
    front = text[: text.index("[suspension.rear]")].replace(
        "\n[design]", '\n[design]\nroll_stiffness_rear = "35 kN*m/rad"\nroll_centre_height_rear = "120 mm"'
    )
    car = tmp_path / "car.toml"
    car.write_text(front)
    study = tmp_path / "study.toml"
    study.write_text(
        f'car = "{car}"\n[variables]\nroll_centre_height_rear = ["0 mm", "300 mm"]\n'
        '[[target]]\nmetric = "roll_gradient"\nvalue = "3.6 deg/g"\n'
    )
    result = rd.optimize(rd.load_study(study))
    assert result.success, result.message
    _, _, suspension = load_with_suspension(car)
    implied = suspension.design_fields(result.vehicle, design=result.design)
    assert result.design.roll_stiffness_front == pytest.approx(implied["roll_stiffness_front"], rel=1e-10)
    assert result.design.roll_centre_height_rear != pytest.approx(0.12, rel=1e-3)
    m = rd.evaluate(result.vehicle, result.design, 25.0)
    assert m["roll_gradient"] == pytest.approx(math.radians(3.6) / 9.80665, rel=1e-6)  # deg/g: standard g
