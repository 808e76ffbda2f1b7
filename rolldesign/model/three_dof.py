"""The 3-DOF lateral-yaw-roll model M x' = F x + H delta (theory section 8, 6.29'-6.33).

States x = (beta, r, phi, p): side slip at the roll-axis point P, yaw rate, roll angle, roll rate.
Input: road-wheel steer angle delta. Cornering and camber stiffnesses are the effective ones of
section 5 (compliance steer included).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..params import Design, Vehicle
from .geometry import effective_roll_stiffness, roll_arm
from .handling import camber_stiffness_front, camber_stiffness_rear, cornering_stiffness_front, cornering_stiffness_rear
from .symbols import design_values, symbols, vehicle_values

STATES = ("side_slip", "yaw_rate", "roll_angle", "roll_rate")
OUTPUTS = ("yaw_rate", "lateral_acceleration", "roll_angle", "side_slip")


def roll_side_force_coefficient(v, d):
    """Y_phi = a_f K_f + a_r K_r - g_f K_cf - g_r K_cr [N/rad] per tyre (6.32)."""
    return (
        d.roll_steer_front * cornering_stiffness_front(v)
        + d.roll_steer_rear * cornering_stiffness_rear(v)
        - d.camber_rate_front * camber_stiffness_front(v)
        - d.camber_rate_rear * camber_stiffness_rear(v)
    )


def roll_yaw_moment_coefficient(v, d):
    """N_phi = l_f a_f K_f - l_r a_r K_r - l_f g_f K_cf + l_r g_r K_cr [N m/rad] per tyre (6.33)."""
    lf, lr = v.cg_to_front_axle, v.cg_to_rear_axle
    return (
        lf * d.roll_steer_front * cornering_stiffness_front(v)
        - lr * d.roll_steer_rear * cornering_stiffness_rear(v)
        - lf * d.camber_rate_front * camber_stiffness_front(v)
        + lr * d.camber_rate_rear * camber_stiffness_rear(v)
    )


def inertial_coupling(v, d):
    """(m_S h_s)^2 / m + I_xz^2 / I [kg m^2]: the roll inertia the roll-yaw coupling takes up (section 8)."""
    return (v.sprung_mass * roll_arm(v, d)) ** 2 / v.mass + v.roll_yaw_product**2 / v.yaw_inertia


def reduced_roll_inertia(v, d):
    """I_phi - (m_S h_s)^2 / m - I_xz^2 / I [kg m^2]: > 0 exactly when the mass matrix of the 3-DOF model
    is positive definite. I_phi is about the roll axis (I_xxS + m_S h_s^2), so a consistent car always
    has it; a fixed I_phi with roll centres that move h_s can lose it (section 8)."""
    return v.roll_inertia - inertial_coupling(v, d)


def matrices(v, d, speed, coupling=1.0) -> tuple[ca.SX, ca.SX, ca.SX]:
    """M, F, H of M x' = F x + H delta (6.29'-6.31' with phi' = p).

    ``coupling`` (default 1, the model) scales the inertial roll-yaw coupling terms m_S h_s and I_xz
    (not K_phi'). At ``coupling = 0`` the roll equation no longer sees beta and r, the system is
    block-triangular and its eigenvalues are exactly the chapter-3 yaw pair and the roll pair
    I_phi s^2 + C_phi s + K_phi' = 0: the start of the eigenvalue continuation in `modes`.
    """
    kf, kr = cornering_stiffness_front(v), cornering_stiffness_rear(v)
    lf, lr, V = v.cg_to_front_axle, v.cg_to_rear_axle, speed
    m, ms_hs = v.mass, coupling * v.sprung_mass * roll_arm(v, d)
    i_xz = coupling * v.roll_yaw_product
    yaw_coupling = 2 * (lf * kf - lr * kr)
    y_phi, n_phi = roll_side_force_coefficient(v, d), roll_yaw_moment_coefficient(v, d)

    M = ca.SX(4, 4)
    M[0, 0], M[0, 3] = m * V, -ms_hs
    M[1, 1], M[1, 3] = v.yaw_inertia, -i_xz
    M[2, 0], M[2, 1], M[2, 3] = -ms_hs * V, -i_xz, v.roll_inertia
    M[3, 2] = 1

    F = ca.SX(4, 4)
    F[0, 0], F[0, 1], F[0, 2] = -2 * (kf + kr), -(m * V + yaw_coupling / V), 2 * y_phi
    F[1, 0], F[1, 1], F[1, 2] = -yaw_coupling, -2 * (lf**2 * kf + lr**2 * kr) / V, 2 * n_phi
    F[2, 1], F[2, 2], F[2, 3] = ms_hs * V, -effective_roll_stiffness(v, d), -v.roll_damping
    F[3, 3] = 1

    H = ca.vertcat(2 * kf, 2 * lf * kf, 0, 0)
    return M, F, H


def state_space_matrices(v, d, speed) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """A, B, C, D with outputs (yaw rate, lateral acceleration V (beta' + r), roll angle, side slip)."""
    M, F, H = matrices(v, d, speed)
    A = ca.solve(M, F)
    B = ca.solve(M, H)
    C = ca.SX(4, 4)
    D = ca.SX(4, 1)
    C[0, 1] = 1
    C[1, :] = speed * A[0, :]
    C[1, 1] += speed
    D[1] = speed * B[0]
    C[2, 2] = 1
    C[3, 0] = 1
    return A, B, C, D


@dataclass(frozen=True)
class StateSpace:
    """x' = A x + B delta, y = C x + D delta of the 3-DOF model at one speed (numpy arrays, SI).

    States `states`, one input (road-wheel steer angle [rad]), outputs `outputs`.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    speed: float
    states: tuple[str, ...] = STATES
    inputs: tuple[str, ...] = ("steer_angle",)
    outputs: tuple[str, ...] = OUTPUTS

    def steady_state(self) -> dict[str, float]:
        """Steady output per unit steer, -C A^-1 B + D, by output name."""
        gain = -self.C @ np.linalg.solve(self.A, self.B) + self.D
        return dict(zip(self.outputs, gain.ravel().tolist()))


@lru_cache(maxsize=1)
def state_space_function() -> ca.Function:
    """casadi.Function (vehicle, design, speed) -> (A, B, C, D)."""
    s = symbols()
    A, B, C, D = state_space_matrices(s.vehicle, s.design, s.speed)
    return ca.Function(
        "rolldesign_state_space",
        [s.vehicle_vector, s.design_vector, s.speed],
        [A, B, C, D],
        ["vehicle", "design", "speed"],
        ["A", "B", "C", "D"],
    )


def state_space(vehicle: Vehicle, design: Design, speed: object) -> StateSpace:
    """The 3-DOF lateral-yaw-roll model at a speed as a numeric state-space system (section 8).

    Parameters
    ----------
    vehicle, design
        The car and its roll design.
    speed
        Forward speed V [m/s] or a unit string ("100 km/h").

    Raises
    ------
    RollInstabilityError
        When the body is statically unstable in roll (the model has no meaningful equilibrium).
    """
    from .geometry import effective_roll_stiffness
    from .guards import check_roll_stability, operating_point

    speed, _ = operating_point(speed)
    check_roll_stability(effective_roll_stiffness(vehicle, design))
    A, B, C, D = (np.array(m) for m in state_space_function()(vehicle_values(vehicle), design_values(design), speed))
    return StateSpace(A, B, C, D, speed)
