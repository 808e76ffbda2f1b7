"""Transient-response figures: step steer, Bode plots, root locus and modes over speed (3-DOF vs 2-DOF).

"with roll" is the 3-DOF model of section 8; "2-DOF" is the equivalent 2-DOF model of section 7 (steady
roll included, roll dynamics neglected), so the difference is what roll dynamics add.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..analysis import transient
from ..errors import TransientError
from ..output import save_figure
from ..params import Design, Vehicle
from .style import GRID, axis_label, figure, figure_legend, kmh, outside_legend, plain_log_ticks

G = 9.80665
DEG = math.pi / 180
_MODELS = (("3dof", "3-DOF (with roll dynamics)", "-"), ("2dof", "equivalent 2-DOF (section 7)", "--"))


def step_figure(vehicle: Vehicle, design: Design, speed: float, duration: float = 3.0):
    """Yaw rate [deg/s per deg], lateral acceleration [g per deg], roll angle [deg per deg] after a step."""
    t = np.linspace(0.0, duration, 601)
    fig, axes = figure(3, 1, (7, 8.4), sharex=True)
    scales = (
        ("yaw_rate", 1.0, axis_label("yaw rate", "deg/s per deg")),
        ("lateral_acceleration", DEG / G, axis_label("$a_y$", "g per deg")),
        ("roll_angle", 1.0, axis_label("roll angle", "deg per deg")),
    )
    for model, label, style in _MODELS:
        r = transient.step_response(vehicle, design, speed, t, model)
        for ax, (name, scale, ylabel) in zip(axes, scales):
            ax.plot(t, r.outputs[name] * scale, style, label=label)
            ax.set_ylabel(ylabel)
    for ax in axes:
        ax.grid(True, **GRID)
    figure_legend(fig, axes[0])
    axes[-1].set_xlabel(axis_label("time", "s"))
    fig.suptitle(f"Step steer (per deg road-wheel angle) at {kmh(speed)}: 3-DOF vs equivalent 2-DOF")
    return fig


def bode_figure(vehicle: Vehicle, design: Design, speed: float):
    """Gain and phase of yaw rate, lateral acceleration and roll angle per steer over 0.05-10 Hz."""
    f = np.geomspace(0.05, 10.0, 400)
    fig, axes = figure(2, 3, (12, 6.4), sharex=True)
    columns = (
        ("yaw_rate", 1.0, "yaw rate", "deg/s per deg"),
        ("lateral_acceleration", DEG / G, "$a_y$", "g per deg"),
        ("roll_angle", 1.0, "roll angle", "deg per deg"),
    )
    for model, label, style in _MODELS:
        r = transient.frequency_response(vehicle, design, speed, f, model)
        for col, (name, scale, quantity, unit) in enumerate(columns):
            g = r.outputs[name]
            axes[0, col].loglog(f, np.abs(g) * scale, style, label=label)
            axes[1, col].semilogx(f, np.degrees(np.unwrap(np.angle(g))), style, label=label)
            axes[0, col].set_title(f"{quantity} per steer")
            axes[0, col].set_ylabel(axis_label("gain", unit))
    for col in range(3):
        axes[1, col].set_ylabel(axis_label("phase", "deg"))
        axes[1, col].set_xlabel(axis_label("frequency", "Hz"))
        for row in range(2):
            axes[row, col].grid(True, which="both", **GRID)
        plain_log_ticks(axes[0, col].yaxis)  # gains as "6", "0.2", not "6x10^0"
        plain_log_ticks(axes[1, col].xaxis)
    figure_legend(fig, axes[0, 0])
    fig.suptitle(f"Frequency response per steer at {kmh(speed)}: 3-DOF vs equivalent 2-DOF")
    return fig


def _speeds(max_speed_kmh: float) -> np.ndarray:
    return np.linspace(5.0, max_speed_kmh, 80) / 3.6


def modes_over_speed(vehicle: Vehicle, design: Design, max_speed_kmh: float = 200.0) -> tuple[list, list]:
    """The `transient.Modes` at 80 speeds from 5 km/h to ``max_speed_kmh``, and the speeds [m/s] at
    which the modes are not defined (left out)."""
    found, skipped = [], []
    for V in _speeds(max_speed_kmh):
        try:
            found.append(transient.modes(vehicle, design, float(V)))
        except TransientError:
            skipped.append(V)
    return found, skipped


def root_locus_figure(vehicle: Vehicle, design: Design, max_speed_kmh: float = 200.0, over_speed=None):
    """Eigenvalues over speed 5 km/h to ``max_speed_kmh``: 3-DOF yaw and roll modes and the 2-DOF roots.

    ``over_speed``: the `modes_over_speed` result, if already computed.
    """
    m, skipped = over_speed or modes_over_speed(vehicle, design, max_speed_kmh)
    locus = transient.locus_of(vehicle, design, m)
    speeds = locus.speeds
    fig, ax = figure(size=(8.4, 6))
    speeds_kmh = speeds * 3.6
    for data, label, marker in ((locus.yaw, "3-DOF yaw", "o"), (locus.roll, "3-DOF roll", "s")):
        sc = ax.scatter(
            data.real.ravel(),
            data.imag.ravel() / (2 * math.pi),
            c=np.repeat(speeds_kmh, 2),
            s=12,
            marker=marker,
            cmap="viridis",
            label=label,
        )
    ax.scatter(
        locus.two_dof.real.ravel(),
        locus.two_dof.imag.ravel() / (2 * math.pi),
        c="none",
        s=14,
        edgecolors="red",
        linewidths=0.6,
        label="equivalent 2-DOF",
    )
    fig.colorbar(sc, ax=ax, label=axis_label("speed", "km/h"))
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel(axis_label("real part", "1/s"))
    ax.set_ylabel(axis_label("imaginary part", "Hz"))
    title = f"Root locus, 5-{max_speed_kmh:.0f} km/h: 3-DOF modes vs equivalent 2-DOF"
    if skipped:
        title += f" ({len(skipped)} speeds without converged modes left out)"
    ax.set_title(title, fontsize=10)
    ax.grid(True, **GRID)
    outside_legend(ax)
    return fig


def modes_over_speed_figure(vehicle: Vehicle, design: Design, max_speed_kmh: float = 200.0, over_speed=None):
    """Natural frequency [Hz] and damping ratio over speed: 3-DOF yaw and roll vs the 2-DOF omega_n', zeta'.

    ``over_speed``: the `modes_over_speed` result, if already computed.
    """
    m, _ = over_speed or modes_over_speed(vehicle, design, max_speed_kmh)
    speeds_kmh = np.array([x.speed for x in m]) * 3.6
    fig, (top, bottom) = figure(2, 1, (7, 7.4), sharex=True)
    rows = (
        ("3-DOF yaw", [x.yaw_natural_frequency for x in m], [x.yaw_damping_ratio for x in m], "-"),
        ("3-DOF roll", [x.roll_natural_frequency for x in m], [x.roll_damping_ratio for x in m], "-."),
        ("equivalent 2-DOF yaw", [x.two_dof_natural_frequency for x in m], [x.two_dof_damping_ratio for x in m], "--"),
    )
    for label, wn, zeta, style in rows:
        top.plot(speeds_kmh, np.array(wn) / (2 * math.pi), style, label=label)
        bottom.plot(speeds_kmh, zeta, style, label=label)
    top.set_ylabel(axis_label("natural frequency", "Hz"))
    bottom.set_ylabel(axis_label("damping ratio", ""))
    bottom.set_xlabel(axis_label("speed", "km/h"))
    for ax in (top, bottom):
        ax.grid(True, **GRID)
    figure_legend(fig, top)
    fig.suptitle("Modes over speed: 3-DOF vs equivalent 2-DOF")
    return fig


def save_response_figures(vehicle: Vehicle, design: Design, speed: float, out: Path) -> list[Path]:
    """Write step.png, bode.png, root_locus.png, modes_over_speed.png into ``out``; return the paths."""
    over_speed = modes_over_speed(vehicle, design)  # computed once for both figures
    figures = {
        "step.png": step_figure(vehicle, design, speed),
        "bode.png": bode_figure(vehicle, design, speed),
        "root_locus.png": root_locus_figure(vehicle, design, over_speed=over_speed),
        "modes_over_speed.png": modes_over_speed_figure(vehicle, design, over_speed=over_speed),
    }
    return [save_figure(fig, out / name, dpi=110) for name, fig in figures.items()]
