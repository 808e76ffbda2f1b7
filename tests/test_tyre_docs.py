"""docs/tyres.md is the contract: each formula it writes down, implemented here in numpy from the docs alone.

Nothing below imports the model's equations: the loads (theory section 4), the smooth positive part p,
the smoothed tyre loads, the tyre curve, the slip solve, the steer and side-slip angles, the
equivalent cornering stiffness and the limit (the first root of the axle's margin) are typed from
docs/tyres.md and docs/theory.md, and compared with `rolldesign.evaluate`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from conftest import SEDAN_TYRES
from scipy.optimize import brentq, minimize_scalar

import rolldesign as rd

G = 9.80665
WIDTH = 1e-3  # width of the smooth positive part, relative (docs/tyres.md)


def p(y, w):
    """The smooth positive part of docs/tyres.md: p_w(y) = (y + sqrt(y^2 + w^2)) / 2."""
    return (y + np.sqrt(y * y + w * w)) / 2


def sat(x):
    """The smoothed load transfer of docs/tyres.md: sat(x) = x - p(x - 1) + p(-x - 1), w = 1e-3."""
    return x - p(x - 1, WIDTH) + p(-x - 1, WIDTH)


@dataclass
class Axle:
    """One axle of a car, from theory sections 2-5 and docs/tyres.md (per tyre, SI)."""

    static: float  # F_s
    transfer: float  # Delta W per unit a_y (section 4)
    camber_per_a_y: float  # (dgamma/dphi) phi / a_y (sections 3, 5)
    roll_steer_per_a_y: float  # (dalpha/dphi) phi / a_y
    required_per_a_y: float  # force the axle must make per unit a_y
    k: float
    kc: float
    compliance: float
    tyre: rd.Tyre

    def loads(self, a):
        x = self.transfer * a / self.static
        return self.static * (1 - sat(x)), self.static * (1 + sat(x))

    def contact(self, load):
        return p(load, 1e-3 * self.static)

    def stiffness(self, load):
        g = lambda u: 2 * u / (1 + u * u)  # noqa: E731
        fp = self.tyre.stiffness_peak_load
        return self.k * g(self.contact(load) / fp) / g(self.contact(self.static) / fp)

    def camber_stiffness(self, load):
        return self.kc * self.contact(load) / self.contact(self.static)

    def peak(self, load):
        t = self.tyre
        mu = t.peak_friction * (1 - t.friction_load_sensitivity * (self.contact(load) / self.contact(self.static) - 1))
        return mu * self.contact(load)

    def tyre_force(self, load, slip, camber):
        c, d, k = self.tyre.shape_factor, self.peak(load), self.stiffness(load)
        return d * np.sin(c * np.arctan(k / (c * d) * (slip - self.camber_stiffness(load) * camber / k)))

    def force(self, a, slip):
        camber = self.camber_per_a_y * a
        return sum(self.tyre_force(load, slip, camber) for load in self.loads(a))

    def equivalent_cornering_stiffness(self, a):
        """K_eq(a_y) = [K(F_in) + K(F_out)] / 2 at the smoothed tyre loads (docs/tyres.md)."""
        inner, outer = self.loads(a)
        return (self.stiffness(inner) + self.stiffness(outer)) / 2

    def capacity(self, a) -> tuple[float, float]:
        """(the largest force of the two tyres together, the slip where it is) at a_y: the global maximum."""
        grid = np.linspace(-0.5, 6.0, 6501)
        values = self.force(a, grid)
        i = int(np.clip(np.argmax(values), 1, grid.size - 2))
        best = minimize_scalar(
            lambda s: -self.force(a, s), bounds=(grid[i - 1], grid[i + 1]), method="bounded", options={"xatol": 1e-12}
        )
        return -best.fun, best.x

    def margin(self, a) -> float:
        return self.capacity(a)[0] - self.required_per_a_y * a

    def limit(self) -> float:
        """The smallest a_y > 0 at which the margin reaches zero (docs/tyres.md, the limit)."""
        grid = np.linspace(0.02, 3.0, 150) * G
        margins = np.array([self.margin(a) for a in grid])
        first = int(np.argmax(margins <= 0))
        assert margins[first] <= 0 < margins[0]
        return brentq(self.margin, grid[first - 1], grid[first], xtol=1e-13, rtol=1e-15)

    def slip(self, a) -> float:
        """beta with F_L(beta) + F_R(beta) = required force, on the rising branch of the axle's curve."""
        top = self.capacity(a)[1]
        return brentq(lambda s: self.force(a, s) - self.required_per_a_y * a, -1.0, top, xtol=1e-15, rtol=1e-15)


def axles(vehicle: rd.Vehicle, design: rd.Design) -> dict[str, Axle]:
    """Both axles from the theory sheet's sections 2-5 (typed here, not imported)."""
    v, d = vehicle, design
    l = v.cg_to_front_axle + v.cg_to_rear_axle  # noqa: E741
    h_s = (
        v.cg_height
        - (d.roll_centre_height_front * v.cg_to_rear_axle + d.roll_centre_height_rear * v.cg_to_front_axle) / l
    )
    k_total = d.roll_stiffness_front + d.roll_stiffness_rear
    k_eff = k_total - v.sprung_mass * v.gravity * h_s
    roll_per_a_y = v.sprung_mass * h_s / k_eff
    out = {}
    for axle, arm in (
        ("front", v.cg_to_rear_axle),
        ("rear", v.cg_to_front_axle),
    ):
        at = lambda name, axle=axle: getattr(d if hasattr(d, f"{name}_{axle}") else v, f"{name}_{axle}")  # noqa: E731
        transfer = (
            v.sprung_mass / at("track") * (at("roll_stiffness") * h_s / k_eff + arm * at("roll_centre_height") / l)
        )
        out[axle] = Axle(
            static=v.mass * v.gravity * arm / (2 * l),
            transfer=transfer,
            camber_per_a_y=at("camber_rate") * roll_per_a_y,
            roll_steer_per_a_y=at("roll_steer") * roll_per_a_y,
            required_per_a_y=v.mass * arm / l,
            k=at("cornering_stiffness"),
            kc=at("camber_stiffness"),
            compliance=at("compliance_steer"),
            tyre=getattr(v.tyre, axle),
        )
    return out


def cars():
    """The bundled car and three variants: front wheel lift before the limit, compliance steer, rear-heavy."""
    vehicle, design = rd.load(SEDAN_TYRES)
    grippy = rd.TyreModel(
        rd.Tyre(peak_friction=1.4, stiffness_peak_load=5000.0, friction_load_sensitivity=0.05, shape_factor=1.8),
        rd.Tyre(peak_friction=1.5, stiffness_peak_load=5000.0, friction_load_sensitivity=0.05, shape_factor=1.8),
    )
    return {
        "sedan": (vehicle, design),
        "front lift": (
            vehicle.replace(cg_height=0.75, track_front=1.40, tyre=grippy),
            design.replace(roll_stiffness_front=110e3, roll_stiffness_rear=25e3),
        ),
        "compliance": (
            vehicle.replace(compliance_steer_front=2.5e-6, compliance_steer_rear=1.5e-6),
            design.replace(camber_rate_front=-0.9, roll_steer_rear=-0.03),
        ),
        "rear heavy": (
            vehicle.replace(cg_to_front_axle=1.5, cg_to_rear_axle=1.2, camber_stiffness_rear=9e3),
            design.replace(roll_stiffness_front=40e3, roll_stiffness_rear=60e3, roll_centre_height_rear=0.2),
        ),
    }


def random_cars(count: int, seed: int = 19):
    """Random road cars with random tyres (numpy, seeded), as in test_tyre's hypothesis strategy."""
    rng = np.random.default_rng(seed)
    out = {}
    vehicle, design = rd.load(SEDAN_TYRES)
    u = lambda lo, hi: float(rng.uniform(lo, hi))  # noqa: E731
    while len(out) < count:
        mass, lf, lr = u(900, 2500), u(0.9, 1.7), u(0.9, 1.7)
        g_l = mass * 9.81 / (2 * (lf + lr))
        tyre = lambda load: rd.Tyre(  # noqa: E731
            peak_friction=u(0.6, 1.4),
            stiffness_peak_load=load * u(0.8, 4.0),
            friction_load_sensitivity=u(0, 0.4),
            shape_factor=u(1.1, 1.9),
        )
        car = (
            vehicle.replace(
                mass=mass,
                sprung_mass=mass * u(0.75, 0.95),
                cg_to_front_axle=lf,
                cg_to_rear_axle=lr,
                cg_height=u(0.35, 0.8),
                track_front=u(1.3, 1.8),
                track_rear=u(1.3, 1.8),
                cornering_stiffness_front=u(3e4, 1.2e5),
                cornering_stiffness_rear=u(3e4, 1.2e5),
                camber_stiffness_front=u(0, 1e4),
                camber_stiffness_rear=u(0, 1e4),
                compliance_steer_front=u(0, 4e-6),
                compliance_steer_rear=u(0, 4e-6),
                tyre=rd.TyreModel(tyre(g_l * lr), tyre(g_l * lf)),
            ),
            design.replace(
                roll_stiffness_front=u(2e4, 1.5e5),
                roll_stiffness_rear=u(2e4, 1.5e5),
                roll_centre_height_front=u(-0.05, 0.2),
                roll_centre_height_rear=u(-0.05, 0.25),
                camber_rate_front=u(-1, 1),
                camber_rate_rear=u(-1, 1),
                roll_steer_front=u(-0.15, 0.15),
                roll_steer_rear=u(-0.15, 0.15),
            ),
        )
        if rd.evaluate(*car, 30.0, metrics=["effective_roll_stiffness"])["effective_roll_stiffness"] > 0.05 * (
            car[1].roll_stiffness_total
        ):
            out[f"random {len(out)}"] = car
    return out


CARS = cars() | random_cars(6)


@pytest.fixture(scope="module")
def limits():
    return {name: rd.evaluate(*car, 30.0) for name, car in CARS.items()}


@pytest.mark.parametrize("name", CARS)
def test_the_limit_is_the_first_root_of_the_axle_margin(name, limits):
    vehicle, design = CARS[name]
    for axle, model in axles(vehicle, design).items():
        assert limits[name][f"lateral_acceleration_limit_{axle}"] == pytest.approx(model.limit(), rel=1e-9), axle


@pytest.mark.parametrize("name", CARS)
@pytest.mark.parametrize("fraction", [0.3, 0.7, 0.98])
def test_slips_steer_and_side_slip_follow_the_documented_formulas(name, fraction, limits):
    vehicle, design = CARS[name]
    a, speed = fraction * limits[name]["lateral_acceleration_limit"], 30.0
    m = rd.evaluate(vehicle, design, speed, a)
    front, rear = axles(vehicle, design).values()
    beta_f, beta_r = front.slip(a), rear.slip(a)
    assert m["front_slip_angle"] == pytest.approx(beta_f, rel=1e-9, abs=1e-14)
    assert m["rear_slip_angle"] == pytest.approx(beta_r, rel=1e-9, abs=1e-14)
    # compliance steer c F with F the axle's mean per-tyre force (half the axle's required force)
    compliance = front.compliance * front.required_per_a_y * a / 2 - rear.compliance * rear.required_per_a_y * a / 2
    understeer = beta_f - beta_r - front.roll_steer_per_a_y * a + rear.roll_steer_per_a_y * a + compliance
    l = vehicle.cg_to_front_axle + vehicle.cg_to_rear_axle  # noqa: E741
    assert m["understeer_angle"] == pytest.approx(understeer, rel=1e-9, abs=1e-14)
    assert m["steer_angle"] == pytest.approx(l * a / speed**2 + understeer, rel=1e-9, abs=1e-14)
    side_slip = (
        rear.roll_steer_per_a_y * a
        + vehicle.cg_to_rear_axle * a / speed**2
        - rear.compliance * rear.required_per_a_y * a / 2
        - beta_r
    )
    assert m["side_slip_angle"] == pytest.approx(side_slip, rel=1e-9, abs=1e-14)


def section_9(model: Axle, a: float) -> float:
    """Theory section 9 read literally: [K(F_s - Delta W a_y) + K(F_s + Delta W a_y)] / 2 at section 4's loads."""
    return (model.stiffness(model.static - model.transfer * a) + model.stiffness(model.static + model.transfer * a)) / 2


@pytest.mark.parametrize("name", CARS)
@pytest.mark.parametrize("fraction", [0.0, 0.4, 0.8, 0.995])
def test_equivalent_cornering_stiffness_is_the_mean_k_at_the_smoothed_tyre_loads(name, fraction, limits):
    vehicle, design = CARS[name]
    a = fraction * limits[name]["lateral_acceleration_limit"]
    m = rd.evaluate(vehicle, design, 30.0, a)
    for axle, model in axles(vehicle, design).items():
        expected = model.equivalent_cornering_stiffness(a)
        assert m[f"equivalent_cornering_stiffness_{axle}"] == pytest.approx(expected, rel=1e-12), axle
        x = model.transfer * a / model.static
        if x < 0.95:  # before lift the smoothed loads are section 4's to 2.5e-7 F_s / (1 - x)
            assert expected == pytest.approx(section_9(model, a), rel=1e-5)


def test_after_wheel_lift_the_outer_tyre_carries_the_axle_and_k_eq_says_so(limits):
    vehicle, design = CARS["front lift"]
    front = axles(vehicle, design)["front"]
    lift = limits["front lift"]["wheel_lift_lateral_acceleration_front"]
    a = 0.5 * (lift + limits["front lift"]["lateral_acceleration_limit"])
    assert lift < a < limits["front lift"]["lateral_acceleration_limit"] and 1.05 < front.transfer * a / front.static
    m = rd.evaluate(vehicle, design, 30.0, a)
    assert m["wheel_lift_front"] == 1.0 and m["inner_wheel_load_front"] < 0  # section 4's load, signed
    k_eq = m["equivalent_cornering_stiffness_front"]
    # the lifted tyre's smoothed load is ~0 and the outer tyre's 2 F_s: K_eq = [K(0) + K(2 F_s)] / 2
    inner, outer = front.loads(a)
    assert abs(inner) < 2.5e-7 * front.static / (front.transfer * a / front.static - 1)
    assert k_eq == pytest.approx((front.stiffness(0.0) + front.stiffness(2 * front.static)) / 2, rel=1e-6)
    assert abs(k_eq / section_9(front, a) - 1) > 0.01  # not section 9 at section 4's loads


def test_the_smoothed_loads_keep_the_documented_bound_of_section_4s():
    x = np.linspace(0.0, 1 - 1e-6, 200_001)
    deviation = np.abs((1 - sat(x)) - (1 - x))  # per F_s
    bound = 2.5e-7 / (1 - x)
    assert np.all(deviation < bound)
    near = (0.98 < x) & (x < 0.99)
    assert np.all(deviation[near] / bound[near] > 0.98)  # the bound is tight near lift (while 1 - x >> w)
    assert np.abs(1 - sat(x) - (p(1 - x, WIDTH) - p(-1 - x, WIDTH))).max() < 1e-15  # the same load, rewritten
    approx = 2.5e-7 * 2 * x / (1 - x**2)
    far = x < 0.9
    assert np.allclose(deviation[far], approx[far], rtol=2e-2, atol=1e-12)
    assert abs(1 - sat(1.0)) == pytest.approx(WIDTH / 2, rel=1e-3)  # 5e-4 F_s at lift
    past = np.linspace(1 + 1e-3, 3, 1000)
    assert np.all(1 - sat(past) < 2.5e-7 / (past - 1) + 1e-15)  # the lifted tyre's load
    assert np.allclose(sat(-x), -sat(x), rtol=0, atol=1e-15)  # odd: a_y < 0 mirrors


def test_compliance_scales_k_and_k_c_by_the_same_e_so_b_keeps_k_c_over_k():
    """Theory section 5 with c != 0: eK and eK_c in place of K and K_c, so B (section 6) has K_c/K."""
    vehicle, design = CARS["compliance"]
    vehicle = vehicle.replace(tyre=None)
    m = rd.evaluate(vehicle, design, 30.0)
    v, d = vehicle, design
    l = v.wheelbase  # noqa: E741
    h_s = (
        v.cg_height
        - (d.roll_centre_height_front * v.cg_to_rear_axle + d.roll_centre_height_rear * v.cg_to_front_axle) / l
    )
    k_eff = d.roll_stiffness_front + d.roll_stiffness_rear - v.sprung_mass * v.gravity * h_s
    b = (
        v.sprung_mass
        * h_s
        / (l * k_eff)
        * (
            d.roll_steer_rear
            - d.roll_steer_front
            + v.camber_stiffness_front / v.cornering_stiffness_front * d.camber_rate_front
            - v.camber_stiffness_rear / v.cornering_stiffness_rear * d.camber_rate_rear
        )
    )
    kf = v.cornering_stiffness_front / (1 + v.compliance_steer_front * v.cornering_stiffness_front)
    kr = v.cornering_stiffness_rear / (1 + v.compliance_steer_rear * v.cornering_stiffness_rear)
    a = -(v.mass / (2 * l**2)) * (v.cg_to_front_axle * kf - v.cg_to_rear_axle * kr) / (kf * kr)
    assert m["roll_stability_factor"] == pytest.approx(b, rel=1e-12)
    assert m["stability_factor"] == pytest.approx(a, rel=1e-12)
    assert m["understeer_gradient"] == pytest.approx((a + b) * l, rel=1e-12)
