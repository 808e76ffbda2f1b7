"""The Pareto front of two objectives, in display units."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..optimization.messages import at_label
from .style import GRID, figure, fit_titles, metric_label, metric_values, outside_legend

if TYPE_CHECKING:
    from ..optimization.pareto_front import ParetoFront


def pareto_figure(front: ParetoFront):
    """The front of a `ParetoFront` (`rolldesign.pareto`), each point marked by whether it was solved."""
    first, second = front.first_objective, front.second_objective
    x = metric_values(first.metric, front.first)
    y = metric_values(second.metric, front.second)
    fig, ax = figure(size=(8.4, 4.8))
    ax.plot(x, y, "-", color="0.6", zorder=1)
    ax.scatter(x[front.success], y[front.success], color="C0", zorder=2, label="Pareto-optimal design")
    if (~front.success).any():
        ax.scatter(x[~front.success], y[~front.success], color="C3", marker="x", zorder=2, label="not solved")

    def label(objective) -> str:
        return f"{metric_label(objective.metric)}{at_label(objective.point)} ({objective.sense[:3]}.)"

    ax.set_xlabel(label(first))
    ax.set_ylabel(label(second))
    ax.grid(True, **GRID)
    outside_legend(ax)
    ax.set_title(f"Pareto front (epsilon-constraint): {first.metric} vs {second.metric}")
    return fit_titles(fig)


__all__ = ["pareto_figure"]
