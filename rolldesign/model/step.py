"""Exact step-steer response of the 3-DOF model in closed form, as differentiable SX (ISO 7401-style ideal step).

With the characteristic quartic factored as Q = q_y q_r (`modes`), an output whose transfer function is
N(s)/Q(s) (N a cubic: yaw rate and roll angle have no direct feed-through) splits into partial fractions
(alpha_i s + beta_i) / (s^2 + b_i s + c_i). Each gives a closed-form step response

    y_i(t) = (beta_i/c_i)(1 - E_c(t)) + (alpha_i - beta_i sigma_i/c_i) E_s(t),   sigma_i = b_i/2,

with E_c = e^(-sigma t) cos(kappa t), E_s = e^(-sigma t) sin(kappa t)/kappa, kappa^2 = c - sigma^2 (cosh and
sinh for a real pair, a series for kappa t -> 0), so the response is exact at any t (no integrator).
Peak and 90 % times are found on a time grid scaled by the slowest mode, then refined by Newton steps on
dy/dt = 0 and y = 0.9 y_ss (unrolled, SX). Definitions (also in docs/transient.md):

- response time: first t with y(t) = 0.9 y_ss;
- peak: the global maximum of y(t)/y_ss over t >= 0; overshoot = max(peak/y_ss - 1, 0), and the peak time
  is +inf when the response never exceeds its steady state (overshoot 0).
"""

from __future__ import annotations

import math

import casadi as ca

from .geometry import Expr
from .modes import max_real_part, memoised_by_identity, mode_factors, partial_fractions
from .three_dof import state_space_matrices

#: Grid points of the search for the peak and the 90 % crossing.
GRID_POINTS = 100
#: The grid ends at this many time constants of the slowest mode (capped at `MAX_TIME`).
TIME_CONSTANTS = 7.0
MAX_TIME = 30.0  # s
NEWTON_STEPS = 8
_SERIES = 1e-3  # |kappa^2| t^2 below which E_c, E_s use their series


def _modal(factor, t):
    """E_c(t), E_s(t) of s^2 + b s + c (any sign of c - b^2/4), and kappa^2."""
    b, c = factor
    sigma = b / 2
    k2 = c - sigma**2
    kappa = ca.sqrt(ca.fabs(k2))
    decay = ca.exp(-sigma * t)
    x = k2 * t**2
    series_c = decay * (1 - x / 2 + x**2 / 24 - x**3 / 720)
    series_s = decay * t * (1 - x / 6 + x**2 / 120 - x**3 / 5040)
    k = ca.fmax(kappa, 1e-300)
    grow, fall = ca.exp((kappa - sigma) * t), ca.exp(-(kappa + sigma) * t)
    real_c, real_s = (grow + fall) / 2, (grow - fall) / (2 * k)
    osc_c, osc_s = decay * ca.cos(kappa * t), decay * ca.sin(kappa * t) / k
    small = ca.fabs(x) < _SERIES
    e_c = ca.if_else(small, series_c, ca.if_else(k2 > 0, osc_c, real_c))
    e_s = ca.if_else(small, series_s, ca.if_else(k2 > 0, osc_s, real_s))
    return e_c, e_s, k2


def _term(alpha, beta, factor, basis):
    """(y, dy/dt, d2y/dt2) of the step response of (alpha s + beta)/(s^2 + b s + c) from `_modal` values."""
    b, c = factor
    sigma = b / 2
    e_c, e_s, k2 = basis
    y = beta / c * (1 - e_c) + (alpha - beta * sigma / c) * e_s
    dy = alpha * e_c + (beta - alpha * sigma) * e_s
    d2y = (beta - 2 * alpha * sigma) * e_c - (alpha * k2 + sigma * (beta - alpha * sigma)) * e_s
    return y, dy, d2y


class StepOutput:
    """Closed-form step response of one output (per unit steer) from its numerator cubic and the modes."""

    def __init__(self, numerator, yaw, roll):
        self.yaw, self.roll = yaw, roll
        self.alpha1, self.beta1, self.alpha2, self.beta2 = partial_fractions(numerator, yaw, roll)
        self.steady = self.beta1 / yaw[1] + self.beta2 / roll[1]

    def basis(self, t):
        """The modal functions of both factors at t (shared by every output with the same modes)."""
        return _modal(self.yaw, t), _modal(self.roll, t)

    def normalised(self, t, basis=None):
        """(y, y', y'') / y_ss at time t [s]."""
        yaw_basis, roll_basis = basis if basis is not None else self.basis(t)
        a = _term(self.alpha1, self.beta1, self.yaw, yaw_basis)
        b = _term(self.alpha2, self.beta2, self.roll, roll_basis)
        return tuple((x + y) / self.steady for x, y in zip(a, b))


def _slowest_decay(yaw, roll):
    """Smallest decay rate -Re(lambda) over the roots of both factors [1/s]."""
    return -ca.fmax(max_real_part(yaw), max_real_part(roll))


def time_grid(yaw, roll) -> tuple[list, Expr]:
    """Search grid t_1..t_N (uniform, ending at `TIME_CONSTANTS` slowest time constants) and its step."""
    end = ca.fmin(TIME_CONSTANTS / ca.fmax(_slowest_decay(yaw, roll), 1e-6), MAX_TIME)
    h = end / GRID_POINTS
    return [h * k for k in range(1, GRID_POINTS + 1)], h


def peak(output: StepOutput, grid, values, h) -> tuple[Expr, Expr]:
    """(peak time [s], overshoot [-]) of the global maximum of y/y_ss (see the module docstring).

    ``values`` are y/y_ss on ``grid``.
    """
    best_t, best_y = grid[0], values[0]
    for t, y in zip(grid[1:], values[1:]):
        better = y > best_y
        best_t, best_y = ca.if_else(better, t, best_t), ca.if_else(better, y, best_y)
    lo, hi = best_t - h, best_t + h
    t = best_t
    for _ in range(NEWTON_STEPS):
        _, dy, d2y = output.normalised(t)
        step = ca.if_else(d2y < 0, dy / d2y, -h / 4 * ca.sign(dy))  # climb when not concave
        t = ca.fmin(ca.fmax(t - step, lo), hi)
    y = output.normalised(t)[0]
    exceeds = y > 1
    return ca.if_else(exceeds, t, ca.inf), ca.fmax(y - 1, 0)


def crossing_time(output: StepOutput, grid, values, level: float) -> Expr:
    """First t at which y/y_ss reaches ``level`` (NaN if it does not on the grid); ``values`` = y/y_ss on grid."""
    found_lo, found_hi, found = ca.SX(0), ca.SX(0), ca.SX(0)
    previous_t, previous_y = 0.0, output.normalised(0.0)[0]
    for t, y in zip(grid, values):
        crosses = ca.logic_and(previous_y < level, y >= level)
        first = ca.logic_and(crosses, found == 0)
        found_lo, found_hi = ca.if_else(first, previous_t, found_lo), ca.if_else(first, t, found_hi)
        found = ca.if_else(first, 1, found)
        previous_t, previous_y = t, y
    y_lo, y_hi = output.normalised(found_lo)[0], output.normalised(found_hi)[0]
    t = found_lo + (level - y_lo) / (y_hi - y_lo) * (found_hi - found_lo)
    for _ in range(NEWTON_STEPS):
        y, dy, _ = output.normalised(t)
        t = ca.fmin(ca.fmax(t - (y - level) / dy, found_lo), found_hi)
    return ca.if_else(found == 1, t, math.nan)


def numerator(v, d, speed, row: int) -> tuple[Expr, Expr, Expr, Expr]:
    """(n3, n2, n1, n0) of C_row adj(sI - A) B for an output without feed-through."""
    _, B, C, _ = state_space_matrices(v, d, speed)
    adjugate = mode_factors(v, d, speed).adjugate
    return tuple(ca.mtimes(ca.mtimes(C[row, :], adjugate[k]), B) for k in range(4))


@memoised_by_identity
def step_metrics(v, d, speed) -> dict[str, Expr]:
    """Yaw-rate response time, peak time, overshoot and roll-angle overshoot (SX), memoised per (v, d, V)."""
    factors = mode_factors(v, d, speed)
    yaw_rate = StepOutput(numerator(v, d, speed, 0), factors.yaw, factors.roll)
    roll = StepOutput(numerator(v, d, speed, 2), factors.yaw, factors.roll)
    grid, h = time_grid(factors.yaw, factors.roll)
    bases = [yaw_rate.basis(t) for t in grid]
    yaw_values = [yaw_rate.normalised(t, basis)[0] for t, basis in zip(grid, bases)]
    roll_values = [roll.normalised(t, basis)[0] for t, basis in zip(grid, bases)]
    peak_time, overshoot = peak(yaw_rate, grid, yaw_values, h)
    _, roll_overshoot = peak(roll, grid, roll_values, h)
    return {
        "yaw_rate_response_time": crossing_time(yaw_rate, grid, yaw_values, 0.9),
        "yaw_rate_peak_time": peak_time,
        "yaw_rate_overshoot": overshoot,
        "roll_angle_overshoot": roll_overshoot,
    }
