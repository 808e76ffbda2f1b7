"""The hardware layer's equations (theory section 12): one function per equation.

Written for floats, numpy arrays and CasADi SX alike (plain arithmetic, no numpy ufuncs), so that
the optimiser can make hardware quantities NLP variables. Front-view points are ``(y, z)`` of the
axle's left wheel, y from the centreline, z above the ground; the tyre contact point is (d/2, 0).
"""

from __future__ import annotations

import math
from typing import Any

Expr = Any  # a float, numpy array or CasADi SX expression
Point = tuple[Expr, Expr]


def wheel_rate_of_spring(spring_rate: Expr, motion_ratio: Expr) -> Expr:
    """k_w = k_s i_s^2 [N/m]: a spring's rate at the wheel, i_s = spring travel per wheel travel (12.1)."""
    return spring_rate * motion_ratio**2


def anti_roll_bar_wheel_rate(torsional_rate: Expr, lever_arm: Expr, motion_ratio: Expr) -> Expr:
    """k_b = 2 k_theta i_b^2 / a^2 [N/m]: a U-bar's rate at each wheel in opposite wheel travel (12.2).

    ``torsional_rate`` k_theta [N m/rad] per radian of relative twist of the two ends, ``lever_arm`` a
    [m] the length of each lever, ``motion_ratio`` i_b the drop-link travel per wheel travel.
    """
    return 2 * torsional_rate * motion_ratio**2 / lever_arm**2


def suspension_roll_stiffness(wheel_rate: Expr, bar_wheel_rate: Expr, track: Expr) -> Expr:
    """K_phi_s = (k_w + k_b) d^2 / 2 [N m/rad], the springs' and bar's roll stiffness (12.3)."""
    return (wheel_rate + bar_wheel_rate) * track**2 / 2


def tyre_roll_stiffness(tyre_vertical_stiffness: Expr, track: Expr) -> Expr:
    """K_phi_t = k_t d^2 / 2 [N m/rad], the two tyres' vertical stiffness as a roll stiffness (12.4)."""
    return tyre_vertical_stiffness * track**2 / 2


def suspension_roll_share(suspension: Expr, tyres: Expr | None) -> Expr:
    """sigma = 1 / (1 + K_phi_s / K_phi_t) [-], the series factor of the springs and the tyres (12.5).

    The suspension's share of the body roll when its elastic moment is the axle's only roll moment;
    `suspension_share` (12.20) is the share when the tyres carry the whole load transfer. ``tyres``
    None: rigid tyres, sigma = 1.
    """
    return 1.0 if tyres is None else 1 / (1 + suspension / tyres)


def roll_stiffness(suspension: Expr, tyres: Expr | None) -> Expr:
    """K_phi = sigma K_phi_s [N m/rad], the suspension in series with the tyres (12.5)."""
    return suspension_roll_share(suspension, tyres) * suspension


def axle_roll_moment(
    sprung_mass: Expr, lever_share: Expr, roll_centre: Expr, unsprung_mass: Expr, unsprung_height: Expr
) -> Expr:
    """mu_i = m_S (l_o / l) h_i + m_u h_u [N m per m/s^2]: an axle's roll moment on its tyres per a_y
    besides its suspension's elastic moment (12.16); ``lever_share`` is l_r/l (front) or l_f/l (rear)."""
    return sprung_mass * lever_share * roll_centre + unsprung_mass * unsprung_height


def body_roll_gradient(
    sprung_mass: Expr,
    roll_arm: Expr,
    gravity: Expr,
    series_stiffness: tuple[Expr, Expr],
    series_share: tuple[Expr, Expr],
    moment: tuple[Expr, Expr],
) -> Expr:
    """G = [m_S h_s + sum (1 - sigma_i) mu_i] / (sum sigma_i K_phi_s,i - m_S g h_s) [rad per m/s^2] (12.19).

    The body's roll to the ground per a_y when each axle rolls on its tyres under its whole load
    transfer; ``series_stiffness`` (sigma_f K_phi_s,f, sigma_r K_phi_s,r) of (12.5), ``series_share``
    (sigma_f, sigma_r), ``moment`` (mu_f, mu_r) of (12.16).
    """
    extra = sum((1 - share) * mu for share, mu in zip(series_share, moment))
    return (sprung_mass * roll_arm + extra) / (sum(series_stiffness) - sprung_mass * gravity * roll_arm)


def suspension_share(series_share: Expr, moment: Expr, tyres: Expr, gradient: Expr) -> Expr:
    """s_i = phi_s,i / phi = sigma_i (1 - mu_i / (K_phi_t,i G)) [-]: the body roll's share taken by the
    axle's suspension when its tyres carry the whole load transfer (12.20); K_phi,i = s_i K_phi_s,i (12.21)."""
    return series_share * (1 - moment / (tyres * gradient))


def roll_centre_height(instant_centre_height: Expr, swing_arm_length: Expr, track: Expr) -> Expr:
    """h = h_ic (d/2) / L [m], the kinematic roll-centre height (12.6); L = inf gives 0."""
    return instant_centre_height * (track / 2) / swing_arm_length


def camber_rate(swing_arm_length: Expr, track: Expr, share: Expr = 1.0) -> Expr:
    """dgamma/dphi = 1 - s d / (2 L) [rad/rad], + = with the roll, s the suspension's share (12.7); L = inf gives 1."""
    return 1 - share * track / (2 * swing_arm_length)


def roll_steer(bump_steer: Expr, track: Expr, share: Expr = 1.0) -> Expr:
    """dalpha/dphi = s b d / 2 [rad/rad] from the toe curve, b + = toe-in in bump [rad/m] (12.11)."""
    return share * bump_steer * track / 2


def _cross(p: tuple[Expr, Expr], q: tuple[Expr, Expr]) -> Expr:
    """p x q = p_y q_z - p_z q_y (front-view points and directions as (y, z))."""
    return p[0] * q[1] - p[1] * q[0]


def intersection(point_1: Point, direction_1: Point, point_2: Point, direction_2: Point) -> tuple[Expr, Expr, Expr]:
    """Homogeneous (Y, Z, W) of the meeting point of two front-view lines (12.8); W = 0: parallel."""
    c1, c2 = _cross(direction_1, point_1), _cross(direction_2, point_2)
    return (
        direction_2[0] * c1 - direction_1[0] * c2,
        direction_2[1] * c1 - direction_1[1] * c2,
        _cross(direction_1, direction_2),
    )


def double_wishbone_centre(
    upper_inner: Point, upper_outer: Point, lower_inner: Point, lower_outer: Point
) -> tuple[Expr, Expr, Expr]:
    """Homogeneous instant centre of a double wishbone: where its two arm lines meet (12.8)."""
    upper = (upper_outer[0] - upper_inner[0], upper_outer[1] - upper_inner[1])
    lower = (lower_outer[0] - lower_inner[0], lower_outer[1] - lower_inner[1])
    return intersection(upper_inner, upper, lower_inner, lower)


def macpherson_centre(
    top_mount: Point, strut_point: Point, lower_inner: Point, lower_outer: Point
) -> tuple[Expr, Expr, Expr]:
    """Homogeneous instant centre of a MacPherson strut (section 12.2).

    The line through the top mount at right angles to the strut axis (top mount to ``strut_point``)
    meets the lower arm's line.
    """
    strut = (strut_point[0] - top_mount[0], strut_point[1] - top_mount[1])
    lower = (lower_outer[0] - lower_inner[0], lower_outer[1] - lower_inner[1])
    return intersection(top_mount, (-strut[1], strut[0]), lower_inner, lower)


def centre_denominator(centre: tuple[Expr, Expr, Expr], track: Expr) -> Expr:
    """N = W d/2 - Y of (12.10): zero when the instant centre is at the contact point."""
    y, _, w = centre
    return w * track / 2 - y


def roll_centre_height_of_centre(centre: tuple[Expr, Expr, Expr], track: Expr) -> Expr:
    """h = Z (d/2) / N [m] from a homogeneous instant centre (12.10)."""
    return centre[1] * (track / 2) / centre_denominator(centre, track)


def camber_rate_of_centre(centre: tuple[Expr, Expr, Expr], track: Expr, share: Expr = 1.0) -> Expr:
    """dgamma/dphi = 1 - s W (d/2) / N [rad/rad] from a homogeneous instant centre (12.10)."""
    return 1 - share * centre[2] * (track / 2) / centre_denominator(centre, track)


def swing_arm_of_centre(centre: tuple[float, float, float], track: float) -> tuple[float, float]:
    """(L, h_ic) [m] of a homogeneous instant centre (12.9), for reports (floats).

    Parallel arms (W = 0) give L = inf and h_ic = +-inf with the sign of the roll-centre height (0 for
    arms parallel to the ground): the limit in which h_ic / L stays the arms' slope.
    """
    y, z, w = (float(x) for x in centre)
    if w == 0:
        height = roll_centre_height_of_centre((y, z, w), track)
        return math.inf, (math.copysign(math.inf, height) if height else 0.0)
    return track / 2 - y / w, z / w


__all__ = [
    "wheel_rate_of_spring",
    "anti_roll_bar_wheel_rate",
    "suspension_roll_stiffness",
    "tyre_roll_stiffness",
    "suspension_roll_share",
    "roll_stiffness",
    "axle_roll_moment",
    "body_roll_gradient",
    "suspension_share",
    "roll_centre_height",
    "camber_rate",
    "roll_steer",
    "intersection",
    "double_wishbone_centre",
    "macpherson_centre",
    "centre_denominator",
    "roll_centre_height_of_centre",
    "camber_rate_of_centre",
    "swing_arm_of_centre",
]
