"""Carpet plots: contours of metrics over a two-parameter sweep, in display units."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..model.registry import metric_info
from ..params import car_field_info
from ..report import display_value
from .style import axis_label, figure, fit_titles, kmh, metric_label, metric_values

if TYPE_CHECKING:
    from ..analysis.parameter_sweep import Sweep


def carpet_figure(result: Sweep, metrics: Sequence[str] | str):
    """Contour ("carpet") plots of metrics over a two-parameter `Sweep`, one panel per metric.

    Raises
    ------
    InputError
        A sweep over other than two parameters.
    """
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if len(result.axes) != 2:
        raise InputError(f"carpet_figure: needs a sweep over 2 parameters, got {len(result.axes)}")
    (x_name, x), (y_name, y) = result.axes.items()
    fig, axes = figure(1, len(metrics), (5.4 * len(metrics), 4.6), squeeze=False)
    xs, x_unit = _display_axis(x_name, x)
    ys, y_unit = _display_axis(y_name, y)
    for ax, name in zip(axes[0], metrics):
        z = metric_values(name, result.metrics[name])
        filled = ax.contourf(xs, ys, z.T, levels=14, cmap="viridis")
        lines = ax.contour(xs, ys, z.T, levels=7, colors="k", linewidths=0.6)
        ax.clabel(lines, fontsize=7, fmt="%.3g")
        fig.colorbar(filled, ax=ax, label=metric_label(name))
        ax.set_xlabel(axis_label(x_name, x_unit))
        ax.set_ylabel(axis_label(y_name, y_unit))
        ax.set_title(f"{metric_info(name).description}", fontsize=9)
    fig.suptitle(f"{', '.join(metrics)} over {x_name} and {y_name}\nat {_point(result)}")
    return fit_titles(fig)


def sweep_figure(result: Sweep, metrics: Sequence[str] | str):
    """A sweep over one quantity as lines (one panel per metric), over two as a carpet (`carpet_figure`),
    titled with the operating point.

    Raises
    ------
    InputError
        A sweep over more than two quantities.
    """
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if len(result.axes) == 2:
        return carpet_figure(result, metrics)
    if len(result.axes) != 1:
        raise InputError(f"sweep_figure: needs a sweep over 1 or 2 quantities, got {len(result.axes)}")
    ((x_name, x),) = result.axes.items()
    xs, x_unit = _display_axis(x_name, x)
    columns = min(3, len(metrics))
    rows = -(-len(metrics) // columns)
    fig, axes = figure(rows, columns, (4.6 * columns, 3.4 * rows + 0.8), squeeze=False)
    for ax in axes.ravel()[len(metrics) :]:
        ax.set_visible(False)
    for ax, name in zip(axes.ravel(), metrics):
        ax.plot(xs, metric_values(name, result.metrics[name]), "-", color="C0")
        ax.set_xlabel(axis_label(x_name, x_unit))
        ax.set_ylabel(metric_label(name))
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"Sweep of {x_name} at {_point(result)}")
    return fit_titles(fig)


def _point(result: Sweep) -> str:
    return f"{kmh(result.speed)}, a_y = {result.lateral_acceleration / 9.80665:.3g} g"


def _display_axis(name: str, values: np.ndarray) -> tuple[np.ndarray, str]:
    info = car_field_info(name)
    return display_value(values, info["unit"], info["display"]), info["display"]


__all__ = ["carpet_figure", "sweep_figure"]
