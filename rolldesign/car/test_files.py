"""Measured tests as CSV files (docs/calibration.md, "Test files"): `read_test` -> a `Measurement`.

A file is leading ``# key: value`` metadata lines, a header row of ``quantity [unit]`` and rows of
numbers. Every channel is converted to SI on reading; errors are one line naming the file, the line and
the column. A pandas DataFrame (columns named ``quantity [unit]``) with the metadata as keywords reads
the same way.
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import InputError, suggest
from ..units import to_si

#: Test kind -> (required channels, optional channels). ``steer_angle`` may be replaced by
#: ``steering_wheel_angle`` with a ``steering_ratio``.
KINDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "steady_state": (("speed", "steer_angle", "lateral_acceleration", "yaw_rate"), ("roll_angle", "side_slip_angle")),
    "step_steer": (("time", "steer_angle", "yaw_rate", "lateral_acceleration"), ("roll_angle",)),
    "frequency_response": (("frequency", "yaw_rate_gain", "yaw_rate_phase"), ("roll_angle_gain", "roll_angle_phase")),
    "kc_roll": (
        ("roll_angle", "roll_moment_front", "roll_moment_rear"),
        (
            "camber_front",
            "camber_rear",
            "toe_front",
            "toe_rear",
            "roll_centre_height_front",
            "roll_centre_height_rear",
        ),
    ),
}

#: Channel -> its SI unit (what `Measurement.channels` holds).
SI_UNITS = {
    "speed": "m/s",
    "steer_angle": "rad",
    "steering_wheel_angle": "rad",
    "lateral_acceleration": "m/s**2",
    "yaw_rate": "rad/s",
    "roll_angle": "rad",
    "side_slip_angle": "rad",
    "time": "s",
    "frequency": "rad/s",
    "yaw_rate_gain": "1/s",
    "yaw_rate_phase": "rad",
    "roll_angle_gain": "rad/rad",
    "roll_angle_phase": "rad",
    "roll_moment_front": "N*m",
    "roll_moment_rear": "N*m",
    "camber_front": "rad",
    "camber_rear": "rad",
    "toe_front": "rad",
    "toe_rear": "rad",
    "roll_centre_height_front": "m",
    "roll_centre_height_rear": "m",
}

#: The display unit of each channel (reports, figures, and what `test_file_writer.write_test` writes).
DISPLAY_UNITS = {
    "speed": "km/h",
    "steer_angle": "deg",
    "steering_wheel_angle": "deg",
    "lateral_acceleration": "m/s^2",
    "yaw_rate": "deg/s",
    "roll_angle": "deg",
    "side_slip_angle": "deg",
    "time": "s",
    "frequency": "Hz",
    "yaw_rate_gain": "1/s",
    "yaw_rate_phase": "deg",
    "roll_angle_gain": "deg/deg",
    "roll_angle_phase": "deg",
    "roll_moment_front": "N*m",
    "roll_moment_rear": "N*m",
    "camber_front": "deg",
    "camber_rear": "deg",
    "toe_front": "deg",
    "toe_rear": "deg",
    "roll_centre_height_front": "mm",
    "roll_centre_height_rear": "mm",
}

#: Metadata keys with a meaning (others are kept as notes).
META_KEYS = ("test", "speed", "steering_ratio", "name")
#: Least rows a test of each kind needs.
MIN_ROWS = {"steady_state": 2, "step_steer": 10, "frequency_response": 2, "kc_roll": 3}
#: Time steps may differ by this fraction of the mean step (a logger's clock rounding).
UNIFORM_TOLERANCE = 1e-3

_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z_0-9]*)\s*\[(.*)\]\s*$")


@dataclass(frozen=True)
class Measurement:
    """One measured test: its kind, channels in SI and metadata (docs/calibration.md).

    Attributes
    ----------
    kind
        ``"steady_state"``, ``"step_steer"``, ``"frequency_response"`` or ``"kc_roll"``.
    channels
        Channel name -> read-only float array in SI (`SI_UNITS`); a steering-wheel angle is also
        given as ``steer_angle`` (road wheel, δ_H / i_s).
    speed
        The test's speed [m/s] from the metadata (step steer, frequency response), else None.
    name
        The ``name`` metadata, else the file's stem.
    source
        The file read (or ``"<DataFrame>"``).
    sha256
        SHA-256 of the file's bytes ("" for a DataFrame): the provenance of a calibration.
    notes
        Metadata keys without a meaning to rolldesign, as written.
    """

    __test__ = False  # not a pytest test class

    kind: str
    channels: Mapping[str, np.ndarray]
    speed: float | None = None
    steering_ratio: float | None = None
    name: str = ""
    source: str = ""
    sha256: str = ""
    notes: Mapping[str, str] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(next(iter(self.channels.values())))

    def has(self, channel: str) -> bool:
        """True when the test measured ``channel``."""
        return channel in self.channels


def read_test(source: str | os.PathLike | Any, **metadata: object) -> Measurement:
    """Read a measured test: a CSV file (docs/calibration.md) or a pandas DataFrame.

    Parameters
    ----------
    source
        Path of the CSV file, or a DataFrame whose columns are named ``quantity [unit]``.
    **metadata
        For a DataFrame: ``test`` (required), ``speed`` (a unit string or m/s), ``steering_ratio``,
        ``name`` and notes. For a file: overrides of its ``# key: value`` lines.

    Raises
    ------
    InputError
        One line naming the file, line and column: unreadable file, unknown test or quantity, wrong
        unit, a cell that is not a finite number, too few rows, a non-uniform time base, mirrored signs.
    """
    if hasattr(source, "columns") and hasattr(source, "to_numpy"):
        header = [str(c) for c in source.columns]
        rows = np.asarray(source.to_numpy(), dtype=object).tolist()
        meta = {k: str(v) for k, v in metadata.items()}
        return _build("<DataFrame>", "", meta, {}, header, 0, [(i, r) for i, r in enumerate(rows)], frame=True)
    if isinstance(source, bool) or not isinstance(source, (str, os.PathLike)):
        raise InputError(f"test = {source!r}: expected the path of a test CSV file or a pandas DataFrame")
    path = Path(source)
    raw = _read_bytes(path)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError(f"{path}:{line}: byte 0x{raw[exc.start]:02x} is not UTF-8 text: expected a CSV file") from None
    lines = text.splitlines()
    meta: dict[str, str] = {}
    lines_of: dict[str, int] = {}
    number = 0
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            break
        key, colon, value = stripped[1:].partition(":")
        if not colon:
            if key.strip():
                raise InputError(f"{path}:{number}: {stripped!r}: expected a metadata line '# key: value'")
            continue
        meta[key.strip()] = value.strip()
        lines_of[key.strip()] = number
    else:
        raise InputError(f"{path}: no header row: expected a row of 'quantity [unit]' after the '# key: value' lines")
    meta.update({k: str(v) for k, v in metadata.items()})
    rows = []
    for offset, cells in enumerate(csv.reader(io.StringIO("\n".join(lines[number - 1 :])))):
        if cells and any(c.strip() for c in cells) and not cells[0].lstrip().startswith("#"):
            rows.append((number + offset, cells))
    header_line, header = rows[0]
    return _build(str(path), hashlib.sha256(raw).hexdigest(), meta, lines_of, header, header_line, rows[1:])


def _read_bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, expected a test CSV file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    except ValueError:
        raise InputError(f"{str(path)!r}: not a usable file name") from None


def _build(source, sha, meta, lines_of, header, header_line, rows, frame=False) -> Measurement:
    def at(key: str) -> str:
        return f"{source}:{lines_of[key]}" if key in lines_of else source

    if "test" not in meta:
        raise InputError(f"{source}: missing metadata 'test' (a line '# test: step_steer'; one of {', '.join(KINDS)})")
    kind = meta["test"]
    if kind not in KINDS:
        raise InputError(f"{at('test')}: test = {kind!r}: unknown test{suggest(kind, KINDS)}")
    speed = _positive(meta, "speed", "m/s", at) if "speed" in meta else None
    if speed is None and kind in ("step_steer", "frequency_response"):
        raise InputError(f"{source}: missing metadata 'speed' (a line '# speed: 80 km/h'), required for a {kind} test")
    ratio = _positive(meta, "steering_ratio", "dimensionless", at) if "steering_ratio" in meta else None
    required, optional = KINDS[kind]
    allowed = (*required, *optional, *(("steering_wheel_angle",) if "steer_angle" in required else ()))
    names, factors = [], []

    def where(column: int, line: int | None = None) -> str:
        if frame:
            return f"{source}: column {header[column]!r}" + ("" if line is None else f", row {line}")
        return f"{source}:{header_line if line is None else line}:{column + 1}"

    for column, cell in enumerate(header):
        match = _HEADER.match(cell)
        if not match:
            raise InputError(
                f"{where(column)}: {cell.strip()!r}: expected a header 'quantity [unit]' such as 'yaw_rate [deg/s]'"
            )
        name, unit = match.group(1), match.group(2).strip()
        if name not in allowed:
            raise InputError(f"{where(column)}: {name!r}: not a quantity of a {kind} test{suggest(name, allowed)}")
        if name in names:
            raise InputError(f"{where(column)}: {name!r} appears twice")
        names.append(name)
        factors.append(_factor(unit, SI_UNITS[name], f"{where(column)}: {name} [{unit}]"))
    if "steering_wheel_angle" in names:
        if "steer_angle" in names:
            raise InputError(f"{source}: both 'steer_angle' and 'steering_wheel_angle' given: expected one of them")
        if ratio is None:
            raise InputError(f"{source}: 'steering_wheel_angle' needs the metadata line '# steering_ratio: <i_s>'")
    missing = [n for n in required if n not in names and not (n == "steer_angle" and "steering_wheel_angle" in names)]
    if missing:
        listed = ", ".join(f"'{n} [unit]'" for n in missing)
        raise InputError(f"{source}: missing column{'s' if len(missing) > 1 else ''} {listed} for a {kind} test")
    table = np.empty((len(rows), len(names)))
    for i, (line, cells) in enumerate(rows):
        if len(cells) != len(names):
            shown = f"row {line}" if frame else f"{source}:{line}"
            raise InputError(f"{shown}: {len(cells)} values, expected {len(names)} (one per header column)")
        for j, cell in enumerate(cells):
            table[i, j] = _number(cell, where(j, line)) * factors[j]
    if len(rows) < MIN_ROWS[kind]:
        raise InputError(f"{source}: {len(rows)} rows of data: a {kind} test needs at least {MIN_ROWS[kind]}")
    channels = {n: table[:, j] for j, n in enumerate(names)}
    if "steering_wheel_angle" in channels:
        channels["steer_angle"] = channels["steering_wheel_angle"] / ratio
    for values in channels.values():
        values.flags.writeable = False
    lines = [line for line, _ in rows]
    _check_signal(kind, channels, source, lines, names, where)
    notes = {k: v for k, v in meta.items() if k not in META_KEYS}
    name = meta.get("name") or (Path(source).stem if not frame else "DataFrame")
    return Measurement(kind, MappingProxyType(channels), speed, ratio, name, source, sha, MappingProxyType(notes))


def _positive(meta, key: str, unit: str, at) -> float:
    value = to_si(_parsed(meta[key]), unit, f"{at(key)}: {key}")
    if value <= 0:
        raise InputError(f"{at(key)}: {key} = {meta[key]!r}: expected a value > 0")
    return value


def _parsed(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text


def _factor(unit: str, si: str, where: str) -> float:
    """SI value of one ``unit`` (a column's scale factor); ``-`` or no unit for a dimensionless column."""
    if unit in ("", "-", "1"):
        if si not in ("rad/rad", "rad"):
            raise InputError(f"{where}: no unit: expected a unit such as {si!r}")
        return 1.0
    try:
        return to_si(f"1 {unit}", si, "")
    except InputError:
        raise InputError(f"{where}: unit {unit!r}: expected a unit convertible to {si!r}") from None


def _number(cell: object, where: str) -> float:
    try:
        value = float(cell.strip() if isinstance(cell, str) else cell)
    except (TypeError, ValueError):
        raise InputError(f"{where}: {str(cell).strip()!r}: expected a number") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: {str(cell).strip()!r}: expected a finite number")
    return value


def _check_signal(kind, channels, source, lines, names, where) -> None:
    """Time base, frequency order and ISO 8855 signs (a right turn / mirrored file is refused)."""
    ordered = {"step_steer": "time", "frequency_response": "frequency"}.get(kind)
    if ordered:
        values, column = channels[ordered], names.index(ordered)
        bad = np.flatnonzero(np.diff(values) <= 0)
        if bad.size:
            raise InputError(
                f"{where(column, lines[bad[0] + 1])}: {ordered} does not increase: expected increasing values"
            )
        if ordered == "frequency" and values[0] <= 0:
            raise InputError(f"{where(column, lines[0])}: frequency {values[0]:g} rad/s: expected a frequency > 0")
    if kind == "step_steer":
        steps = np.diff(channels["time"])
        off = np.flatnonzero(np.abs(steps - steps.mean()) > UNIFORM_TOLERANCE * steps.mean())
        if off.size:
            raise InputError(
                f"{where(names.index('time'), lines[off[0] + 1])}: time step {steps[off[0]]:g} s differs from the "
                f"mean step {steps.mean():g} s: expected a uniformly sampled time history"
            )
    if kind in ("steady_state", "step_steer"):
        steer, yaw = channels["steer_angle"], channels["yaw_rate"]
        strong = np.abs(steer) >= 0.5 * np.abs(steer).max()
        if np.abs(steer).max() > 0 and np.all(steer[strong] * yaw[strong] < 0):
            raise InputError(
                f"{source}: steer angle and yaw rate have opposite signs throughout: a right turn, or signs mirrored "
                "from ISO 8855 (left turn positive); negate steer, yaw rate, lateral acceleration, roll and side slip"
            )
    if kind == "kc_roll":
        roll = channels["roll_angle"]
        slopes = [np.polyfit(roll, channels[m], 1)[0] for m in ("roll_moment_front", "roll_moment_rear")]
        if np.ptp(roll) > 0 and all(s < 0 for s in slopes):
            raise InputError(
                f"{source}: both roll moments fall as the roll angle grows: signs mirrored (the theory sheet's roll "
                "angle is + for the roll a left turn produces, the moment + resisting it); negate the roll angle"
            )
