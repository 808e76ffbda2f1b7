"""Make the bundled measured tests of studies/measured/ (synthetic: how they were made).

The "measured car" is the example sedan (rolldesign/examples/sedan.toml) as built, which differs from its
car file the way a real car differs from its drawing: cornering stiffnesses 8 % lower at the front and
6 % higher at the rear, 7 % more yaw inertia, a 70 kN*m/rad front roll stiffness (65 in the file). Its
tests are simulated with rolldesign's 3-DOF model (theory section 8): the step steer with scipy's
`lsim` (input linear between samples), the steady state from the state-space steady gains, the K&C
roll test from the design's rates; each channel gets seeded Gaussian noise of a good logger.

    python studies/measured/make_tests.py [--out DIR]     # (re)writes the CSV files (default: next to this script)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import scipy.signal

import rolldesign as rd
from rolldesign.car.test_file_writer import write_test

HERE = Path(__file__).resolve().parent
SEDAN = HERE.parents[1] / "rolldesign" / "examples" / "sedan.toml"
SEED = 28


def measured_car() -> tuple[rd.Vehicle, rd.Design]:
    """The car the tests were run on (module docstring)."""
    vehicle, design = rd.load(SEDAN)
    vehicle = vehicle.replace(
        cornering_stiffness_front=0.92 * vehicle.cornering_stiffness_front,
        cornering_stiffness_rear=1.06 * vehicle.cornering_stiffness_rear,
        yaw_inertia=1.07 * vehicle.yaw_inertia,
    )
    return vehicle, design.replace(roll_stiffness_front=70e3)


def main(folder: Path = HERE) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    vehicle, design = measured_car()
    rng = np.random.default_rng(SEED)
    note = {
        "made_by": "studies/measured/make_tests.py (synthetic: rolldesign's 3-DOF model of the measured car + noise)"
    }
    written = []

    # ISO 7401 step steer at 80 km/h: 1.5 deg road-wheel ramp in 0.15 s at t = 0.5 s, 100 Hz, 3 s
    speed, t = 80 / 3.6, np.round(np.arange(301) * 0.01, 10)
    steer = np.clip((t - 0.5) / 0.15, 0, 1) * math.radians(1.5) + rng.normal(0, math.radians(0.005), len(t))
    ss = rd.state_space(vehicle, design, speed)
    _, y, _ = scipy.signal.lsim((ss.A, ss.B, ss.C, ss.D), steer, t, interp=True)
    noise = {"yaw_rate": math.radians(0.1), "lateral_acceleration": 0.05, "roll_angle": math.radians(0.02)}
    channels = {"time": t, "steering_wheel_angle": 16.0 * steer}
    for k, channel in enumerate(noise):
        channels[channel] = y[:, k] + rng.normal(0, noise[channel], len(t))
    written.append(
        write_test(
            folder / "step_80.csv",
            "step_steer",
            channels,
            speed="80 km/h",
            steering_ratio=16,
            name="step 80 km/h",
            **note,
        )
    )

    # ISO 4138 constant-speed steady state at 100 km/h: 10 settled points, 0.05-0.5 g
    speed = 100 / 3.6
    gains = rd.state_space(vehicle, design, speed).steady_state()
    a_y = np.linspace(0.05, 0.5, 10) * 9.80665
    delta = a_y / gains["lateral_acceleration"]
    channels = {
        "speed": np.full(10, speed),
        "steer_angle": delta + rng.normal(0, math.radians(0.02), 10),
        "lateral_acceleration": a_y,
        "yaw_rate": a_y / speed,
        "roll_angle": gains["roll_angle"] * delta + rng.normal(0, math.radians(0.02), 10),
    }
    written.append(write_test(folder / "steady_100.csv", "steady_state", channels, name="steady 100 km/h", **note))

    # K&C roll test: body rolled -3 .. 3 deg with the wheels on the pads
    roll = np.radians(np.linspace(-3, 3, 13))
    channels = {
        "roll_angle": roll,
        "roll_moment_front": design.roll_stiffness_front * roll + rng.normal(0, 20.0, 13),
        "roll_moment_rear": design.roll_stiffness_rear * roll + rng.normal(0, 20.0, 13),
        "camber_front": design.camber_rate_front * roll + rng.normal(0, math.radians(0.01), 13),
        "camber_rear": design.camber_rate_rear * roll + rng.normal(0, math.radians(0.01), 13),
        "toe_front": design.roll_steer_front * roll + rng.normal(0, math.radians(0.002), 13),
        "toe_rear": design.roll_steer_rear * roll + rng.normal(0, math.radians(0.002), 13),
        "roll_centre_height_front": design.roll_centre_height_front + rng.normal(0, 0.5e-3, 13),
        "roll_centre_height_rear": design.roll_centre_height_rear + rng.normal(0, 0.5e-3, 13),
    }
    written.append(write_test(folder / "kc_roll.csv", "kc_roll", channels, name="K&C roll", **note))
    return written


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE, help="folder for the CSV files (default: studies/measured)")
    for path in main(parser.parse_args().out):
        print(f"wrote {path}")
