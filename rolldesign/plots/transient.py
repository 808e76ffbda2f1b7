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
from .style import GRID, axis_label, figure, figure_legend, fit_titles, kmh, outside_legend, plain_log_ticks

G = 9.80665
DEG = math.pi / 180
_MODELS = (("3dof", "3-DOF (with roll dynamics)", "-"), ("2dof", "equivalent 2-DOF (section 7)", "--"))


def _operating_point(speed: float, lateral_acceleration: float) -> str:
    """Where a response figure was made: speed and the lateral acceleration the 3-DOF model is linearised at."""
    if lateral_acceleration == 0:
        return f"{kmh(speed)}, a_y = 0 (linearised about straight running)"
    return f"{kmh(speed)}, 3-DOF linearised at a_y = {lateral_acceleration / G:.3g} g (2-DOF at a_y = 0)"


def step_figure(vehicle: Vehicle, design: Design, speed: float, duration: float = 3.0, lateral_acceleration=0.0):
    """Yaw rate [deg/s per deg], lateral acceleration [g per deg], roll angle [deg per deg] after a step
    (increments about the steady state at ``lateral_acceleration`` [m/s^2])."""
    t = np.linspace(0.0, duration, 601)
    fig, axes = figure(3, 1, (7, 8.4), sharex=True)
    scales = (
        ("yaw_rate", 1.0, axis_label("yaw rate", "deg/s per deg")),
        ("lateral_acceleration", DEG / G, axis_label("$a_y$", "g per deg")),
        ("roll_angle", 1.0, axis_label("roll angle", "deg per deg")),
    )
    for model, label, style in _MODELS:
        r = transient.step_response(vehicle, design, speed, t, model, lateral_acceleration)
        for ax, (name, scale, ylabel) in zip(axes, scales):
            ax.plot(t, r.outputs[name] * scale, style, label=label)
            ax.set_ylabel(ylabel)
    for ax in axes:
        ax.grid(True, **GRID)
    figure_legend(fig, axes[0])
    axes[-1].set_xlabel(axis_label("time", "s"))
    fig.suptitle(
        f"Step steer (per deg road-wheel angle) at {_operating_point(speed, lateral_acceleration)}: "
        "3-DOF vs equivalent 2-DOF"
    )
    return fit_titles(fig)


def bode_figure(vehicle: Vehicle, design: Design, speed: float, lateral_acceleration: float = 0.0):
    """Gain and phase of yaw rate, lateral acceleration and roll angle per steer over 0.05-10 Hz."""
    f = np.geomspace(0.05, 10.0, 400)
    fig, axes = figure(2, 3, (12, 6.4), sharex=True)
    columns = (
        ("yaw_rate", 1.0, "yaw rate", "deg/s per deg"),
        ("lateral_acceleration", DEG / G, "$a_y$", "g per deg"),
        ("roll_angle", 1.0, "roll angle", "deg per deg"),
    )
    for model, label, style in _MODELS:
        r = transient.frequency_response(vehicle, design, speed, f, model, lateral_acceleration)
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
    fig.suptitle(
        f"Frequency response per steer at {_operating_point(speed, lateral_acceleration)}: 3-DOF vs equivalent 2-DOF"
    )
    return fit_titles(fig)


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


#: Damping ratios drawn as rays from the origin in the root locus.
DAMPING_RAYS = (0.3, 0.5, 0.7)


def locus_window(poles: np.ndarray) -> float:
    """How far left the root locus shows [1/s]: the dominant poles (eq. R1 of docs/exploration.md),
    i.e. 1.5 x the largest of |Re| of the complex poles and |Im| of all poles (at least 1 1/s); the
    fast real poles of low speeds lie further left and are only counted in an annotation."""
    poles = np.asarray(poles, dtype=complex).ravel()
    poles = poles[np.isfinite(poles)]
    complex_ = poles[np.abs(poles.imag) > 1e-9]
    reach = max([*np.abs(complex_.real), *np.abs(poles.imag), 1.0 / 1.5])
    return 1.5 * float(reach)


def root_locus_figure(vehicle: Vehicle, design: Design, max_speed_kmh: float = 200.0, over_speed=None):
    """Eigenvalues over speed 5 km/h to ``max_speed_kmh`` at a_y = 0: 3-DOF yaw and roll modes and the
    2-DOF roots, zoomed on the dominant poles (`locus_window`); rays of constant damping ratio.

    ``over_speed``: the `modes_over_speed` result, if already computed.
    """
    m, skipped = over_speed or modes_over_speed(vehicle, design, max_speed_kmh)
    locus = transient.locus_of(vehicle, design, m)
    speeds = locus.speeds
    fig, ax = figure(size=(8.4, 5.6))
    speeds_kmh = speeds * 3.6
    left = -locus_window(np.concatenate([locus.yaw.ravel(), locus.roll.ravel(), locus.two_dof.ravel()]))
    for data, label, marker in ((locus.yaw, "3-DOF yaw", "o"), (locus.roll, "3-DOF roll", "s")):
        sc = ax.scatter(
            data.real.ravel(),
            data.imag.ravel(),
            c=np.repeat(speeds_kmh, 2),
            s=12,
            marker=marker,
            cmap="viridis",
            vmin=speeds_kmh.min(),
            vmax=speeds_kmh.max(),
            label=label,
        )
    ax.scatter(
        locus.two_dof.real.ravel(),
        locus.two_dof.imag.ravel(),
        c="none",
        s=14,
        edgecolors="red",
        linewidths=0.6,
        label="equivalent 2-DOF",
    )
    fig.colorbar(sc, ax=ax, label=axis_label("speed", "km/h"), pad=0.02)
    top = max(float(np.nanmax(np.abs(np.concatenate([locus.yaw, locus.roll, locus.two_dof]).imag))), 1.0) * 1.15
    for zeta in DAMPING_RAYS:
        reach = min(-left / zeta, top / math.sqrt(1 - zeta**2))
        x, y = -zeta * reach, math.sqrt(1 - zeta**2) * reach
        ax.plot([0, x], [0, y], color="0.75", lw=0.7, zorder=0)
        ax.plot([0, x], [0, -y], color="0.75", lw=0.7, zorder=0)
        ax.annotate(f"ζ = {zeta}", (0.8 * x, 0.8 * y), fontsize=7, color="0.45", ha="right", va="bottom")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlim(left, -0.08 * left)
    ax.set_ylim(-top, top)
    beyond = [(z, V) for data in (locus.yaw, locus.roll) for z, V in zip(data, speeds_kmh) for z in z if z.real < left]
    if beyond:
        fastest = min(beyond, key=lambda zv: zv[0].real)
        ax.annotate(
            f"◀ {len(beyond)} fast real 3-DOF poles further left (low speeds, to {fastest[0].real:.0f} 1/s at "
            f"{fastest[1]:.0f} km/h)",
            (0.01, 0.02),
            xycoords="axes fraction",
            fontsize=8,
            color="0.3",
        )
    ax.set_xlabel(axis_label("real part", "1/s"))
    ax.set_ylabel(axis_label("imaginary part", "rad/s"))
    title = f"Root locus at a_y = 0, 5-{max_speed_kmh:.0f} km/h: 3-DOF modes vs equivalent 2-DOF"
    if skipped:
        title += f" ({len(skipped)} speeds without converged modes left out)"
    ax.set_title(title, fontsize=10)
    ax.grid(True, **GRID)
    outside_legend(ax)
    return fit_titles(fig)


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
    fig.suptitle("Modes over speed at a_y = 0 (straight running): 3-DOF vs equivalent 2-DOF")
    return fit_titles(fig)


def save_response_figures(
    vehicle: Vehicle, design: Design, speed: float, out: Path, lateral_acceleration: float = 0.0
) -> list[Path]:
    """Write step.png, bode.png (at ``speed`` and ``lateral_acceleration``), root_locus.png and
    modes_over_speed.png (over speed, at a_y = 0: their titles say so) into ``out``; return the paths."""
    over_speed = modes_over_speed(vehicle, design)  # computed once for both figures
    figures = {
        "step.png": step_figure(vehicle, design, speed, lateral_acceleration=lateral_acceleration),
        "bode.png": bode_figure(vehicle, design, speed, lateral_acceleration),
        "root_locus.png": root_locus_figure(vehicle, design, over_speed=over_speed),
        "modes_over_speed.png": modes_over_speed_figure(vehicle, design, over_speed=over_speed),
    }
    return [save_figure(fig, out / name, dpi=110) for name, fig in figures.items()]
