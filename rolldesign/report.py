"""Readable tables in display units, and JSON-safe dictionaries, for the CLI and scripts."""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import cache

import casadi as ca

from .model.compiled import expressions, registry
from .model.flags import FLAGS
from .model.registry import METRICS, MODE_METRICS, TYRE_METRICS
from .model.symbols import symbols
from .rich_display import format_number
from .units import convert


@cache
def display_factor(unit: str, display: str) -> float:
    """Multiplier from ``unit`` to the display unit (every display unit here is a pure scale)."""
    return 1.0 if unit == display else convert(1.0, unit or "dimensionless", display or "dimensionless")


def display_value(value: float, unit: str, display: str) -> float:
    """``value`` (in ``unit``) expressed in the display unit (works on numpy arrays too)."""
    return value * display_factor(unit, display)


def metric_rows(result: Mapping[str, float], read_at: bool = False) -> list[tuple[str, ...]]:
    """(name, value, display unit, description) for every metric in ``result``; with ``read_at`` (a car
    with load-sensitive tyres) also where each value is read (`read_at_label`), before the description."""
    rows = []
    for name, metric in (METRICS | TYRE_METRICS).items():
        if name in result:
            shown = display_value(result[name], metric.unit, metric.display)
            where = (read_at_label(name),) if read_at else ()
            rows.append((name, format_number(shown), metric.display, *where, metric.description))
    return rows


#: What the labels of `read_at_label` mean (printed under the table of a car with load-sensitive tyres).
READ_AT = {
    "a_y": "local value of the steady state at the given a_y (load-sensitive tyres, docs/tyres.md)",
    "linear": "the linear car: linearisation at the static tyre loads (a_y = 0), whatever a_y is given",
    "limit": "the tyres' steady-state limit (independent of a_y and speed)",
}


@cache
def read_at_label(name: str) -> str:
    """Where a metric of a load-sensitive car is read: ``"a_y"``, ``"linear"``, ``"limit"`` (`READ_AT`), or
    ``""`` for one that does not involve the tyres at all (roll geometry, roll stiffness)."""
    metric = registry("load_sensitive")[name]
    if metric.needs_lateral_acceleration:
        return "a_y"
    if metric.tyre:
        return "limit"
    v = symbols().vehicle
    tyre_fields = [getattr(v, f"{q}_{axle}") for q in _TYRE_FIELDS for axle in ("front", "rear")]
    expression = expressions("load_sensitive")[name]
    return "linear" if any(ca.depends_on(expression, sym) for sym in tyre_fields) else ""


_TYRE_FIELDS = ("cornering_stiffness", "camber_stiffness", "compliance_steer")


def format_table(rows: list[tuple[str, ...]], header: tuple[str, ...] | None = None) -> str:
    """Left-aligned text columns (the last column is free-form)."""
    rows = [header, *rows] if header else rows
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]) - 1)]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)) + "  " + row[-1] for row in rows]
    return "\n".join(line.rstrip() for line in lines)


def metrics_report(result: Mapping[str, float], speed: float, lateral_acceleration: float) -> str:
    """The table `rolldesign evaluate` prints."""
    a_y = convert(lateral_acceleration, "m/s**2", "g")
    head = f"at V = {convert(speed, 'm/s', 'km/h'):.4g} km/h, a_y = {a_y:.3g} g"
    tyres = "lateral_acceleration_limit" in result
    header = ("metric", "value", "unit", *(("read at",) if tyres else ()), "meaning")
    text = [head, format_table(metric_rows(result, read_at=tyres), header)]
    if tyres:
        text.append("read at: " + "; ".join(f"{label} = {meaning}" for label, meaning in READ_AT.items()))
    flags = [(flag, format_number(float(result[flag])), meaning) for flag, meaning in FLAGS.items() if flag in result]
    if flags:
        text.append("\n" + format_table(flags, ("flag", "value", "meaning (1 = true)")))
    for axle in ("front", "rear"):
        if result.get(f"wheel_lift_{axle}"):
            text.append(
                f"note: the inner {axle} wheel has lifted (section 4 load {result[f'inner_wheel_load_{axle}']:.4g} N): "
                "its tyre makes no force and the outer tyre carries the axle"
            )
    if result.get("above_critical_speed"):
        text.append(
            f"note: above the critical speed of {convert(result['critical_speed'], 'm/s', 'km/h'):.4g} km/h: the "
            "steady state is unstable, and yaw_rate_gain is that of an unstable equilibrium"
        )
    if not result.get("oscillatory_yaw_mode", 1.0):
        text.append(
            "note: no oscillatory yaw mode at this speed (P'^2 = "
            f"{result['natural_frequency_squared']:.4g} 1/s^2 <= 0): natural frequency and damping are undefined"
        )
    for flag, meaning in FLAGS.items():
        if flag not in _NOTED and result.get(flag, 1.0) == 0.0:
            text.append(f"note: {flag} = 0 ({meaning})")
    return "\n".join(text)


#: Flags whose 0 needs no note (or has its own, above).
_NOTED = {
    "understeering",
    "oversteering",
    "above_critical_speed",
    "oscillatory_yaw_mode",
    "wheel_lift_front",
    "wheel_lift_rear",
}


def finite_or_none(value):
    """A NaN/inf float becomes None (JSON has no NaN); anything else is returned as it is."""
    return None if isinstance(value, float) and not math.isfinite(value) else value


def json_safe(values: Mapping[str, float]) -> dict[str, float | None]:
    """The values with NaN/inf as None (JSON has no NaN)."""
    return {k: finite_or_none(v) for k, v in values.items()}


def response_report(modes, metrics: Mapping[str, float]) -> str:
    """The text `rolldesign response` prints: 3-DOF modes vs the equivalent 2-DOF, step and frequency metrics."""
    hz = lambda w: format_number(w / (2 * math.pi))  # noqa: E731
    where = f"at V = {convert(modes.speed, 'm/s', 'km/h'):.4g} km/h"
    if modes.lateral_acceleration:
        a_y = convert(modes.lateral_acceleration, "m/s**2", "g")
        where += f", linearised at a_y = {a_y:.3g} g (docs/transient.md L1-L5; equivalent 2-DOF at a_y = 0)"
    lines = [f"{where} (3-DOF lateral-yaw-roll model, section 8)"]
    rows = [
        ("yaw (3-DOF)", hz(modes.yaw_natural_frequency), format_number(modes.yaw_damping_ratio)),
        ("yaw (equivalent 2-DOF)", hz(modes.two_dof_natural_frequency), format_number(modes.two_dof_damping_ratio)),
        ("roll (3-DOF)", hz(modes.roll_natural_frequency), format_number(modes.roll_damping_ratio)),
    ]
    lines.append(format_table(rows, ("mode", "natural frequency [Hz]", "damping ratio")))
    if math.isfinite(modes.two_dof_natural_frequency) and not modes.lateral_acceleration:
        dw = modes.yaw_natural_frequency / modes.two_dof_natural_frequency - 1
        dz = modes.yaw_damping_ratio / modes.two_dof_damping_ratio - 1
        lines.append(
            f"roll dynamics change the yaw mode by {100 * dw:+.1f} % in frequency, {100 * dz:+.1f} % in damping"
        )
    lines.append(
        f"largest real eigenvalue {modes.max_real_eigenvalue:.4g} 1/s (stable); "
        f"yaw-mode participation {modes.yaw_mode_participation:.3f} (about 1: nearly pure yaw; 0.5: fully mixed)"
    )
    names = [n for n in metrics if n not in MODE_METRICS]
    lines.append(format_table(metric_rows({n: metrics[n] for n in names}), ("metric", "value", "unit", "meaning")))
    if not math.isfinite(metrics["yaw_rate_peak_time"]):
        lines.append("note: the yaw rate does not overshoot its steady state (peak time inf, overshoot 0)")
    return "\n".join(lines)
