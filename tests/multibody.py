"""Tests of a car rolldesign did not make: CommonRoad's multibody vehicle model (PyPI
`commonroad-vehicle-models`, module `vehiclemodels`, 29 states: sprung mass with roll and pitch, two
unsprung axles with their own roll, four wheels with spin and Pacejka tyres) simulated with scipy.

Its BMW 320i parameter set (vehicle 2) is the car. One change: its tyre applies the horizontal and
vertical shifts p_hy1, p_vy1 with sign(camber), a force step of ~300 N per tyre at zero camber that no
smooth model has (conicity written as camber-odd); they are set to 0 here, everything else is kept.

Conventions: CommonRoad's steer and yaw rate are ISO 8855 (left positive); its roll angle is positive
for a lean to the left, the theory sheet's negative, so the measured roll is -x[6].
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np
from scipy.integrate import solve_ivp

import rolldesign as rd
from rolldesign.car.test_files import Measurement

vehiclemodels = __import__("pytest").importorskip("vehiclemodels")
from vehiclemodels import parameters_vehicle2  # noqa: E402
from vehiclemodels.init_mb import init_mb  # noqa: E402
from vehiclemodels.utils import tire_model  # noqa: E402
from vehiclemodels.vehicle_dynamics_mb import vehicle_dynamics_mb  # noqa: E402

G = 9.81  # the multibody model's gravity
RAMP = 0.15  # s: steer ramp of every step (ISO 7401 asks for <= 0.15 s)
SPEED_GAIN = 2.0  # 1/s: the driver's speed hold, acceleration = k (V - v_x)


def parameters():
    """CommonRoad's vehicle 2 with the tyre's sign(camber) shifts removed (module docstring)."""
    p = parameters_vehicle2.parameters_vehicle2()
    p.tire.p_hy1 = 0.0
    p.tire.p_vy1 = 0.0
    return p


def _slope(f, step=1e-6) -> float:
    return (f(step) - f(-step)) / (2 * step)


def rolldesign_car(p) -> tuple[rd.Vehicle, rd.Design]:
    """The multibody car's parameters read as a rolldesign car (what a chassis engineer would type in).

    Tyres: the Pacejka curve's slope in slip and camber at each axle's static load. Roll stiffness: the
    springs (K_s T^2 / 2) and the bar (|K_ts|), in series with the tyres (K_zt T^2 / 2). Roll centres:
    CommonRoad's h_ra. Camber to the ground per body roll: the wheel leans with the body, less the
    D (rad/m) of the wheel travel T/2 per roll; CommonRoad's tyre pushes against its camber (dF_y/dgamma
    < 0), so in the theory sheet's signs K_c = -dF_y/dgamma with that rate negated.
    """
    length = p.a + p.b
    static = {"front": (p.m_s * G * p.b / length + p.m_uf * G) / 2, "rear": (p.m_s * G * p.a / length + p.m_ur * G) / 2}
    K = {a: -_slope(lambda s, z=z: tire_model.formula_lateral(s, 0.0, z, p.tire)[0]) for a, z in static.items()}
    Kc = {a: -_slope(lambda c, z=z: tire_model.formula_lateral(0.0, c, z, p.tire)[0]) for a, z in static.items()}

    def series(a, b):
        return a * b / (a + b)

    vehicle = rd.Vehicle(
        mass=p.m,
        sprung_mass=p.m_s,
        yaw_inertia=p.I_z,
        roll_inertia=p.I_Phi_s + p.m_s * (p.h_s - p.h_raf) ** 2,
        cg_to_front_axle=p.a,
        cg_to_rear_axle=p.b,
        cg_height=p.h_s,
        track_front=p.T_f,
        track_rear=p.T_r,
        cornering_stiffness_front=K["front"],
        cornering_stiffness_rear=K["rear"],
        camber_stiffness_front=Kc["front"],
        camber_stiffness_rear=Kc["rear"],
        roll_damping=(p.K_sdf * p.T_f**2 + p.K_sdr * p.T_r**2) / 2,
    )
    design = rd.Design(
        roll_stiffness_front=series(p.K_sf * p.T_f**2 / 2 + abs(p.K_tsf), p.K_zt * p.T_f**2 / 2),
        roll_stiffness_rear=series(p.K_sr * p.T_r**2 / 2 + abs(p.K_tsr), p.K_zt * p.T_r**2 / 2),
        roll_centre_height_front=p.h_raf,
        roll_centre_height_rear=p.h_rar,
        camber_rate_front=-(1 + p.D_f * p.T_f / 2),
        camber_rate_rear=-(1 + p.D_r * p.T_r / 2),
    )
    return vehicle, design


def simulate(p, speed: float, steps: list[tuple[float, float]], duration: float, h: float):
    """Constant speed, steer ramps of `RAMP` s: ``steps`` = [(start time, road-wheel change)], sampled at h.

    Returns the time, the ISO 8855 channels (steer, yaw rate, lateral acceleration, roll) and the speed.
    """
    changes = sorted(steps)

    def inputs(t, x):
        rate = sum(amount / RAMP for start, amount in changes if start <= t < start + RAMP)
        return [rate, SPEED_GAIN * (speed - x[3])]

    def rhs(t, x):
        return vehicle_dynamics_mb(x, inputs(t, x), p)

    edges = sorted({0.0, duration, *(s for s, _ in changes), *(s + RAMP for s, _ in changes)})
    grid = np.round(np.arange(0.0, duration + h / 2, h), 12)
    x = init_mb([0, 0, 0, speed, 0, 0, 0], p)
    times, states = [], []
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        wanted = grid[(grid >= a - 1e-12 if k == 0 else grid > a + 1e-12) & (grid <= b + 1e-12)]
        ends = np.union1d(wanted, [b])  # the segment's end state starts the next one
        solution = solve_ivp(rhs, (a, b), x, method="LSODA", t_eval=ends, rtol=1e-7, atol=1e-9)
        keep = np.isin(solution.t, wanted)
        times.append(solution.t[keep])
        states.append(solution.y[:, keep])
        x = solution.y[:, -1]
    t, X = np.concatenate(times), np.concatenate(states, axis=1)
    a_y = np.array([rhs(tk, xk)[10] for tk, xk in zip(t, X.T)]) + X[3] * X[5]  # v_y' + v_x r at the sprung CG
    channels = {"steer_angle": X[2], "yaw_rate": X[5], "lateral_acceleration": a_y, "roll_angle": -X[6]}
    return t, channels, X[3]


def step_test(t, channels, speed, rng, noise, name) -> Measurement:
    """A step-steer `Measurement` of a simulation, with noise (yaw rate, a_y, roll) and offsets zeroed."""
    data = {"time": t, "steer_angle": channels["steer_angle"]}
    for sigma, channel in zip(noise, ("yaw_rate", "lateral_acceleration", "roll_angle")):
        data[channel] = channels[channel] - channels[channel][0] + rng.normal(0.0, sigma, len(t))
    return Measurement("step_steer", MappingProxyType(data), speed=speed, name=name)


def steady_state_test(t, channels, speed_of_t, levels, rng, noise, name) -> Measurement:
    """The settled points at the end of each steer level (the sample before the next change)."""
    rows = [int(np.searchsorted(t, end - 1e-9)) - 1 for end in levels]
    data = {
        "speed": speed_of_t[rows],
        "steer_angle": channels["steer_angle"][rows] + rng.normal(0.0, noise[0], len(rows)),
        "lateral_acceleration": channels["lateral_acceleration"][rows],
        "yaw_rate": channels["yaw_rate"][rows],
        "roll_angle": channels["roll_angle"][rows] + rng.normal(0.0, noise[1], len(rows)),
    }
    return Measurement("steady_state", MappingProxyType(data), name=name)
