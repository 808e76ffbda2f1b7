"""Yaw and roll modes of the 3-DOF model as exact, differentiable CasADi SX expressions (section 8).

CasADi has no symbolic eigenvalue routine, so the modes are computed as follows (all SX, no branching
in Python on symbolic values):

1. **Characteristic quartic.** det(sI - A) = s^4 + a3 s^3 + a2 s^2 + a1 s + a0 of A = M^-1 F by the
   Faddeev-LeVerrier recursion, which also gives adj(sI - A) (used for numerators and participation).
2. **Continuation from the uncoupled car.** A coupling c in [0, 1] scales the inertial roll-yaw terms
   m_S h_s and I_xz (`three_dof.matrices`); along the path I_phi is lowered by (1 - c^2) [(m_S h_s)^2/m +
   I_xz^2/I] so that the reduced roll inertia, and so det M, stay the model's. At c = 0 the system is
   block-triangular and factors exactly into the chapter-3 yaw quadratic and a roll quadratic; at c = 1
   it is the model. On this path the quartic's coefficients are exactly quadratic in c, so they are
   interpolated from three LeVerrier evaluations (c = 0, 1/2, 1).
3. **Bairstow-Newton.** The yaw factor s^2 + b s + c is followed along `CONTINUATION_STEPS` values of c
   with `NEWTON_STEPS` Newton steps on the division remainder each, then `FINAL_NEWTON_STEPS` at c = 1.
   Two fallback candidates (Newton from the equivalent 2-DOF yaw quadratic s^2 + 2D' s + P'^2 and from
   the reduced roll quadratic) are run too; the candidate with the smallest remainder is kept.
4. **Labelling.** The factor whose two eigenvalues carry the larger participation of side slip and yaw
   rate is the yaw mode. The participation of states (beta, r) summed over the roots of a factor q1 is
   the s-coefficient alpha_1 of the partial fraction (adj_00 + adj_11)(s) / Q(s) = (alpha_1 s + beta_1)/q1
   + ..., a smooth real function of the factors, so no complex arithmetic is needed.

5. **Crossings (M1).** Where the yaw and roll frequencies cross, the two modes mix and exchange character
   (mode veering: the sedan near 72 km/h), and the label "yaw" passes from one factor to the other where
   the yaw participation share s of a factor crosses 1/2. So that no metric jumps there, the yaw and roll
   natural frequencies and damping ratios are, within `CROSSING_BAND` of s = 1/2, participation-weighted
   blends of the two factors' values:

       m_yaw = w m(q_yaw) + (1 - w) m(q_roll),   m_roll = w m(q_roll) + (1 - w) m(q_yaw),
       w = 1/2 + (15 x - 10 x^3 + 3 x^5)/16,   x = min((s - 1/2)/CROSSING_BAND, 1)                (M1)

   (s >= 1/2 is the share of the factor labelled yaw; w is C2 and equals 1 at the band's edge, so outside
   the band the metrics are the modes' own; at s = 1/2 both labels give the mean, so the metrics are
   continuous through the swap). `evaluate` flags ``modes_distinct`` = 0 inside the band, and where the
   modes cannot be told apart at all: when all four eigenvalues are real (both modes over-damped, the
   pairing is ambiguous) or the share exceeds `MAX_PARTICIPATION` (a root of one factor close to a root
   of the other: two real roots of different modes can merge into a complex pair there, so the factors
   exchange roots and their metrics jump; the share grows without bound at such a collision).

A quadratic s^2 + b s + c gives omega_n = sqrt(c) and zeta = b / (2 sqrt(c)) whether its roots are
complex (zeta < 1) or real (zeta >= 1). `ModeFactors.residual` (dimensionless remainder of the
division, ~1e-16 when converged) and `yaw_participation` let numeric callers check the result;
`rolldesign.transient` does, and refuses to report numbers that did not converge.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from types import SimpleNamespace

import casadi as ca

from ..params import Vehicle
from .geometry import Expr
from .handling import natural_frequency_squared, yaw_damping_coefficient
from .symbols import symbols
from .three_dof import inertial_coupling, matrices

#: Coupling steps of the continuation from the uncoupled system (c = 1/K, ..., 1).
CONTINUATION_STEPS = 24
#: Newton steps after each continuation step.
NEWTON_STEPS = 3
#: Newton steps at full coupling (also for each fallback candidate).
FINAL_NEWTON_STEPS = 12
#: Dimensionless remainder above which a factorisation counts as not converged.
RESIDUAL_TOLERANCE = 1e-9
#: Half-width in yaw participation share around 1/2 where the yaw and roll mode metrics are blended (M1).
CROSSING_BAND = 0.25
#: Yaw participation share above which a root of one mode is close to a root of the other (the share grows
#: without bound at such a collision, where the two factors may exchange roots): ``modes_distinct`` = 0.
MAX_PARTICIPATION = 2.0


@dataclass(frozen=True)
class ModeFactors:
    """The characteristic quartic and its yaw and roll quadratic factors (SX or floats).

    Attributes
    ----------
    quartic
        (a3, a2, a1, a0) of s^4 + a3 s^3 + a2 s^2 + a1 s + a0 = det(sI - A).
    yaw, roll
        (b, c) of the factors s^2 + b s + c [1/s, 1/s^2].
    residual
        Dimensionless remainder of quartic / yaw factor (0 for an exact factorisation).
    yaw_participation
        Participation of (side slip, yaw rate) summed over the yaw factor's two eigenvalues, / 2
        (1 = pure yaw mode, 0.5 = fully mixed; the roll factor's is 1 minus it).
    adjugate
        [N_0 .. N_3] with adj(sI - A) = sum_k N_k s^(3-k), for transfer-function numerators.
    """

    quartic: tuple[Expr, Expr, Expr, Expr]
    yaw: tuple[Expr, Expr]
    roll: tuple[Expr, Expr]
    residual: Expr
    yaw_participation: Expr
    adjugate: tuple


def characteristic_polynomial(A) -> tuple[list[Expr], list[ca.SX]]:
    """Faddeev-LeVerrier: det(sI - A) = s^n + c_1 s^(n-1) + ... + c_n and adj(sI - A).

    Returns
    -------
    (coefficients, adjugate_terms)
        ``[c_1, ..., c_n]`` and ``[N_0, ..., N_(n-1)]`` with adj(sI - A) = sum_k N_k s^(n-1-k), N_0 = I.
    """
    A = ca.SX(A)
    n = A.shape[0]
    eye = ca.SX.eye(n)
    terms, coefficients = [eye], []
    for k in range(1, n + 1):
        product = ca.mtimes(A, terms[-1])
        c = -ca.trace(product) / k
        coefficients.append(c)
        if k < n:
            terms.append(product + c * eye)
    return coefficients, terms


def divide(quartic, b, c):
    """Quotient s^2 + e s + f and remainder R1 s + R0 of the quartic divided by s^2 + b s + c."""
    a3, a2, a1, a0 = quartic
    e = a3 - b
    f = a2 - c - b * e
    return e, f, a1 - b * f - c * e, a0 - c * f


def newton_step(quartic, b, c):
    """One Bairstow (Newton) step on (b, c) driving the remainder of the division to zero."""
    e, f, r1, r0 = divide(quartic, b, c)
    # derivatives of (e, f, R1, R0) with respect to (b, c): e_b = -1, f_b = b - e, f_c = -1
    j11 = -f - b * (b - e) + c
    j12 = b - e
    j21 = -c * (b - e)
    j22 = c - f
    det = j11 * j22 - j12 * j21
    return b - (j22 * r1 - j12 * r0) / det, c - (j11 * r0 - j21 * r1) / det


def scaled_residual(quartic, b, c) -> Expr:
    """|R1| / (|a1| + |b f| + |c e|) + |R0| / (|a0| + |c f|): remainder relative to the terms it balances."""
    a3, a2, a1, a0 = quartic
    e, f, r1, r0 = divide(quartic, b, c)
    return ca.fabs(r1) / (ca.fabs(a1) + ca.fabs(b * f) + ca.fabs(c * e)) + ca.fabs(r0) / (ca.fabs(a0) + ca.fabs(c * f))


def partial_fractions(numerator, first, second):
    """(alpha1, beta1, alpha2, beta2) with N(s)/(q1 q2) = (alpha1 s + beta1)/q1 + (alpha2 s + beta2)/q2.

    ``numerator = (n3, n2, n1, n0)`` of a cubic; ``first``, ``second`` = (b, c) of coprime quadratics.
    Solved in closed form in the ring R[s]/(q): the determinant is the resultant of q1 and q2.
    """

    def residue(q, other):
        b, c = q
        n3, n2, n1, n0 = numerator
        p = n3 * (b**2 - c) - n2 * b + n1  # N mod q = p s + r
        r = n3 * b * c - n2 * c + n0
        u, w = other[0] - b, other[1] - c  # other mod q = u s + w
        det = (w - u * b) * w + u**2 * c
        return (p * w - u * r) / det, ((w - u * b) * r + u * c * p) / det

    alpha1, beta1 = residue(first, second)
    alpha2, beta2 = residue(second, first)
    return alpha1, beta1, alpha2, beta2


def _path_vehicle(v, d, coupling):
    """The vehicle on the continuation path: I_phi lowered so that I_phi - (m_S h_s)^2/m - I_xz^2/I is kept."""
    fields = {name: getattr(v, name) for name in Vehicle.field_names()}
    fields["roll_inertia"] = v.roll_inertia - (1 - coupling**2) * inertial_coupling(v, d)
    return SimpleNamespace(**fields)


def _state_matrix(v, d, speed, coupling):
    M, F, _ = matrices(_path_vehicle(v, d, coupling), d, speed, coupling)
    return ca.solve(M, F)


def _quartic_on_path(nodes, coupling):
    """Quadratic (exact) interpolation in c of the quartic's coefficients from c = 0, 1/2, 1."""
    q0, qh, q1 = nodes
    l0 = 2 * (coupling - 0.5) * (coupling - 1)
    lh = -4 * coupling * (coupling - 1)
    l1 = 2 * coupling * (coupling - 0.5)
    return tuple(l0 * x + lh * y + l1 * z for x, y, z in zip(q0, qh, q1))


def _newton(quartic, b, c, steps):
    for _ in range(steps):
        b, c = newton_step(quartic, b, c)
    return b, c


def factorise(v, d, speed) -> ModeFactors:
    """Yaw and roll quadratic factors of the 3-DOF characteristic quartic (see the module docstring).

    Parameters
    ----------
    v, d
        Vehicle and design namespaces (SX symbols or floats).
    speed
        Forward speed V [m/s].
    """
    A0 = _state_matrix(v, d, speed, 0.0)
    nodes = [tuple(characteristic_polynomial(A)[0]) for A in (A0, _state_matrix(v, d, speed, 0.5))]
    coefficients, adjugate = characteristic_polynomial(_state_matrix(v, d, speed, 1.0))
    quartic = tuple(coefficients)
    nodes.append(quartic)

    # continuation from the uncoupled yaw block
    b, c = -(A0[0, 0] + A0[1, 1]), A0[0, 0] * A0[1, 1] - A0[0, 1] * A0[1, 0]
    for k in range(1, CONTINUATION_STEPS):
        b, c = _newton(_quartic_on_path(nodes, k / CONTINUATION_STEPS), b, c, NEWTON_STEPS)
    candidates = [_newton(quartic, b, c, FINAL_NEWTON_STEPS)]
    # fallbacks: the equivalent 2-DOF yaw quadratic, and the reduced roll quadratic of A0
    two_dof = yaw_damping_coefficient(v, d, speed), natural_frequency_squared(v, d, speed)
    candidates.append(_newton(quartic, *two_dof, FINAL_NEWTON_STEPS))
    roll_b, roll_c = -(A0[2, 2] + A0[3, 3]), A0[2, 2] * A0[3, 3] - A0[2, 3] * A0[3, 2]
    e, f, _, _ = divide(quartic, roll_b, roll_c)
    candidates.append(_newton(quartic, e, f, FINAL_NEWTON_STEPS))

    b, c = candidates[0]
    residual = scaled_residual(quartic, b, c)
    for cb, cc in candidates[1:]:
        other = scaled_residual(quartic, cb, cc)
        better = other < residual * 1e-3  # prefer the continuation unless it clearly did not converge
        b, c, residual = ca.if_else(better, cb, b), ca.if_else(better, cc, c), ca.if_else(better, other, residual)
    e, f, _, _ = divide(quartic, b, c)

    # participation of (beta, r): numerator adj_00 + adj_11 of the (beta, r) block
    numerator = tuple(adjugate[k][0, 0] + adjugate[k][1, 1] for k in range(4))
    alpha1, _, _, _ = partial_fractions(numerator, (b, c), (e, f))
    share = alpha1 / 2
    swap = share < 0.5
    yaw = (ca.if_else(swap, e, b), ca.if_else(swap, f, c))
    roll = (ca.if_else(swap, b, e), ca.if_else(swap, c, f))
    share = ca.if_else(swap, 1 - share, share)
    return ModeFactors(quartic, yaw, roll, residual, share, tuple(adjugate))


def memoised_by_identity(build):
    """``build(v, d, speed)`` memoised on the identity of its arguments (SX namespaces are not hashable),
    so that every metric reading it shares one graph; the last four results are kept."""
    cache: list[tuple[tuple, object]] = []

    def memoised(v, d, speed):
        key = (v, d, speed)
        for cached_key, value in cache:
            if all(a is b for a, b in zip(cached_key, key)):
                return value
        value = build(v, d, speed)
        cache.append((key, value))
        del cache[:-4]
        return value

    memoised.__doc__ = build.__doc__
    return memoised


mode_factors = memoised_by_identity(factorise)


def natural_frequency(factor) -> Expr:
    """omega_n = sqrt(c) [rad/s] of s^2 + b s + c (NaN when c < 0: a real unstable root)."""
    return ca.sqrt(factor[1])


def damping_ratio(factor) -> Expr:
    """zeta = b / (2 sqrt(c)) [-] of s^2 + b s + c (>= 1 for a real pair)."""
    return factor[0] / (2 * ca.sqrt(factor[1]))


def max_real_part(factor) -> Expr:
    """Largest real part of the roots of s^2 + b s + c: -b/2 + sqrt(max(b^2/4 - c, 0)) [1/s].

    Written with if_else so that its derivative is finite (0 from the square root) for a complex pair.
    """
    b, c = factor
    disc = b**2 / 4 - c
    return -b / 2 + ca.if_else(disc > 0, ca.sqrt(ca.fabs(disc)), 0)


def crossing_weight(share) -> Expr:
    """w of M1: 1 outside the crossing band, 1/2 at share = 1/2 (C2 smooth step in between)."""
    x = ca.fmin((share - 0.5) / CROSSING_BAND, 1)
    return 0.5 + (15 * x - 10 * x**3 + 3 * x**5) / 16


def blended(metric, factors: ModeFactors, mode: str) -> Expr:
    """``metric`` (natural_frequency or damping_ratio) of the yaw or roll mode, blended near a crossing (M1).

    Outside the band the value is the mode's own (the other factor is not read, so a NaN there, e.g. a real
    pair of opposite sign, does not leak in).
    """
    own, other = (factors.yaw, factors.roll) if mode == "yaw" else (factors.roll, factors.yaw)
    w = crossing_weight(factors.yaw_participation)
    inside = factors.yaw_participation < 0.5 + CROSSING_BAND
    return ca.if_else(inside, w * metric(own) + (1 - w) * metric(other), metric(own))


def yaw_natural_frequency(v, d, speed) -> Expr:
    """3-DOF yaw-mode natural frequency [rad/s] (M1 near a crossing)."""
    return blended(natural_frequency, mode_factors(v, d, speed), "yaw")


def yaw_damping_ratio(v, d, speed) -> Expr:
    """3-DOF yaw-mode damping ratio [-] (M1 near a crossing)."""
    return blended(damping_ratio, mode_factors(v, d, speed), "yaw")


def roll_natural_frequency(v, d, speed) -> Expr:
    """3-DOF roll-mode natural frequency [rad/s] (M1 near a crossing)."""
    return blended(natural_frequency, mode_factors(v, d, speed), "roll")


def roll_damping_ratio(v, d, speed) -> Expr:
    """3-DOF roll-mode damping ratio [-] (M1 near a crossing)."""
    return blended(damping_ratio, mode_factors(v, d, speed), "roll")


def max_real_eigenvalue(v, d, speed) -> Expr:
    """Largest real part of the four eigenvalues [1/s]: < 0 for a (directionally) stable car."""
    factors = mode_factors(v, d, speed)
    return ca.fmax(max_real_part(factors.yaw), max_real_part(factors.roll))


def mode_residual(v, d, speed) -> Expr:
    """Dimensionless remainder of the modal factorisation [-] (~1e-16 when converged)."""
    return mode_factors(v, d, speed).residual


def yaw_mode_participation(v, d, speed) -> Expr:
    """Participation of side slip and yaw rate in the yaw mode [-] (~1 pure yaw, 0.5 fully mixed; the
    participation factors of a non-normal system are not bounded by 1)."""
    return mode_factors(v, d, speed).yaw_participation


@lru_cache(maxsize=1)
def factor_function() -> ca.Function:
    """casadi.Function (vehicle, design, speed) -> [b_y, c_y, b_r, c_r] of the yaw and roll factors."""
    s = symbols()
    f = mode_factors(s.vehicle, s.design, s.speed)
    return ca.Function(
        "rolldesign_mode_factors", [s.vehicle_vector, s.design_vector, s.speed], [ca.vertcat(*f.yaw, *f.roll)]
    )
