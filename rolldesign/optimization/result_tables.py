"""The tables of a `Result` outside its report: the CSV rows of `Result.to_csv` and the load-case table."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..model.registry import metric_info
from ..params import Vehicle
from ..report import display_value, format_number, format_table
from .variables import variable_units

if TYPE_CHECKING:
    from .result import Result

#: Columns of `Result.to_csv` (values SI; ``unit`` is the SI unit of each row's values).
CSV_HEADER = (
    "kind",
    "name",
    "case",
    "speed [m/s]",
    "lateral_acceleration [m/s**2]",
    "requested",
    "tolerance",
    "min",
    "max",
    "before",
    "after",
    "margin",
    "passed",
    "unit",
)

#: The car numbers a report shows per load case.
CASE_FIELDS = (
    "mass",
    "sprung_mass",
    "cg_to_front_axle",
    "cg_height",
    "yaw_inertia",
    "roll_inertia",
    "cornering_stiffness_front",
    "cornering_stiffness_rear",
)


def _si_unit(metric: str) -> str:
    return metric_info(metric).unit or "1"


def csv_rows(result: Result) -> list[tuple]:
    """One row per target, constraint and variable of ``result``, in `CSV_HEADER` order (SI)."""
    rows = []
    for t in result.targets:
        rows.append(
            ("target", t.metric, t.case, t.speed, t.lateral_acceleration, t.requested, t.tolerance, None, None,
             t.baseline, t.achieved, t.margin, t.passed, _si_unit(t.metric))
        )  # fmt: skip
    for c in result.constraints:
        rows.append(
            ("constraint", c.metric, c.case, c.speed, c.lateral_acceleration, None, None, c.min, c.max,
             c.baseline, c.value, c.margin, c.passed, _si_unit(c.metric))
        )  # fmt: skip
    for name in result.variables:
        before, after = result.variable_value(name, "before"), result.variable_value(name)
        rows.append(
            ("variable", name, None, None, None, None, None, None, None, before, after, None, None,
             variable_units(name)[0] or "1")
        )  # fmt: skip
    return rows


def cases_table(cases: tuple[tuple[str, Vehicle], ...]) -> str:
    """The load cases side by side: mass, CG, inertias and cornering stiffnesses in display units."""
    rows = []
    for name in CASE_FIELDS:
        info = Vehicle.field_info(name)
        values = [format_number(display_value(getattr(car, name), info["unit"], info["display"])) for _, car in cases]
        rows.append((name, *values, info["display"]))
    return format_table(rows, ("", *(name for name, _ in cases), "unit"))
