"""Steady-state cornering with nonlinear tyres: slip angles, steer, the limit (theory sections 4, 5, 9).

At a steady lateral acceleration a_y each axle must make the force equilibrium asks of it (front m a_y
l_r / l, rear m a_y l_f / l, `cornering`). Its two tyres carry the loads of section 4, F_z,static -/+
Delta W a_y (the first is the left tyre, the inner one for a_y > 0; past wheel lift the outer tyre
carries the whole axle), have the camber of section 5 and one common slip angle beta. The axle force
F_L(beta) + F_R(beta) must equal the required force: beta is solved by a fixed number of unrolled Newton
steps, so it is an SX expression of the vehicle, design, tyre parameters and a_y, and its derivatives
(for the understeer gradient and for IPOPT) are those of the implicit function at convergence.

The limit of an axle is the a_y at which its required force reaches the largest force its two tyres can
make together: the root (beta*, a*) of

    dF_axle / dbeta (beta, a) = 0,    F_axle(beta, a) = required force (a),

again by unrolled Newton steps (in two unknowns) from the limit of the sum of the two tyres' peak forces.
The car's limit is the smaller of the two axle limits. All of this is smooth (no branching on values)
except the final min of the two axle limits.

The tyres are any kind behind the `tyre.AxleTyre` interface (``t`` is a `tyre.CarTyres`): the load-
sensitive tyre of `load_sensitive`, the Magic Formula tyre of `magic_formula`. The left tyre of an axle
is the kind's, the right one its mirror image (`tyre.MirroredTyre`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from types import SimpleNamespace

import casadi as ca

from . import cornering, geometry, load_sensitive, tyre
from .geometry import Expr

#: Newton steps of the slip-angle solve (quadratic convergence; the last steps matter only near the limit).
SLIP_ITERATIONS = 20
#: Newton steps for the limit of the sum of the tyre peak forces (the start of the limit solve).
PEAK_ITERATIONS = 6
#: Newton steps of the two-unknown limit solve.
LIMIT_ITERATIONS = 10
AXLES = ("front", "rear")


@dataclass(frozen=True)
class AxleState:
    """One axle at a lateral acceleration: its two tyres, their loads, camber and the required force.

    ``left`` is the axle's `tyre.AxleTyre` (on the left of the car), the right tyre its mirror image.
    Loads are per tyre [N] (section 4; ``inner_load`` is the left tyre, the inner one for a_y > 0; past
    wheel lift it is ~0 and the outer tyre carries the axle, `tyre.axle_contact_loads`); ``camber``
    [rad] is common to both tyres; ``required_force`` [N] is the lateral force of the whole axle that
    equilibrium needs.
    """

    left: tyre.AxleTyre
    static_load: Expr
    inner_load: Expr
    outer_load: Expr
    camber: Expr
    required_force: Expr

    @property
    def tyres(self) -> tuple[tuple[tyre.AxleTyre, Expr], tuple[tyre.AxleTyre, Expr]]:
        """(tyre, load) of the left (inner for a_y > 0) and the right tyre."""
        return (self.left, self.inner_load), (tyre.MirroredTyre(self.left), self.outer_load)

    @property
    def loads(self) -> tuple[Expr, Expr]:
        return self.inner_load, self.outer_load

    def force(self, slip) -> Expr:
        """F_axle(beta): the sum of the two tyres' lateral forces at slip ``slip`` [N]."""
        return sum(t.lateral_force(load, slip, self.camber) for t, load in self.tyres)

    def static_stiffness(self) -> Expr:
        """K of one tyre at the static load, zero slip and camber [N/rad] (the linear car's K)."""
        return self.left.cornering_stiffness(self.static_load)

    def stiffness(self) -> Expr:
        """Sum of the two tyres' cornering stiffnesses at their loads, 2 K_eq (section 9) [N/rad]."""
        return sum(t.cornering_stiffness(load) for t, load in self.tyres)

    def camber_force(self) -> Expr:
        """Sum of K_c(F_z) gamma over the two tyres [N]: the camber thrust is minus this."""
        return sum(t.camber_stiffness(load) for t, load in self.tyres) * self.camber

    def peak_force(self) -> Expr:
        """Sum of the two tyres' peak (leftward) forces [N], an upper bound of the axle's force."""
        return sum(t.peak_force(load, self.camber) for t, load in self.tyres)

    def peak_slip(self) -> Expr:
        """Peak-force-weighted mean of the two tyres' peak slips [rad]: a start for the limit solve."""
        weighted = 0
        for t, load in self.tyres:
            weighted = weighted + t.peak_force(load, self.camber) * t.peak_slip(load, self.camber)
        return weighted / self.peak_force()


def car_tyres(t) -> tyre.CarTyres:
    """``t`` as `tyre.CarTyres`: itself, or an object with ``front``/``rear`` attributes that carry the
    load-sensitive `rolldesign.params.Tyre` fields (the load-sensitive kind's symbols or a `TyreModel`)."""
    if isinstance(t, tyre.CarTyres):
        return t
    kind = load_sensitive.LOAD_SENSITIVE
    names = kind.parameter_names()
    front, rear = ({name: getattr(axle, name) for name in names} for axle in (t.front, t.rear))
    return tyre.CarTyres(kind, front, kind, rear)


def linear_car(v, t):
    """``v`` with the cornering and camber stiffness of each axle whose tyre defines them (a ``.tir``
    file) replaced by the tyre's K(F_z,static), K_c(F_z,static) at zero slip and camber (docs/tyres.md):
    the linear car of the tyres, for every metric of such a car (a namespace; SX or floats)."""
    tyres = car_tyres(t)
    fields = {name: getattr(v, name) for name in v.field_names()} if hasattr(v, "field_names") else dict(vars(v))
    for axle in AXLES:
        if getattr(tyres, f"{axle}_kind").defines_stiffness:
            left = tyres.axle_tyre(v, axle)
            static = getattr(geometry, f"static_wheel_load_{axle}")(v)
            fields[f"cornering_stiffness_{axle}"] = left.cornering_stiffness(static)
            fields[f"camber_stiffness_{axle}"] = left.camber_stiffness(static)
    return SimpleNamespace(**fields)


def axle_state(v, d, t, axle: str, a_y) -> AxleState:
    """The `AxleState` of the ``"front"`` or ``"rear"`` axle at lateral acceleration ``a_y``.

    ``t`` is a `tyre.CarTyres` (or the load-sensitive tyres' ``front``/``rear`` parameters, `car_tyres`).
    """
    if axle not in AXLES:
        raise ValueError(f"axle = {axle!r}: expected 'front' or 'rear'")
    per_axle = lambda module, name: getattr(module, f"{name}_{axle}")  # noqa: E731 (the _front/_rear pairs)
    static = per_axle(geometry, "static_wheel_load")(v)
    inner = per_axle(cornering, "inner_wheel_load")(v, d, a_y)
    outer = per_axle(cornering, "outer_wheel_load")(v, d, a_y)
    return AxleState(
        car_tyres(t).axle_tyre(v, axle),
        static,
        *tyre.axle_contact_loads(static, inner, outer),
        per_axle(cornering, "camber_angle")(v, d, a_y),
        2 * per_axle(cornering, "tyre_lateral_force")(v, a_y),
    )


def _newton(residual: ca.SX, unknown: ca.SX, start, iterations: int) -> ca.SX:
    """``iterations`` unrolled Newton steps on ``residual(unknown) = 0`` (1 or 2 unknowns) from ``start``."""
    jac = ca.jacobian(residual, unknown)
    if unknown.numel() == 1:
        step = residual / jac
    else:  # 2 x 2, written out so that the step stays a plain SX expression
        det = jac[0, 0] * jac[1, 1] - jac[0, 1] * jac[1, 0]
        step = ca.vertcat(
            (jac[1, 1] * residual[0] - jac[0, 1] * residual[1]) / det,
            (jac[0, 0] * residual[1] - jac[1, 0] * residual[0]) / det,
        )
    x = ca.SX(start)
    for _ in range(iterations):
        x = x - ca.substitute(step, unknown, x)
    return x


def slip_angle(v, d, t, axle: str, a_y, iterations: int = SLIP_ITERATIONS) -> ca.SX:
    """Tyre slip angle beta of an axle at a_y: F_axle(beta) = required force [rad].

    Newton from the linear-tyre slip at the current loads, (F + sum K_c gamma) / sum K, which makes
    the result's derivative in a_y at a_y = 0 exactly the linear one. Meaningless past the axle's
    limit (no root): check `lateral_acceleration_limit` first.
    """
    state = axle_state(v, d, t, axle, a_y)
    start = (state.required_force + state.camber_force()) / state.stiffness()
    beta = ca.SX.sym("beta")
    return _newton(state.force(beta) - state.required_force, beta, start, iterations)


def slip_residual(v, d, t, axle: str, a_y, slip) -> Expr:
    """(F_axle(slip) - required force) / (sum of peak forces) [-]: ~0 where the slip solve converged."""
    state = axle_state(v, d, t, axle, a_y)
    return (state.force(slip) - state.required_force) / state.peak_force()


def _limit_equations(v, d, t, axle: str) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Unknown (beta, a) and the scaled residuals [dF/dbeta / sum K_static, (F - required) / sum D]."""
    unknown = ca.SX.sym("beta_a", 2)
    state = axle_state(v, d, t, axle, unknown[1])
    force = state.force(unknown[0])
    static = axle_state(v, d, t, axle, 0.0)
    residual = ca.vertcat(
        ca.jacobian(force, unknown[0]) / (2 * static.static_stiffness()),
        (force - state.required_force) / static.peak_force(),
    )
    return unknown, residual, force


def axle_limit(v, d, t, axle: str) -> tuple[ca.SX, ca.SX]:
    """(slip, lateral acceleration) at which the axle makes the largest force it can [rad, m/s^2].

    Start: the a_y at which the required force equals the sum of the two tyres' peak forces (Newton
    in a_y from mu_0 g-like a_y = sum D(0) / (required force per a_y)), and the peak-force-weighted
    peak slip there. Then Newton on dF/dbeta = 0, F = required force in (beta, a_y). Positive a_y;
    by symmetry the limit for a_y < 0 is its negative.
    """
    a = ca.SX.sym("a")
    state = axle_state(v, d, t, axle, a)
    per_unit = axle_state(v, d, t, axle, 1.0).required_force
    a_start = axle_state(v, d, t, axle, 0.0).peak_force() / per_unit
    a_peaks = _newton(state.peak_force() - state.required_force, a, a_start, PEAK_ITERATIONS)
    beta_start = axle_state(v, d, t, axle, a_peaks).peak_slip()
    unknown, residual, _ = _limit_equations(v, d, t, axle)
    solution = _newton(residual, unknown, ca.vertcat(beta_start, a_peaks), LIMIT_ITERATIONS)
    return solution[0], solution[1]


def limit_residual(v, d, t, axle: str, slip, a_y) -> ca.SX:
    """Scaled residuals of the limit equations at (slip, a_y) [-]: ~0 where the limit solve converged."""
    unknown, residual, _ = _limit_equations(v, d, t, axle)
    return ca.substitute(residual, unknown, ca.vertcat(slip, a_y))


def limit_curvature(v, d, t, axle: str, slip, a_y) -> ca.SX:
    """d^2 F_axle / dbeta^2 at (slip, a_y) / sum K_static [1/rad]: < 0 where the limit is a force maximum."""
    unknown, residual, _ = _limit_equations(v, d, t, axle)
    curvature = ca.jacobian(residual[0], unknown[0])
    return ca.substitute(curvature, unknown, ca.vertcat(slip, a_y))


class SteadyState:
    """Steady-state cornering of a car with nonlinear tyres (``t``: `tyre.CarTyres`) at lateral acceleration ``a_y``.

    Each quantity is built once (SX, or numbers for numeric inputs) and shared by every metric.
    """

    def __init__(self, v, d, t, a_y) -> None:
        self.v, self.d, self.t, self.a_y = v, d, car_tyres(t), a_y

    @cached_property
    def front_slip_angle(self) -> ca.SX:
        """Front tyre slip beta_f [rad]."""
        return slip_angle(self.v, self.d, self.t, "front", self.a_y)

    @cached_property
    def rear_slip_angle(self) -> ca.SX:
        """Rear tyre slip beta_r [rad]."""
        return slip_angle(self.v, self.d, self.t, "rear", self.a_y)

    @cached_property
    def understeer_angle(self) -> ca.SX:
        """delta - l/R [rad] (6.6' with the nonlinear slip angles)."""
        return cornering.understeer_angle(self.v, self.d, self.a_y, self.front_slip_angle, self.rear_slip_angle)

    def steer_angle(self, speed) -> ca.SX:
        """Road-wheel steer delta [rad]."""
        return cornering.steer_angle(self.v, self.d, speed, self.a_y, self.front_slip_angle, self.rear_slip_angle)

    def side_slip_angle(self, speed) -> ca.SX:
        """Body side slip at the roll-axis point [rad]."""
        return cornering.side_slip_angle(self.v, self.d, speed, self.a_y, self.rear_slip_angle)

    def equivalent_cornering_stiffness(self, axle: str) -> Expr:
        """K_eq(a_y) = [K(F_in) + K(F_out)] / 2 per tyre [N/rad]: section 9's mean cornering stiffness of the
        axle's two tyres, at the loads they carry (`tyre.axle_contact_loads`, docs/tyres.md (T2): section 4's
        F_z,static -/+ Delta W a_y before wheel lift, then ~0 and 2 F_z,static)."""
        return axle_state(self.v, self.d, self.t, axle, self.a_y).stiffness() / 2

    @cached_property
    def front_limit(self) -> tuple[ca.SX, ca.SX]:
        """(slip, a_y) at the front axle's limit."""
        return axle_limit(self.v, self.d, self.t, "front")

    @cached_property
    def rear_limit(self) -> tuple[ca.SX, ca.SX]:
        """(slip, a_y) at the rear axle's limit."""
        return axle_limit(self.v, self.d, self.t, "rear")

    @property
    def lateral_acceleration_limit(self) -> ca.SX:
        """The highest steady a_y: the smaller of the two axle limits [m/s^2]."""
        return ca.fmin(self.front_limit[1], self.rear_limit[1])

    @property
    def limit_balance(self) -> ca.SX:
        """(a*_rear - a*_front) / (a*_rear + a*_front) [-]: > 0 the front saturates first (limit understeer)."""
        front, rear = self.front_limit[1], self.rear_limit[1]
        return (rear - front) / (rear + front)

    def diagnostics(self) -> ca.SX:
        """Convergence residuals: slip (front, rear), limit (front 2, rear 2), curvature at the limits."""
        v, d, t, a_y = self.v, self.d, self.t, self.a_y
        parts = [
            slip_residual(v, d, t, "front", a_y, self.front_slip_angle),
            slip_residual(v, d, t, "rear", a_y, self.rear_slip_angle),
            limit_residual(v, d, t, "front", *self.front_limit),
            limit_residual(v, d, t, "rear", *self.rear_limit),
            limit_curvature(v, d, t, "front", *self.front_limit),
            limit_curvature(v, d, t, "rear", *self.rear_limit),
        ]
        return ca.vertcat(*parts)
