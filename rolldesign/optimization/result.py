"""What `optimize` returns: the design, tables of targets and constraints, and a readable report."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from ..model.registry import metric_info
from ..output import write_csv
from ..params import Design, Vehicle, car_field_info
from ..report import display_factor, display_value, finite_or_none, format_number, format_table, json_safe
from .result_display import ResultDisplay
from .result_tables import CSV_HEADER, cases_table, csv_rows
from .study import OperatingPoint
from .variables import baseline_value, variable_units

if TYPE_CHECKING:
    from ..car.suspension import Suspension

#: IPOPT return statuses of a converged solve (any other status leaves the last iterate).
CONVERGED_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def _solver_label(solver: str) -> str:
    return {"ipopt": "IPOPT", "sqpmethod": "SQP"}.get(solver, solver.replace("ipopt", "IPOPT", 1))


def _shown(metric: str, value: float | None) -> str:
    if value is None:
        return "-"
    info = metric_info(metric)
    return format_number(display_value(value, info.unit, info.display))


def _unit(metric: str) -> str:
    return metric_info(metric).display


@dataclass(frozen=True)
class TargetResult:
    """One target: requested and achieved values (SI), error = achieved - requested."""

    metric: str
    speed: float | None
    lateral_acceleration: float | None
    requested: float
    achieved: float
    baseline: float
    weight: float
    #: The load case (None: the study has no [[case]] tables).
    case: str | None = None
    #: The pass band: |error| <= tolerance passes (SI; `Target.band`).
    tolerance: float = math.inf

    @property
    def error(self) -> float:
        return self.achieved - self.requested

    @property
    def margin(self) -> float:
        """tolerance - |error| (> 0 inside the band, < 0 outside; -inf where the design has no value)."""
        return self.tolerance - abs(self.error) if math.isfinite(self.achieved) else -math.inf

    @property
    def passed(self) -> bool:
        return self.margin >= 0

    def to_dict(self) -> dict:
        return {
            **json_safe(asdict(self)),
            "error": finite_or_none(self.error),
            "margin": finite_or_none(self.margin),
            "passed": self.passed,
        }


@dataclass(frozen=True)
class ConstraintResult:
    """One constraint at the returned design (SI).

    ``margin`` is the distance to the nearest bound (> 0 inside, < 0 violated); ``multiplier`` is
    IPOPT's Lagrange multiplier in objective units per SI unit of the metric (CasADi sign convention:
    > 0 when the upper bound is active, < 0 when the lower one is); d(objective)/d(bound) = -multiplier.
    ``violation`` is the least violation the elastic problem found when the constraints conflict.
    """

    metric: str
    speed: float | None
    lateral_acceleration: float | None
    min: float | None
    max: float | None
    value: float
    baseline: float
    margin: float
    active: bool
    multiplier: float
    violation: float = 0.0
    #: The load case (None: the study has no [[case]] tables).
    case: str | None = None

    @property
    def passed(self) -> bool:
        """The bound holds (``margin`` is 0 within the re-evaluation tolerance, 1e-6 of its scale)."""
        return math.isfinite(self.value) and self.margin >= 0

    def to_dict(self) -> dict:
        return {**json_safe(asdict(self)), "passed": self.passed}


@dataclass(frozen=True)
class RequirementSensitivity:
    """Post-optimal sensitivity of the objective to one requirement (target value or bound).

    ``derivative`` = d(objective*)/d(requirement) in objective units per SI unit (from IPOPT's
    multipliers); ``per_percent`` = the objective change for a 1 % change of the requirement's scale,
    the number to rank requirements by cost.
    """

    requirement: str
    value: float
    derivative: float
    per_percent: float

    def to_dict(self) -> dict:
        return json_safe(asdict(self))


@dataclass(frozen=True, repr=False)  # repr, _repr_html_ and to_pandas: ResultDisplay
class Result(ResultDisplay):
    """The outcome of `optimize`.

    ``success`` is true only when IPOPT converged *and* every constraint holds on independent
    re-evaluation. Otherwise ``design`` is the best design found (the least-violation design when the
    constraints conflict), never an optimum: read ``message`` and ``conflicts``.
    """

    success: bool
    status: str
    message: str
    vehicle: Vehicle
    design: Design
    baseline: Design
    baseline_vehicle: Vehicle
    variables: tuple[str, ...]
    objective: float
    targets: tuple[TargetResult, ...]
    constraints: tuple[ConstraintResult, ...]
    metrics_point: OperatingPoint
    metrics_before: Mapping[str, float]  # every metric at metrics_point (evaluated when first read)
    metrics_after: Mapping[str, float]
    iterations: int
    solve_time: float
    starts: int = 1
    starts_reached: int = 1
    conflicts: tuple[ConstraintResult, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)
    requirement_sensitivities: tuple[RequirementSensitivity, ...] = ()
    target_gradients: tuple[tuple[int, str, float], ...] = ()  # (target index, variable, d metric / d variable, SI)
    #: The solver whose answer this is: "ipopt", "sqpmethod" or "ipopt after sqpmethod (<its status>)".
    solver: str = "ipopt"
    #: Where the study reads the equivalent 2-DOF yaw mode: the exact 3-DOF counterparts (`proxy_watch`).
    proxy_watch: Sequence = ()  # (a LazyProxyWatch: evaluated on first read)
    #: The car's suspension hardware (theory section 12) at the answer and at the baseline; None without.
    suspension: Suspension | None = None
    baseline_suspension: Suspension | None = None
    #: The load cases (name, that case's car with the returned design's varied fields); () without [[case]].
    cases: tuple[tuple[str, Vehicle], ...] = ()

    @property
    def car(self) -> tuple[Vehicle, Design]:
        """(vehicle, design) of the returned design: the study's car with its varied fields."""
        return self.vehicle, self.design

    def variable_value(self, name: str, which: str = "after") -> float:
        if which == "after":
            return baseline_value(name, self.vehicle, self.design, self.suspension)
        return baseline_value(name, self.baseline_vehicle, self.baseline, self.baseline_suspension)

    def implied_roll_parameters(self) -> dict[str, tuple[float, float]]:
        """Design field -> (before, after) for every roll parameter the car's hardware determines (SI)."""
        if self.suspension is None:
            return {}
        return {
            name: (getattr(self.baseline, name), getattr(self.design, name))
            for name in self.suspension.design_fields(self.vehicle, design=self.design)
        }

    def metric_at(self, metric: str, point: OperatingPoint) -> float:
        """A metric of the returned design at an operating point (SI)."""
        from ..model.evaluation import evaluate

        speed = point.speed if point.speed is not None else self.metrics_point.speed
        return evaluate(self.vehicle, self.design, speed, point.lateral_acceleration or 0.0)[metric]

    @property
    def design_status(self) -> str:
        """What ``design`` is: "optimal", or why it is not (the last iterate, the least-violation design...)."""
        if self.success:
            return "optimal"
        if self.conflicts:
            return "not optimal: the least-violation design (the constraints conflict)"
        if self.status not in CONVERGED_STATUSES:
            return f"not optimal: IPOPT's last iterate (IPOPT stopped: {self.status})"
        return "not optimal: a constraint fails at IPOPT's answer"

    def to_dict(self, timing: bool = True) -> dict:
        """JSON-ready dictionary (SI values; NaN/inf become None).

        Parameters
        ----------
        timing
            Include ``solve_time`` (wall-clock seconds). Without it the dictionary depends only on
            the study, so the same study gives byte-identical JSON (the command line leaves it out).
        """
        data = {
            "success": self.success,
            "optimal": self.success,
            "status": self.status,
            "solver": self.solver,
            "design_status": self.design_status,
            "message": self.message,
            "design": self.design.to_dict(),
            "baseline_design": self.baseline.to_dict(),
            "variables": {
                name: {"before": self.variable_value(name, "before"), "after": self.variable_value(name)}
                for name in self.variables
            },
            "implied_roll_parameters": {
                name: {"before": before, "after": after}
                for name, (before, after) in self.implied_roll_parameters().items()
            },
            "roll_damping": self.vehicle.roll_damping,
            "objective": finite_or_none(self.objective),
            "metrics": {
                "speed": self.metrics_point.speed,
                "lateral_acceleration": self.metrics_point.lateral_acceleration,
                "before": json_safe(self.metrics_before),
                "after": json_safe(self.metrics_after),
            },
            "targets": [t.to_dict() for t in self.targets],
            "constraints": [c.to_dict() for c in self.constraints],
            "conflicts": [c.to_dict() for c in self.conflicts],
            "notes": list(self.notes),
            "requirement_sensitivities": [r.to_dict() for r in self.requirement_sensitivities],
            "target_gradients": [
                {
                    "target": self.targets[i].metric,
                    "case": self.targets[i].case,
                    "variable": name,
                    "derivative": finite_or_none(value),
                }
                for i, name, value in self.target_gradients
            ],
            "proxy_watch": [w.to_dict() for w in self.proxy_watch],
            "cases": {name: car.to_dict() for name, car in self.cases},
            "iterations": self.iterations,
            "solve_time": self.solve_time,
            "starts": self.starts,
            "starts_reached": self.starts_reached,
        }
        if not timing:
            del data["solve_time"]
        return data

    def to_csv(self, path) -> Path:
        """Write the result's tables as CSV (atomically): one row per target, constraint (per load case)
        and variable, SI values; the header names each column with its unit, and the ``unit`` column
        gives the SI unit of a row's values. Returns the path."""
        return write_csv(path, CSV_HEADER, csv_rows(self))

    def report(self) -> str:
        """A readable report in display units: outcome, targets, constraints, design before -> after."""
        head = "SOLVED: all constraints hold" if self.success else "NOT SOLVED: the design below is NOT OPTIMAL"
        if self.success and any(note.startswith("targets not reached") for note in self.notes):
            head += "; the targets are not all reached (see the notes)"
        lines = [
            f"{head} ({_solver_label(self.solver)}: {self.status}, {self.iterations} iterations, "
            f"{self.solve_time * 1e3:.1f} ms"
            + (f", {self.starts_reached}/{self.starts} starts reached the best" if self.starts > 1 else "")
            + ")"
        ]
        if self.message:
            lines.append(self.message)
        if self.cases:
            lines += ["", "Load cases", cases_table(self.cases)]
        if self.targets:
            cases = any(t.case for t in self.targets)
            rows = [
                (
                    t.metric,
                    *((t.case,) if cases else ()),
                    OperatingPoint(t.speed, t.lateral_acceleration).label(),
                    _shown(t.metric, t.requested),
                    _shown(t.metric, t.baseline),
                    _shown(t.metric, t.achieved),
                    _shown(t.metric, t.error),
                    _shown(t.metric, t.tolerance),
                    "pass" if t.passed else "FAIL",
                    _unit(t.metric),
                )
                for t in self.targets
            ]
            header = ("metric", *(("case",) if cases else ()), "at", "requested", "before", "achieved", "error")
            lines += ["", "Targets", format_table(rows, (*header, "tolerance", "", "unit"))]
        if self.constraints:
            cases = any(c.case for c in self.constraints)
            rows = [
                (
                    c.metric,
                    *((c.case,) if cases else ()),
                    OperatingPoint(c.speed, c.lateral_acceleration).label(),
                    _shown(c.metric, c.min),
                    _shown(c.metric, c.max),
                    _shown(c.metric, c.baseline),
                    _shown(c.metric, c.value),
                    _shown(c.metric, c.margin),
                    ("pass" if c.passed else "FAIL") + (", active" if c.active else ""),
                    _unit(c.metric),
                )
                for c in self.constraints
            ]
            header = ("metric", *(("case",) if cases else ()), "at", "min", "max", "before", "after", "margin")
            lines += ["", "Constraints", format_table(rows, (*header, "", "unit"))]
        rows = []
        for name in self.variables:
            unit, display, _ = variable_units(name)
            before = display_value(self.variable_value(name, "before"), unit, display)
            after = display_value(self.variable_value(name), unit, display)
            rows.append((name, format_number(before), format_number(after), display))
        title = "Design" if self.success else f"Design (NOT OPTIMAL{self.design_status.removeprefix('not optimal')})"
        lines += ["", title, format_table(rows, ("variable", "before", "after", "unit"))]
        implied = self.implied_roll_parameters()
        if implied:
            rows = []
            for name, (before, after) in implied.items():
                info = car_field_info(name)
                shown_before, shown_after = (display_value(x, info["unit"], info["display"]) for x in (before, after))
                rows.append((name, format_number(shown_before), format_number(shown_after), info["display"]))
            lines += [
                "",
                "Roll parameters the hardware implies (theory section 12)",
                format_table(rows, ("parameter", "before", "after", "unit")),
            ]
        if self.target_gradients:
            rows = []
            for i, name, value in self.target_gradients:
                target = self.targets[i]
                if not (math.isfinite(value) and math.isfinite(target.achieved)):
                    continue  # no derivative of a value that is undefined there (e.g. beyond the limit)
                unit, display, _ = variable_units(name)
                info = metric_info(target.metric)
                shown = value * display_factor(info.unit, info.display) / display_factor(unit, display)
                rows.append(
                    (
                        target.metric + (f" ({target.case})" if target.case else ""),
                        OperatingPoint(target.speed, target.lateral_acceleration).label(),
                        name,
                        format_number(shown),
                        f"{info.display or '-'} per {display}",
                    )
                )
            if rows:
                lines += [
                    "",
                    "How each variable moves each target at the returned design",
                    format_table(rows, ("target", "at", "variable", "derivative", "unit")),
                ]
        costly = [r for r in self.requirement_sensitivities if abs(r.per_percent) > 1e-12][:6]
        if costly:
            rows = [(r.requirement, f"{r.per_percent:+.3g}") for r in costly]
            lines += [
                "",
                "What the requirements cost (objective change if each moves by 1 % of its scale)",
                format_table(rows, ("requirement", "d objective")),
            ]
        lines += self._proxy_lines()
        for note in self.notes:
            lines += ["", f"note: {note}"]
        return "\n".join(lines)

    def _proxy_lines(self) -> list[str]:
        """The proxy watch: equivalent 2-DOF metrics the study reads next to the exact 3-DOF ones."""
        lines = []
        for watch in self.proxy_watch:
            rows = [
                (name, _shown(name, watch.before[name]), _shown(name, watch.after[name]), _unit(name))
                for name in watch.before
            ]
            at = OperatingPoint(watch.speed, None).label()
            lines += [
                "",
                f"Equivalent 2-DOF proxy vs exact 3-DOF model at {at}",
                format_table(rows, ("metric", "before", "after", "unit")),
            ]
            if watch.warning:
                lines.append(f"warning: {watch.warning}")
        return lines
