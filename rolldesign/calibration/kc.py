"""The K&C roll test: roll stiffness per axle, roll-centre heights, camber and roll-steer rates by linear
regression with their sigma (docs/calibration.md C12), and a warning where the car disagrees."""

from __future__ import annotations

import warnings

import numpy as np

from ..car.test_files import Measurement
from ..errors import CalibrationWarning
from ..params import Design
from ..units import convert

#: Design field -> the K&C channel whose slope against the roll angle it is.
SLOPES = {
    "roll_stiffness_front": "roll_moment_front",
    "roll_stiffness_rear": "roll_moment_rear",
    "camber_rate_front": "camber_front",
    "camber_rate_rear": "camber_rear",
    "roll_steer_front": "toe_front",
    "roll_steer_rear": "toe_rear",
}
#: Design field -> the K&C channel whose mean it is.
MEANS = {"roll_centre_height_front": "roll_centre_height_front", "roll_centre_height_rear": "roll_centre_height_rear"}
#: A rig value more than this many sigma from the car's is warned about.
DISAGREEMENT_SIGMA = 2.0


def slope_with_sigma(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Least-squares slope of y = a + b x and its standard error sqrt(s^2 / sum (x - mean x)^2)."""
    X = np.column_stack([np.ones_like(x), x])
    coefficients, *_ = np.linalg.lstsq(X, y, rcond=None)
    residual = y - X @ coefficients
    s2 = residual @ residual / max(len(x) - 2, 1)
    return float(coefficients[1]), float(np.sqrt(s2 / np.sum((x - x.mean()) ** 2)))


def kc_values(test: Measurement) -> dict[str, tuple[float, float]]:
    """Design field -> (value, 1 sigma) in SI from one K&C roll test."""
    roll = test.channels["roll_angle"]
    out = {field: slope_with_sigma(roll, test.channels[c]) for field, c in SLOPES.items() if test.has(c)}
    for field, channel in MEANS.items():
        if test.has(channel):
            values = test.channels[channel]
            out[field] = (float(values.mean()), float(values.std(ddof=1) / np.sqrt(len(values))))
    return out


def disagreements(test: Measurement, values: dict[str, tuple[float, float]], design: Design) -> list[str]:
    """One line per field where the rig and the car's design differ by more than `DISAGREEMENT_SIGMA` sigma."""
    lines = []
    for field, (value, sigma) in values.items():
        car = getattr(design, field)
        if abs(value - car) <= DISAGREEMENT_SIGMA * sigma or abs(value - car) <= 1e-9 * max(abs(car), abs(value)):
            continue
        info = Design.field_info(field)
        unit, display = info["unit"], info["display"]
        shown = [convert(x, unit, display) for x in (value, sigma, car)]
        apart = f"{abs(value - car) / sigma:.3g} sigma" if sigma > 0 else "exactly measured"
        lines.append(
            f"{test.source}: K&C {field} = {shown[0]:.4g} +/- {shown[1]:.2g} {display}, the car has {shown[2]:.4g} "
            f"{display} ({apart} apart): check the car's [design] or [suspension] hardware"
        )
    return lines


def kc_roll(tests: list[Measurement], design: Design) -> tuple[dict[str, tuple[float, float]], list[str]]:
    """All K&C roll tests: field -> (value, sigma) (several tests of one field: their inverse-variance mean)
    and the disagreement lines, each also issued as a `CalibrationWarning`."""
    per_field: dict[str, list[tuple[float, float]]] = {}
    lines = []
    for test in tests:
        values = kc_values(test)
        lines += disagreements(test, values, design)
        for field, pair in values.items():
            per_field.setdefault(field, []).append(pair)
    combined = {}
    for field, pairs in per_field.items():
        if len(pairs) == 1 or any(s == 0 for _, s in pairs):
            combined[field] = pairs[0]
            continue
        w = np.array([1 / s**2 for _, s in pairs])
        combined[field] = (float(np.sum(w * [v for v, _ in pairs]) / w.sum()), float(1 / np.sqrt(w.sum())))
    for line in lines:
        warnings.warn(line, CalibrationWarning, stacklevel=3)
    return combined, lines
