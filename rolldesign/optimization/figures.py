"""Figures of an optimisation result: where each variable sits in its bounds, before and after."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..report import display_value  # noqa: E402
from .result import Result  # noqa: E402
from .study import Study  # noqa: E402
from .variables import variable_units  # noqa: E402


def design_change_figure(study: Study, result: Result):
    """Left: each variable's position in [lower, upper], baseline vs optimum.
    Right: each target and constraint, baseline vs optimum, relative to the requested value/bound."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 0.5 * max(len(study.variables), 4) + 1.8))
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
    left.set_xlabel("position within bounds (0 = lower, 1 = upper)")
    left.set_title("Design variables")
    left.invert_yaxis()
    left.legend(loc="lower right", fontsize=8)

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
    right.set_xlabel("target: relative error; constraint: relative excess (<= 0 holds)")
    right.set_title("Targets and constraints" + ("" if result.success else "  (NOT SOLVED)"))
    right.legend(loc="lower right", fontsize=8)
    fig.suptitle(f"{study.name}: {'solved' if result.success else result.status}")
    fig.tight_layout()
    return fig


__all__ = ["design_change_figure"]
