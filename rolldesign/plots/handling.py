"""The handling diagram: steer beyond Ackermann against lateral acceleration, vs the linear model."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..units import convert
from .style import GRID, axis_label, fit_titles, outside_legend

if TYPE_CHECKING:
    from ..analysis.diagram import HandlingDiagram


def handling_diagram_figure(diagram: HandlingDiagram):
    """delta - l/R [deg] against a_y [g] of a `HandlingDiagram`, with the linear line and the limit.

    A matplotlib `Figure` of the object API (no pyplot state); `HandlingDiagram.figure` returns it.
    """
    from matplotlib.figure import Figure  # the object API: no pyplot state, no display needed

    g = convert(1.0, "g", "m/s**2")
    a_g = diagram.lateral_acceleration / g
    fig = Figure(figsize=(8.4, 4.8), layout="constrained")
    ax = fig.add_subplot()
    label = {"linear": "linear tyres", "load_sensitive": "load-sensitive tyres"}.get(
        diagram.kind, "Magic Formula tyres"
    )
    gradient = convert(diagram.linear_understeer_gradient, "rad/(m/s**2)", "deg/g")
    linear = diagram.kind == "linear"  # then the curve is the linear model's line: one entry, not two
    curve = f"{label} (the linear model), A'l = {gradient:.3g} deg/g" if linear else label
    ax.plot(a_g, np.degrees(diagram.values["understeer_angle"]), color="C0", lw=2, label=curve)
    span = np.array([min(0.0, a_g.min()), max(0.0, a_g.max())])
    if not linear:
        ax.plot(
            span,
            np.degrees(diagram.linear_understeer_gradient * span * g),
            color="0.4",
            ls="--",
            lw=1,
            label=f"linear model, A'l = {gradient:.3g} deg/g",
        )
    if diagram.lateral_acceleration_limit is not None:
        limit = diagram.lateral_acceleration_limit / g
        saturates = (
            "front saturates: limit understeer" if diagram.limit_axle == "front" else "rear saturates: limit oversteer"
        )
        ax.axvline(limit, color="C3", ls=":", lw=1.5, label=f"limit {limit:.3f} g\n({saturates})")
        if a_g.min() < 0:
            ax.axvline(-limit, color="C3", ls=":", lw=1.5)
    ax.axhline(0.0, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel(axis_label("lateral acceleration $a_y$", "g"))
    ax.set_ylabel(axis_label(r"steer beyond Ackermann $\delta - l/R$", "deg"))
    speed = convert(diagram.speed, "m/s", "km/h")
    versus = "" if linear else " vs the linear model"
    ax.set_title(f"Handling diagram at V = {speed:.4g} km/h: {label}{versus}")
    ax.grid(True, **GRID)
    outside_legend(ax)
    return fit_titles(fig)


__all__ = ["handling_diagram_figure"]
