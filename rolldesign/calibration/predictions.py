"""What the model predicts for each measured test, as CasADi Functions of the fitted parameters with
their exact Jacobian (docs/calibration.md C1-C5).

Every Function takes ``(theta, scale, vehicle, design, ...)``: the fitted fields are ``theta * scale``
(their `Vehicle` / `Design` field names fixed per Function), every other field is read from the numeric
``vehicle`` and ``design`` vectors. It returns the predicted channels stacked, and their Jacobian with
respect to ``theta``. Functions are built once per structure (names, sizes) and reused.
"""

from __future__ import annotations

import math
from functools import cache

import casadi as ca
import numpy as np

from ..model.compiled import compiled_model
from ..model.three_dof import state_space_function
from ..params import Design, Vehicle

#: Steady-state channels (C1), in the order of the stacked prediction.
STEADY_CHANNELS = ("steer_angle", "roll_angle", "side_slip_angle")
#: Step-steer channels (C4): the 3-DOF model's outputs.
STEP_CHANNELS = ("yaw_rate", "lateral_acceleration", "roll_angle", "side_slip")
#: Frequency-response channels (C5).
FREQUENCY_CHANNELS = ("yaw_rate_gain", "yaw_rate_phase", "roll_angle_gain", "roll_angle_phase")
#: Degree of the Taylor polynomial of exp in (C2) and the norm bound after scaling.
TAYLOR_DEGREE = 8
SCALED_NORM = 1 / 8
EXTRA_SQUARINGS = 3


def car_vectors(theta, names: tuple[str, ...], scale, vehicle, design) -> tuple[ca.SX, ca.SX]:
    """The full vehicle and design vectors with the fields ``names`` replaced by ``theta * scale``."""
    fitted = {name: theta[k] * scale[k] for k, name in enumerate(names)}
    v = [fitted.get(n, vehicle[i]) for i, n in enumerate(Vehicle.field_names())]
    d = [fitted.get(n, design[i]) for i, n in enumerate(Design.field_names())]
    return ca.vertcat(*v), ca.vertcat(*d)


def _symbols(names: tuple[str, ...]):
    p = len(names)
    return (
        ca.SX.sym("theta", p),
        ca.SX.sym("scale", p),
        ca.SX.sym("vehicle", len(Vehicle.field_names())),
        ca.SX.sym("design", len(Design.field_names())),
    )


def _with_jacobian(name: str, inputs: list, theta, prediction) -> ca.Function:
    return ca.Function(name, inputs, [prediction, ca.jacobian(prediction, theta)], {"cse": True})


@cache
def steady_state_function(kind: str, rows: int, names: tuple[str, ...]) -> ca.Function:
    """(theta, scale, vehicle, design, tyre, speed[1 x n], lateral_acceleration[1 x n]) -> (prediction, J).

    The prediction is the steer angle, roll angle and side slip (`STEADY_CHANNELS`) of the car's steady
    state at each row's speed and lateral acceleration (C1), on the car's own tyre model ``kind``.
    """
    theta, scale, vehicle, design = _symbols(names)
    tyre = ca.SX.sym("tyre", compiled_model(kind).function.size1_in(4))
    speed, a_y = ca.SX.sym("speed", 1, rows), ca.SX.sym("lateral_acceleration", 1, rows)
    v, d = car_vectors(theta, names, scale, vehicle, design)
    model = compiled_model(kind).subset(STEADY_CHANNELS).map(rows)
    out = model(v, d, speed, a_y, tyre)  # 3 x rows
    prediction = ca.vec(out.T)
    return _with_jacobian("steady_state", [theta, scale, vehicle, design, tyre, speed, a_y], theta, prediction)


def expm_taylor(X: ca.SX, squarings: int) -> ca.SX:
    """exp(X) by a degree-`TAYLOR_DEGREE` Taylor polynomial of X / 2^s, squared s times (C2)."""
    n = X.shape[0]
    Y = X / 2.0**squarings
    E = ca.SX.eye(n)
    for k in range(TAYLOR_DEGREE, 0, -1):  # Horner: I + Y (I + Y/2 (I + Y/3 (...)))
        E = ca.SX.eye(n) + ca.mtimes(Y, E) / k
    for _ in range(squarings):
        E = ca.mtimes(E, E)
    return E


def first_order_hold(A, B, h, squarings: int):
    """Phi, Gamma_1, Gamma_2 of the exact discretisation of x' = A x + B u with u linear between samples (C2)."""
    n = A.shape[0]
    M = ca.SX(n + 2, n + 2)
    M[:n, :n] = A
    M[:n, n] = B
    M[n, n + 1] = 1 / h
    E = expm_taylor(M * h, squarings)
    return E[:n, :n], E[:n, n], E[:n, n + 1]


def squarings_for(A: np.ndarray, B: np.ndarray, h: float) -> int:
    """Squarings s with 2^-s ||h M||_1 <= `SCALED_NORM` at this car, plus `EXTRA_SQUARINGS` of margin."""
    n = A.shape[0]
    M = np.zeros((n + 2, n + 2))
    M[:n, :n], M[:n, n], M[n, n + 1] = A, B.ravel(), 1 / h
    norm = np.abs(M * h).sum(axis=0).max()
    return max(0, math.ceil(math.log2(norm / SCALED_NORM))) + EXTRA_SQUARINGS


@cache
def _stepper(n: int) -> ca.Function:
    x, u, P = ca.SX.sym("x", n), ca.SX.sym("u", 2), ca.SX.sym("P", n * n + 2 * n)
    Phi = ca.reshape(P[: n * n], n, n)
    x_next = ca.mtimes(Phi, x) + P[n * n : n * n + n] * u[0] + P[n * n + n :] * u[1]  # (C3)
    return ca.Function("foh_step", [x, u, P], [x_next])


@cache
def step_steer_function(samples: int, names: tuple[str, ...], squarings: int) -> ca.Function:
    """(theta, scale, vehicle, design, speed, h, steer[samples]) -> (prediction, J).

    The prediction stacks the yaw rate, lateral acceleration, roll angle and side slip
    (`STEP_CHANNELS`) at every sample of the linear 3-DOF model driven by the measured steer (C2-C4).
    """
    theta, scale, vehicle, design = _symbols(names)
    speed, h, steer = ca.SX.sym("speed"), ca.SX.sym("h"), ca.SX.sym("steer", samples)
    v, d = car_vectors(theta, names, scale, vehicle, design)
    A, B, C, D = state_space_function()(v, d, speed)
    Phi, gamma1, gamma2 = first_order_hold(A, B, h, squarings)
    x0 = -ca.solve(A, B * steer[0])  # (C4): steady straight running at the first sample
    inputs = ca.vertcat(steer[: samples - 1].T, (steer[1:] - steer[: samples - 1]).T)
    P = ca.repmat(ca.vertcat(ca.vec(Phi), gamma1, gamma2), 1, samples - 1)
    X = ca.horzcat(x0, _stepper(4).mapaccum(samples - 1)(x0, inputs, P))
    Y = ca.mtimes(C, X) + ca.mtimes(D, steer.T)  # 4 x samples
    return _with_jacobian("step_steer", [theta, scale, vehicle, design, speed, h, steer], theta, ca.vec(Y.T))


@cache
def frequency_response_function(points: int, names: tuple[str, ...]) -> ca.Function:
    """(theta, scale, vehicle, design, speed, omega[points]) -> (prediction, J).

    The prediction stacks |G_r|, arg G_r, |G_phi|, arg G_phi (`FREQUENCY_CHANNELS`) of the yaw rate and
    roll angle per road-wheel steer at each angular frequency (C5), phases in (-pi, pi].
    """
    theta, scale, vehicle, design = _symbols(names)
    speed, omega = ca.SX.sym("speed"), ca.SX.sym("omega", points)
    v, d = car_vectors(theta, names, scale, vehicle, design)
    A, B, C, D = state_space_function()(v, d, speed)
    n = 4
    channels: list[list[ca.SX]] = [[], [], [], []]
    for k in range(points):
        w = omega[k] * ca.SX.eye(n)
        system = ca.vertcat(ca.horzcat(-A, -w), ca.horzcat(w, -A))
        x = ca.solve(system, ca.vertcat(B, ca.SX(n, 1)))
        for out, row in ((0, 0), (2, 2)):  # yaw rate, roll angle
            re = ca.mtimes(C[row, :], x[:n]) + D[row]
            im = ca.mtimes(C[row, :], x[n:])
            channels[out].append(ca.sqrt(re**2 + im**2))
            channels[out + 1].append(ca.atan2(im, re))
    prediction = ca.vertcat(*(ca.vertcat(*c) for c in channels))
    return _with_jacobian("frequency_response", [theta, scale, vehicle, design, speed, omega], theta, prediction)
