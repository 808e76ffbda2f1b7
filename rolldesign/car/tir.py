"""Reading Magic Formula tyre property files (``.tir``, TYDEX/MF-Tyre format): an input layer.

`read_tir` turns a file into a frozen, validated `MagicFormulaCoefficients`: the version (MF 5.2 /
PAC2002 or MF 6.1 / 6.2, from ``[MODEL] FITTYP``), the nominal load, the tyre side, the inflation
pressure and the scaling and lateral coefficients that the version's pure-slip lateral force uses
(docs/tyres.md, "Magic Formula tyres"; the equations are in `rolldesign.model.magic_formula`).

The format: ``[SECTION]`` headers, ``KEY = value`` lines, ``$`` (or ``!``) comments outside quotes,
values that are numbers, quoted strings or bare words. Sections this module does not need are read
and ignored (table lines in them too). Every error is one `InputError` line naming the file, the
line and the key.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from .mf_coefficients import (
    LATERAL_52,
    LATERAL_61,
    SCALING_52,
    SCALING_61,
    SUPPORTED,
    VERSIONS,
    MagicFormulaCoefficients,
    MagicFormulaTyres,
    parameter_names,
)

__all__ = ["MagicFormulaCoefficients", "MagicFormulaTyres", "parameter_names", "read_tir"]

#: The SI spellings accepted in ``[UNITS]`` (lower case); the first is the one error messages name.
SI_UNITS = {
    "LENGTH": ("meter", "metre", "meters", "metres", "m"),
    "FORCE": ("newton", "newtons", "n"),
    "ANGLE": ("radian", "radians", "rad"),
    "MASS": ("kg", "kilogram", "kilograms"),
    "TIME": ("second", "seconds", "sec", "s"),
    "PRESSURE": ("pascal", "pa"),
}

_SECTION = re.compile(r"^\[\s*([A-Za-z0-9_]+)\s*\]$")
_ASSIGNMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


@dataclass(frozen=True)
class _Entry:
    value: float | str
    line: int


@dataclass
class _Section:
    line: int
    entries: dict[str, _Entry] = field(default_factory=dict)


def _strip_comment(text: str) -> str:
    """``text`` without a ``$``/``!`` comment that is outside quotes."""
    quote = None
    for i, ch in enumerate(text):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in "$!":
            return text[:i]
    return text


def _value(raw: str, where: str) -> float | str:
    """A number (a Fortran ``D`` exponent allowed), a quoted string or a bare word."""
    raw = raw.strip()
    if not raw:
        raise InputError(f"{where}: missing value (expected a number or a quoted string)")
    if raw[0] in "'\"":
        if len(raw) < 2 or raw[-1] != raw[0]:
            raise InputError(f"{where} = {raw}: unterminated string (expected a closing {raw[0]})")
        return raw[1:-1].strip()
    if _NUMBER.match(raw):
        return float(raw.replace("d", "e").replace("D", "e"))
    if " " in raw or "\t" in raw:
        raise InputError(f"{where} = {raw}: expected one number or a quoted string")
    return raw


def _read_text(path: Path) -> str:
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, expected a tyre property file (.tir)") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    except ValueError:
        raise InputError(f"{str(path)!r}: not a usable file name") from None
    if b"\0" in raw:
        line = raw[: raw.index(b"\0")].count(b"\n") + 1
        raise InputError(f"{path}:{line}: binary data: not a tyre property file (.tir)")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("latin-1")  # property files are ASCII; tolerate an accented comment


def _parse(path: Path, text: str) -> dict[str, _Section]:
    """Section name (upper case) -> its ``KEY = value`` entries (keys upper case) with line numbers."""
    sections: dict[str, _Section] = {}
    current: _Section | None = None
    for number, raw_line in enumerate(text.splitlines(), start=1):
        line = _strip_comment(raw_line).strip()
        if not line:
            continue
        header = _SECTION.match(line)
        if header:
            name = header.group(1).upper()
            if name in sections:
                raise InputError(f"{path}:{number}: section [{name}] repeated (first at line {sections[name].line})")
            current = sections[name] = _Section(number)
            continue
        assignment = _ASSIGNMENT.match(line)
        if current is None:
            what = f"{assignment.group(1)} = ..." if assignment else repr(line[:40])
            raise InputError(f"{path}:{number}: {what} before any [SECTION] header: not a tyre property file (.tir)")
        if assignment is None:
            if name in _READ:
                raise InputError(f"{path}:{number}: [{name}] {line[:40]!r}: expected KEY = value")
            continue  # a table line ({...} header, rows of numbers) of a section that is ignored
        key = assignment.group(1).upper()
        where = f"{path}:{number}: {key}"
        if key in current.entries:
            raise InputError(f"{where} repeated in [{name}] (first at line {current.entries[key].line})")
        current.entries[key] = _Entry(_value(assignment.group(2), where), number)
    if not sections:
        raise InputError(f"{path}: no [SECTION] headers: not a tyre property file (.tir)")
    return sections


#: The sections whose lines must all be ``KEY = value``.
_READ = {"MDI_HEADER", "UNITS", "MODEL", "OPERATING_CONDITIONS", "VERTICAL", "SCALING_COEFFICIENTS"}
_READ.add("LATERAL_COEFFICIENTS")


def _number(path: Path, section: _Section, name: str, key: str, required: bool, default: float | None = None):
    entry = section.entries.get(key) if section else None
    if entry is None:
        if required:
            raise _missing(path, section, name, key, "")
        return default
    if not isinstance(entry.value, float):
        raise InputError(f"{path}:{entry.line}: [{name}] {key} = {entry.value!r}: expected a number")
    return entry.value


def _missing(path: Path, section: _Section | None, name: str, key: str, why: str) -> InputError:
    if section is None:
        return InputError(f"{path}: missing section [{name}] (needed for {key}{why})")
    return InputError(f"{path}:{section.line}: [{name}] is missing {key}{why}")


def _check_units(path: Path, sections: dict[str, _Section]) -> None:
    units = sections.get("UNITS")
    if units is None:
        return  # TYDEX default: SI
    for key, entry in units.entries.items():
        accepted = SI_UNITS.get(key)
        if accepted is None:
            continue
        if str(entry.value).lower() not in accepted:
            raise InputError(
                f"{path}:{entry.line}: [UNITS] {key} = {entry.value!r}: only SI units are supported "
                f"(expected {accepted[0]!r})"
            )


def _fittyp(path: Path, sections: dict[str, _Section]) -> int:
    model = sections.get("MODEL")
    value = _number(path, model, "MODEL", "FITTYP", True)
    entry = model.entries["FITTYP"]
    if value != int(value) or int(value) not in VERSIONS:
        raise InputError(f"{path}:{entry.line}: [MODEL] FITTYP = {value:g}: {SUPPORTED}")
    return int(value)


def _side(path: Path, sections: dict[str, _Section]) -> float:
    entry = sections["MODEL"].entries.get("TYRESIDE")
    if entry is None:
        return 1.0
    side = str(entry.value).upper()
    if side not in ("LEFT", "RIGHT"):
        raise InputError(f"{path}:{entry.line}: [MODEL] TYRESIDE = {entry.value!r}: expected 'LEFT' or 'RIGHT'")
    return 1.0 if side == "LEFT" else -1.0


def _pressure_ratio(path: Path, sections: dict[str, _Section]) -> float:
    """dp_i = (INFLPRES - NOMPRES) / NOMPRES from [OPERATING_CONDITIONS] (or [VERTICAL]); 0 without them."""
    found: dict[str, tuple[float, int]] = {}
    for name in ("OPERATING_CONDITIONS", "VERTICAL"):
        section = sections.get(name)
        for key in ("INFLPRES", "NOMPRES"):
            if section is not None and key in section.entries and key not in found:
                found[key] = (_number(path, section, name, key, True), section.entries[key].line)
    for key, (value, line) in found.items():
        if not value > 0:
            raise InputError(f"{path}:{line}: {key} = {value:g}: expected a pressure > 0 Pa")
    if "NOMPRES" not in found:
        return 0.0
    nominal = found["NOMPRES"][0]
    return (found.get("INFLPRES", (nominal, 0))[0] - nominal) / nominal


def read_tir(path: str | os.PathLike) -> MagicFormulaCoefficients:
    """Read the pure-slip lateral force of a Magic Formula property file.

    Parameters
    ----------
    path
        A ``.tir`` file (TYDEX/MF-Tyre format, SI units, FITTYP 6, 21, 61 or 62).

    Returns
    -------
    MagicFormulaCoefficients

    Raises
    ------
    InputError
        One line naming the file, the line and the key: unreadable or not a property file, a unit
        that is not SI, an unsupported FITTYP, a missing section or coefficient, a value that is not a
        number, a repeated key, an impossible coefficient.
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path = {path!r}: expected the path of a tyre property file (.tir)")
    path = Path(path)
    sections = _parse(path, _read_text(path))
    header = sections.get("MDI_HEADER")
    if header is not None and "FILE_TYPE" in header.entries:
        entry = header.entries["FILE_TYPE"]
        if str(entry.value).lower() != "tir":
            raise InputError(f"{path}:{entry.line}: [MDI_HEADER] FILE_TYPE = {entry.value!r}: expected 'tir'")
    _check_units(path, sections)
    fittyp = _fittyp(path, sections)
    version = VERSIONS[fittyp]
    why = f" (required by FITTYP {fittyp}, MF {version})"
    values: dict[str, float] = {}
    vertical = sections.get("VERTICAL")
    if vertical is None or "FNOMIN" not in vertical.entries:
        raise _missing(path, vertical, "VERTICAL", "FNOMIN", why)
    values["FNOMIN"] = _number(path, vertical, "VERTICAL", "FNOMIN", True)
    values["SIDE"] = _side(path, sections)
    scaling = sections.get("SCALING_COEFFICIENTS")
    lmuv = _number(path, scaling, "SCALING_COEFFICIENTS", "LMUV", False, 0.0)
    if lmuv != 0:
        line = scaling.entries["LMUV"].line
        raise InputError(
            f"{path}:{line}: [SCALING_COEFFICIENTS] LMUV = {lmuv:g}: expected 0 (slip-speed friction "
            "decay is not modelled)"
        )
    family = "5.2" if version == "5.2" else "6.1"
    for key in SCALING_52 if family == "5.2" else SCALING_61:
        values[key] = _number(path, scaling, "SCALING_COEFFICIENTS", key, False, 1.0)
    lateral = sections.get("LATERAL_COEFFICIENTS")
    for key in LATERAL_52 if family == "5.2" else LATERAL_61:
        if lateral is None or key not in lateral.entries:
            raise _missing(path, lateral, "LATERAL_COEFFICIENTS", key, why)
        values[key] = _number(path, lateral, "LATERAL_COEFFICIENTS", key, True)
    if family == "6.1":
        values["DPI"] = _pressure_ratio(path, sections)
    try:
        return MagicFormulaCoefficients(str(path), fittyp, values)
    except InputError as exc:
        raise InputError(_with_line(str(exc), path, sections)) from None


def _with_line(message: str, path: Path, sections: dict[str, _Section]) -> str:
    """Put the line of the first coefficient a range error names after the file name."""
    prefix = f"{path}: "
    if not message.startswith(prefix):
        return message
    rest = message[len(prefix) :]
    key = re.match(r"[A-Z0-9_]+", rest)
    for section in sections.values():
        if key and key.group(0) in section.entries:
            return f"{path}:{section.entries[key.group(0)].line}: {rest}"
    return message
