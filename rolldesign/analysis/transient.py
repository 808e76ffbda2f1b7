"""Transient response of the 3-DOF lateral-yaw-roll model: modes, step steer, frequency response.

Numeric (numpy) counterparts of the transient metrics for reports and figures, and the comparison with
the equivalent 2-DOF model of theory section 7 (steady roll included, roll dynamics neglected).
Every function checks what the optimiser's SX expressions cannot: that the modal factorisation
converged and that the car has a stable steady state; it raises `TransientError` otherwise.
Definitions and conventions: docs/transient.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, TransientError
from ..model import geometry, handling
from ..model.evaluation import evaluate
from ..model.guards import operating_point
from ..model.modes import factor_function
from ..model.registry import MODE_METRICS, RESPONSE_METRICS
from ..model.symbols import design_values, vehicle_values
from ..model.three_dof import StateSpace, state_space
from ..params import Design, Vehicle

#: What `transient_metrics` reports.
_REPORTED = (*MODE_METRICS, *RESPONSE_METRICS)


@dataclass(frozen=True)
class Modes:
    """Modes of the car at one speed (SI: rad/s, -, 1/s).

    ``eigenvalues`` are the 3-DOF eigenvalues (numpy); ``yaw_eigenvalues`` and ``roll_eigenvalues`` the
    roots of the identified factors; ``two_dof_*`` the equivalent 2-DOF omega_n', zeta' (section 7,
    NaN when P'^2 <= 0).
    """

    speed: float
    eigenvalues: np.ndarray
    yaw_eigenvalues: np.ndarray
    roll_eigenvalues: np.ndarray
    yaw_natural_frequency: float
    yaw_damping_ratio: float
    roll_natural_frequency: float
    roll_damping_ratio: float
    max_real_eigenvalue: float
    yaw_mode_participation: float
    two_dof_natural_frequency: float
    two_dof_damping_ratio: float

    @property
    def stable(self) -> bool:
        return self.max_real_eigenvalue < 0


#: What `_checked_values` asks `evaluate` for.
_READ = (
    *_REPORTED,
    "mode_residual",
    "yaw_mode_participation",
    "reduced_roll_inertia",
    "natural_frequency",
    "damping_ratio",
)


def _checked_values(vehicle: Vehicle, design: Design, speed: object) -> tuple[float, dict[str, float]]:
    """`evaluate`'s transient metrics and flags at a speed, raising where they are not defined."""
    speed, _ = operating_point(speed)
    # the 3-DOF model is the linearisation at a_y = 0, where load-sensitive tyres are the linear ones
    values = evaluate(vehicle.replace(tyre=None), design, speed, metrics=_READ)
    if not values["roll_inertia_consistent"]:
        raise TransientError(
            f"roll_inertia = {vehicle.roll_inertia:g} kg*m**2 is too small for this roll arm: "
            f"I_phi - (m_S h_s)^2/m - I_xz^2/I = {values['reduced_roll_inertia']:.4g} kg*m**2, expected > 0 "
            "(I_phi is about the roll axis)"
        )
    if not values["modes_converged"]:
        raise TransientError(
            f"at V = {speed:g} m/s the modal factorisation did not converge (residual "
            f"{values['mode_residual']:.3g}); the yaw and roll modes are strongly mixed (roll damping ratio "
            "about 0.7 or above); no transient metric is reported"
        )
    return speed, values


def modes(vehicle: Vehicle, design: Design, speed: object) -> Modes:
    """Yaw and roll modes at a speed (3-DOF) and the equivalent 2-DOF omega_n', zeta'.

    Raises
    ------
    TransientError
        When the factorisation did not converge or the mass matrix is not positive definite.
    """
    speed, values = _checked_values(vehicle, design, speed)
    eig = np.linalg.eigvals(state_space(vehicle, design, speed).A)
    by, cy, br, cr = np.asarray(factor_function()(vehicle_values(vehicle), design_values(design), speed)).ravel()
    yaw, roll = np.roots([1.0, by, cy]), np.roots([1.0, br, cr])
    return Modes(
        speed,
        eig,
        yaw,
        roll,
        values["yaw_natural_frequency"],
        values["yaw_damping_ratio"],
        values["roll_natural_frequency"],
        values["roll_damping_ratio"],
        values["max_real_eigenvalue"],
        values["yaw_mode_participation"],
        values["natural_frequency"],  # NaN where P'^2 <= 0 (evaluate's oscillatory_yaw_mode)
        values["damping_ratio"],
    )


def transient_metrics(vehicle: Vehicle, design: Design, speed: object) -> dict[str, float]:
    """The transient metrics at a speed (SI, names as in `METRICS`), checked.

    Raises
    ------
    TransientError
        As `modes`, and when the car has no stable steady state (max_real_eigenvalue >= 0).
    """
    speed, values = _checked_values(vehicle, design, speed)
    if not values["directionally_stable"]:
        raise TransientError(
            f"at V = {speed:g} m/s the car is unstable (largest real eigenvalue "
            f"{values['max_real_eigenvalue']:.4g} 1/s >= 0): it has no steady state, so no step or frequency metric"
        )
    return {name: values[name] for name in _REPORTED}


def equivalent_two_dof(vehicle: Vehicle, design: Design, speed: object) -> StateSpace:
    """The equivalent 2-DOF model of section 7 as a state-space system (states side_slip, yaw_rate).

    l_f', l_r' replace the axle distances in the lateral-force equation (steady roll included, roll
    dynamics neglected); its eigenvalues are the roots of s^2 + 2D' s + P'^2 and its steady yaw-rate gain
    is section 6's. Outputs as `state_space`; its roll angle is the quasi-static m_S h_s a_y / K_phi'.
    """
    speed, _ = operating_point(speed)
    v, d, V = vehicle, design, speed
    kf, kr = handling.cornering_stiffness_front(v), handling.cornering_stiffness_rear(v)
    lf, lr, m, inertia = v.cg_to_front_axle, v.cg_to_rear_axle, v.mass, v.yaw_inertia
    lf_eq, lr_eq = handling.equivalent_arm_front(v, d, V), handling.equivalent_arm_rear(v, d, V)
    A = np.array(
        [
            [-2 * (kf + kr) / (m * V), -1 - 2 * (lf_eq * kf - lr_eq * kr) / (m * V**2)],
            [-2 * (lf * kf - lr * kr) / inertia, -2 * (lf * lf_eq * kf + lr * lr_eq * kr) / (inertia * V)],
        ]
    )
    B = np.array([[2 * kf / (m * V)], [2 * lf * kf / inertia]])
    lateral = V * (A[0] + np.array([0.0, 1.0]))
    gradient = geometry.roll_gradient(v, d)
    C = np.array([[0.0, 1.0], lateral, gradient * lateral, [1.0, 0.0]])
    D = np.array([[0.0], [V * B[0, 0]], [gradient * V * B[0, 0]], [0.0]])
    return StateSpace(A, B, C, D, V, states=("side_slip", "yaw_rate"))


def _expm(M: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring with a degree-18 Taylor series (||M/2^s|| <= 1/2)."""
    norm = np.linalg.norm(M, 1)
    squarings = max(0, math.ceil(math.log2(norm / 0.5))) if norm > 0.5 else 0
    X = M / 2**squarings
    result, term = np.eye(len(M)), np.eye(len(M))
    for k in range(1, 19):
        term = term @ X / k
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


@dataclass(frozen=True)
class Response:
    """Outputs per unit road-wheel steer [output unit per rad] on a time or frequency axis.

    ``steady`` is the equilibrium -C A^-1 B + D; the response settles there only when ``stable``
    (every eigenvalue of A in the left half-plane). For an unstable car (e.g. above its critical
    speed) the step response diverges from it and a frequency response is that of an unstable
    system (it describes no steady oscillation).
    """

    axis: np.ndarray
    outputs: dict[str, np.ndarray]
    steady: dict[str, float]
    stable: bool


def _system(vehicle, design, speed, model: str) -> StateSpace:
    if model == "3dof":
        return state_space(vehicle, design, speed)
    if model == "2dof":
        return equivalent_two_dof(vehicle, design, speed)
    raise InputError(f"model = {model!r}: expected '3dof' or '2dof'")


def step_response(vehicle: Vehicle, design: Design, speed: object, times, model: str = "3dof") -> Response:
    """Exact response to a unit step of road-wheel steer at t = 0 (matrix exponential, no integrator).

    Parameters
    ----------
    times
        Times [s] (any order, >= 0).
    model
        "3dof" (section 8) or "2dof" (the equivalent 2-DOF model of section 7).

    Returns
    -------
    Response
        ``outputs[name][k]`` at ``times[k]``, per rad of steer (yaw rate 1/s, lateral acceleration
        m/s^2, roll angle and side slip rad/rad); ``steady`` the final values (-C A^-1 B + D).
    """
    speed, _ = operating_point(speed)
    ss = _system(vehicle, design, speed, model)
    n = ss.A.shape[0]
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n], augmented[:n, n:] = ss.A, ss.B
    times = np.asarray(times, dtype=float)
    states = np.array([_expm(augmented * t)[:n, n] for t in times.ravel()])
    y = states @ ss.C.T + ss.D.ravel()
    return Response(times, {name: y[:, i] for i, name in enumerate(ss.outputs)}, ss.steady_state(), _stable(ss))


def frequency_response(vehicle: Vehicle, design: Design, speed: object, frequencies, model: str = "3dof") -> Response:
    """Complex frequency response G(j 2 pi f) = C (j w I - A)^-1 B + D of every output per steer.

    Parameters
    ----------
    frequencies
        Frequencies f [Hz, cycles/s].

    Returns
    -------
    Response
        ``outputs[name]`` complex arrays; gain = abs, phase = np.angle (lag = -phase).
    """
    speed, _ = operating_point(speed)
    ss = _system(vehicle, design, speed, model)
    f = np.asarray(frequencies, dtype=float)
    eye = np.eye(ss.A.shape[0])
    g = np.array([(ss.C @ np.linalg.solve(2j * math.pi * x * eye - ss.A, ss.B) + ss.D).ravel() for x in f.ravel()])
    return Response(f, {name: g[:, i] for i, name in enumerate(ss.outputs)}, ss.steady_state(), _stable(ss))


def _stable(ss: StateSpace) -> bool:
    return bool(np.all(np.linalg.eigvals(ss.A).real < 0))


@dataclass(frozen=True)
class RootLocus:
    """Eigenvalues over speed: 3-DOF yaw and roll pairs (n x 2 complex) and the equivalent 2-DOF pair."""

    speeds: np.ndarray
    yaw: np.ndarray
    roll: np.ndarray
    two_dof: np.ndarray


def root_locus(vehicle: Vehicle, design: Design, speeds) -> RootLocus:
    """Yaw and roll eigenvalues of the 3-DOF model and the 2-DOF roots over speeds [m/s]."""
    return locus_of(vehicle, design, [modes(vehicle, design, float(V)) for V in np.asarray(speeds, dtype=float)])


def locus_of(vehicle: Vehicle, design: Design, mode_list: list[Modes]) -> RootLocus:
    """The `RootLocus` of modes already computed (one `Modes` per speed)."""
    yaw, roll, two = [], [], []
    for m in mode_list:
        V = m.speed
        yaw.append(np.sort_complex(m.yaw_eigenvalues.astype(complex)))
        roll.append(np.sort_complex(m.roll_eigenvalues.astype(complex)))
        two.append(np.sort_complex(np.linalg.eigvals(equivalent_two_dof(vehicle, design, float(V)).A).astype(complex)))
    return RootLocus(np.array([m.speed for m in mode_list]), np.array(yaw), np.array(roll), np.array(two))
