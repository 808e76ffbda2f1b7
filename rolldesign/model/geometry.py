"""Roll geometry, steady roll and lateral load transfer (theory sections 2-4, 12.4).

Each function is one equation of the theory sheet, written for CasADi SX (it also runs on
floats). ``v`` carries the `Vehicle` fields and ``d`` the `Design` fields by name.
"""

from __future__ import annotations

from typing import Any

Expr = Any  # a CasADi SX expression or a float


def wheelbase(v) -> Expr:
    """l = l_f + l_r [m]."""
    return v.cg_to_front_axle + v.cg_to_rear_axle


def roll_stiffness_total(d) -> Expr:
    """K_phi = K_phi_f + K_phi_r [N m/rad] (section 1)."""
    return d.roll_stiffness_front + d.roll_stiffness_rear


def roll_stiffness_split(d) -> Expr:
    """lambda = K_phi_f / K_phi [-] (section 1)."""
    return d.roll_stiffness_front / roll_stiffness_total(d)


def roll_axis_height(v, d) -> Expr:
    """h_ra = (h_f l_r + h_r l_f) / l [m], roll-axis height under the CG (6.2.1)."""
    front, rear = d.roll_centre_height_front, d.roll_centre_height_rear
    return (front * v.cg_to_rear_axle + rear * v.cg_to_front_axle) / wheelbase(v)


def roll_arm(v, d) -> Expr:
    """h_s = h - h_ra [m], CG to roll axis (6.2.1)."""
    return v.cg_height - roll_axis_height(v, d)


def effective_roll_stiffness(v, d) -> Expr:
    """K_phi' = K_phi - m_S g h_s [N m/rad]; must be > 0 for static roll stability (6.2.1)."""
    return roll_stiffness_total(d) - v.sprung_mass * v.gravity * roll_arm(v, d)


def roll_gradient(v, d) -> Expr:
    """phi / a_y = m_S h_s / K_phi' [rad per m/s^2] (6.1, 6.36)."""
    return v.sprung_mass * roll_arm(v, d) / effective_roll_stiffness(v, d)


def roll_angle(v, d, lateral_acceleration) -> Expr:
    """phi = m_S a_y h_s / K_phi' [rad] (6.1)."""
    return roll_gradient(v, d) * lateral_acceleration


def unsprung_load_transfer_front(v) -> Expr:
    """m_uf h_uf / d_f [N per m/s^2], per tyre: the front unsprung mass's own load transfer (12.12)."""
    return v.unsprung_mass_front * v.unsprung_cg_height_front / v.track_front


def unsprung_load_transfer_rear(v) -> Expr:
    """m_ur h_ur / d_r [N per m/s^2], per tyre: the rear unsprung mass's own load transfer (12.13)."""
    return v.unsprung_mass_rear * v.unsprung_cg_height_rear / v.track_rear


def load_transfer_front(v, d) -> Expr:
    """Delta W_f / a_y = (m_S/d_f) [K_phi_f h_s / K_phi' + l_r h_f / l] + m_uf h_uf / d_f [N per m/s^2],
    per tyre (6.4, 12.12)."""
    elastic = d.roll_stiffness_front * roll_arm(v, d) / effective_roll_stiffness(v, d)
    geometric = v.cg_to_rear_axle * d.roll_centre_height_front / wheelbase(v)
    return v.sprung_mass / v.track_front * (elastic + geometric) + unsprung_load_transfer_front(v)


def load_transfer_rear(v, d) -> Expr:
    """Delta W_r / a_y = (m_S/d_r) [K_phi_r h_s / K_phi' + l_f h_r / l] + m_ur h_ur / d_r [N per m/s^2],
    per tyre (6.5, 12.13)."""
    elastic = d.roll_stiffness_rear * roll_arm(v, d) / effective_roll_stiffness(v, d)
    geometric = v.cg_to_front_axle * d.roll_centre_height_rear / wheelbase(v)
    return v.sprung_mass / v.track_rear * (elastic + geometric) + unsprung_load_transfer_rear(v)


def load_transfer_distribution_front(v, d) -> Expr:
    """Front share of the total lateral load transfer, Delta W_f / (Delta W_f + Delta W_r) [-] (section 4)."""
    front, rear = load_transfer_front(v, d), load_transfer_rear(v, d)
    return front / (front + rear)


def static_wheel_load_front(v) -> Expr:
    """Static load of one front tyre, m g l_r / (2 l) [N] (section 4)."""
    return v.mass * v.gravity * v.cg_to_rear_axle / (2 * wheelbase(v))


def static_wheel_load_rear(v) -> Expr:
    """Static load of one rear tyre, m g l_f / (2 l) [N] (section 4)."""
    return v.mass * v.gravity * v.cg_to_front_axle / (2 * wheelbase(v))


def wheel_lift_lateral_acceleration_front(v, d) -> Expr:
    """a_y at which the inner front tyre lifts: static load / (Delta W_f / a_y) [m/s^2] (section 4)."""
    return static_wheel_load_front(v) / load_transfer_front(v, d)


def wheel_lift_lateral_acceleration_rear(v, d) -> Expr:
    """a_y at which the inner rear tyre lifts: static load / (Delta W_r / a_y) [m/s^2] (section 4)."""
    return static_wheel_load_rear(v) / load_transfer_rear(v, d)
