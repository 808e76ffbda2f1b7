"""The 3-DOF model linearised about the nonlinear steady state at a lateral acceleration (docs/transient.md
L1-L5): the response a car with load-sensitive tyres has at a_y*, e.g. the 4 m/s^2 of ISO 7401 tests.

At a_y* each axle i has its solved slip beta_i*, camber gamma_i* and tyre loads (`nonlinear`). Written
against the axle force F_i(beta, gamma, a_y) of the tyre interface (`nonlinear.AxleState.force`, the sum of
its two tyres' `tyre.lateral_force`; the loads follow a_y by section 4), per tyre

    K_i   =  (1/2) dF_i/dbeta      at (beta_i*, gamma_i*, a_y*)    local cornering stiffness     (L1)
    K_ci  = -(1/2) dF_i/dgamma     at (beta_i*, gamma_i*, a_y*)    local camber stiffness        (L2)
    W_i   =  (1/2) dF_i/da_y |beta,gamma                           load-transfer force per a_y   (L3)

(W_i = 0 at a_y = 0: both tyres of an unloaded, unslipped axle make no force whatever their loads). The
linearised model is section 8's with K_i, K_ci in place of the static stiffnesses (compliance steer as
there: e_i = 1/(1 + c_i K_i)) and the load-transfer force taken as proportional to roll, 2 e_i W_i a_y =
2 e_i W_i phi / G with G = m_S h_s / K_phi' the roll gradient (exact in steady state, phi = G a_y):

    Y_phi += (e_f W_f + e_r W_r) / G,    N_phi += (l_f e_f W_f - l_r e_r W_r) / G                 (L4)

Its steady state is then the incremental steady state of the nonlinear model: the DC yaw-rate gain is

    r/delta (a_y*) = (1/V) / (d delta / d a_y)(a_y*)                                               (L5)

(the steer angle of `nonlinear.SteadyState`), and at a_y* = 0 every coefficient is the linear one (the
tyre is normalised to be the linear tyre at its static load).
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache
from types import SimpleNamespace

import casadi as ca

from ..params import Vehicle
from .geometry import Expr, roll_gradient
from .modes import mode_factors
from .nonlinear import AXLES, SteadyState, axle_state, linear_car
from .symbols import MAGIC_FORMULA_KINDS, symbols, tyre_inputs
from .three_dof import state_space_matrices


def local_stiffnesses(steady: SteadyState, axle: str) -> tuple[Expr, Expr, Expr]:
    """(K_i, K_ci, W_i) per tyre of an axle at the steady state's a_y (L1-L3) [N/rad, N/rad, N/(m/s^2)]."""
    v, d, t, a_y = steady.v, steady.d, steady.t, steady.a_y
    slip = steady.front_slip_angle if axle == "front" else steady.rear_slip_angle
    state = axle_state(v, d, t, axle, a_y)
    beta, gamma, a = ca.SX.sym("beta"), ca.SX.sym("gamma"), ca.SX.sym("a")
    force = replace(state, camber=gamma).force(beta)
    at = [beta, gamma]
    point = [slip, state.camber]
    stiffness = ca.substitute(ca.jacobian(force, beta), ca.vertcat(*at), ca.vertcat(*point)) / 2
    camber_stiffness = -ca.substitute(ca.jacobian(force, gamma), ca.vertcat(*at), ca.vertcat(*point)) / 2
    moved = replace(axle_state(v, d, t, axle, a), camber=state.camber).force(slip)
    load = ca.substitute(ca.jacobian(moved, a), a, a_y) / 2
    return stiffness, camber_stiffness, load


def linearised_vehicle(steady: SteadyState) -> SimpleNamespace:
    """The vehicle whose section-8 model is the linearisation at the steady state's a_y (L1-L4).

    Its ``cornering_stiffness_*`` and ``camber_stiffness_*`` are the local ones; ``load_transfer_force_*``
    (W_i, read by `three_dof.roll_side_force_coefficient`) carries L4.
    """
    v = steady.v
    fields = {name: getattr(v, name) for name in Vehicle.field_names()}
    for axle in AXLES:
        k, kc, w = local_stiffnesses(steady, axle)
        fields[f"cornering_stiffness_{axle}"] = k
        fields[f"camber_stiffness_{axle}"] = kc
        fields[f"load_transfer_force_{axle}"] = w
    fields["roll_gradient"] = roll_gradient(v, steady.d)
    return SimpleNamespace(**fields)


def linearised(steady: SteadyState) -> SimpleNamespace:
    """`linearised_vehicle` of a steady state, built once per steady state (so every metric shares one graph)."""
    cache = steady.__dict__
    if "_linearised_vehicle" not in cache:
        cache["_linearised_vehicle"] = linearised_vehicle(steady)
    return cache["_linearised_vehicle"]


def incremental_yaw_rate_gain(steady: SteadyState, speed) -> Expr:
    """(1/V) / (d delta / d a_y) of the nonlinear steady state [1/s] (L5)."""
    return 1 / (speed * ca.jacobian(steady.steer_angle(speed), steady.a_y))


def _model_symbols(kind: str):
    """(symbols, tyres, tyre vector, vehicle) of a nonlinear tyre kind (Magic Formula: its linear car)."""
    s = symbols()
    t, t_vector = tyre_inputs(kind)
    vehicle = linear_car(s.vehicle, t) if kind in MAGIC_FORMULA_KINDS else s.vehicle
    return s, t, t_vector, vehicle


@lru_cache(maxsize=8)
def state_space_function(kind: str = "load_sensitive") -> ca.Function:
    """casadi.Function (vehicle, design, speed, lateral_acceleration, tyre) -> (A, B, C, D) of the
    linearisation, for a nonlinear tyre kind."""
    s, t, t_vector, vehicle = _model_symbols(kind)
    steady = SteadyState(vehicle, s.design, t, s.lateral_acceleration)
    A, B, C, D = state_space_matrices(linearised(steady), s.design, s.speed)
    return ca.Function(
        "rolldesign_linearised_state_space",
        [s.vehicle_vector, s.design_vector, s.speed, s.lateral_acceleration, t_vector],
        [A, B, C, D],
        ["vehicle", "design", "speed", "lateral_acceleration", "tyre"],
        ["A", "B", "C", "D"],
    )


@lru_cache(maxsize=8)
def factor_function(kind: str = "load_sensitive") -> ca.Function:
    """casadi.Function (vehicle, design, speed, lateral_acceleration, tyre) -> [b_y, c_y, b_r, c_r] of the
    linearisation's yaw and roll factors (`modes.factorise`), for a nonlinear tyre kind."""
    s, t, t_vector, vehicle = _model_symbols(kind)
    f = mode_factors(linearised(SteadyState(vehicle, s.design, t, s.lateral_acceleration)), s.design, s.speed)
    return ca.Function(
        "rolldesign_linearised_mode_factors",
        [s.vehicle_vector, s.design_vector, s.speed, s.lateral_acceleration, t_vector],
        [ca.vertcat(*f.yaw, *f.roll)],
    )
