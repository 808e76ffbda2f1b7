"""Steady-state cornering at a lateral acceleration a_y with linear tyres (theory sections 3-5).

The axle forces follow from equilibrium (front m a_y l_r / l, rear m a_y l_f / l); each tyre's slip
angle is what its linear curve needs for that force, given its camber thrust; the steer angle closes
the geometry of 6.6'. Slip angles are the tyres' own (compliance steer is added separately), and
positive slip makes positive (leftward) force.
"""

from __future__ import annotations

from .geometry import (
    Expr,
    load_transfer_front,
    load_transfer_rear,
    roll_angle,
    static_wheel_load_front,
    static_wheel_load_rear,
    wheelbase,
)


def tyre_lateral_force_front(v, a_y) -> Expr:
    """Lateral force of one front tyre for equilibrium, m a_y l_r / (2 l) [N] (section 4)."""
    return v.mass * a_y * v.cg_to_rear_axle / (2 * wheelbase(v))


def tyre_lateral_force_rear(v, a_y) -> Expr:
    """Lateral force of one rear tyre for equilibrium, m a_y l_f / (2 l) [N] (section 4)."""
    return v.mass * a_y * v.cg_to_front_axle / (2 * wheelbase(v))


def camber_angle_front(v, d, a_y) -> Expr:
    """Front wheel camber to ground, (dgamma_f/dphi) phi [rad] (section 5)."""
    return d.camber_rate_front * roll_angle(v, d, a_y)


def camber_angle_rear(v, d, a_y) -> Expr:
    """Rear wheel camber to ground, (dgamma_r/dphi) phi [rad] (section 5)."""
    return d.camber_rate_rear * roll_angle(v, d, a_y)


def front_slip_angle(v, d, a_y) -> Expr:
    """Front tyre slip angle: K_f beta_f - K_cf gamma_f = tyre force [rad] (section 5)."""
    force = tyre_lateral_force_front(v, a_y) + v.camber_stiffness_front * camber_angle_front(v, d, a_y)
    return force / v.cornering_stiffness_front


def rear_slip_angle(v, d, a_y) -> Expr:
    """Rear tyre slip angle: K_r beta_r - K_cr gamma_r = tyre force [rad] (section 5)."""
    force = tyre_lateral_force_rear(v, a_y) + v.camber_stiffness_rear * camber_angle_rear(v, d, a_y)
    return force / v.cornering_stiffness_rear


def understeer_angle(v, d, a_y, beta_front=None, beta_rear=None) -> Expr:
    """delta - l/R = beta_f - beta_r - alpha_f + alpha_r + compliance steer [rad] (6.6'), independent of V.

    ``beta_front`` / ``beta_rear`` default to the linear-tyre slip angles; a nonlinear tyre model
    passes its own.
    """
    beta_front = front_slip_angle(v, d, a_y) if beta_front is None else beta_front
    beta_rear = rear_slip_angle(v, d, a_y) if beta_rear is None else beta_rear
    phi = roll_angle(v, d, a_y)
    compliance = v.compliance_steer_front * tyre_lateral_force_front(v, a_y) - (
        v.compliance_steer_rear * tyre_lateral_force_rear(v, a_y)
    )
    roll_steer = (d.roll_steer_rear - d.roll_steer_front) * phi
    return beta_front - beta_rear + roll_steer + compliance


def steer_angle(v, d, speed, a_y, beta_front=None, beta_rear=None) -> Expr:
    """Road-wheel steer delta = l/R + beta_f - beta_r - alpha_f + alpha_r + compliance steer [rad] (6.6').

    ``beta_front`` / ``beta_rear`` default to the linear-tyre slip angles; a nonlinear tyre model
    passes its own. l/R = l a_y / V^2 in steady state.
    """
    return wheelbase(v) * a_y / speed**2 + understeer_angle(v, d, a_y, beta_front, beta_rear)


def side_slip_angle(v, d, speed, a_y, beta_rear=None) -> Expr:
    """Body side slip beta at the roll-axis point P, from the rear-axle geometry [rad] (section 8).

    The rear tyre slip is alpha_r phi - beta + l_r r / V - c_r F_r with r = a_y / V.
    """
    beta_rear = rear_slip_angle(v, d, a_y) if beta_rear is None else beta_rear
    return (
        d.roll_steer_rear * roll_angle(v, d, a_y)
        + v.cg_to_rear_axle * a_y / speed**2
        - v.compliance_steer_rear * tyre_lateral_force_rear(v, a_y)
        - beta_rear
    )


def inner_wheel_load_front(v, d, a_y) -> Expr:
    """Load of the inner front tyre, static load - Delta W_f [N] (section 4)."""
    return static_wheel_load_front(v) - load_transfer_front(v, d) * a_y


def inner_wheel_load_rear(v, d, a_y) -> Expr:
    """Load of the inner rear tyre, static load - Delta W_r [N] (section 4)."""
    return static_wheel_load_rear(v) - load_transfer_rear(v, d) * a_y


def wheel_lift_margin_front(v, d, a_y) -> Expr:
    """Inner front tyre load as a share of its static load [-]: 1 = no transfer, 0 = lift (section 4)."""
    return inner_wheel_load_front(v, d, a_y) / static_wheel_load_front(v)


def wheel_lift_margin_rear(v, d, a_y) -> Expr:
    """Inner rear tyre load as a share of its static load [-]: 1 = no transfer, 0 = lift (section 4)."""
    return inner_wheel_load_rear(v, d, a_y) / static_wheel_load_rear(v)


def outer_wheel_load_front(v, d, a_y) -> Expr:
    """Load of the outer front tyre, static load + Delta W_f [N] (section 4)."""
    return static_wheel_load_front(v) + load_transfer_front(v, d) * a_y


def outer_wheel_load_rear(v, d, a_y) -> Expr:
    """Load of the outer rear tyre, static load + Delta W_r [N] (section 4)."""
    return static_wheel_load_rear(v) + load_transfer_rear(v, d) * a_y
