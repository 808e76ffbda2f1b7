"""How a `Result` shows itself in a notebook: one short line (``repr``), HTML tables of its targets,
constraints and design in display units with pass/FAIL shown (``_repr_html_``), and DataFrames
(`to_pandas`) of its requirement rows, its metrics before and after, and its load cases."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import InputError
from ..model.registry import metric_info
from ..params import Vehicle
from ..report import display_value, format_number
from ..rich_display import html_sections, html_table, optional
from .result_tables import CASE_FIELDS, CSV_HEADER, csv_rows
from .study import OperatingPoint
from .variables import variable_units

if TYPE_CHECKING:
    from .result import Result

#: The tables `ResultDisplay.to_pandas` makes.
TABLES = ("requirements", "metrics", "cases")


def _shown(metric: str, value: float | None) -> str:
    if value is None:
        return "-"
    info = metric_info(metric)
    return format_number(display_value(value, info.unit, info.display))


def _verdict(passed: bool, active: bool = False) -> str:
    return ("pass" if passed else "FAIL") + (", active" if active else "")


class ResultDisplay:
    """The notebook side of `Result` (a mixin: it reads the Result's fields, holds none)."""

    def __repr__(self: Result) -> str:
        head = "SOLVED" if self.success else "NOT SOLVED"
        passed = sum(t.passed for t in self.targets), sum(c.passed for c in self.constraints)
        active = sum(c.active for c in self.constraints)
        return (
            f"<Result {head} ({self.solver}: {self.status}, {self.iterations} iterations): "
            f"targets {passed[0]}/{len(self.targets)} pass, constraints {passed[1]}/{len(self.constraints)} pass "
            f"({active} active), {len(self.variables)} variables; .report() or .to_pandas() for the tables>"
        )

    def _repr_html_(self: Result) -> str:
        head = "SOLVED: all constraints hold" if self.success else f"NOT SOLVED: the design is {self.design_status}"
        caption = f"{head} ({self.solver}: {self.status}, {self.iterations} iterations)"
        tables = [f"<b>{caption}</b>"]
        if self.targets:
            rows = [
                (t.metric, t.case or "", OperatingPoint(t.speed, t.lateral_acceleration).label(),
                 _shown(t.metric, t.requested), _shown(t.metric, t.baseline), _shown(t.metric, t.achieved),
                 _shown(t.metric, t.tolerance), _verdict(t.passed), metric_info(t.metric).display)
                for t in self.targets
            ]  # fmt: skip
            header = ("metric", "case", "at", "requested", "before", "achieved", "tolerance", "", "unit")
            tables.append(html_table(header, rows, "Targets"))
        if self.constraints:
            rows = [
                (c.metric, c.case or "", OperatingPoint(c.speed, c.lateral_acceleration).label(),
                 _shown(c.metric, c.min), _shown(c.metric, c.max), _shown(c.metric, c.baseline),
                 _shown(c.metric, c.value), _shown(c.metric, c.margin), _verdict(c.passed, c.active),
                 metric_info(c.metric).display)
                for c in self.constraints
            ]  # fmt: skip
            header = ("metric", "case", "at", "min", "max", "before", "after", "margin", "", "unit")
            tables.append(html_table(header, rows, "Constraints"))
        rows = []
        for name in self.variables:
            unit, display, _ = variable_units(name)
            before, after = (display_value(self.variable_value(name, w), unit, display) for w in ("before", "after"))
            rows.append((name, format_number(before), format_number(after), display))
        tables.append(html_table(("variable", "before", "after", "unit"), rows, "Design"))
        return html_sections(*tables, notes=[self.message, *self.notes] if self.message else self.notes)

    def to_pandas(self: Result, table: str = "requirements"):
        """A table of the result as a pandas DataFrame (SI; ``attrs["units"]`` where columns have one).

        Parameters
        ----------
        table
            "requirements": one row per target, constraint and variable, the columns of `to_csv`;
            "metrics": one row per metric, its value before and after at ``metrics_point``;
            "cases": one row per load case, its mass, CG and inertias (`CASE_FIELDS`).

        Needs pandas (the ``notebook`` extra).
        """
        pd = optional("pandas", "Result.to_pandas")
        if table == "requirements":
            return pd.DataFrame(csv_rows(self), columns=[c.split(" [")[0] for c in CSV_HEADER])
        if table == "metrics":
            names = [n for n in self.metrics_after if n in self.metrics_before]
            frame = pd.DataFrame(
                {
                    "before": [self.metrics_before[n] for n in names],
                    "after": [self.metrics_after[n] for n in names],
                    "unit": [_unit(n) for n in names],
                },
                index=pd.Index(names, name="metric"),
            )
            frame.attrs["speed"] = self.metrics_point.speed
            frame.attrs["lateral_acceleration"] = self.metrics_point.lateral_acceleration
            return frame
        if table == "cases":
            frame = pd.DataFrame(
                [[getattr(car, f) for f in CASE_FIELDS] for _, car in self.cases],
                columns=list(CASE_FIELDS),
                index=pd.Index([name for name, _ in self.cases], name="case"),
            )
            frame.attrs["units"] = {f: Vehicle.field_info(f)["unit"] for f in CASE_FIELDS}
            return frame
        raise InputError(f"to_pandas: table = {table!r}: expected one of {', '.join(map(repr, TABLES))}")


def _unit(name: str) -> str:
    try:
        return metric_info(name).unit or "1"
    except KeyError:
        return "1"  # a flag


__all__ = ["TABLES", "ResultDisplay"]
