"""Local sensitivities as bars: the largest elasticities of each metric to the car's parameters."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .style import axis_label, figure, kmh

if TYPE_CHECKING:
    from ..analysis.local_sensitivity import Sensitivity


def sensitivity_figure(result: Sensitivity, metrics: Sequence[str] | None = None, top: int = 10):
    """Horizontal bars of the ``top`` largest elasticities of each metric (default: the first four).

    Blue: the metric grows with the parameter; red: it falls. `Sensitivity.figure` returns it.
    """
    metrics = list(metrics or result.metrics[:4])
    fig, axes = figure(1, len(metrics), (5.5 * len(metrics), 0.42 * top + 1.8), squeeze=False)
    for ax, metric in zip(axes[0], metrics):
        rows = result.ranked(metric, top)
        names = [r[0].split(".", 1)[1] for r in rows]
        values = [r[2] if np.isfinite(r[2]) else 0.0 for r in rows]
        ax.barh(range(len(rows)), values, color=["C3" if v < 0 else "C0" for v in values])
        ax.set_yticks(range(len(rows)), names, fontsize=8)
        ax.invert_yaxis()
        ax.axvline(0, color="k", lw=0.8)
        ax.set_xlabel(axis_label(f"elasticity of {metric}", "% per % of the parameter"))
        ax.set_title(f"{metric}: parameters compared", fontsize=10)
    g = result.lateral_acceleration / 9.80665
    fig.suptitle(f"Which parameters move each metric most, at {kmh(result.speed)}, {g:.2g} g")
    return fig


__all__ = ["sensitivity_figure"]
