"""One measured test as a block of the least-squares problem: its measured channels stacked, and the
model's prediction of them with the exact Jacobian (docs/calibration.md C1-C5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..car.test_files import Measurement
from ..model.compiled import tyre_kind, tyre_values
from ..model.symbols import design_values, vehicle_values
from ..model.three_dof import state_space
from ..params import Design, Vehicle
from . import predictions

#: Measured channel -> its name in the prediction, per test kind.
CHANNELS = {
    "steady_state": {"steer_angle": "steer_angle", "roll_angle": "roll_angle", "side_slip_angle": "side_slip_angle"},
    "step_steer": {"yaw_rate": "yaw_rate", "lateral_acceleration": "lateral_acceleration", "roll_angle": "roll_angle"},
    "frequency_response": {c: c for c in predictions.FREQUENCY_CHANNELS},
}
ORDER = {
    "steady_state": predictions.STEADY_CHANNELS,
    "step_steer": predictions.STEP_CHANNELS,
    "frequency_response": predictions.FREQUENCY_CHANNELS,
}
#: Parameters a test identifies by default (docs/calibration.md, "Which test identifies what").
DEFAULTS = {
    "steady_state": ("cornering_stiffness_front", "cornering_stiffness_rear"),
    "step_steer": ("cornering_stiffness_front", "cornering_stiffness_rear", "yaw_inertia"),
    "frequency_response": ("cornering_stiffness_front", "cornering_stiffness_rear", "yaw_inertia"),
}
#: With a measured roll angle, a dynamic test also identifies the roll damping.
ROLL_DEFAULTS = ("roll_damping",)


def default_parameters(tests: list[Measurement]) -> tuple[str, ...]:
    """The fields the tests identify by default, in `Vehicle` then `Design` field order."""
    wanted = set()
    for test in tests:
        wanted.update(DEFAULTS.get(test.kind, ()))
        if test.kind in ("step_steer", "frequency_response") and (
            test.has("roll_angle") or test.has("roll_angle_gain")
        ):
            wanted.update(ROLL_DEFAULTS)
    return tuple(n for n in (*Vehicle.field_names(), *Design.field_names()) if n in wanted)


@dataclass(frozen=True)
class Piece:
    """A test's block: the measured values it fits, stacked channel by channel, and the model of them."""

    test: Measurement
    channels: tuple[str, ...]
    measured: np.ndarray
    x: np.ndarray  # the abscissa of each sample (a_y, time or frequency), for figures and metrics
    function: object
    arguments: tuple
    rows: np.ndarray  # which entries of the Function's prediction are fitted
    offset: np.ndarray  # added to the prediction (2 pi multiples of a phase)

    def __call__(self, theta, scale, vehicle_vector, design_vector) -> tuple[np.ndarray, np.ndarray]:
        prediction, J = self.function(theta, scale, vehicle_vector, design_vector, *self.arguments)
        return np.asarray(prediction).ravel()[self.rows] + self.offset, np.asarray(J)[self.rows]

    def split(self, values: np.ndarray) -> dict[str, np.ndarray]:
        """Stacked values -> channel name -> its samples."""
        n = len(self.x)
        return {c: values[k * n : (k + 1) * n] for k, c in enumerate(self.channels)}


def piece(test: Measurement, vehicle: Vehicle, design: Design, names: tuple[str, ...], scale) -> Piece:
    """The block of one steady-state, step-steer or frequency-response test."""
    measured_channels = [c for c in CHANNELS[test.kind] if test.has(c)]
    order = ORDER[test.kind]
    n = len(test)
    if test.kind == "steady_state":
        kind = tyre_kind(vehicle)
        function = predictions.steady_state_function(kind, n, names)
        speed = test.channels["speed"].reshape(1, n)
        arguments = (tyre_values(vehicle), speed, test.channels["lateral_acceleration"].reshape(1, n))
        x = test.channels["lateral_acceleration"]
    elif test.kind == "step_steer":
        time = test.channels["time"]
        h = float(np.mean(np.diff(time)))
        ss = state_space(vehicle, design, test.speed)
        function = predictions.step_steer_function(n, names, predictions.squarings_for(ss.A, ss.B, h))
        arguments = (test.speed, h, test.channels["steer_angle"])
        x = time
    else:
        function = predictions.frequency_response_function(n, names)
        arguments = (test.speed, test.channels["frequency"])
        x = test.channels["frequency"]
    rows = np.concatenate([np.arange(n) + order.index(CHANNELS[test.kind][c]) * n for c in measured_channels])
    measured = np.concatenate([test.channels[c] for c in measured_channels])
    block = Piece(test, tuple(measured_channels), measured, x, function, arguments, rows, np.zeros(len(rows)))
    if test.kind != "frequency_response":
        return block
    start, _ = block(np.ones(len(names)), scale, vehicle_values(vehicle), design_values(design))
    phase = np.array([c.endswith("_phase") for c in measured_channels]).repeat(n)
    offset = np.where(phase, 2 * np.pi * np.round((measured - start) / (2 * np.pi)), 0.0)
    return Piece(test, block.channels, measured, x, function, arguments, rows, offset)
