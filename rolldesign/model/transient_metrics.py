"""Registry family: the transient metrics of the 3-DOF lateral-yaw-roll model (theory section 8;
docs/transient.md): its modes, step-steer and frequency responses.

A new response metric is one `_m` entry here, naming its equation in `modes`, `step` or
`frequency`; a mode metric also goes into `MODE_METRICS`, a step/frequency one into
`RESPONSE_METRICS` (so that the flags of `flags` blank it where the 3-DOF model has no answer).
"""

from __future__ import annotations

from . import frequency, modes, step, three_dof
from .metric import Metric, _m

ENTRIES: tuple[Metric, ...] = (
    _m(
        "yaw_natural_frequency",
        "rad/s",
        "Hz",
        "3-DOF yaw-mode natural frequency",
        lambda v, d, V, a: modes.yaw_natural_frequency(v, d, V),
    ),
    _m(
        "yaw_damping_ratio",
        "",
        "",
        "3-DOF yaw-mode damping ratio",
        lambda v, d, V, a: modes.yaw_damping_ratio(v, d, V),
    ),
    _m(
        "roll_natural_frequency",
        "rad/s",
        "Hz",
        "3-DOF roll-mode natural frequency",
        lambda v, d, V, a: modes.roll_natural_frequency(v, d, V),
    ),
    _m(
        "roll_damping_ratio",
        "",
        "",
        "3-DOF roll-mode damping ratio",
        lambda v, d, V, a: modes.roll_damping_ratio(v, d, V),
    ),
    _m(
        "reduced_roll_inertia",
        "kg*m**2",
        "kg*m**2",
        "I_phi - (m_S h_s)^2/m - I_xz^2/I (must be > 0 for the 3-DOF model)",
        lambda v, d, V, a: three_dof.reduced_roll_inertia(v, d),
    ),
    _m(
        "max_real_eigenvalue",
        "1/s",
        "1/s",
        "largest real part of the 3-DOF eigenvalues (< 0: stable)",
        lambda v, d, V, a: modes.max_real_eigenvalue(v, d, V),
    ),
    _m(
        "yaw_rate_response_time",
        "s",
        "s",
        "step steer: time to 90 % of steady yaw rate",
        lambda v, d, V, a: step.step_metrics(v, d, V)["yaw_rate_response_time"],
    ),
    _m(
        "yaw_rate_peak_time",
        "s",
        "s",
        "step steer: time of the yaw-rate peak (inf: no overshoot)",
        lambda v, d, V, a: step.step_metrics(v, d, V)["yaw_rate_peak_time"],
    ),
    _m(
        "yaw_rate_overshoot",
        "",
        "%",
        "step steer: yaw-rate peak / steady - 1 (0: none)",
        lambda v, d, V, a: step.step_metrics(v, d, V)["yaw_rate_overshoot"],
    ),
    _m(
        "roll_angle_overshoot",
        "",
        "%",
        "step steer: roll-angle peak / steady - 1 (0: none)",
        lambda v, d, V, a: step.step_metrics(v, d, V)["roll_angle_overshoot"],
    ),
    _m(
        "yaw_rate_bandwidth",
        "rad/s",
        "Hz",
        "-3 dB bandwidth of yaw rate per steer",
        lambda v, d, V, a: frequency.yaw_rate_bandwidth(v, d, V),
    ),
    _m(
        "yaw_rate_phase_lag_1hz",
        "rad",
        "deg",
        "phase lag of yaw rate behind steer at 1 Hz",
        lambda v, d, V, a: frequency.yaw_rate_phase_lag_1hz(v, d, V),
    ),
    _m(
        "mode_residual",
        "",
        "",
        "convergence check of the modal factorisation (~1e-16)",
        lambda v, d, V, a: modes.mode_residual(v, d, V),
    ),
    _m(
        "yaw_mode_participation",
        "",
        "",
        "participation of side slip + yaw rate in the yaw mode (~1 pure, 0.5 mixed; may exceed 1)",
        lambda v, d, V, a: modes.yaw_mode_participation(v, d, V),
    ),
)


#: Metrics of the 3-DOF modes (undefined when the modal factorisation did not converge).
MODE_METRICS = (
    "yaw_natural_frequency",
    "yaw_damping_ratio",
    "roll_natural_frequency",
    "roll_damping_ratio",
    "max_real_eigenvalue",
)
#: Step and frequency metrics (undefined, in addition, for a car without a stable steady state).
RESPONSE_METRICS = (
    "yaw_rate_response_time",
    "yaw_rate_peak_time",
    "yaw_rate_overshoot",
    "roll_angle_overshoot",
    "yaw_rate_bandwidth",
    "yaw_rate_phase_lag_1hz",
)

#: Metrics computed from the 3-DOF modal factorisation (undefined where it did not converge).
TRANSIENT_METRICS = frozenset({*MODE_METRICS, *RESPONSE_METRICS, "mode_residual", "yaw_mode_participation"})
