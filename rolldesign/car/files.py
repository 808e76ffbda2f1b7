"""Reading cars and designs from TOML files (``[vehicle]``, ``[design]``, ``[tyre]`` and ``[suspension]`` tables)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, TypeVar

from ..errors import InputError
from ..params import Design, Tyre, TyreModel, Vehicle, checked_value, is_required
from .mf_coefficients import MagicFormulaTyres
from .plausibility import check_fields
from .suspension import DERIVED, Suspension, suspension_from_table
from .toml_files import KNOWN_TABLES, check_keys, read_toml  # noqa: F401 (the file layer's names)
from .tyre_input import complete_vehicle, is_file_table, read_tyre_files, with_tyre_stiffnesses

T = TypeVar("T", Vehicle, Design)

#: Tolerance on ``sprung_mass`` against mass - unsprung masses (12.14) [kg]: rounding to the kilogram.
SPRUNG_MASS_ROUNDING = 0.5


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
    """`rolldesign.car.plausibility` remarks on the fields ``names`` (default: all) of a car read from a file."""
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


def vehicle_and_design(data: Mapping[str, Any], source: str) -> tuple[Vehicle, Design]:
    """The `Vehicle` and `Design` of a parsed file (both tables are required; ``[tyre]`` is optional)."""
    vehicle, design, _ = car_parts(data, source)
    return vehicle, design


def car_parts(
    data: Mapping[str, Any], source: str, base: Path | None = None
) -> tuple[Vehicle, Design, Suspension | None]:
    """`Vehicle`, `Design` and `Suspension` (None without ``[suspension]``) of a parsed file.

    An axle's hardware (theory section 12) determines some of its roll parameters, which ``[design]``
    may then not also give; the unsprung masses go into the vehicle and ``sprung_mass`` follows from
    (12.14) (if it is also given it must agree to within `SPRUNG_MASS_ROUNDING`). A ``[tyre]`` table
    with ``file = ...`` (paths relative to ``base``) gives Magic Formula tyres, whose stiffnesses at the
    static loads are the vehicle's (`rolldesign.car.tyre_input`).
    """
    for table in ("vehicle", "design"):
        if table not in data:
            raise InputError(f"{source}: missing table [{table}]")
    try:
        suspension = suspension_from_table(data["suspension"]) if "suspension" in data else None
        table = _vehicle_table(data["vehicle"], suspension)
        tyres = read_tyre_files(data["tyre"], base) if is_file_table(data.get("tyre")) else None
        if tyres is not None and isinstance(table, Mapping):
            table = with_tyre_stiffnesses(table, tyres, f"{source}: [vehicle]")
        vehicle = build(Vehicle, table, "vehicle")
        warn_implausible(vehicle, f"{source}: vehicle")
        if tyres is not None:
            vehicle = vehicle.replace(tyre=tyres)
        elif "tyre" in data:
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
    derived = suspension.design_fields(vehicle, series=True)  # the series shares (12.5): a first pass
    for key in table:
        if key in derived:
            check_not_derived(key, suspension, "[design]")
    if suspension.compliant():  # the whole car's roll on its tyres (12.19-12.21) reads the rest of [design]
        first = build(Design, {**table, **{key: float(value) for key, value in derived.items()}}, "design")
        derived = suspension.design_fields(vehicle, design=first)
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


def overridden(
    vehicle: Vehicle, design: Design, data: Mapping[str, Any], base: Path | None = None
) -> tuple[Vehicle, Design]:
    """``vehicle`` and ``design`` with the partial ``[vehicle]``, ``[tyre]`` and ``[design]`` tables of
    ``data`` applied (each key checked: an unknown one is an `InputError` naming the nearest).

    A ``[tyre]`` table overrides the car's tyres key by key (`build_tyres`); on a car without tyres it
    must be complete, and makes the car load-sensitive; ``file = ...`` (relative to ``base``) puts the
    car on Magic Formula tyres. A car on ``.tir`` tyres gets its stiffnesses from them again at its new
    static loads (`rolldesign.car.tyre_input.complete_vehicle`).
    """
    changes: dict[str, dict[str, Any]] = {}
    for name, cls in (("vehicle", Vehicle), ("design", Design)):
        if name in data:
            table = data[name]
            if not isinstance(table, Mapping):
                raise InputError(f"[{name}] must be a table of key = value pairs, got {table!r}")
            check_keys(table, cls.field_names(), f"[{name}]")
            changes[name] = dict(table)
    if is_file_table(data.get("tyre")):
        changes.setdefault("vehicle", {})["tyre"] = read_tyre_files(data["tyre"], base)
    elif "tyre" in data:
        if isinstance(vehicle.tyre, MagicFormulaTyres):
            raise InputError("[tyre]: the car's tyres are .tir files: override them with file = ...")
        changes.setdefault("vehicle", {})["tyre"] = build_tyres(data["tyre"], vehicle.tyre)
    if "vehicle" in changes:
        vehicle = vehicle.replace(**changes["vehicle"])
        if isinstance(vehicle.tyre, MagicFormulaTyres):
            vehicle = complete_vehicle(vehicle, data.get("vehicle", {}), "[vehicle]")
    if "design" in changes:
        design = design.replace(**changes["design"])
    return vehicle, design


def _overridden_with_hardware(
    vehicle: Vehicle, design: Design, suspension: Suspension | None, data: Mapping[str, Any], base: Path | None = None
) -> tuple[Vehicle, Design]:
    """`overridden`, for a car whose hardware (theory section 12) sets some of its fields.

    ``[design]`` may not override what the hardware determines, nor ``[vehicle]`` its unsprung
    masses; a new ``mass`` moves ``sprung_mass`` by (12.14), and new treads move the roll parameters
    the hardware implies.
    """
    if suspension is None:
        return overridden(vehicle, design, data, base)
    table = data.get("design")
    if isinstance(table, Mapping):
        for key in table:
            if isinstance(key, str) and key.endswith(AXLES):
                check_not_derived(key, suspension, "[design]")
    unsprung = suspension.vehicle_fields()
    table = data.get("vehicle")
    if unsprung and isinstance(table, Mapping):
        data = {**data, "vehicle": _vehicle_table({"mass": vehicle.mass, **table}, suspension)}
    vehicle, design = overridden(vehicle, design, data, base)
    implied = suspension.design_fields(vehicle, design=design)
    return vehicle, design.replace(**{key: float(value) for key, value in implied.items()})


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
        return car_parts(data, source, base)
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
        vehicle, design = _overridden_with_hardware(vehicle, design, suspension, data, base)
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
    """`load`, and the car's `rolldesign.car.suspension.Suspension` (None without ``[suspension]``)."""
    data = read_toml(path)  # checks that path is one
    return car_and_suspension_of(data, str(path), Path(path).parent)
