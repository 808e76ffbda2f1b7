"""The design change of an optimisation: where each variable sits in its bounds, and each target and
constraint relative to what was asked, baseline vs optimum."""

from __future__ import annotations

from ..optimization.result import Result
from ..optimization.study import Study
from ..optimization.variables import variable_units
from ..report import display_value
from .style import GRID, figure, figure_legend


def design_change_figure(study: Study, result: Result):
    """Left: each variable's position in [lower, upper], baseline vs optimum.
    Right: each target and constraint, baseline vs optimum, relative to the requested value/bound."""
    fig, (left, right) = figure(1, 2, (12, 0.5 * max(len(study.variables), 4) + 2.2))
    names = [v.name for v in study.variables]
    for row, variable in enumerate(study.variables):
        unit, display, _ = variable_units(variable.name)
        before = (result.variable_value(variable.name, "before") - variable.lower) / variable.scale
        after = (result.variable_value(variable.name) - variable.lower) / variable.scale
        left.annotate("", xy=(after, row), xytext=(before, row), arrowprops={"arrowstyle": "->", "color": "0.4"})
        left.plot(before, row, "o", color="0.6", label="baseline" if row == 0 else None)
        left.plot(after, row, "o", color="C0", label="optimum" if row == 0 else None)
        low = display_value(variable.lower, unit, display)
        high = display_value(variable.upper, unit, display)
        names[row] = f"{variable.name}\n[{low:.3g}, {high:.3g}] {display}"
    left.set_yticks(range(len(names)), names, fontsize=8)
    left.set_xlim(-0.05, 1.05)
    left.set_xlabel("position within bounds [-] (0 = lower, 1 = upper)")
    left.set_title("Design variables: baseline vs optimum")
    left.invert_yaxis()
    left.grid(True, axis="x", **GRID)

    labels, before, after = [], [], []
    for t in result.targets:
        scale = abs(t.requested) or abs(t.baseline) or 1.0
        labels.append(f"target {t.metric}")
        before.append((t.baseline - t.requested) / scale)
        after.append((t.achieved - t.requested) / scale)
    for c in result.constraints:
        bound = c.max if c.max is not None else c.min
        sign = 1.0 if c.max is not None else -1.0
        scale = abs(bound) or abs(c.baseline) or 1.0
        labels.append(f"{'max' if c.max is not None else 'min'} {c.metric}")
        before.append(sign * (c.baseline - bound) / scale)
        after.append(sign * (c.value - bound) / scale)
    rows = range(len(labels))
    right.axvline(0.0, color="k", lw=0.8)
    right.plot(before, rows, "o", color="0.6", label="baseline")
    right.plot(after, rows, "o", color="C0", label="optimum")
    right.set_yticks(list(rows), labels, fontsize=8)
    right.yaxis.tick_right()
    right.invert_yaxis()
    right.set_xlabel("target: relative error [-]; constraint: relative excess [-] (<= 0 holds)")
    right.set_title("Requirements: baseline vs optimum" + ("" if result.success else "  (NOT SOLVED)"))
    right.grid(True, axis="x", **GRID)
    figure_legend(fig, left)
    fig.suptitle(f"{study.name}: {'solved' if result.success else result.status}")
    return fig


__all__ = ["design_change_figure"]
