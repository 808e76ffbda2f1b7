"""Reading cars and designs from TOML files (``[vehicle]``, ``[design]``, ``[tyre]`` and ``[suspension]`` tables)."""

from __future__ import annotations

import os
import re
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, TypeVar

from .errors import InputError, suggest
from .params import Design, Tyre, TyreModel, Vehicle, checked_value, is_required
from .plausibility import check_fields
from .suspension import DERIVED, Suspension, suspension_from_table

T = TypeVar("T", Vehicle, Design)

#: Top-level tables a rolldesign file may hold; a study adds its own to this set.
KNOWN_TABLES = {
    "car",
    "vehicle",
    "design",
    "tyre",
    "suspension",
    "variables",
    "case",
    "target",
    "constraint",
    "objective",
}

#: Tolerance on ``sprung_mass`` against mass - unsprung masses (12.14) [kg]: rounding to the kilogram.
SPRUNG_MASS_ROUNDING = 0.5


def check_keys(table: Mapping[str, Any], valid: Iterable[str], where: str) -> None:
    """Reject any key of ``table`` that is not in ``valid``, suggesting the nearest one."""
    valid = list(valid)
    for key in table:
        if key not in valid:
            raise InputError(f"{where}: unknown key {key!r}{suggest(key, valid)}")


def build(cls: type[T], table: Any, where: str) -> T:
    """Construct a `Vehicle` or `Design` from a TOML table, with one-line errors."""
    if not isinstance(table, Mapping):
        raise InputError(f"[{where}] must be a table of key = value pairs, got {table!r}")
    check_keys(table, cls.field_names(), f"[{where}]")
    required = [f for f in cls.field_names() if f not in table and is_required(cls, f)]
    if required:
        count = "" if len(required) == 1 else f"{len(required)} keys: "
        raise InputError(f"[{where}] is missing {count}{missing_keys(cls, required)}")
    return cls(**table)


def missing_keys(cls: type, names: list[str]) -> str:
    """``'mass' (total vehicle mass m), 'cg_height' (...)``: every missing key with its description."""
    return ", ".join(f"{name!r} ({cls.field_info(name)['description']})" for name in names)


def warn_implausible(obj: Vehicle | Design | Tyre, section: str, names: Iterable[str] | None = None) -> None:
    """`rolldesign.plausibility` remarks on the fields ``names`` (default: all) of a car read from a file."""
    names = obj.field_names() if names is None else names
    check_fields({n: getattr(obj, n) for n in names}, {n: obj.field_info(n)["unit"] for n in names}, section)


AXLES = ("front", "rear")


def build_tyres(table: Any, base: TyreModel | None = None) -> TyreModel:
    """The `TyreModel` of a ``[tyre]`` table: common keys, overridden per axle by ``[tyre.front]``/``[tyre.rear]``.

    Parameters
    ----------
    table
        The parsed ``[tyre]`` table.
    base
        The tyres the table overrides (a study's ``[tyre]`` over its ``car = ...`` file's): a key of
        ``table`` replaces that key on both axles, a key of ``[tyre.front]``/``[tyre.rear]`` on one.
        None: the table must give every required key itself.

    Raises
    ------
    InputError
        Unknown key (with the nearest valid one), missing parameter, wrong unit or impossible value,
        naming the key as written (``tyre.front.peak_friction = -1: expected a value > 0``).
    """
    if not isinstance(table, Mapping):
        raise InputError(f"[tyre] must be a table of key = value pairs, got {table!r}")
    names = Tyre.field_names()
    check_keys(table, (*names, *AXLES), "[tyre]")
    common = {key: checked_value(Tyre, key, value, f"tyre.{key}") for key, value in table.items() if key in names}
    axles = {}
    for axle in AXLES:
        override = table.get(axle, {})
        if not isinstance(override, Mapping):
            raise InputError(f"[tyre.{axle}] must be a table of key = value pairs, got {override!r}")
        check_keys(override, names, f"[tyre.{axle}]")
        inherited = {} if base is None else getattr(base, axle).to_dict()
        merged = (
            inherited
            | common
            | {key: checked_value(Tyre, key, value, f"tyre.{axle}.{key}") for key, value in override.items()}
        )
        missing = [name for name in names if name not in merged and is_required(Tyre, name)]
        if missing:
            if len(missing) == 1:
                description = Tyre.field_info(missing[0])["description"]
                raise InputError(f"[tyre] is missing {missing[0]!r} for the {axle} axle ({description})")
            raise InputError(
                f"[tyre] is missing {len(missing)} keys for the {axle} axle: {missing_keys(Tyre, missing)}"
            )
        axles[axle] = Tyre(**merged)
        warn_implausible(axles[axle], f"tyre.{axle}", [n for n in names if n in table or n in override])
    return TyreModel(**axles)


_TOML_POSITION = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")
_TOML_AT_END = re.compile(r"\s*\(at end of document\)\s*$")


def _toml_error(path: Path, text: str, exc: tomllib.TOMLDecodeError) -> InputError:
    """``file:line:column: not valid TOML: <what tomllib says>`` (the position moved to the front)."""
    message = str(exc)
    position = _TOML_POSITION.search(message)
    if position:
        line, column = position.groups()
        message = message[: position.start()]
    else:
        at_end = _TOML_AT_END.search(message)
        if at_end:
            message = message[: at_end.start()] + " at the end of the file"
        line, column = str(max(text.count("\n") + (not text.endswith("\n")), 1)), None
    where = f"{path}:{line}" + (f":{column}" if column else "")
    return InputError(f"{where}: not valid TOML: {' '.join(message.split())}")


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file.

    Raises
    ------
    InputError
        One line naming the file: missing file, a folder, unreadable, not UTF-8, empty, or a syntax
        error (``file:line:column: not valid TOML: ...``).
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path = {path!r}: expected the path of a TOML file (a string)")
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        resolved = path.resolve()
        shown = "" if str(resolved) == str(path) else f" ({resolved})"
        raise InputError(f"{path}: no such file{shown}") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, expected a TOML file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    except ValueError:  # e.g. a NUL character: no file can have that name
        raise InputError(f"{str(path)!r}: not a usable file name") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError(
            f"{path}:{line}: byte 0x{raw[exc.start]:02x} is not UTF-8 text: expected a TOML file (UTF-8)"
        ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _toml_error(path, text, exc) from None
    if not data:
        raise InputError(f"{path}: the file is empty: expected [vehicle] and [design] tables (or car = ...)")
    check_keys(data, KNOWN_TABLES, str(path))
    return data


def vehicle_and_design(data: Mapping[str, Any], source: str) -> tuple[Vehicle, Design]:
    """The `Vehicle` and `Design` of a parsed file (both tables are required; ``[tyre]`` is optional)."""
    vehicle, design, _ = car_parts(data, source)
    return vehicle, design


def car_parts(data: Mapping[str, Any], source: str) -> tuple[Vehicle, Design, Suspension | None]:
    """`Vehicle`, `Design` and `Suspension` (None without ``[suspension]``) of a parsed file.

    An axle's hardware (theory section 12) determines some of its roll parameters, which ``[design]``
    may then not also give; the unsprung masses go into the vehicle and ``sprung_mass`` follows from
    (12.14) (if it is also given it must agree to within `SPRUNG_MASS_ROUNDING`).
    """
    for table in ("vehicle", "design"):
        if table not in data:
            raise InputError(f"{source}: missing table [{table}]")
    try:
        suspension = suspension_from_table(data["suspension"]) if "suspension" in data else None
        vehicle = build(Vehicle, _vehicle_table(data["vehicle"], suspension), "vehicle")
        warn_implausible(vehicle, f"{source}: vehicle")
        if "tyre" in data:
            vehicle = vehicle.replace(tyre=build_tyres(data["tyre"]))
        design = build(Design, _design_table(data["design"], suspension, vehicle), "design")
        warn_implausible(design, f"{source}: design")
        return vehicle, design, suspension
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None


_UNSPRUNG = tuple(f"{name}_{axle}" for name in ("unsprung_mass", "unsprung_cg_height") for axle in AXLES)


def _vehicle_table(table: Any, suspension: Suspension | None) -> Any:
    """``[vehicle]`` with the unsprung masses of ``[suspension]`` and the sprung mass of (12.14)."""
    if not isinstance(table, Mapping):
        return table  # build() reports it
    unsprung = suspension.vehicle_fields() if suspension is not None else {}
    if not unsprung:
        return table
    for key in _UNSPRUNG:
        if key in table and key in unsprung:
            name, axle = key.rsplit("_", 1)
            raise InputError(f"[vehicle]: {key} is also given as {name} in [suspension.{axle}]: give it in one place")
    if "mass" not in table:
        return table  # build() reports the missing mass
    mass = checked_value(Vehicle, "mass", table["mass"], "vehicle.mass")
    sprung = mass - unsprung.get("unsprung_mass_front", 0.0) - unsprung.get("unsprung_mass_rear", 0.0)
    if "sprung_mass" in table:
        given = checked_value(Vehicle, "sprung_mass", table["sprung_mass"], "vehicle.sprung_mass")
        if abs(given - sprung) > SPRUNG_MASS_ROUNDING:
            raise InputError(
                f"vehicle.sprung_mass = {given:g} kg: expected mass - unsprung masses = {sprung:g} kg "
                "(theory 12.14), or leave it out"
            )
    return {**table, **unsprung, "sprung_mass": sprung}


def _design_table(table: Any, suspension: Suspension | None, vehicle: Vehicle) -> Any:
    """``[design]`` completed with the roll parameters the hardware determines (theory section 12)."""
    if suspension is None or not isinstance(table, Mapping):
        return table
    derived = suspension.design_fields(vehicle)
    for key in table:
        if key in derived:
            check_not_derived(key, suspension, "[design]")
    return {**table, **{key: float(value) for key, value in derived.items()}}


def check_not_derived(key: str, suspension: Suspension | None, where: str) -> None:
    """Reject ``key`` of ``where`` when the car's hardware determines that roll parameter."""
    if suspension is None:
        return
    name, axle = key.rsplit("_", 1)
    hardware = suspension.axles().get(axle)
    if hardware is not None and name in hardware.determines():
        raise InputError(
            f"{where}: {key} follows from the {DERIVED[name].replace('_', ' ')} of [suspension.{axle}]: "
            "give it in one place"
        )


def overridden(vehicle: Vehicle, design: Design, data: Mapping[str, Any]) -> tuple[Vehicle, Design]:
    """``vehicle`` and ``design`` with the partial ``[vehicle]``, ``[tyre]`` and ``[design]`` tables of
    ``data`` applied (each key checked: an unknown one is an `InputError` naming the nearest).

    A ``[tyre]`` table overrides the car's tyres key by key (`build_tyres`); on a car without tyres it
    must be complete, and makes the car load-sensitive.
    """
    changes: dict[str, dict[str, Any]] = {}
    for name, cls in (("vehicle", Vehicle), ("design", Design)):
        if name in data:
            table = data[name]
            if not isinstance(table, Mapping):
                raise InputError(f"[{name}] must be a table of key = value pairs, got {table!r}")
            check_keys(table, cls.field_names(), f"[{name}]")
            changes[name] = dict(table)
    if "tyre" in data:
        changes.setdefault("vehicle", {})["tyre"] = build_tyres(data["tyre"], vehicle.tyre)
    if "vehicle" in changes:
        vehicle = vehicle.replace(**changes["vehicle"])
    if "design" in changes:
        design = design.replace(**changes["design"])
    return vehicle, design


def _overridden_with_hardware(
    vehicle: Vehicle, design: Design, suspension: Suspension | None, data: Mapping[str, Any]
) -> tuple[Vehicle, Design]:
    """`overridden`, for a car whose hardware (theory section 12) sets some of its fields.

    ``[design]`` may not override what the hardware determines, nor ``[vehicle]`` its unsprung
    masses; a new ``mass`` moves ``sprung_mass`` by (12.14), and new treads move the roll parameters
    the hardware implies.
    """
    if suspension is None:
        return overridden(vehicle, design, data)
    table = data.get("design")
    if isinstance(table, Mapping):
        for key in table:
            if isinstance(key, str) and key.endswith(AXLES):
                check_not_derived(key, suspension, "[design]")
    unsprung = suspension.vehicle_fields()
    table = data.get("vehicle")
    if unsprung and isinstance(table, Mapping):
        data = {**data, "vehicle": _vehicle_table({"mass": vehicle.mass, **table}, suspension)}
    vehicle, design = overridden(vehicle, design, data)
    return vehicle, design.replace(**{key: float(value) for key, value in suspension.design_fields(vehicle).items()})


def car_of(
    data: Mapping[str, Any], source: str, base: Path | None = None, _within: tuple[Path, ...] = ()
) -> tuple[Vehicle, Design]:
    """[vehicle] and [design] of a parsed file, or of the car file named by ``car = "..."``.

    ``car`` is relative to ``base`` (the folder of the file that names it); ``[vehicle]``, ``[tyre]``
    and ``[design]`` tables next to it override part of that car (`overridden`). The named file may
    itself name a car (a variant of a variant); a file that names itself, directly or not, is an error.
    """
    vehicle, design, _ = car_and_suspension_of(data, source, base, _within)
    return vehicle, design


def car_and_suspension_of(
    data: Mapping[str, Any], source: str, base: Path | None = None, _within: tuple[Path, ...] = ()
) -> tuple[Vehicle, Design, Suspension | None]:
    """`car_of` and the car's `Suspension` (None when its file has no ``[suspension]``).

    Overrides next to ``car = ...`` may not change what the car's hardware determines.
    """
    if "car" not in data:
        return car_parts(data, source)
    if not isinstance(data["car"], str):
        raise InputError(f"{source}: car = {data['car']!r}: expected the path of a car file (a string)")
    car_path = Path(data["car"])
    if base is not None and not car_path.is_absolute():
        car_path = base / car_path
    if "suspension" in data:
        raise InputError(f"{source}: give the suspension in the car file {str(car_path)!r}, not next to car = ...")
    car_data = read_toml(car_path)  # checks that car_path names a readable file
    resolved = car_path.resolve()
    if resolved in _within:
        raise InputError(f"{source}: car = {data['car']!r}: names a file that names this one (a loop of car = ...)")
    vehicle, design, suspension = car_and_suspension_of(car_data, str(car_path), car_path.parent, (*_within, resolved))
    try:
        vehicle, design = _overridden_with_hardware(vehicle, design, suspension, data)
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None
    for name, obj in (("vehicle", vehicle), ("design", design)):  # what this file sets (the car file warned)
        if isinstance(data.get(name), Mapping):
            warn_implausible(obj, f"{source}: {name}", [n for n in data[name] if n in obj.field_names()])
    return vehicle, design, suspension


def load(path: str | Path) -> tuple[Vehicle, Design]:
    """Read a car and its roll design from a TOML file.

    Parameters
    ----------
    path
        A TOML file with tables ``[vehicle]`` and ``[design]`` whose keys are the field names of
        `Vehicle` and `Design`, and optionally ``[tyre]`` (load-sensitive tyres, docs/tyres.md) and
        ``[suspension.front]`` / ``[suspension.rear]`` (hardware, theory section 12), from which
        some of ``[design]`` then follows; or ``car = "other.toml"`` (relative to this file) with
        partial ``[vehicle]``, ``[tyre]`` and ``[design]`` tables overriding that car. Values are SI
        numbers or unit strings (``"520 mm"``).

    Returns
    -------
    (Vehicle, Design)

    Raises
    ------
    InputError
        Missing file or table, unknown key (with the nearest valid key), wrong unit, impossible value,
        a roll parameter given both through hardware and in ``[design]``.
    """
    vehicle, design, _ = load_with_suspension(path)
    return vehicle, design


def load_with_suspension(path: str | Path) -> tuple[Vehicle, Design, Suspension | None]:
    """`load`, and the car's `rolldesign.suspension.Suspension` (None without ``[suspension]``)."""
    data = read_toml(path)  # checks that path is one
    return car_and_suspension_of(data, str(path), Path(path).parent)
