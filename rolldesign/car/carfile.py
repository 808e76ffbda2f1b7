"""Writing a car file: `save` is the inverse of `rolldesign.load`.

The file holds ``[vehicle]`` (every `Vehicle` field), ``[tyre]`` (when the car has load-sensitive
tyres) and ``[design]`` (every `Design` field), each value an SI unit string (``"65000.0 N*m/rad"``)
whose number is Python's shortest round-tripping repr, so that `rolldesign.load` reads back objects
equal to the saved ones bit for bit; a comment shows the value in display units and what it means.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..output import write_atomic
from ..params import Design, Tyre, TyreModel, Vehicle
from ..units import convert
from .mf_coefficients import MagicFormulaTyres

_DIMENSIONLESS = ("", "dimensionless")


def _number(value: float) -> str:
    """Python's shortest repr of a float that reads back exactly (TOML and pint accept it)."""
    return repr(float(value))


def _value(value: float, unit: str) -> str:
    return _number(value) if unit in _DIMENSIONLESS else f'"{_number(value)} {unit}"'


def _comment(value: float, unit: str, display: str, description: str) -> str:
    if display and display != unit and convert(1.0, unit, display) != 1.0:
        return f"{convert(value, unit, display):.6g} {display}: {description}"
    return description


def _table(name: str, obj: Vehicle | Design | Tyre) -> list[str]:
    lines = [f"[{name}]"]
    entries = []
    for key in obj.field_names():
        info = obj.field_info(key)
        entries.append(
            (f"{key} = {_value(getattr(obj, key), info['unit'])}", _comment(getattr(obj, key), **_info(info)))
        )
    width = max(len(text) for text, _ in entries)
    lines += [f"{text:<{width}}  # {comment}" for text, comment in entries]
    return lines


def _info(info: dict) -> dict:
    return {"unit": info["unit"], "display": info["display"], "description": info["description"]}


def _tyre_tables(tyres: TyreModel) -> list[str]:
    if tyres.front == tyres.rear:
        return _table("tyre", tyres.front)
    return [*_table("tyre.front", tyres.front), "", *_table("tyre.rear", tyres.rear)]


def car_toml(vehicle: Vehicle, design: Design, title: str | None = None) -> str:
    """The text of the car file of ``vehicle`` and ``design`` (see `save`)."""
    for name, obj, cls in (("vehicle", vehicle, Vehicle), ("design", design, Design)):
        if not isinstance(obj, cls):
            raise InputError(f"save: {name} = {obj!r}: expected a {cls.__name__}")
        if obj.shape:
            raise InputError(f"save: {name} has array fields (shape {obj.shape}): expected one car (plain floats)")
    if isinstance(vehicle.tyre, MagicFormulaTyres):
        raise InputError("save: the car has Magic Formula (.tir) tyres, which a car file cannot hold yet")
    lines = []
    if title:
        lines += [f"# {line}" if line else "#" for line in title.splitlines()]
    lines.append("# SI values; read with rolldesign.load (written by rolldesign.save)")
    lines += ["", *_table("vehicle", vehicle)]
    if vehicle.tyre is not None:
        lines += ["", *_tyre_tables(vehicle.tyre)]
    lines += ["", *_table("design", design)]
    return "\n".join(lines) + "\n"


def save(path: str | Path, vehicle: Vehicle, design: Design, title: str | None = None) -> Path:
    """Write a car file that `rolldesign.load` reads back to ``(vehicle, design)`` exactly.

    Parameters
    ----------
    path
        The TOML file to write (atomically: whole or not at all; an existing file is replaced).
    vehicle, design
        One car (plain-float fields) and its roll design; the vehicle's tyres go in ``[tyre]``.
    title
        Optional comment lines at the top of the file.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        Not a Vehicle/Design, a batch of cars, or a path that cannot be written (missing folder,
        a folder, no permission), in one line.
    """
    text = car_toml(vehicle, design, title)
    if isinstance(path, bool) or not isinstance(path, (str, Path)):
        raise InputError(f"save: path = {path!r}: expected the path of a TOML file (a string)")
    path = Path(path)
    if path.is_dir():
        raise InputError(f"save: {path}: is a directory, expected a file name")
    try:
        return write_atomic(path, text)
    except FileNotFoundError:
        raise InputError(f"save: {path}: the folder {path.parent} does not exist") from None
    except OSError as exc:
        raise InputError(f"save: {path}: cannot write the file ({exc.strerror or exc})") from None
