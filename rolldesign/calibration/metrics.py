"""Residual metrics of the correlation report (docs/calibration.md, issue 28 item 5): normalised RMS of
every channel; response time, peak and overshoot of a step test (ISO 7401); gradients of a steady-state
test (ISO 4138). Measured and model are treated alike, so each metric's error is model - measured."""

from __future__ import annotations

import math

import numpy as np

#: A step's steady state is the mean over this last fraction of the record.
STEADY_FRACTION = 0.1
#: A yaw-rate peak less than this above the steady state is no peak: its time is undefined (NaN).
PEAK_THRESHOLD = 0.01


def normalised_rms(model: np.ndarray, measured: np.ndarray) -> float:
    """RMS of model - measured over the measured channel's range (peak to peak) [-]."""
    span = np.ptp(measured) or np.abs(measured).max() or 1.0
    return float(np.sqrt(np.mean((model - measured) ** 2)) / span)


def _crossing(time: np.ndarray, values: np.ndarray, level: float) -> float:
    """First time ``values`` reaches ``level`` (linear between samples), NaN if never."""
    above = np.flatnonzero(values >= level) if level >= 0 else np.flatnonzero(values <= level)
    if not above.size:
        return float("nan")
    k = above[0]
    if k == 0:
        return float(time[0])
    t0, t1, y0, y1 = time[k - 1], time[k], values[k - 1], values[k]
    return float(t0 + (level - y0) * (t1 - t0) / (y1 - y0))


def step_features(time: np.ndarray, steer: np.ndarray, yaw_rate: np.ndarray) -> dict[str, float]:
    """ISO 7401 features of a step steer (SI): the response time from 50 % of the steer to 90 % of the
    steady yaw rate, the peak response time (NaN for a peak within `PEAK_THRESHOLD` of the steady state),
    the peak yaw rate, the overshoot and the steady yaw-rate gain (the mean over the last
    `STEADY_FRACTION` of the record, per steer)."""
    tail = max(1, int(round(STEADY_FRACTION * len(time))))
    steady_steer, steady = float(np.mean(steer[-tail:])), float(np.mean(yaw_rate[-tail:]))
    # the start: the mean over the samples before the steer has moved 5 % of its change (noise averaged)
    moved = np.abs(steer - steer[0]) >= 0.05 * abs(steady_steer - steer[0])
    before = slice(0, max(1, int(np.argmax(moved))))
    start, start_yaw = float(np.mean(steer[before])), float(np.mean(yaw_rate[before]))
    sign = np.sign(steady_steer - start) or 1.0
    s, r = sign * (steer - start), sign * (yaw_rate - start_yaw)
    half = _crossing(time, s, 0.5 * sign * (steady_steer - start))
    level = sign * (steady - start_yaw)
    peak_index = int(np.argmax(r))
    return {
        "yaw_rate_response_time": _crossing(time, r, 0.9 * level) - half,
        "yaw_rate_peak_time": float(time[peak_index]) - half
        if r[peak_index] > (1 + PEAK_THRESHOLD) * level
        else math.nan,
        "peak_yaw_rate": float(yaw_rate[peak_index]),
        "yaw_rate_overshoot": float(r[peak_index] / level - 1),
        "yaw_rate_gain": (steady - start_yaw) / (steady_steer - start) if steady_steer != start else float("nan"),
    }


def steady_state_features(lateral_acceleration: np.ndarray, channels: dict[str, np.ndarray]) -> dict[str, float]:
    """Gradients of each steady-state channel against a_y (least-squares slopes, rad per m/s^2)."""
    return {
        f"{name}_gradient": float(np.polyfit(lateral_acceleration, values, 1)[0]) for name, values in channels.items()
    }


def features(kind: str, x: np.ndarray, steer: np.ndarray | None, channels: dict[str, np.ndarray]) -> dict[str, float]:
    """The features of one test's channels (measured or model alike): step or steady-state metrics."""
    if kind == "step_steer":
        return step_features(x, steer, channels["yaw_rate"])
    if kind == "steady_state":
        return steady_state_features(x, channels)
    return {}


def correlation_metrics(kind, x, steer, measured: dict, model: dict) -> dict[str, float]:
    """``<channel>_nrms`` per channel and ``<feature>_error`` (model - measured) per feature of one test."""
    out = {f"{c}_nrms": normalised_rms(model[c], measured[c]) for c in measured}
    wanted, got = features(kind, x, steer, measured), features(kind, x, steer, model)
    out.update({f"{k}_error": got[k] - wanted[k] for k in wanted})
    return out
