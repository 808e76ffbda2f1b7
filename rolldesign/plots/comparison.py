"""Before and after an optimisation: the handling diagram, the step steer and the yaw-rate gain over
speed of the baseline against the design found, at the study's speed (written by ``optimize --out``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis import transient
from ..analysis.diagram import handling_diagram
from ..errors import RolldesignError
from ..model.evaluation import evaluate
from ..optimization.result import Result
from ..output import save_figure
from ..units import convert
from .style import GRID, axis_label, figure, figure_legend, fit_titles, kmh

DEG = np.pi / 180


def _cars(result: Result) -> tuple[tuple[str, object, object, str], ...]:
    found = "optimum" if result.success else "design shown (NOT optimal)"
    return (
        ("baseline", result.baseline_vehicle, result.baseline, "0.5"),
        (found, result.vehicle, result.design, "C0"),
    )


def handling_comparison_figure(result: Result):
    """delta - l/R [deg] against a_y [g], baseline vs the design found, at the study's speed."""
    speed = result.metrics_point.speed
    fig, ax = figure(1, 1, (8.0, 4.8))
    limits = []
    for label, vehicle, design, color in _cars(result):
        try:
            diagram = handling_diagram(vehicle, design, speed)
        except RolldesignError as exc:  # e.g. a design unstable in roll: nothing to draw, say so
            ax.plot([], [], color=color, label=f"{label}: {exc}")
            continue
        a_g = convert(1.0, "m/s**2", "g") * diagram.lateral_acceleration
        gradient = convert(diagram.linear_understeer_gradient, "rad/(m/s**2)", "deg/g")
        ax.plot(
            a_g,
            np.degrees(diagram["understeer_angle"]),
            color=color,
            lw=2,
            label=f"{label}, A'l = {gradient:.3g} deg/g",
        )
        if diagram.lateral_acceleration_limit is not None:
            limits.append(diagram.lateral_acceleration_limit)
            ax.axvline(convert(diagram.lateral_acceleration_limit, "m/s**2", "g"), color=color, ls=":", lw=1.2)
    ax.axhline(0.0, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel(axis_label("lateral acceleration $a_y$", "g"))
    ax.set_ylabel(axis_label(r"steer beyond Ackermann $\delta - l/R$", "deg"))
    ax.set_title(
        f"Handling diagram at {kmh(speed)}: baseline vs {_cars(result)[1][0]}" + (" (dotted: limits)" if limits else "")
    )
    ax.grid(True, **GRID)
    figure_legend(fig, ax)
    return fit_titles(fig)


def step_comparison_figure(result: Result, duration: float = 3.0):
    """Yaw rate and roll angle per degree of steer after a step, baseline vs the design found (3-DOF)."""
    speed = result.metrics_point.speed
    t = np.linspace(0.0, duration, 601)
    fig, axes = figure(2, 1, (7.0, 6.0), sharex=True)
    for label, vehicle, design, color in _cars(result):
        try:
            response = transient.step_response(vehicle, design, speed, t)
        except RolldesignError as exc:
            axes[0].plot([], [], color=color, label=f"{label}: {exc}")
            continue
        axes[0].plot(t, response.outputs["yaw_rate"], color=color, label=label)  # (1/s per rad) = deg/s per deg
        axes[1].plot(t, response.outputs["roll_angle"], color=color)
    axes[0].set_ylabel(axis_label("yaw rate", "deg/s per deg"))
    axes[1].set_ylabel(axis_label("roll angle", "deg per deg"))
    axes[1].set_xlabel(axis_label("time", "s"))
    for ax in axes:
        ax.grid(True, **GRID)
    figure_legend(fig, axes[0])
    fig.suptitle(f"Step steer at {kmh(speed)} (3-DOF): baseline vs {_cars(result)[1][0]}")
    return fit_titles(fig)


def yaw_gain_comparison_figure(result: Result, max_speed_kmh: float = 200.0):
    """Steady yaw-rate gain r/delta [1/s] over speed, baseline vs the design found (theory 6.45)."""
    speeds = np.linspace(5.0, max_speed_kmh, 80) / 3.6
    fig, ax = figure(1, 1, (7.5, 4.6))
    for label, vehicle, design, color in _cars(result):
        try:
            gain = evaluate(vehicle, design, speeds, metrics=["yaw_rate_gain"])["yaw_rate_gain"]
        except RolldesignError as exc:
            ax.plot([], [], color=color, label=f"{label}: {exc}")
            continue
        ax.plot(speeds * 3.6, gain, color=color, lw=2, label=label)
    ax.axvline(
        result.metrics_point.speed * 3.6,
        color="0.7",
        ls="--",
        lw=1,
        label=f"study speed {kmh(result.metrics_point.speed)}",
    )
    ax.set_xlabel(axis_label("speed", "km/h"))
    ax.set_ylabel(axis_label(r"yaw-rate gain $r/\delta$", "1/s"))
    ax.set_title(f"Steady yaw-rate gain over speed: baseline vs {_cars(result)[1][0]}")
    ax.grid(True, **GRID)
    figure_legend(fig, ax)
    return fit_titles(fig)


#: File name -> figure of `comparison_figures`.
COMPARISONS = {
    "handling_comparison.png": handling_comparison_figure,
    "step_comparison.png": step_comparison_figure,
    "yaw_gain_comparison.png": yaw_gain_comparison_figure,
}


def save_comparison_figures(result: Result, out: Path) -> list[Path]:
    """Write the before/after figures of `COMPARISONS` into ``out`` (each atomically); their paths."""
    written = []
    for name, make in COMPARISONS.items():
        save_figure(make(result), out / name, dpi=120)
        written.append(out / name)
    return written


__all__ = [
    "handling_comparison_figure",
    "save_comparison_figures",
    "step_comparison_figure",
    "yaw_gain_comparison_figure",
]
