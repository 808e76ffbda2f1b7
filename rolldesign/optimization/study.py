"""A design study: the car, the baseline design, design variables, targets, constraints, objective.

Everything is validated on construction and converted to SI, so a `Study` built in code and one read
from a TOML file (`load_study`) are the same object. See the README ("Design studies") for the format.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from ..car.loadcase import LoadCase
from ..car.plausibility import warn_if_implausible
from ..car.suspension import Suspension
from ..errors import InputError, StudyWarning, suggest
from ..model.compiled import registry, tyre_kind
from ..model.registry import METRICS, TYRE_METRICS, metric_info
from ..params import Design, Vehicle
from ..units import convert, shown, to_si
from . import hardware_variables
from .variables import VEHICLE_VARIABLES, Variable, baseline_value, variable_units

#: Every metric name of every tyre model kind (a study checks its car's kind in `Study`).
KNOWN_METRICS = {**METRICS, **TYRE_METRICS}


def _finite_positive_weight(value: object, where: str) -> float:
    weight = to_si(value, "", where)
    if weight < 0:
        raise InputError(f"{where} = {shown(value, weight)}: expected a weight >= 0")
    return weight


@dataclass(frozen=True)
class OperatingPoint:
    """Where a metric is read: speed [m/s] and steady lateral acceleration [m/s^2] (both optional)."""

    speed: float | None = None
    lateral_acceleration: float | None = None

    def label(self) -> str:
        from ..units import convert

        parts = []
        if self.speed is not None:
            parts.append(f"{convert(self.speed, 'm/s', 'km/h'):.4g} km/h")
        if self.lateral_acceleration is not None:
            parts.append(f"{convert(self.lateral_acceleration, 'm/s**2', 'g'):.3g} g")
        return ", ".join(parts)


def _metric_and_point(metric: str, speed: object, lateral_acceleration: object, where: str) -> OperatingPoint:
    if not isinstance(metric, str):
        raise InputError(f"{where}: metric = {metric!r}: expected a metric name (a string)")
    if metric not in KNOWN_METRICS:
        raise InputError(f"{where}: unknown metric {metric!r}{suggest(str(metric), KNOWN_METRICS)}")
    # what a metric needs is its linear definition's (a_y = 0 is a meaningful default for the
    # understeer gradient of a load-sensitive car, whose graph depends on a_y)
    info = METRICS.get(metric) or TYRE_METRICS[metric]
    point_speed = None if speed is None else to_si(speed, "m/s", f"{where}.speed")
    if point_speed is not None and point_speed <= 0:
        raise InputError(f"{where}.speed = {shown(speed, point_speed)}: expected a forward speed > 0")
    a_y = (
        None if lateral_acceleration is None else to_si(lateral_acceleration, "m/s**2", f"{where}.lateral_acceleration")
    )
    if info.needs_speed and point_speed is None:
        raise InputError(f'{where}: metric {metric!r} depends on speed: give speed = (e.g. "100 km/h")')
    if point_speed is not None and not info.needs_speed:
        warnings.warn(
            f"{where}: speed = {shown(speed, point_speed)} is ignored: {metric!r} does not depend on speed",
            StudyWarning,
            stacklevel=2,
        )
    elif point_speed is not None:
        warn_if_implausible("speed", point_speed, "m/s", f"{where}.speed")
    if info.needs_lateral_acceleration and a_y is None:
        raise InputError(
            f'{where}: metric {metric!r} is read at a lateral acceleration: give lateral_acceleration = (e.g. "0.5 g")'
        )
    return OperatingPoint(point_speed, a_y)


class _ReadAtPoint:
    """A metric read at an operating point: checks the metric and converts ``speed`` and
    ``lateral_acceleration`` in place (the subclasses are frozen dataclasses with those fields).

    ``cases`` names the load cases it applies to (None: every case of the study).
    """

    metric: str | None
    speed: float | None
    lateral_acceleration: float | None
    cases: tuple[str, ...] | None

    def _resolve_cases(self, where: str) -> None:
        cases = self.cases
        if cases is None:
            return
        names = [cases] if isinstance(cases, str) else cases
        if isinstance(names, Mapping) or not hasattr(names, "__iter__"):
            raise InputError(f"{where}: cases = {cases!r}: expected a case name or a list of names")
        names = tuple(names)
        if not names or not all(isinstance(n, str) and n for n in names):
            raise InputError(f"{where}: cases = {cases!r}: expected a case name or a non-empty list of names")
        if len(set(names)) != len(names):
            raise InputError(f"{where}: case {next(n for n in names if names.count(n) > 1)!r} is named twice")
        object.__setattr__(self, "cases", names)

    def _resolve_point(self, where: str) -> None:
        point = _metric_and_point(self.metric, self.speed, self.lateral_acceleration, where)
        object.__setattr__(self, "speed", point.speed)
        object.__setattr__(self, "lateral_acceleration", point.lateral_acceleration)

    @property
    def point(self) -> OperatingPoint:
        return OperatingPoint(self.speed, self.lateral_acceleration)


#: The pass tolerance of a target without ``tolerance =``: 5 % of its value (a check of a target of
#: value 0 needs an explicit absolute tolerance).
DEFAULT_TOLERANCE = "5 %"


def _tolerance(value: object, unit: str, where: str) -> float | str:
    """A tolerance as given: ``"x %"`` (kept as the string ``"x %"``) or an absolute value (SI float) >= 0."""
    if isinstance(value, str) and value.strip().endswith("%"):
        number = value.strip()[:-1].strip()
        try:
            percent = float(number)
        except ValueError:
            raise InputError(f"{where} = {value!r}: expected a percentage such as '2 %'") from None
        if not (math.isfinite(percent) and percent >= 0):
            raise InputError(f"{where} = {value!r}: expected a percentage >= 0")
        return f"{percent:g} %"
    number = to_si(value, unit, where)
    if number < 0:
        raise InputError(f"{where} = {shown(value, number)}: expected a tolerance >= 0")
    return number


@dataclass(frozen=True)
class Target(_ReadAtPoint):
    """A least-squares target: weight * ((metric - value) / scale)^2 in the objective."""

    metric: str
    value: float
    weight: float = 1.0
    speed: float | None = None
    lateral_acceleration: float | None = None
    cases: tuple[str, ...] | None = None
    #: The pass band of a requirement check (`rolldesign.check`): an absolute value (SI or a unit string,
    #: ``"0.1 deg/g"``) or a percentage of ``value`` (``"2 %"``); None: `DEFAULT_TOLERANCE`.
    tolerance: float | str | None = None
    where: str = field(default="target", compare=False, repr=False)

    def __post_init__(self) -> None:
        self._resolve_point(self.where)
        self._resolve_cases(self.where)
        unit = metric_info(self.metric).unit or ""
        object.__setattr__(self, "value", to_si(self.value, unit, f"{self.where}.value"))
        object.__setattr__(self, "weight", _finite_positive_weight(self.weight, f"{self.where}.weight"))
        if self.tolerance is not None:
            object.__setattr__(self, "tolerance", _tolerance(self.tolerance, unit, f"{self.where}.tolerance"))

    @property
    def band(self) -> float:
        """The absolute pass tolerance [SI]: |achieved - value| <= band passes a check."""
        tolerance = DEFAULT_TOLERANCE if self.tolerance is None else self.tolerance
        if isinstance(tolerance, str):  # "x %"
            return abs(self.value) * float(tolerance.rstrip("% ")) / 100
        return tolerance


@dataclass(frozen=True)
class Constraint(_ReadAtPoint):
    """min <= metric <= max at an operating point (either bound may be None)."""

    metric: str
    min: float | None = None
    max: float | None = None
    speed: float | None = None
    lateral_acceleration: float | None = None
    cases: tuple[str, ...] | None = None
    where: str = field(default="constraint", compare=False, repr=False)

    def __post_init__(self) -> None:
        self._resolve_point(self.where)
        self._resolve_cases(self.where)
        unit = metric_info(self.metric).unit or ""
        written = {"min": self.min, "max": self.max}
        for bound in ("min", "max"):
            value = getattr(self, bound)
            if value is not None:
                object.__setattr__(self, bound, to_si(value, unit, f"{self.where}.{bound}"))
        if self.min is None and self.max is None:
            raise InputError(f"{self.where} ({self.metric}): give min, max or both")
        if self.min is not None and self.max is not None and self.min > self.max:
            low, high = shown(written["min"], self.min), shown(written["max"], self.max)
            raise InputError(f"{self.where} ({self.metric}): min = {low} > max = {high}: expected min <= max")


@dataclass(frozen=True)
class Objective(_ReadAtPoint):
    """Terms beyond the targets: change penalty, and optionally minimise or maximise one metric.

    ``change_weight`` multiplies sum(((x - x_baseline) / (upper - lower))^2) over the variables.
    ``metric`` with ``sense`` "minimize"/"maximize" adds weight * metric / |baseline metric| (summed
    over its ``cases``, default every case). ``worst_case``: the target term is the largest, over the
    cases, of each case's sum of weighted squared target errors (an epigraph variable in the NLP)
    instead of their sum.
    """

    change_weight: float = 0.0
    metric: str | None = None
    sense: str = "minimize"
    weight: float = 1.0
    speed: float | None = None
    lateral_acceleration: float | None = None
    cases: tuple[str, ...] | None = None
    worst_case: bool = False

    def __post_init__(self) -> None:
        self._resolve_cases("objective")
        if not isinstance(self.worst_case, bool):
            raise InputError(f"objective.worst_case = {self.worst_case!r}: expected true or false")
        object.__setattr__(
            self, "change_weight", _finite_positive_weight(self.change_weight, "objective.change_weight")
        )
        object.__setattr__(self, "weight", _finite_positive_weight(self.weight, "objective.weight"))
        if self.sense not in ("minimize", "maximize"):
            raise InputError(f"objective.sense = {self.sense!r}: expected 'minimize' or 'maximize'")
        if self.metric is not None:
            self._resolve_point(f"objective.{self.sense}")


#: The name of the one load case of a study without ``[[case]]`` tables (its rows show no case).
STUDY_CAR = "study car"


@dataclass(frozen=True)
class Study:
    """A complete design problem. ``design`` is the baseline and the starting point.

    ``cases`` are the load cases (`rolldesign.car.loadcase.LoadCase`: the study's car changed by overrides,
    a payload or another tyre); none: the study's car is the one case. One set of variables serves
    every case; a requirement applies to the cases it names (``cases``), by default to every case.
    """

    vehicle: Vehicle
    design: Design
    variables: tuple[Variable, ...]
    targets: tuple[Target, ...] = ()
    constraints: tuple[Constraint, ...] = ()
    objective: Objective = Objective()
    name: str = "study"
    #: The car's suspension hardware (theory section 12), whose quantities may be variables.
    suspension: Suspension | None = None
    cases: tuple[LoadCase, ...] = ()

    def __post_init__(self) -> None:
        for name, cls in (("vehicle", Vehicle), ("design", Design), ("objective", Objective)):
            if not isinstance(getattr(self, name), cls):
                article = "an" if name == "objective" else "a"
                got = type(getattr(self, name)).__name__
                raise InputError(f"study.{name}: expected {article} {cls.__name__}, got {got}")
        for name, cls in (
            ("variables", Variable),
            ("targets", Target),
            ("constraints", Constraint),
            ("cases", LoadCase),
        ):
            items = getattr(self, name)
            if isinstance(items, (str, Mapping)) or not hasattr(items, "__iter__"):
                raise InputError(f"study.{name}: expected a sequence of {cls.__name__}, got {type(items).__name__}")
            items = tuple(items)
            wrong = next((item for item in items if not isinstance(item, cls)), None)
            if wrong is not None:
                raise InputError(f"study.{name}: expected {cls.__name__} items, got {type(wrong).__name__} {wrong!r}")
            object.__setattr__(self, name, items)
        if self.suspension is not None and not isinstance(self.suspension, Suspension):
            raise InputError(f"study.suspension: expected a Suspension or None, got {type(self.suspension).__name__}")
        names = [v.name for v in self.variables]
        if not names:
            raise InputError("variables: the study varies nothing; list at least one design quantity")
        if len(set(names)) != len(names):
            raise InputError(f"variables: {next(n for n in names if names.count(n) > 1)!r} is listed twice")
        derived = {"roll_stiffness_split", "roll_stiffness_total"} & set(names)
        direct = {"roll_stiffness_front", "roll_stiffness_rear"} & set(names)
        if derived and direct:
            raise InputError(
                f"variables: {sorted(derived)[0]!r} and {sorted(direct)[0]!r} both set the roll stiffnesses; "
                "use either front/rear or total/split"
            )
        hardware_variables.check_study(self.variables, self.vehicle, self.design, self.suspension)
        self._check_cases(names)
        for variable in self.variables:
            value = baseline_value(variable.name, self.vehicle, self.design, self.suspension)
            _warn_baseline_outside(variable, value)
        available = registry(tyre_kind(self.vehicle))
        for item in (*self.targets, *self.constraints, self.objective):
            if item.metric is not None and item.metric not in available:
                raise InputError(
                    f"metric {item.metric!r} needs load-sensitive tyres: add a [tyre] table to the car (docs/tyres.md)"
                )
        if (
            not self.targets
            and not self.constraints
            and self.objective.metric is None
            and not self.objective.change_weight
        ):
            raise InputError("study: nothing to optimise (no target, constraint or objective)")

    def _check_cases(self, variables: list[str]) -> None:
        case_names = [case.name for case in self.cases]
        if len(set(case_names)) != len(case_names):
            raise InputError(
                f"[[case]]: the name {next(n for n in case_names if case_names.count(n) > 1)!r} is used twice"
            )
        kind = tyre_kind(self.vehicle)
        for case in self.cases:
            if tyre_kind(case.vehicle) != kind:
                raise InputError(
                    f"case {case.name!r}: its tyre model ({tyre_kind(case.vehicle)}) differs from the study car's "
                    f"({kind}): give the [tyre] table in the study, a [case.tyre] only changes its keys"
                )
            tracks = [name for name in ("track_front", "track_rear") if name in case.changes]
            if tracks and self.suspension is not None:
                raise InputError(
                    f"case {case.name!r}: sets {tracks[0]!r} on a car whose roll design comes from its suspension "
                    "hardware (roll stiffness, roll centres and rates follow the track, theory section 12): not "
                    "supported in a load case; give the other track in a study of its own"
                )
            varied = [name for name in variables if name in VEHICLE_VARIABLES and name in case.changes]
            if varied:
                raise InputError(
                    f"case {case.name!r}: sets {varied[0]!r}, which the study varies (one value for every case)"
                )
        for item in (*self.targets, *self.constraints, self.objective):
            for name in item.cases or ():
                if not self.cases:
                    raise InputError(f"{_where(item)}: case {name!r}: the study has no [[case]] tables")
                if name not in case_names:
                    raise InputError(f"{_where(item)}: unknown case {name!r}{suggest(name, case_names)}")

    @cached_property
    def load_cases(self) -> tuple[LoadCase, ...]:
        """The cases, or the study's car as the one case (named `STUDY_CAR`; built once per study)."""
        return self.cases or (LoadCase(STUDY_CAR, self.vehicle),)

    def case_names(self, item: Target | Constraint | Objective) -> tuple[str, ...]:
        """The names of the cases ``item`` applies to (its ``cases``, or every case)."""
        return item.cases or tuple(case.name for case in self.load_cases)

    def vehicle_of(self, case: str, varied: Vehicle | None = None) -> Vehicle:
        """The car of case ``case``, with the study's varied vehicle fields taken from ``varied``
        (a decoded design's vehicle; None: the baseline)."""
        car = next((c.vehicle for c in self.load_cases if c.name == case), None)
        if car is None:
            raise InputError(f"unknown case {case!r}{suggest(case, [c.name for c in self.load_cases])}")
        if varied is None:
            return car
        names = [v.name for v in self.variables if v.name in VEHICLE_VARIABLES]
        return car.replace(**{name: getattr(varied, name) for name in names}) if names else car

    def replace(self, **changes: Any) -> Study:
        import dataclasses

        return dataclasses.replace(self, **changes)


def _where(item: Target | Constraint | Objective) -> str:
    return getattr(item, "where", "objective")


def _warn_baseline_outside(variable: Variable, baseline: float) -> None:
    """A `StudyWarning` when the baseline of ``variable`` lies outside its bounds (the optimiser starts at
    the nearest bound; the change penalty still measures from the baseline)."""
    if variable.lower <= baseline <= variable.upper:
        return
    unit, display, _ = variable_units(variable.name)
    show = lambda x: f"{convert(x, unit or 'dimensionless', display or 'dimensionless'):.4g}"  # noqa: E731
    suffix = f" {display}" if display else ""
    nearest = "lower" if baseline < variable.lower else "upper"
    warnings.warn(
        f"variables.{variable.name} = [{show(variable.lower)}, {show(variable.upper)}]{suffix}: the baseline "
        f"{show(baseline)}{suffix} is outside the bounds; the optimiser starts from the {nearest} bound",
        StudyWarning,
        stacklevel=3,
    )
