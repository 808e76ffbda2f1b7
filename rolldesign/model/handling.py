"""Compliance steer, stability factors, yaw-rate gain, natural frequency and damping with roll
(theory sections 5-7).

Compliance steer (section 5) scales each axle's tyre forces by e = 1 / (1 + c K): it acts on the
total lateral force of the tyre, so the camber thrust is scaled by the same e as the cornering
force. Every equation below uses these effective stiffnesses.
"""

from __future__ import annotations

import casadi as ca

from .geometry import Expr, effective_roll_stiffness, roll_arm, wheelbase


def compliance_factor_front(v) -> Expr:
    """e_f = 1 / (1 + c_f K_f) [-] (section 5)."""
    return 1 / (1 + v.compliance_steer_front * v.cornering_stiffness_front)


def compliance_factor_rear(v) -> Expr:
    """e_r = 1 / (1 + c_r K_r) [-] (section 5)."""
    return 1 / (1 + v.compliance_steer_rear * v.cornering_stiffness_rear)


def cornering_stiffness_front(v) -> Expr:
    """Effective front cornering stiffness e_f K_f per tyre [N/rad] (section 5)."""
    return compliance_factor_front(v) * v.cornering_stiffness_front


def cornering_stiffness_rear(v) -> Expr:
    """Effective rear cornering stiffness e_r K_r per tyre [N/rad] (section 5)."""
    return compliance_factor_rear(v) * v.cornering_stiffness_rear


def camber_stiffness_front(v) -> Expr:
    """Effective front camber stiffness e_f K_cf per tyre [N/rad] (section 5)."""
    return compliance_factor_front(v) * v.camber_stiffness_front


def camber_stiffness_rear(v) -> Expr:
    """Effective rear camber stiffness e_r K_cr per tyre [N/rad] (section 5)."""
    return compliance_factor_rear(v) * v.camber_stiffness_rear


def stability_factor(v) -> Expr:
    """A = -(m / (2 l^2)) (l_f K_f - l_r K_r) / (K_f K_r) [s^2/m^2] (chapter 3, section 6)."""
    kf, kr, l = cornering_stiffness_front(v), cornering_stiffness_rear(v), wheelbase(v)
    return -v.mass / (2 * l**2) * (v.cg_to_front_axle * kf - v.cg_to_rear_axle * kr) / (kf * kr)


def roll_coefficient_front(v, d) -> Expr:
    """B_f = m_S h_s [(K_cf/K_f) dgamma_f/dphi - dalpha_f/dphi] / (l_f K_phi') [s^2/m^2] (6.39-6.40)."""
    camber = camber_stiffness_front(v) / cornering_stiffness_front(v) * d.camber_rate_front
    return (
        v.sprung_mass
        * roll_arm(v, d)
        * (camber - d.roll_steer_front)
        / (v.cg_to_front_axle * effective_roll_stiffness(v, d))
    )


def roll_coefficient_rear(v, d) -> Expr:
    """B_r = m_S h_s [dalpha_r/dphi - (K_cr/K_r) dgamma_r/dphi] / (l_r K_phi') [s^2/m^2] (6.39-6.40)."""
    camber = camber_stiffness_rear(v) / cornering_stiffness_rear(v) * d.camber_rate_rear
    return (
        v.sprung_mass
        * roll_arm(v, d)
        * (d.roll_steer_rear - camber)
        / (v.cg_to_rear_axle * effective_roll_stiffness(v, d))
    )


def roll_stability_factor(v, d) -> Expr:
    """B = (l_f B_f + l_r B_r) / l [s^2/m^2] (6.44); B > 0 pushes toward understeer."""
    front = v.cg_to_front_axle * roll_coefficient_front(v, d)
    return (front + v.cg_to_rear_axle * roll_coefficient_rear(v, d)) / wheelbase(v)


def equivalent_stability_factor(v, d) -> Expr:
    """A' = A + B [s^2/m^2] (6.46)."""
    return stability_factor(v) + roll_stability_factor(v, d)


def understeer_gradient(v, d) -> Expr:
    """A' l [rad per m/s^2]: delta = l/R + A' l a_y (section 6, from 6.6')."""
    return equivalent_stability_factor(v, d) * wheelbase(v)


def yaw_rate_gain(v, d, speed) -> Expr:
    """Steady yaw-rate gain r/delta = (V/l) / (1 + A' V^2) [1/s] (6.45)."""
    return speed / wheelbase(v) / (1 + equivalent_stability_factor(v, d) * speed**2)


def equivalent_arm_front(v, d, speed) -> Expr:
    """l_f' = l_f (1 + B_f V^2) [m] (6.39)."""
    return v.cg_to_front_axle * (1 + roll_coefficient_front(v, d) * speed**2)


def equivalent_arm_rear(v, d, speed) -> Expr:
    """l_r' = l_r (1 + B_r V^2) [m] (6.40)."""
    return v.cg_to_rear_axle * (1 + roll_coefficient_rear(v, d) * speed**2)


def yaw_damping_coefficient(v, d, speed) -> Expr:
    """2D' = 2(K_f + K_r)/(m V) + 2(l_f l_f' K_f + l_r l_r' K_r)/(I V) [1/s] (6.48)."""
    kf, kr = cornering_stiffness_front(v), cornering_stiffness_rear(v)
    lf_eq, lr_eq = equivalent_arm_front(v, d, speed), equivalent_arm_rear(v, d, speed)
    return 2 * (kf + kr) / (v.mass * speed) + 2 * (v.cg_to_front_axle * lf_eq * kf + v.cg_to_rear_axle * lr_eq * kr) / (
        v.yaw_inertia * speed
    )


def natural_frequency_squared(v, d, speed) -> Expr:
    """P'^2 = 4 K_f K_r l (l_f' + l_r') / (m I V^2) - 2 (l_f K_f - l_r K_r) / I [1/s^2] (6.49).

    P'^2 <= 0 means the equivalent 2-DOF model has no oscillatory yaw mode (over-critical speed).
    """
    kf, kr, l = cornering_stiffness_front(v), cornering_stiffness_rear(v), wheelbase(v)
    arms = equivalent_arm_front(v, d, speed) + equivalent_arm_rear(v, d, speed)
    return (
        4 * kf * kr * l * arms / (v.mass * v.yaw_inertia * speed**2)
        - 2 * (v.cg_to_front_axle * kf - v.cg_to_rear_axle * kr) / v.yaw_inertia
    )


def natural_frequency(v, d, speed) -> Expr:
    """omega_n' = P' [rad/s] (6.50); NaN where P'^2 < 0."""
    return ca.sqrt(natural_frequency_squared(v, d, speed))


def damping_ratio(v, d, speed) -> Expr:
    """zeta' = D' / P' [-] (6.51)."""
    return yaw_damping_coefficient(v, d, speed) / (2 * natural_frequency(v, d, speed))


def characteristic_speed(v, d) -> Expr:
    """V_ch = sqrt(1 / A') [m/s] of an understeering car (A' > 0); NaN otherwise (section 6)."""
    return ca.sqrt(1 / equivalent_stability_factor(v, d))


def critical_speed(v, d) -> Expr:
    """V_c = sqrt(-1 / A') [m/s] of an oversteering car (A' < 0); NaN otherwise (section 6)."""
    return ca.sqrt(-1 / equivalent_stability_factor(v, d))
