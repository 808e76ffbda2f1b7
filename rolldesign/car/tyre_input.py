"""Magic Formula tyres of a car file: ``[tyre] file = "front.tir"`` and the linear car they give (docs/tyres.md).

An input layer between the files and the model. `read_tyre_files` reads the ``file`` keys of a
``[tyre]`` table (both axles, or ``[tyre.front]`` / ``[tyre.rear]``; paths relative to the file that
names them) into `rolldesign.car.tir.MagicFormulaTyres`. `with_tyre_stiffnesses` completes a ``[vehicle]``
table: its cornering and camber stiffness are the tyre's dF_y/dbeta and -dF_y/dgamma at each axle's
static tyre load and zero slip (`rolldesign.model.magic_formula.stiffnesses`); given values must agree
within 1 %, else the file's value is used and a one-line `InputWarning` says so. `linear_car` does the
same for a `Vehicle`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from ..errors import InputError, InputWarning
from ..model.geometry import static_wheel_load_front, static_wheel_load_rear
from ..model.magic_formula import stiffnesses
from ..params import Vehicle, checked_value, is_required
from .mf_coefficients import MagicFormulaTyres
from .tir import describe, read_tir

AXLES = ("front", "rear")
#: Largest relative difference between a given stiffness and the tyre file's that is accepted silently.
AGREEMENT = 0.01
STIFFNESS_FIELDS = ("cornering_stiffness", "camber_stiffness")
_STATIC_LOAD = {"front": static_wheel_load_front, "rear": static_wheel_load_rear}


def is_file_table(table: Any) -> bool:
    """True when a ``[tyre]`` table names a ``.tir`` file (for both axles or one)."""
    if not isinstance(table, Mapping):
        return False
    return "file" in table or any(isinstance(table.get(a), Mapping) and "file" in table[a] for a in AXLES)


def _path(value: Any, where: str, base: Path | None) -> Path:
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"{where} = {value!r}: expected the path of a .tir file (a string)")
    path = Path(value)
    return base / path if base is not None and not path.is_absolute() else path


def read_tyre_files(table: Mapping[str, Any], base: Path | None = None) -> MagicFormulaTyres:
    """The Magic Formula tyres of a ``[tyre]`` table with ``file`` keys.

    ``[tyre] file`` applies to both axles; ``[tyre.front] file`` / ``[tyre.rear] file`` name (or
    override) one axle's. The table may hold nothing else: a ``.tir`` file describes the whole tyre.

    Raises
    ------
    InputError
        A key other than ``file``, an axle without a file, a path that is not a string, or any error
        of `rolldesign.car.tir.read_tir` (naming the ``.tir`` file, its line and key).
    """
    files: dict[str, Path] = {}
    for key, value in table.items():
        if key == "file":
            files = dict.fromkeys(AXLES, _path(value, "tyre.file", base)) | files
        elif key in AXLES:
            if not isinstance(value, Mapping):
                raise InputError(f"[tyre.{key}] must be a table of key = value pairs, got {value!r}")
            for inner in value:
                if inner != "file":
                    raise InputError(
                        f"[tyre.{key}]: key {inner!r} cannot be combined with file = ... "
                        "(a .tir file describes the whole tyre)"
                    )
            if "file" in value:
                files[key] = _path(value["file"], f"tyre.{key}.file", base)
        else:
            raise InputError(
                f"[tyre]: key {key!r} cannot be combined with file = ... (a .tir file describes the whole tyre)"
            )
    for axle in AXLES:
        if axle not in files:
            raise InputError(
                f"[tyre] names no .tir file for the {axle} axle: give file = ... in [tyre] or [tyre.{axle}]"
            )
    read = {path: read_tir(path) for path in set(files.values())}
    return MagicFormulaTyres(read[files["front"]], read[files["rear"]])


def _static_loads(vehicle) -> dict[str, Any]:
    return {axle: _STATIC_LOAD[axle](vehicle) for axle in AXLES}


def tyre_stiffnesses(vehicle, tyres: MagicFormulaTyres) -> dict[str, Any]:
    """``cornering_stiffness_*`` and ``camber_stiffness_*`` [N/rad] of ``tyres`` at the static tyre loads
    of ``vehicle`` (anything with mass, cg_to_front_axle, cg_to_rear_axle, gravity; arrays broadcast)."""
    result = {}
    for axle, load in _static_loads(vehicle).items():
        k, kc = stiffnesses(getattr(tyres, axle), load)
        result[f"cornering_stiffness_{axle}"], result[f"camber_stiffness_{axle}"] = k, kc
    return result


def _check_agreement(name: str, given: Any, derived: Any, load: Any, where: str) -> None:
    given_a, derived_a = np.asarray(given, dtype=float), np.asarray(derived, dtype=float)
    scale = np.maximum(np.abs(derived_a), 1e-9)
    off = np.abs(given_a - derived_a) / scale
    if np.any(off > AGREEMENT):
        worst = np.unravel_index(int(np.argmax(off)), off.shape) if off.ndim else ()
        g, dv, ld = (float(np.broadcast_to(x, off.shape)[worst]) for x in (given_a, derived_a, load))
        warnings.warn(
            f"{where}: {name} = {g:.6g} N/rad differs by {100 * off[worst]:.1f} % from the tyre file's "
            f"{dv:.6g} N/rad at the static tyre load {ld:.0f} N (more than {100 * AGREEMENT:.0f} %): "
            "the file's value is used",
            InputWarning,
            stacklevel=3,
        )


def with_tyre_stiffnesses(table: Mapping[str, Any], tyres: MagicFormulaTyres, where: str = "[vehicle]") -> dict:
    """A ``[vehicle]`` table whose cornering and camber stiffnesses are the tyre files' at the static loads.

    A stiffness the table gives is checked against the file's (within 1 %; else a one-line
    `InputWarning`) and replaced by it. When the table lacks the mass or axle distances, it is returned
    unchanged (building the `Vehicle` then names what is missing).
    """
    inputs = {}
    for name in ("mass", "cg_to_front_axle", "cg_to_rear_axle", "gravity"):
        if name in table:
            inputs[name] = checked_value(Vehicle, name, table[name], f"vehicle.{name}")
        elif is_required(Vehicle, name):
            return dict(table)
        else:
            inputs[name] = Vehicle.__dataclass_fields__[name].default
    car = SimpleNamespace(**inputs)
    derived = tyre_stiffnesses(car, tyres)
    loads = _static_loads(car)
    result = dict(table)
    for name, value in derived.items():
        if name in table:
            given = checked_value(Vehicle, name, table[name], f"vehicle.{name}")
            _check_agreement(name, given, value, loads[name.rpartition("_")[2]], where)
        result[name] = value
    return result


def complete_vehicle(vehicle: Vehicle, given: Mapping[str, Any], where: str = "[vehicle]") -> Vehicle:
    """`linear_car` of a vehicle on ``.tir`` tyres, checking the stiffnesses ``given`` (a table that was
    applied to it) against the tyres' (within 1 %, else a one-line `InputWarning`)."""
    derived = tyre_stiffnesses(vehicle, vehicle.tyre)
    loads = _static_loads(vehicle)
    for name, value in derived.items():
        if name in given:
            given_value = checked_value(Vehicle, name, given[name], f"vehicle.{name}")
            _check_agreement(name, given_value, value, loads[name.rpartition("_")[2]], where)
    return vehicle.replace(**derived)


def linear_car(vehicle: Vehicle) -> Vehicle:
    """``vehicle`` with the cornering and camber stiffnesses of its ``.tir`` tyres at its static loads.

    The linear car of a Magic Formula car (docs/tyres.md); a vehicle without ``.tir`` tyres is returned
    as it is. Use it after changing the mass or the axle distances of such a car.
    """
    if not isinstance(vehicle.tyre, MagicFormulaTyres):
        return vehicle
    return vehicle.replace(**tyre_stiffnesses(vehicle, vehicle.tyre))


def tyre_file_report(vehicle: Vehicle) -> list[str]:
    """Which of a car's stiffnesses came from which ``.tir`` file at which load, one line per axle, and
    what each file's reading defaulted or mapped (`rolldesign.tir.describe`); empty without ``.tir`` tyres."""
    if not isinstance(vehicle.tyre, MagicFormulaTyres):
        return []
    derived = tyre_stiffnesses(vehicle, vehicle.tyre)
    lines = []
    for axle, load in _static_loads(vehicle).items():
        tyre = getattr(vehicle.tyre, axle)
        lines.append(
            f"{axle} tyre {tyre.source} (MF {tyre.version}): cornering_stiffness_{axle} = "
            f"{derived[f'cornering_stiffness_{axle}'] / 1e3:.5g} kN/rad and camber_stiffness_{axle} = "
            f"{derived[f'camber_stiffness_{axle}'] / 1e3:.5g} kN/rad from the file at the static tyre load "
            f"{float(load) / 1e3:.4g} kN (zero slip and camber)"
        )
    for tyre in dict.fromkeys((vehicle.tyre.front, vehicle.tyre.rear)):
        lines += [f"  {tyre.source}: {line}" for line in describe(tyre)[2:]]
    return lines
