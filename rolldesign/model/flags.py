"""The flags `evaluate` adds to its metrics, and what each flag's 0 blanks (NaN) or raises.

`FLAGS` names and explains every flag (one dict); `flag` computes them from the raw metric values,
`raise_for_steady_state` turns a missing steady state of one car into its error.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from ..errors import ConvergenceError, LimitExceededError
from ..units import convert
from . import modes
from .compiled import registry
from .registry import MODE_METRICS, RESPONSE_METRICS, TRANSIENT_METRICS, TYRE_METRICS

#: Largest scaled residual `evaluate` accepts from the unrolled Newton solves.
CONVERGENCE_TOLERANCE = 1e-7

#: The flags `evaluate` adds (1.0 yes / 0.0 no, arrays for arrays); where a flag is 0.0 the metrics it
#: covers are NaN (a single car raises instead for ``roll_stable``, ``steady_state_exists`` and
#: ``steady_state_converged``, which then cover every metric, or every per-a_y one).
FLAGS = {
    "roll_stable": "K_phi - m_S g h_s > 0; 0: every metric NaN (single car: RollInstabilityError)",
    "understeering": "A' > 0: characteristic_speed defined (A' = 0, neutral steer: neither speed exists)",
    "oversteering": "A' < 0: critical_speed defined",
    "above_critical_speed": "1 + A' V^2 <= 0: the steady state is unstable; yaw_rate_gain (< 0) is its equilibrium",
    "oscillatory_yaw_mode": "P'^2 > 0; 0: natural_frequency and damping_ratio NaN",
    "roll_inertia_consistent": "3-DOF mass matrix positive definite; 0: mode, step and frequency metrics NaN",
    "modes_converged": "modal factorisation converged; 0: mode, step and frequency metrics NaN",
    "directionally_stable": "3-DOF max real eigenvalue < 0; 0: step and frequency metrics NaN",
    "yaw_mode_defined": "the yaw factor's c > 0 (else a real pair of opposite sign, e.g. above the critical speed); "
    "0: yaw_natural_frequency, yaw_damping_ratio NaN",
    "roll_mode_defined": "the roll factor's c > 0; 0: roll_natural_frequency, roll_damping_ratio NaN",
    "yaw_rate_response_in_range": "the yaw rate reaches 90 % within the step search (30 s); 0: response time NaN",
    "yaw_rate_bandwidth_in_range": "the -3 dB point lies in 0.01-100 Hz; 0: yaw_rate_bandwidth NaN",
    "step_peaks_proven": "the tail bound proves the step peaks global within 300 s (docs/transient.md); "
    "0: yaw_rate_peak_time, yaw_rate_overshoot, roll_angle_overshoot NaN",
    "modes_distinct": "yaw and roll modes told apart (docs/transient.md M1): yaw participation share in "
    "[0.75, 2] and not all four eigenvalues real; 0 near a crossing: yaw_*/roll_* natural frequencies and "
    "damping ratios are participation-weighted blends (continuous); 0 with four real eigenvalues or a share "
    "above 2 (a root of one mode near one of the other): the modes may exchange roots",
    "steady_state_exists": "tyres: |a_y| within the limit; 0: per-a_y metrics NaN (single car: LimitExceededError)",
    "steady_state_converged": "tyres: the Newton solves converged; 0: per-a_y (or all tyre) metrics NaN",
    "wheel_lift_front": "tyres: an inner front tyre has lifted (it makes no force)",
    "wheel_lift_rear": "tyres: an inner rear tyre has lifted",
}


def compute_flags(raw: dict, kind: str, wanted, speed, residuals: np.ndarray, a_y, batch: bool) -> dict[str, Any]:
    """Compute the flags of `FLAGS` and blank (NaN) in ``raw`` what each 0 invalidates."""

    def blank(names, keep) -> None:
        _blank(raw, names, keep)

    flags: dict[str, Any] = {}
    stable = raw["effective_roll_stiffness"] > 0
    flags["roll_stable"] = stable
    blank([n for n in raw if n != "effective_roll_stiffness"], stable)
    a = raw["equivalent_stability_factor"]
    flags["understeering"], flags["oversteering"] = a > 0, a < 0
    blank(["characteristic_speed"], a > 0)
    blank(["critical_speed"], a < 0)
    above = a * speed**2 <= -1
    flags["above_critical_speed"] = above
    oscillatory = raw["natural_frequency_squared"] > 0
    flags["oscillatory_yaw_mode"] = oscillatory
    blank(["natural_frequency", "damping_ratio"], oscillatory)
    if TRANSIENT_METRICS & set(wanted):
        flags |= _transient_flags(raw)
    if kind != "linear":
        slip, limit, curvature = residuals[:2], residuals[2:6], residuals[6:]
        limit_ok = np.all(np.abs(limit) < CONVERGENCE_TOLERANCE, axis=0) & np.all(curvature < 0, axis=0)
        exists = np.abs(a_y) <= raw["lateral_acceleration_limit"]
        slip_ok = np.all(np.abs(slip) < CONVERGENCE_TOLERANCE, axis=0)
        if not batch:
            limit_ok, slip_ok = limit_ok[0], slip_ok[0]
            raw["_limit_residual"], raw["_slip_ok"], raw["_limit_ok"] = np.abs(limit).max(), slip_ok, limit_ok
        flags["steady_state_exists"] = exists & limit_ok
        flags["steady_state_converged"] = limit_ok & slip_ok
        per_a_y = [n for n in raw if n in _per_a_y()]
        blank([n for n in raw if n in TYRE_METRICS or n in per_a_y], limit_ok)
        blank(per_a_y, exists & slip_ok)
        for axle in ("front", "rear"):
            inner, outer = raw[f"inner_wheel_load_{axle}"], raw[f"outer_wheel_load_{axle}"]
            flags[f"wheel_lift_{axle}"] = (inner <= 0) | (outer <= 0)
    return flags


@cache
def _per_a_y() -> frozenset[str]:
    """Metrics of the load-sensitive kind that depend on a_y (undefined where there is no steady state)."""
    return frozenset(name for name, m in registry("load_sensitive").items() if m.needs_lateral_acceleration)


def raise_for_steady_state(a_y: float, raw: dict, flags: dict) -> None:
    """One car with load-sensitive tyres: raise unless its steady state at ``a_y`` exists and was solved.

    Raises
    ------
    ConvergenceError
        When the limit solve did not converge to a force maximum (a car outside the model's range).
    LimitExceededError
        When |a_y| is above `lateral_acceleration_limit` (no steady state exists).
    ConvergenceError
        When the slip-angle solve did not converge (only within a hair of the limit).
    """
    if not raw["_limit_ok"]:
        raise ConvergenceError(
            f"the limit lateral acceleration could not be solved (scaled residuals {raw['_limit_residual']:.2g}): "
            "check the [tyre] table and the design"
        )
    limit = float(raw["lateral_acceleration_limit"])
    if not flags["steady_state_exists"]:
        axle = "front" if raw["limit_balance"] > 0 else "rear"
        raise LimitExceededError(
            f"lateral_acceleration = {convert(a_y, 'm/s**2', 'g'):.4g} g: beyond the steady-state "
            f"limit of {convert(limit, 'm/s**2', 'g'):.4g} g ({axle} axle saturates first), no steady state"
        )
    if not raw["_slip_ok"]:
        raise ConvergenceError(
            f"lateral_acceleration = {convert(a_y, 'm/s**2', 'g'):.4g} g: the slip angles could not "
            f"be solved this close to the limit of {convert(limit, 'm/s**2', 'g'):.4g} g"
        )


def _blank(raw: dict[str, Any], names, keep) -> None:
    """Set the metrics ``names`` in ``raw`` to NaN where ``keep`` is False (floats or arrays)."""
    if keep is True or keep is np.True_ or np.all(keep):  # (one car: a bool, without numpy's reduction)
        return
    drop = ~np.asarray(keep)
    for name in names:
        if name in raw:
            value = raw[name]
            if isinstance(value, np.ndarray) and value.shape == drop.shape and value.flags.writeable:
                value[drop] = math.nan  # in place: a bulk result's own rows (issue 17: e.g. a Workspace's)
            else:
                raw[name] = np.where(keep, value, math.nan)


def _transient_flags(raw: dict[str, Any]) -> dict[str, Any]:
    """``roll_inertia_consistent``, ``modes_converged``, ``directionally_stable`` and the search-range and
    mode-existence flags; blanks in ``raw`` what they invalidate.

    When the mass matrix is not positive definite (``reduced_roll_inertia`` <= 0) or the modal
    factorisation did not converge (``mode_residual`` above `modes.RESIDUAL_TOLERANCE`), every mode,
    step and frequency metric is NaN; when the car has no stable steady state
    (``max_real_eigenvalue >= 0``) the step and frequency metrics are NaN. ``yaw_rate_response_in_range``
    and ``yaw_rate_bandwidth_in_range`` say whether those two were found within their search ranges
    (NaN otherwise, docs/transient.md); ``yaw_mode_defined`` / ``roll_mode_defined`` whether a mode's
    quadratic has c > 0, so that its natural frequency and damping ratio exist.
    """
    consistent = raw["reduced_roll_inertia"] > 0
    converged = consistent & (raw["mode_residual"] < modes.RESIDUAL_TOLERANCE)
    stable = converged & (raw["max_real_eigenvalue"] < 0)
    _blank(raw, (*MODE_METRICS, *RESPONSE_METRICS), converged)
    _blank(raw, RESPONSE_METRICS, stable)
    flags = {"roll_inertia_consistent": consistent, "modes_converged": converged, "directionally_stable": stable}
    over_damped = [~(raw[n] < 1) for n in ("yaw_damping_ratio", "roll_damping_ratio")]  # NaN: c < 0, real too
    share = raw["yaw_mode_participation"]
    separate = (share >= 0.5 + modes.CROSSING_BAND) & (share <= modes.MAX_PARTICIPATION)
    separate &= ~(over_damped[0] & over_damped[1])
    flags["modes_distinct"] = converged & separate
    peaks = [raw[n] for n in ("yaw_rate_overshoot", "yaw_rate_peak_time", "roll_angle_overshoot") if n in raw]
    if peaks:
        flags["step_peaks_proven"] = stable & ~np.any([np.isnan(x) for x in peaks], axis=0)
    # searched on bounded grids (step.MAX_TIME, frequency.GRID): e.g. just below an oversteering car's
    # critical speed the yaw rate rises too slowly and the bandwidth falls below 0.01 Hz
    for name, flag in (
        ("yaw_natural_frequency", "yaw_mode_defined"),
        ("roll_natural_frequency", "roll_mode_defined"),
        ("yaw_rate_response_time", "yaw_rate_response_in_range"),
        ("yaw_rate_bandwidth", "yaw_rate_bandwidth_in_range"),
    ):
        if name in raw:
            flags[flag] = (converged if flag.endswith("defined") else stable) & ~np.isnan(raw[name])
    return flags
