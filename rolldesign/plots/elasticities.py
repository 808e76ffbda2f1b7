"""Local sensitivities as bars: for each metric, the parameters that move it most over their ranges
(derivative x range width, docs/theory.md S1, in the metric's display unit), with the derivative in
engineering units (display unit of the metric per display unit of the parameter) and the elasticity
(% per %) written at each bar."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.ticker import MaxNLocator

from ..model.registry import metric_info
from .style import GRID, axis_label, figure, fit_titles, kmh

if TYPE_CHECKING:
    from ..analysis.local_sensitivity import Sensitivity


def sensitivity_figure(
    result: Sensitivity, metrics: Sequence[str] | None = None, top: int = 10, parameters: str = "design"
):
    """Horizontal bars of the ``top`` largest effects over the range of each metric (default: the first
    four), two panels per row, ranked as `Sensitivity.ranked` (design parameters by default;
    ``parameters`` = "vehicle" or "all" on request).

    Bar length: |effect over the parameter's range| in the metric's display unit; blue: the metric
    grows with the parameter (derivative > 0), red: it falls. Each bar carries its derivative in
    display units and its elasticity.
    """
    metrics = list(metrics or result.metrics[:4])
    columns = min(2, len(metrics))
    rows = -(-len(metrics) // columns)
    height = max(3.2, 0.34 * top + 1.5)
    fig, axes = figure(rows, columns, (7.2 * columns, height * rows), squeeze=False)
    for ax in axes.ravel()[len(metrics) :]:
        ax.set_visible(False)
    for ax, metric in zip(axes.ravel(), metrics):
        ranked = result.ranked(metric, top, parameters)
        effects = [result.effect(metric, name) for name, _, _ in ranked]
        sizes = np.array([abs(e) if np.isfinite(e) else 0.0 for e in effects])
        colors = ["C0" if derivative > 0 else "C3" for _, derivative, _ in ranked]
        ax.barh(range(len(ranked)), sizes, color=colors, height=0.7)
        ax.set_yticks(range(len(ranked)), [r[0] for r in ranked], fontsize=9)
        ax.invert_yaxis()
        ax.set_xlim(0.0, 2.6 * max(float(sizes.max()) if sizes.size else 0.0, 1e-12))  # room for the text
        ax.xaxis.set_major_locator(MaxNLocator(nbins=4))
        for row, (name, _, elasticity) in enumerate(ranked):
            shown = f"{elasticity:.3g}" if np.isfinite(elasticity) else "undefined"
            text = f" {result.display_derivative(metric, name)}; elasticity {shown}"
            ax.text(sizes[row], row, text, va="center", ha="left", fontsize=8, color="0.2")
        ax.set_xlabel(axis_label("|change over the parameter's range|", metric_info(metric).display or "-"), fontsize=9)
        ax.set_title(metric, fontsize=10)
        ax.grid(True, axis="x", **GRID)
        if not ranked:
            ax.text(0.5, 0.5, f"no {parameters} parameter moves {metric}", transform=ax.transAxes, ha="center")
    g = result.lateral_acceleration / 9.80665
    which = {"design": "design parameters", "vehicle": "vehicle parameters", "all": "parameters"}[parameters]
    fig.suptitle(
        f"Which {which} move each metric most over their ranges, at {kmh(result.speed)}, a_y = {g:.2g} g\n"
        "(bar: derivative x range; blue: the metric grows with the parameter, red: it falls)"
    )
    return fit_titles(fig)


__all__ = ["sensitivity_figure"]
