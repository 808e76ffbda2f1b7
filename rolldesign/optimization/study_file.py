"""Reading a study TOML file: the car (or ``car = "..."`` with overrides), ``[variables]``,
``[[case]]``, ``[[target]]``, ``[[constraint]]`` and ``[objective]`` (README "Design studies")."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..car.files import car_and_suspension_of, check_keys, read_toml
from ..car.loadcase import load_case
from ..errors import InputError
from . import hardware_variables
from .study import Constraint, Objective, Study, Target
from .variables import Variable


def _table(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InputError(f"{where} must be a table, got {value!r}")
    return value


def _array_of_tables(data: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise InputError(f"[[{key}]] must be an array of tables (write [[{key}]] for each entry)")
    return [_table(item, f"[[{key}]] #{i + 1}") for i, item in enumerate(items)]


_CASE_KEYS = ("case", "cases")
_TARGET_KEYS = ("metric", "value", "weight", "speed", "lateral_acceleration", "tolerance", *_CASE_KEYS)
_CONSTRAINT_KEYS = ("metric", "min", "max", "speed", "lateral_acceleration", *_CASE_KEYS)
_OBJECTIVE_KEYS = (
    "change_weight",
    "minimize",
    "maximize",
    "weight",
    "speed",
    "lateral_acceleration",
    "worst_case",
    *_CASE_KEYS,
)


def _with_cases(item: Mapping[str, Any], where: str) -> dict[str, Any]:
    """``item`` with ``case = "x"`` / ``cases = [...]`` as the ``cases`` argument."""
    item = dict(item)
    if "case" in item and "cases" in item:
        raise InputError(f'{where}: give case = "..." or cases = [...], not both')
    if "case" in item:
        if not isinstance(item["case"], str):
            raise InputError(f"{where}: case = {item['case']!r}: expected one case name (cases = [...] for several)")
        item["cases"] = (item.pop("case"),)
    return item


def study_from_dict(data: Mapping[str, Any], source: str = "study", base: Path | None = None) -> Study:
    """Build a `Study` from parsed TOML (see `load_study`)."""
    vehicle, design, suspension = car_and_suspension_of(data, source, base)  # its errors name their file already
    try:
        variables = []
        for name, bounds in hardware_variables.flattened(_table(data.get("variables", {}), "[variables]")).items():
            if not (isinstance(bounds, list) and len(bounds) == 2):
                raise InputError(f"variables.{name} = {bounds!r}: expected [lower, upper]")
            variables.append(Variable(name, *bounds))
        cases = [
            load_case(item, vehicle, design, f"[[case]] #{i + 1}")
            for i, item in enumerate(_array_of_tables(data, "case"))
        ]
        targets = []
        for i, item in enumerate(_array_of_tables(data, "target")):
            where = f"target #{i + 1}"
            check_keys(item, _TARGET_KEYS, where)
            if "metric" not in item or "value" not in item:
                raise InputError(f"{where}: needs metric = ... and value = ...")
            targets.append(Target(**_with_cases(item, where), where=where))
        constraints = []
        for i, item in enumerate(_array_of_tables(data, "constraint")):
            where = f"constraint #{i + 1}"
            check_keys(item, _CONSTRAINT_KEYS, where)
            if "metric" not in item:
                raise InputError(f"{where}: needs metric = ...")
            constraints.append(Constraint(**_with_cases(item, where), where=where))
        objective = _objective(_table(data.get("objective", {}), "[objective]"))
        return Study(
            vehicle,
            design,
            tuple(variables),
            tuple(targets),
            tuple(constraints),
            objective,
            name=Path(source).stem,
            suspension=suspension,
            cases=tuple(cases),
        )
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None


def _objective(table: Mapping[str, Any]) -> Objective:
    check_keys(table, _OBJECTIVE_KEYS, "[objective]")
    if "minimize" in table and "maximize" in table:
        raise InputError("[objective]: give minimize or maximize, not both")
    table = _with_cases(table, "[objective]")
    sense = "maximize" if "maximize" in table else "minimize"
    return Objective(
        change_weight=table.get("change_weight", 0.0),
        metric=table.get(sense),
        sense=sense,
        weight=table.get("weight", 1.0),
        speed=table.get("speed"),
        lateral_acceleration=table.get("lateral_acceleration"),
        cases=table.get("cases"),
        worst_case=table.get("worst_case", False),
    )


def load_study(path: str | Path) -> Study:
    """Read a study TOML file.

    The file holds ``[vehicle]`` and ``[design]`` (or ``car = "file.toml"`` naming a car file, which
    partial ``[vehicle]``, ``[tyre]`` and ``[design]`` tables may override), ``[variables]`` (name =
    [lower, upper]), optional ``[[case]]`` load cases, ``[[target]]`` and ``[[constraint]]`` entries
    (each optionally ``case = "..."`` or ``cases = [...]``) and an optional ``[objective]``.

    Raises
    ------
    InputError
        Unknown metric, variable or case (with the nearest valid name), lower > upper, a
        speed-dependent metric without speed, wrong units, impossible values.
    """
    data = read_toml(path)  # checks that path is one
    path = Path(path)
    return study_from_dict(data, str(path), path.parent)
