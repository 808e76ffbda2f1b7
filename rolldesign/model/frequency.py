"""Exact frequency response of the 3-DOF model as differentiable SX: yaw-rate bandwidth and phase lag.

G(jw) = N(jw) / Q(jw) with the numerator cubic of `step.numerator` and the characteristic quartic of
`modes`, both evaluated in closed form (no factorisation needed, so these metrics do not depend on which
mode is called yaw). Definitions (also in docs/transient.md):

- ``yaw_rate_bandwidth``: the lowest angular frequency w > 0 [rad/s] at which |G(jw)| = |G(0)| / sqrt(2)
  (-3 dB of the steady gain), found on a fixed logarithmic grid from 0.01 Hz to 100 Hz and refined by
  Newton steps in log w (unrolled, SX); NaN if the gain stays above -3 dB up to 100 Hz.
- ``yaw_rate_phase_lag_1hz``: -arg G(j 2 pi) [rad], the principal value in (-pi, pi].
"""

from __future__ import annotations

import math
from functools import cache

import casadi as ca
import numpy as np

from .geometry import Expr
from .modes import mode_factors
from .step import numerator

GRID = np.geomspace(0.01, 100.0, 81) * 2 * math.pi  # rad/s
NEWTON_STEPS = 8


def response(num, quartic, w):
    """(Re G, Im G) of N(jw)/Q(jw) for a numerator cubic (n3, n2, n1, n0) and the monic quartic."""
    n3, n2, n1, n0 = num
    a3, a2, a1, a0 = quartic
    nr, ni = n0 - n2 * w**2, n1 * w - n3 * w**3
    qr, qi = w**4 - a2 * w**2 + a0, a1 * w - a3 * w**3
    q2 = qr**2 + qi**2
    return (nr * qr + ni * qi) / q2, (ni * qr - nr * qi) / q2


@cache
def _half_power() -> ca.Function:
    """(num, quartic, log w) -> (|G|^2/|G(0)|^2 - 1/2, its derivative in log w)."""
    num, quartic, x = ca.SX.sym("num", 4), ca.SX.sym("quartic", 4), ca.SX.sym("x")
    re, im = response(ca.vertsplit(num), ca.vertsplit(quartic), ca.exp(x))
    h = (re**2 + im**2) / (num[3] / quartic[3]) ** 2 - 0.5
    return ca.Function("half_power", [num, quartic, x], [h, ca.jacobian(h, x)])


def bandwidth(num, quartic) -> Expr:
    """Lowest w [rad/s] with |G(jw)|^2 = |G(0)|^2 / 2 (see the module docstring)."""
    f = _half_power()
    num_v, quartic_v = ca.vertcat(*num), ca.vertcat(*quartic)
    logs = [math.log(w) for w in GRID]
    values = [f(num_v, quartic_v, x)[0] for x in logs]
    lo, hi, found = ca.SX(logs[0]), ca.SX(logs[1]), ca.SX(0)
    for k in range(1, len(logs)):
        first = ca.logic_and(ca.logic_and(values[k - 1] > 0, values[k] <= 0), found == 0)
        lo, hi = ca.if_else(first, logs[k - 1], lo), ca.if_else(first, logs[k], hi)
        found = ca.if_else(first, 1, found)
    h_lo, h_hi = f(num_v, quartic_v, lo)[0], f(num_v, quartic_v, hi)[0]
    x = lo + h_lo / (h_lo - h_hi) * (hi - lo)
    for _ in range(NEWTON_STEPS):
        h, dh = f(num_v, quartic_v, x)
        x = ca.fmin(ca.fmax(x - h / dh, lo), hi)
    return ca.if_else(found == 1, ca.exp(x), math.nan)


def phase_lag(num, quartic, w) -> Expr:
    """-arg G(jw) [rad], principal value."""
    re, im = response(num, quartic, w)
    return -ca.atan2(im, re)


def yaw_rate_bandwidth(v, d, speed) -> Expr:
    """-3 dB bandwidth of yaw rate per steer [rad/s]."""
    return bandwidth(numerator(v, d, speed, 0), mode_factors(v, d, speed).quartic)


def yaw_rate_phase_lag_1hz(v, d, speed) -> Expr:
    """Phase lag of yaw rate behind steer at 1 Hz [rad]."""
    return phase_lag(numerator(v, d, speed, 0), mode_factors(v, d, speed).quartic, 2 * math.pi)
