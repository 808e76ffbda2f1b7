"""Requirement checks: a study's targets (each with its pass tolerance) and constraints evaluated on a
given design, in every load case, without optimising (`check`, ``rolldesign check``).

A target passes when |achieved - value| <= its tolerance (`Target.band`: ``tolerance = "0.1 deg/g"``
or ``"2 %"``; default `DEFAULT_TOLERANCE`, 5 % of the value); a constraint when min <= achieved <= max
within the re-evaluation tolerance of the optimiser (1e-6 of its scale), so that a design `optimize`
returned passes the check of its own study. A metric the design has no value of (beyond the limit,
roll-unstable, no oscillatory yaw mode) fails, with the reason.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

from ..car.files import read_toml
from ..errors import InputError, RolldesignError, one_line
from ..model.registry import metric_info
from ..params import Design, Vehicle
from ..report import display_value, format_number, format_table, json_safe
from .case_reads import case_of, expanded
from .encoding import scale_of
from .feasibility import CONSTRAINT_TOLERANCE
from .reevaluation import metric_at
from .result import Result
from .study import DEFAULT_TOLERANCE, STUDY_CAR, Constraint, OperatingPoint, Study, Target
from .study_file import load_study
from .variables import VEHICLE_VARIABLES


@dataclass(frozen=True)
class Requirement:
    """One requirement in one load case, checked (SI values).

    ``kind`` is "target" or "constraint"; a target has ``requested`` and ``tolerance``, a constraint
    ``min`` and/or ``max``. ``margin`` > 0 inside (tolerance - |error| for a target, the distance to the
    nearest bound for a constraint), < 0 outside; ``note`` says why ``achieved`` is missing (NaN).
    """

    kind: str
    metric: str
    case: str | None
    speed: float | None
    lateral_acceleration: float | None
    requested: float | None
    tolerance: float | None
    min: float | None
    max: float | None
    achieved: float
    margin: float
    passed: bool
    note: str = ""

    def to_dict(self) -> dict:
        return json_safe(asdict(self))

    @property
    def label(self) -> str:
        """What is asked, in display units: ``= 3 ± 0.15``, ``>= 3.5``, ``<= 4.5``, ``3.5 .. 4.5``."""
        shown = lambda value: format_number(_display(self.metric, value))  # noqa: E731
        if self.kind == "target":
            return f"= {shown(self.requested)} ± {shown(self.tolerance)}"
        if self.min is not None and self.max is not None:
            return f"{shown(self.min)} .. {shown(self.max)}"
        return f">= {shown(self.min)}" if self.min is not None else f"<= {shown(self.max)}"


def _display(metric: str, value: float) -> float:
    info = metric_info(metric)
    return display_value(value, info.unit, info.display)


@dataclass(frozen=True)
class Check:
    """The outcome of `check`: one `Requirement` row per (requirement, load case)."""

    study: str
    rows: tuple[Requirement, ...]

    @property
    def passed(self) -> bool:
        """Every requirement holds in every case."""
        return all(row.passed for row in self.rows)

    @property
    def failures(self) -> tuple[Requirement, ...]:
        return tuple(row for row in self.rows if not row.passed)

    def to_dict(self) -> dict:
        return {
            "study": self.study,
            "passed": self.passed,
            "failures": len(self.failures),
            "requirements": [row.to_dict() for row in self.rows],
        }

    def table(self) -> str:
        """A readable pass/fail table in display units, headed by the verdict."""
        cases = any(row.case for row in self.rows)
        rows = [
            (
                row.kind,
                row.metric,
                *((row.case or "",) if cases else ()),
                OperatingPoint(row.speed, row.lateral_acceleration).label(),
                row.label,
                format_number(_display(row.metric, row.achieved)) if math.isfinite(row.achieved) else "-",
                format_number(_display(row.metric, row.margin)) if math.isfinite(row.margin) else "-",
                "pass" if row.passed else "FAIL",
                metric_info(row.metric).display,
                row.note,
            )
            for row in self.rows
        ]
        header = ("", "metric", *(("case",) if cases else ()), "at", "required", "achieved", "margin", "", "unit", "")
        failed = len(self.failures)
        verdict = "PASSED: every requirement holds" if not failed else f"FAILED: {failed} of {len(self.rows)} fail"
        return f"{self.study}: {verdict}\n{format_table(rows, header)}"


def _value(study: Study, vehicle: Vehicle, design: Design, item: Target | Constraint) -> tuple[float, str]:
    """The metric of a requirement in its case, or (NaN, why) where the design has none."""
    car = study.vehicle_of(case_of(item) or STUDY_CAR, vehicle)
    try:
        value = metric_at(car, design, item.metric, item.point)
    except RolldesignError as exc:
        return math.nan, one_line(exc)
    return value, "" if math.isfinite(value) else "undefined for this design"


def _target_row(study: Study, vehicle: Vehicle, design: Design, t: Target) -> Requirement:
    if t.value == 0 and (t.tolerance is None or isinstance(t.tolerance, str)):
        given = "the default " + DEFAULT_TOLERANCE if t.tolerance is None else repr(t.tolerance)
        raise InputError(
            f"{t.where} ({t.metric} = 0): a tolerance in % of 0 ({given}) is 0: give an absolute "
            f'tolerance = (e.g. "0.1 {metric_info(t.metric).display}")'
        )
    value, note = _value(study, vehicle, design, t)
    band = t.band
    margin = band - abs(value - t.value) if math.isfinite(value) else -math.inf
    return Requirement(
        "target", t.metric, case_of(t), t.speed, t.lateral_acceleration, t.value, band, None, None,
        value, margin, margin >= 0, note,
    )  # fmt: skip


def _constraint_row(study: Study, vehicle: Vehicle, design: Design, c: Constraint) -> Requirement:
    value, note = _value(study, vehicle, design, c)
    margin = -math.inf
    if math.isfinite(value):
        margin = min(value - c.min if c.min is not None else math.inf, c.max - value if c.max is not None else math.inf)
        if abs(margin) <= CONSTRAINT_TOLERANCE * scale_of(c.max, c.min, value):
            margin = 0.0  # on the bound within the optimiser's re-evaluation tolerance
    return Requirement(
        "constraint", c.metric, case_of(c), c.speed, c.lateral_acceleration, None, None, c.min, c.max,
        value, margin, margin >= 0, note,
    )  # fmt: skip


def _design_from_file(study: Study, path: str | Path) -> tuple[Vehicle, Design]:
    """The design of a car file (e.g. an ``optimize --out`` car.toml), or the baseline changed by the
    keys of a file with only ``[design]``; from a ``[vehicle]`` only the fields the study varies (roll
    damping) are taken."""
    from ..car.files import car_of, overridden

    data = read_toml(path)
    vehicle = study.vehicle
    if "vehicle" in data or "car" in data:
        file_vehicle, design = car_of(data, str(path), Path(path).parent)
        varied = {v.name: getattr(file_vehicle, v.name) for v in study.variables if v.name in VEHICLE_VARIABLES}
        vehicle = vehicle.replace(**varied) if varied else vehicle
        return vehicle, design
    if "design" not in data:
        raise InputError(f"{path}: missing table [design]")
    try:
        return overridden(vehicle, study.design, {"design": data["design"]})  # changes to the baseline
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def check(study: Study | str | Path, design: Design | Result | str | Path | None = None) -> Check:
    """Evaluate a study's requirements on a design, in every load case.

    Parameters
    ----------
    study
        A `Study`, or the path of a study TOML file.
    design
        None: the study's baseline design; a `Design`; a `Result` (its design and varied vehicle
        fields); or the path of a car file (``optimize --out``'s car.toml) or a file with ``[design]``.

    Returns
    -------
    Check
        ``passed``, ``rows`` (one per requirement and case), ``failures``, ``to_dict()``, ``table()``.

    Raises
    ------
    InputError
        A bad study or design file, or a target of value 0 without an absolute tolerance.
    """
    if isinstance(study, (str, Path)):
        study = load_study(study)
    if not isinstance(study, Study):
        raise InputError(f"check: study = {study!r}: expected a Study or the path of a study file")
    vehicle = study.vehicle
    if design is None:
        design = study.design
    elif isinstance(design, Result):
        vehicle, design = design.vehicle, design.design
    elif isinstance(design, (str, Path)):
        vehicle, design = _design_from_file(study, design)
    elif not isinstance(design, Design):
        raise InputError(f"check: design = {design!r}: expected a Design, a Result or the path of a car file")
    flat = expanded(study)
    rows = [_target_row(flat, vehicle, design, t) for t in flat.targets]
    rows += [_constraint_row(flat, vehicle, design, c) for c in flat.constraints]
    return Check(study.name, tuple(rows))


__all__ = ["Check", "Requirement", "check"]
