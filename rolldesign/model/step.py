"""Exact step-steer response of the 3-DOF model in closed form, as differentiable SX (ISO 7401-style ideal step).

With the characteristic quartic factored as Q = q_y q_r (`modes`), an output whose transfer function is
N(s)/Q(s) (N a cubic: yaw rate and roll angle have no direct feed-through) splits into partial fractions
(alpha_i s + beta_i) / (s^2 + b_i s + c_i). Each gives a closed-form step response

    y_i(t) = (beta_i/c_i)(1 - E_c(t)) + (alpha_i - beta_i sigma_i/c_i) E_s(t),   sigma_i = b_i/2,     (T1)

with E_c = e^(-sigma t) cos(kappa t), E_s = e^(-sigma t) sin(kappa t)/kappa, kappa^2 = c - sigma^2 (cosh and
sinh for a real pair, a series for kappa t -> 0), so the response is exact at any t (no integrator).
Definitions (also in docs/transient.md):

- response time: first t with y(t) = 0.9 y_ss;
- peak: the global maximum of y(t)/y_ss over t > 0; overshoot = max(peak/y_ss - 1, 0), and the peak time
  is +inf when the response never exceeds its steady state (overshoot 0: the supremum, y_ss, is reached
  only as t -> inf).

**Global peak, proven (T2-T4).** Normalised, y/y_ss - 1 = sum_i [-A_i E_c,i(t) + B_i E_s,i(t)] with
A_i = beta_i/(c_i y_ss), B_i = (alpha_i - beta_i sigma_i/c_i)/y_ss. For t >= T, with rho_i < 0 the largest
real part of the roots of factor i, |E_c| <= e^(rho t) and |E_s| <= e^(rho t) min(t, 1/|kappa|), so

    sup_{t >= T} |y/y_ss - 1| <= S(T) = sum_i e^(rho_i T) (|A_i| + |B_i| min(1/|kappa_i|, max(T, 1/|rho_i|)))  (T2)

(sup_{t >= T} t e^(rho (t - T)) = max(T, 1/|rho|) up to a factor <= 1). The search runs over
`TIME_CONSTANTS` slowest time constants (two grids: the first `EARLY_PERIODS` periods of the fastest
oscillation, then the rest; best value p_1 found there), then on a third grid up to the
tail time T* with S(T*) <= eps = max(p_1 - 1, `PEAK_TOLERANCE`) for every output (T3, by the fixed point
T <- max_i ln(2 C_i(T)/eps)/|rho_i|, C_i the bracket of T2, which only grows with T). After T* no value
exceeds p_1 (or 1 + `PEAK_TOLERANCE`), so the best of both grids, refined by Newton steps on dy/dt = 0, is
the global maximum (T4), to within `PEAK_TOLERANCE` of the steady state when the overshoot is smaller.
When the bound cannot be met by `TAIL_MAX_TIME` (a car within a hair of its critical speed) the peak
metrics are NaN (flag ``step_peaks_proven``). The grids only choose the Newton start, so the
derivatives are those of the exact stationary point.

**Grid values by the addition theorem (T5).** E_c and E_s of one factor solve the same linear ODE, so on
a uniform grid t_k = t_0 + k h they advance by one 2x2 product (cos/cosh of a sum, any sign of kappa^2):

    E_c(t + h) = E_c(h) E_c(t) - kappa^2 E_s(h) E_s(t),   E_s(t + h) = E_s(h) E_c(t) + E_c(h) E_s(t)     (T5)

from the exact values at t_0 and h: four products a point instead of three exponentials, a sine and a
cosine (the step graph had ~3,300 transcendental calls, ~2/3 of its bulk time). The recurrence's
rounding grows like k eps (a few 1e-14 over a grid), far below `PEAK_TOLERANCE`; the Newton steps and
the reported values use the exact closed form.
"""

from __future__ import annotations

import math

import casadi as ca

from .geometry import Expr
from .modes import max_real_part, memoised_by_identity, mode_factors, partial_fractions
from .three_dof import state_space_matrices

#: Grid points of each of the two first search grids (peak and 90 % crossing), and of the tail grid.
GRID_POINTS = 100
#: The first grid covers this many periods of the fastest oscillation (10 points a period).
EARLY_PERIODS = 10.0
TAIL_GRID_POINTS = 100
#: The first grid ends at this many time constants of the slowest mode (capped at `MAX_TIME`).
TIME_CONSTANTS = 7.0
MAX_TIME = 30.0  # s
#: The tail grid ends where the bound T2 proves the peak, at most at `TAIL_MAX_TIME`.
TAIL_MAX_TIME = 300.0  # s
#: Overshoots (in units of the steady state) below this may be missed (the tail bound stops there).
PEAK_TOLERANCE = 1e-6
#: Fixed-point iterations of the tail time (T3).
TAIL_ITERATIONS = 8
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
    small = ca.fabs(x) < _SERIES
    # each branch sees kappa only where it is taken (else 0, and 1 as a divisor): SX's if_else passes the
    # other branches into the derivatives (0 * inf = NaN), and exp((kappa - sigma) t) of a lightly damped
    # oscillatory pair overflows at the tail's long times
    real_kappa = ca.if_else(k2 < 0, kappa, 0)
    k = ca.if_else(small, 1, kappa)
    grow, fall = ca.exp((real_kappa - sigma) * t), ca.exp(-(real_kappa + sigma) * t)
    real_c, real_s = (grow + fall) / 2, (grow - fall) / (2 * k)
    osc_c, osc_s = decay * ca.cos(kappa * t), decay * ca.sin(kappa * t) / k
    e_c = ca.if_else(small, series_c, ca.if_else(k2 > 0, osc_c, real_c))
    e_s = ca.if_else(small, series_s, ca.if_else(k2 > 0, osc_s, real_s))
    return e_c, e_s, k2


def grid_basis(factor, start, h, points: int) -> list[tuple]:
    """`_modal` values (E_c, E_s, kappa^2) at start + k h, k = 1..points, by the addition theorem T5 from
    the exact values at ``start`` (the number 0.0: E_c = 1, E_s = 0) and at ``h``."""
    step_c, step_s, k2 = _modal(factor, h)
    cross = k2 * step_s
    e_c, e_s = (1.0, 0.0) if isinstance(start, float) and start == 0.0 else _modal(factor, start)[:2]
    values = []
    for _ in range(points):
        e_c, e_s = step_c * e_c - cross * e_s, step_s * e_c + step_c * e_s
        values.append((e_c, e_s, k2))
    return values


def _coefficients(alpha, beta, factor):
    """(beta/c, alpha - beta sigma/c): y = beta/c (1 - E_c) + (alpha - beta sigma/c) E_s of T1."""
    b, c = factor
    return beta / c, alpha - beta * (b / 2) / c


def _term(alpha, beta, factor, basis):
    """(y, dy/dt, d2y/dt2) of the step response of (alpha s + beta)/(s^2 + b s + c) from `_modal` values (T1)."""
    sigma = factor[0] / 2
    e_c, e_s, k2 = basis
    p, q = _coefficients(alpha, beta, factor)
    y = p * (1 - e_c) + q * e_s
    dy = alpha * e_c + (beta - alpha * sigma) * e_s
    d2y = (beta - 2 * alpha * sigma) * e_c - (alpha * k2 + sigma * (beta - alpha * sigma)) * e_s
    return y, dy, d2y


class StepOutput:
    """Closed-form step response of one output (per unit steer) from its partial fractions and the modes."""

    def __init__(self, fractions, yaw, roll):
        self.yaw, self.roll = yaw, roll
        self.alpha1, self.beta1, self.alpha2, self.beta2 = fractions
        self.steady = self.beta1 / yaw[1] + self.beta2 / roll[1]

    @classmethod
    def of(cls, numerator, yaw, roll) -> StepOutput:
        """The output with transfer function N(s) / (q_y q_r), N = (n3, n2, n1, n0)."""
        return cls(partial_fractions(numerator, yaw, roll), yaw, roll)

    def basis(self, t):
        """The modal functions of both factors at t (shared by every output with the same modes)."""
        return _modal(self.yaw, t), _modal(self.roll, t)

    def grid_bases(self, start, h, points: int) -> list[tuple]:
        """`basis` at start + k h, k = 1..points (T5: `grid_basis`)."""
        return list(zip(grid_basis(self.yaw, start, h, points), grid_basis(self.roll, start, h, points)))

    def grid_values(self, bases) -> list:
        """y / y_ss at the grid points of `grid_bases` (the value alone, the same operations as `normalised`
        with the coefficients formed once: a fraction of the symbolic work of ~400 `normalised` calls)."""
        p1, q1 = _coefficients(self.alpha1, self.beta1, self.yaw)
        p2, q2 = _coefficients(self.alpha2, self.beta2, self.roll)
        return [
            (p1 * (1 - yaw[0]) + q1 * yaw[1] + (p2 * (1 - roll[0]) + q2 * roll[1])) / self.steady for yaw, roll in bases
        ]

    def normalised(self, t, basis=None):
        """(y, y', y'') / y_ss at time t [s]."""
        yaw_basis, roll_basis = basis if basis is not None else self.basis(t)
        a = _term(self.alpha1, self.beta1, self.yaw, yaw_basis)
        b = _term(self.alpha2, self.beta2, self.roll, roll_basis)
        return tuple((x + y) / self.steady for x, y in zip(a, b))

    def tail_terms(self):
        """Per mode (|A_i|, |B_i|, 1/|kappa_i|, |rho_i|) of the tail bound T2."""
        terms = []
        for alpha, beta, factor in ((self.alpha1, self.beta1, self.yaw), (self.alpha2, self.beta2, self.roll)):
            b, c = factor
            kappa = ca.sqrt(ca.fabs(c - b**2 / 4))
            rate = ca.fmax(-max_real_part(factor), 1e-12)
            a_i = ca.fabs(beta / (c * self.steady))
            b_i = ca.fabs((alpha - beta * b / (2 * c)) / self.steady)
            terms.append((a_i, b_i, 1 / ca.fmax(kappa, 1e-300), rate))
        return terms

    def tail_bound(self, T) -> Expr:
        """S(T) of T2: sup over t >= T of |y(t)/y_ss - 1| is at most this."""
        return sum(ca.exp(-term[3] * T) * _bracket(term, T) for term in self.tail_terms())


def _bracket(term, T):
    """C_i(T) = |A_i| + |B_i| min(1/|kappa_i|, max(T, 1/|rho_i|)) of T2 (nondecreasing in T)."""
    a_i, b_i, inverse_kappa, rate = term
    return a_i + b_i * ca.fmin(inverse_kappa, ca.fmax(T, 1 / rate))


def _slowest_decay(yaw, roll):
    """Smallest decay rate -Re(lambda) over the roots of both factors [1/s]."""
    return -ca.fmax(max_real_part(yaw), max_real_part(roll))


def time_grid(yaw, roll) -> tuple[list, Expr]:
    """First search grid t_1..t_N (uniform, ending at `TIME_CONSTANTS` slowest time constants) and its step."""
    end = ca.fmin(TIME_CONSTANTS / ca.fmax(_slowest_decay(yaw, roll), 1e-6), MAX_TIME)
    h = end / GRID_POINTS
    return [h * k for k in range(1, GRID_POINTS + 1)], h


def _damped_frequency(factor) -> Expr:
    """kappa = sqrt(c - b^2/4) of s^2 + b s + c, 0 for a real pair [rad/s]; its derivative is 0 there, not
    the 0 * inf = NaN of sqrt(fmax(., 0)) at 0 (SX passes both branches of an if_else into derivatives)."""
    b, c = factor
    disc = c - b**2 / 4
    oscillates = disc > 0
    return ca.if_else(oscillates, ca.sqrt(ca.if_else(oscillates, disc, 1)), 0)


def _shortest_period(yaw, roll) -> Expr:
    """2 pi / (largest damped frequency kappa of the two factors) [s] (inf for two real pairs)."""
    kappa = [_damped_frequency(factor) for factor in (yaw, roll)]
    return 2 * math.pi / ca.fmax(ca.fmax(kappa[0], kappa[1]), 1e-12)


def search_grids(yaw, roll) -> list[tuple[list, Expr, Expr | float]]:
    """The first search window split in two uniform grids [(times, step, start)], times = start + k step,
    k = 1..`GRID_POINTS`: over the first `EARLY_PERIODS` periods of the fastest oscillation (at least 10
    points a period, so the first and largest swing of a lightly damped mode is not stepped over), then
    to the window's end."""
    window, _ = time_grid(yaw, roll)
    end = window[-1]
    early = ca.fmin(EARLY_PERIODS * _shortest_period(yaw, roll), end)
    h1, h2 = early / GRID_POINTS, (end - early) / GRID_POINTS
    return [
        ([h1 * k for k in range(1, GRID_POINTS + 1)], h1, 0.0),
        ([early + h2 * k for k in range(1, GRID_POINTS + 1)], h2, early),
    ]


def tail_time(outputs, margins, start) -> Expr:
    """T* >= start with S(T*) <= margin for every output (T3; capped at `TAIL_MAX_TIME`)."""
    needs = [(term, margin) for output, margin in zip(outputs, margins) for term in output.tail_terms()]
    T = start
    for _ in range(TAIL_ITERATIONS):
        required = start
        for term, margin in needs:
            rate = term[3]
            ratio = 2 * _bracket(term, T) / margin  # each of the two modes at most margin / 2
            required = ca.fmax(required, ca.log(ca.fmax(ratio, 1)) / rate)
        T = ca.fmin(required, TAIL_MAX_TIME)
    return T


#: Newton starts are rounded down to this step [s] (`frozen_start`).
START_RESOLUTION = 2.0**-40


def frozen_start(t) -> Expr:
    """A Newton start t rounded down to `START_RESOLUTION` (~1e-12 s) by floor, whose derivative is 0.

    Where the search grids put the start only chooses the root Newton converges to; the root's derivative
    is the implicit one, which the Newton steps from a constant start reach at convergence (T4). A start
    that carries its own derivative (through the grid step, the tail time T* and the selection over ~400
    grid points) adds nothing at convergence but a derivative graph several times the size of the
    metric's (the optimiser's Hessian).
    """
    return ca.floor(t / START_RESOLUTION) * START_RESOLUTION


def best_on(grid, values, h):
    """(t, y, h) of the largest value on a grid (the first one of equal values)."""
    best_t, best_y = grid[0], values[0]
    for t, y in zip(grid[1:], values[1:]):
        better = y > best_y
        best_t, best_y = ca.if_else(better, t, best_t), ca.if_else(better, y, best_y)
    return best_t, best_y, h


def refine_peak(output: StepOutput, best, proven) -> tuple[Expr, Expr]:
    """(peak time [s], overshoot [-]) from the best grid point (t, y, h): safeguarded Newton on dy/dt = 0
    within t +- h (T4); NaN where the tail bound is not ``proven``."""
    best_t, h = frozen_start(best[0]), frozen_start(best[2])
    lo, hi = best_t - h, best_t + h
    t = best_t
    for _ in range(NEWTON_STEPS):
        _, dy, d2y = output.normalised(t)
        concave = d2y < 0
        # the quotient's denominator is -1 where the branch is not taken: SX's if_else passes a NaN of
        # the other branch into the derivatives (0 * NaN), and a monotone tail has dy = d2y = 0 exactly
        step = ca.if_else(concave, dy / ca.if_else(concave, d2y, -1), -h / 4 * ca.sign(dy))  # climb if not concave
        t = ca.fmin(ca.fmax(t - step, lo), hi)
    y = output.normalised(t)[0]
    peak_time = ca.if_else(y > 1, t, ca.inf)
    # if_else, not fmax(y - 1, 0): without overshoot its derivative is exactly 0 (fmax's would be 0 times
    # dy/dz, NaN where the refined peak time sits on a monotone response's flat end)
    overshoot = ca.if_else(y > 1, y - 1, 0)
    return ca.if_else(proven, peak_time, math.nan), ca.if_else(proven, overshoot, math.nan)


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
    found_lo, found_hi = frozen_start(found_lo), frozen_start(found_hi)
    y_lo, y_hi = output.normalised(found_lo)[0], output.normalised(found_hi)[0]
    rise = y_hi - y_lo  # > 0 where found; the guards below keep 0/0 (not found) out of the derivatives
    t = frozen_start(found_lo + (level - y_lo) / ca.if_else(found == 1, rise, 1) * (found_hi - found_lo))
    for _ in range(NEWTON_STEPS):
        y, dy, _ = output.normalised(t)
        t = ca.fmin(ca.fmax(t - (y - level) / ca.if_else(dy != 0, dy, 1), found_lo), found_hi)
    return ca.if_else(found == 1, t, math.nan)


def numerator(v, d, speed, row: int) -> tuple[Expr, Expr, Expr, Expr]:
    """(n3, n2, n1, n0) of C_row adj(sI - A) B for an output without feed-through."""
    _, B, C, _ = state_space_matrices(v, d, speed)
    adjugate = mode_factors(v, d, speed).adjugate
    return tuple(ca.mtimes(ca.mtimes(C[row, :], adjugate[k]), B) for k in range(4))


def global_peaks(outputs: list[StepOutput]) -> tuple[list[tuple[Expr, Expr]], Expr, tuple]:
    """Proven global peaks of outputs sharing the same modes (T2-T4).

    Returns
    -------
    (peaks, proven, grids)
        ``peaks[k]`` = (peak time [s], overshoot [-]) of ``outputs[k]``; ``proven`` 1 where the tail
        bound holds for every output (else the peaks are NaN); ``grids`` = (times, values per output) of
        both search grids, in time order (for the 90 % crossing).
    """
    yaw, roll = outputs[0].yaw, outputs[0].roll
    segments = search_grids(yaw, roll)
    values = [[] for _ in outputs]  # per output, one list of values per segment

    def search(grid, h, start):
        bases = outputs[0].grid_bases(start, h, len(grid))  # (T5)
        for k, o in enumerate(outputs):
            values[k].append(o.grid_values(bases))

    for segment in segments:
        search(*segment)
    first = [_best(segments, v) for v in values]
    # p_1 re-evaluated in closed form at the best grid time, not taken from the grid: the grid values then
    # reach the result only through comparisons (derivative 0), so the derivatives (and the optimiser's
    # Hessian) skip the ~400 grid points (T5 note)
    margins = [ca.fmax(output.normalised(best[0])[0] - 1, PEAK_TOLERANCE) for output, best in zip(outputs, first)]
    start = segments[-1][0][-1]
    end = tail_time(outputs, margins, start)
    tail_h = (end - start) / TAIL_GRID_POINTS
    segments.append(([start + tail_h * k for k in range(1, TAIL_GRID_POINTS + 1)], tail_h, start))
    search(*segments[-1])
    proven = ca.SX(1)
    for output, margin in zip(outputs, margins):
        proven = ca.logic_and(proven, output.tail_bound(end) <= margin * (1 + 1e-9))
    peaks = [refine_peak(output, _best(segments, v), proven) for output, v in zip(outputs, values)]
    times = [t for grid, _, _ in segments for t in grid]
    return peaks, proven, (times, [[y for segment in v for y in segment] for v in values])


def _best(segments, values) -> tuple[Expr, Expr, Expr]:
    """(t, y, h) of the largest value over grid segments (times, step h, start)."""
    best = None
    for (grid, h, _), v in zip(segments, values):
        found = best_on(grid, v, h)
        if best is None:
            best = found
        else:
            better = found[1] > best[1]
            best = tuple(ca.if_else(better, x, y) for x, y in zip(found, best))
    return best


@memoised_by_identity
def step_metrics(v, d, speed) -> dict[str, Expr]:
    """Yaw-rate response time, peak time, overshoot and roll-angle overshoot (SX), memoised per (v, d, V)."""
    factors = mode_factors(v, d, speed)
    yaw_rate = StepOutput.of(numerator(v, d, speed, 0), factors.yaw, factors.roll)
    roll = StepOutput.of(numerator(v, d, speed, 2), factors.yaw, factors.roll)
    ((peak_time, overshoot), (_, roll_overshoot)), _, (times, (yaw_values, _)) = global_peaks([yaw_rate, roll])
    return {
        "yaw_rate_response_time": crossing_time(yaw_rate, times, yaw_values, 0.9),
        "yaw_rate_peak_time": peak_time,
        "yaw_rate_overshoot": overshoot,
        "roll_angle_overshoot": roll_overshoot,
    }
