"""The design change of an optimisation: where each variable sits in its bounds, and each target and
constraint relative to what was asked, baseline vs the design found, with the physical values."""

from __future__ import annotations

import math

from ..model.registry import metric_info
from ..optimization.result import Result
from ..optimization.study import OperatingPoint, Study
from ..optimization.variables import variable_units
from ..report import display_value, format_number
from .style import GRID, figure, figure_legend, fit_titles


def _found(result: Result) -> str:
    """What the design found is: "optimum" only when the study is solved."""
    return "optimum" if result.success else "design shown (NOT optimal)"


def _shown(metric: str, value: float) -> str:
    info = metric_info(metric)
    return format_number(display_value(value, info.unit, info.display)) if math.isfinite(value) else "undefined"


def _requirement_rows(result: Result) -> list[tuple[str, float, float, str]]:
    """(label, baseline excess, found excess, "before -> after unit") per target and constraint.

    A target's excess is its relative error; a constraint's the relative amount by which the value
    passes its nearer bound (<= 0: it holds); a two-sided constraint is one row with both bounds.
    """
    rows = []
    for t in result.targets:
        scale = abs(t.requested) or abs(t.baseline) or 1.0
        at = OperatingPoint(t.speed, t.lateral_acceleration).label()
        label = f"target {t.metric} = {_shown(t.metric, t.requested)} {metric_info(t.metric).display}".rstrip()
        label += f" at {at}" if at else ""
        label += f" [case {t.case}]" if t.case else ""
        values = f"{_shown(t.metric, t.baseline)} -> {_shown(t.metric, t.achieved)} {metric_info(t.metric).display}"
        rows.append((label, (t.baseline - t.requested) / scale, (t.achieved - t.requested) / scale, values))
    for c in result.constraints:
        scale = max(abs(b) for b in (c.min, c.max, c.baseline) if b is not None and math.isfinite(b)) or 1.0

        def excess(value: float, c=c, scale=scale) -> float:
            sides = [
                (c.min - value) if c.min is not None else -math.inf,
                (value - c.max) if c.max is not None else -math.inf,
            ]
            return max(sides) / scale

        info = metric_info(c.metric)
        if c.min is not None and c.max is not None:
            label = f"{_shown(c.metric, c.min)} <= {c.metric} <= {_shown(c.metric, c.max)}"
        elif c.min is not None:
            label = f"{c.metric} >= {_shown(c.metric, c.min)}"
        else:
            label = f"{c.metric} <= {_shown(c.metric, c.max)}"
        at = OperatingPoint(c.speed, c.lateral_acceleration).label()
        label = f"{label} {info.display}".rstrip() + (f" at {at}" if at else "")
        label += f" [case {c.case}]" if c.case else ""
        values = f"{_shown(c.metric, c.baseline)} -> {_shown(c.metric, c.value)} {info.display}"
        rows.append((label, excess(c.baseline), excess(c.value), values))
    return rows


def design_change_figure(study: Study, result: Result):
    """Left: each variable's position in [lower, upper], baseline vs the design found, with both values
    in display units. Right: each target and constraint, baseline vs the design found, relative to
    the requested value or bound (two-sided constraints with both bounds), with both values."""
    requirements = _requirement_rows(result)
    height = 0.55 * max(len(study.variables), len(requirements), 4) + 2.4
    fig, (left, right) = figure(1, 2, (14, height))
    found = _found(result)
    names = []
    for row, variable in enumerate(study.variables):
        unit, display, _ = variable_units(variable.name)
        before_value, after_value = result.variable_value(variable.name, "before"), result.variable_value(variable.name)
        before = (before_value - variable.lower) / variable.scale
        after = (after_value - variable.lower) / variable.scale
        left.annotate("", xy=(after, row), xytext=(before, row), arrowprops={"arrowstyle": "->", "color": "0.4"})
        left.plot(before, row, "o", color="0.6", label="baseline" if row == 0 else None)
        left.plot(after, row, "o", color="C0", label=found if row == 0 else None)
        shown = lambda x, unit=unit, display=display: format_number(display_value(x, unit or "", display or ""))  # noqa: E731
        bounds = f"[{shown(variable.lower)}, {shown(variable.upper)}] {display}".rstrip()
        names.append(f"{variable.name} {bounds}\n{shown(before_value)} -> {shown(after_value)} {display}".rstrip())
    left.set_yticks(range(len(names)), names, fontsize=8)
    left.set_xlim(-0.05, 1.05)
    left.set_ylim(len(names) - 0.4, -0.6)
    left.set_xlabel("position within bounds [-] (0: lower, 1: upper)", fontsize=9)
    left.set_title(f"Design variables: baseline vs {found}")
    left.grid(True, axis="x", **GRID)

    for row, (_, before, after, _) in enumerate(requirements):
        right.plot(before, row, "o", color="0.6")
        right.plot(after, row, "o", color="C0")
    right.axvline(0.0, color="k", lw=0.8)
    right.set_yticks(range(len(requirements)), [f"{r[0]}\n{r[3]}" for r in requirements], fontsize=8)
    right.set_ylim(len(requirements) - 0.4, -0.6)
    right.yaxis.tick_right()
    right.set_xlabel("target: relative error; constraint: relative excess over its bound (<= 0 holds) [-]", fontsize=9)
    right.set_title(f"Requirements: baseline vs {found}")
    right.grid(True, axis="x", **GRID)
    figure_legend(fig, left)
    fig.suptitle(f"{study.name}: {'solved' if result.success else 'NOT solved (' + result.status + ')'}")
    return fit_titles(fig)


__all__ = ["design_change_figure"]
