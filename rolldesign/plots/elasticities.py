"""Local sensitivities as bars: for each metric, the parameters that move it most, as elasticities
(% per %) with the derivative in engineering units (display unit of the metric per display unit of
the parameter) written at each bar."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.ticker import MaxNLocator

from .style import GRID, axis_label, figure, kmh

if TYPE_CHECKING:
    from ..analysis.local_sensitivity import Sensitivity


def sensitivity_figure(
    result: Sensitivity, metrics: Sequence[str] | None = None, top: int = 10, parameters: str = "design"
):
    """Horizontal bars of the ``top`` largest elasticities of each metric (default: the first four), two
    panels per row, ranked as `Sensitivity.ranked` (design parameters by default; ``parameters`` =
    "vehicle" or "all" on request).

    Bar length: |elasticity|; blue: the metric grows with the parameter (derivative > 0), red: it
    falls. Each bar carries its derivative in display units, which also shows the effect of a
    parameter whose value is 0 (no elasticity).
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
        sizes = np.array([abs(r[2]) if np.isfinite(r[2]) else 0.0 for r in ranked])
        colors = ["C0" if derivative > 0 else "C3" for _, derivative, _ in ranked]
        ax.barh(range(len(ranked)), sizes, color=colors, height=0.7)
        ax.set_yticks(range(len(ranked)), [r[0] for r in ranked], fontsize=9)
        ax.invert_yaxis()
        ax.set_xlim(0.0, 2.3 * max(float(sizes.max()) if sizes.size else 0.0, 1e-12))  # room for the text
        ax.xaxis.set_major_locator(MaxNLocator(nbins=4))
        for row, (name, _, _) in enumerate(ranked):
            text = f" {result.display_derivative(metric, name)}"
            ax.text(sizes[row], row, text, va="center", ha="left", fontsize=8, color="0.2")
        ax.set_xlabel(axis_label("|elasticity|", "% change of the metric per % of the parameter"), fontsize=9)
        ax.set_title(metric, fontsize=10)
        ax.grid(True, axis="x", **GRID)
        if not ranked:
            ax.text(0.5, 0.5, f"no {parameters} parameter moves {metric}", transform=ax.transAxes, ha="center")
    g = result.lateral_acceleration / 9.80665
    which = {"design": "design parameters", "vehicle": "vehicle parameters", "all": "parameters"}[parameters]
    fig.suptitle(
        f"Which {which} move each metric most, at {kmh(result.speed)}, {g:.2g} g "
        "(blue: the metric grows with the parameter, red: it falls; text: the derivative)"
    )
    return fig


__all__ = ["sensitivity_figure"]
