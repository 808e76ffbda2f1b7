"""Reading a design study from TOML (`load_study`): the car (`car = ...` or its tables, with its
suspension hardware), ``[variables]``, ``[[target]]``, ``[[constraint]]`` and ``[objective]``."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..files import car_and_suspension_of, check_keys, read_toml
from . import hardware_variables
from .study import Constraint, Objective, Study, Target, Variable


def _table(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InputError(f"{where} must be a table, got {value!r}")
    return value


def _array_of_tables(data: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise InputError(f"[[{key}]] must be an array of tables (write [[{key}]] for each entry)")
    return [_table(item, f"[[{key}]] #{i + 1}") for i, item in enumerate(items)]


_TARGET_KEYS = ("metric", "value", "weight", "speed", "lateral_acceleration")
_CONSTRAINT_KEYS = ("metric", "min", "max", "speed", "lateral_acceleration")
_OBJECTIVE_KEYS = ("change_weight", "minimize", "maximize", "weight", "speed", "lateral_acceleration")


def study_from_dict(data: Mapping[str, Any], source: str = "study", base: Path | None = None) -> Study:
    """Build a `Study` from parsed TOML (see `load_study`)."""
    vehicle, design, suspension = car_and_suspension_of(data, source, base)  # its errors name their file already
    try:
        variables = []
        for name, bounds in hardware_variables.flattened(_table(data.get("variables", {}), "[variables]")).items():
            if not (isinstance(bounds, list) and len(bounds) == 2):
                raise InputError(f"variables.{name} = {bounds!r}: expected [lower, upper]")
            variables.append(Variable(name, *bounds))
        targets = []
        for i, item in enumerate(_array_of_tables(data, "target")):
            where = f"target #{i + 1}"
            check_keys(item, _TARGET_KEYS, where)
            if "metric" not in item or "value" not in item:
                raise InputError(f"{where}: needs metric = ... and value = ...")
            targets.append(Target(**item, where=where))
        constraints = []
        for i, item in enumerate(_array_of_tables(data, "constraint")):
            where = f"constraint #{i + 1}"
            check_keys(item, _CONSTRAINT_KEYS, where)
            if "metric" not in item:
                raise InputError(f"{where}: needs metric = ...")
            constraints.append(Constraint(**item, where=where))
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
        )
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None


def _objective(table: Mapping[str, Any]) -> Objective:
    check_keys(table, _OBJECTIVE_KEYS, "[objective]")
    if "minimize" in table and "maximize" in table:
        raise InputError("[objective]: give minimize or maximize, not both")
    sense = "maximize" if "maximize" in table else "minimize"
    return Objective(
        change_weight=table.get("change_weight", 0.0),
        metric=table.get(sense),
        sense=sense,
        weight=table.get("weight", 1.0),
        speed=table.get("speed"),
        lateral_acceleration=table.get("lateral_acceleration"),
    )


def load_study(path: str | Path) -> Study:
    """Read a study TOML file.

    The file holds ``[vehicle]`` and ``[design]`` (or ``car = "file.toml"`` naming a car file, whose
    design a ``[design]`` table may partly override), ``[variables]`` (name = [lower, upper]),
    ``[[target]]`` and ``[[constraint]]`` entries and an optional ``[objective]``.

    Raises
    ------
    InputError
        Unknown metric or variable (with the nearest valid name), lower > upper, a speed-dependent
        metric without speed, wrong units, impossible values.
    """
    data = read_toml(path)  # checks that path is one
    path = Path(path)
    return study_from_dict(data, str(path), path.parent)
