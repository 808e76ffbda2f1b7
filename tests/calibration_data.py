"""Synthetic measured tests of a known car, made without rolldesign's calibration code: the step steer by
scipy's `lsim` (linear interpolation of the input), the steady state from the state-space steady gains
(numpy), the frequency response from C (jwI - A)^-1 B. Noise is Gaussian, per channel."""

from __future__ import annotations

from types import MappingProxyType

import numpy as np
import scipy.signal

import rolldesign as rd
from rolldesign.car.test_files import Measurement

RAMP = 0.15  # s: the steer ramp of a step test
STEER = np.radians(1.5)  # road-wheel step amplitude


def step_input(samples: int = 301, h: float = 0.01, amplitude: float = STEER, start: float = 0.2) -> np.ndarray:
    t = np.arange(samples) * h
    return t, np.clip((t - start) / RAMP, 0.0, 1.0) * amplitude


def step_outputs(vehicle, design, speed, t, steer) -> np.ndarray:
    """(samples, 4): yaw rate, a_y, roll angle, side slip of the 3-DOF model (scipy lsim, from rest)."""
    ss = rd.state_space(vehicle, design, speed)
    _, y, _ = scipy.signal.lsim((ss.A, ss.B, ss.C, ss.D), steer, t, interp=True)
    return y


def step_test(vehicle, design, speed, rng=None, noise=(0.0, 0.0, 0.0), samples=301, h=0.01, amplitude=STEER):
    """A step-steer `Measurement` with noise sigmas (yaw rate [rad/s], a_y [m/s^2], roll [rad])."""
    t, steer = step_input(samples, h, amplitude)
    y = step_outputs(vehicle, design, speed, t, steer)
    return step_measurement(t, steer, y, speed, rng, noise)


def step_measurement(t, steer, y, speed, rng=None, noise=(0.0, 0.0, 0.0), name="step", roll=True):
    """A step `Measurement` of the outputs ``y`` (lsim's columns) with noise (yaw rate, a_y, roll);
    without ``roll`` the roll angle is not measured."""
    rng = rng or np.random.default_rng(0)
    channels = {"time": t, "steer_angle": steer}
    for k, channel in enumerate(("yaw_rate", "lateral_acceleration", "roll_angle")[: 3 if roll else 2]):
        channels[channel] = y[:, k] + rng.normal(0.0, noise[k], len(t)) if noise[k] else y[:, k]
    return Measurement("step_steer", MappingProxyType(channels), speed=speed, name=name)


def steady_state_test(
    vehicle, design, speed, rng=None, noise=(0.0, 0.0, 0.0), points=12, side_slip=False, name="steady"
):
    """A constant-speed steady-state `Measurement`: a_y from 0.5 to 5 m/s^2, noise on steer, roll, side slip."""
    rng = rng or np.random.default_rng(0)
    a_y = np.linspace(0.5, 5.0, points)
    gains = rd.state_space(vehicle, design, speed).steady_state()
    steer = a_y / gains["lateral_acceleration"]
    channels = {"speed": np.full(points, speed), "lateral_acceleration": a_y, "yaw_rate": a_y / speed}
    channels["steer_angle"] = steer + rng.normal(0.0, noise[0], points) if noise[0] else steer
    channels["roll_angle"] = gains["roll_angle"] * steer + (rng.normal(0.0, noise[1], points) if noise[1] else 0.0)
    if side_slip:
        channels["side_slip_angle"] = gains["side_slip"] * steer + (rng.normal(0, noise[2], points) if noise[2] else 0)
    return Measurement("steady_state", MappingProxyType(channels), name="steady")


def frequency_test(vehicle, design, speed, frequencies_hz=(0.2, 0.4, 0.7, 1.0, 1.5, 2.0, 3.0), name="sweep"):
    ss = rd.state_space(vehicle, design, speed)
    omega = 2 * np.pi * np.asarray(frequencies_hz)
    G = np.array([ss.C @ np.linalg.solve(1j * w * np.eye(4) - ss.A, ss.B) + ss.D for w in omega])[:, :, 0]
    channels = {
        "frequency": omega,
        "yaw_rate_gain": np.abs(G[:, 0]),
        "yaw_rate_phase": np.angle(G[:, 0]),
        "roll_angle_gain": np.abs(G[:, 2]),
        "roll_angle_phase": np.angle(G[:, 2]),
    }
    return Measurement("frequency_response", MappingProxyType(channels), speed=speed, name=name)


def off_by(vehicle, **factors):
    """The vehicle with some fields multiplied by factors (a deliberately wrong starting car)."""
    return vehicle.replace(**{name: getattr(vehicle, name) * f for name, f in factors.items()})
