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

import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from .errors import InputError

#: FITTYP -> version label.
VERSIONS = {6: "5.2", 21: "5.2", 61: "6.1", 62: "6.2"}

#: Scaling factors of the pure-slip lateral force per equation family; each defaults to 1.
SCALING_52 = ("LFZO", "LCY", "LMUY", "LEY", "LKY", "LHY", "LVY", "LGAY")
SCALING_61 = ("LFZO", "LCY", "LMUY", "LEY", "LKY", "LKYC", "LHY", "LVY")

#: Lateral coefficients each version requires (docs/tyres.md (MF.6)-(MF.19)).
LATERAL_52 = (
    *("PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PEY2", "PEY3", "PEY4", "PKY1", "PKY2", "PKY3"),
    *("PHY1", "PHY2", "PHY3", "PVY1", "PVY2", "PVY3", "PVY4"),
)
LATERAL_61 = (
    *("PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PEY2", "PEY3", "PEY4", "PEY5"),
    *("PKY1", "PKY2", "PKY3", "PKY4", "PKY5", "PKY6", "PKY7", "PHY1", "PHY2"),
    *("PVY1", "PVY2", "PVY3", "PVY4", "PPY1", "PPY2", "PPY3", "PPY4", "PPY5"),
)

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


def parameter_names(version: str) -> tuple[str, ...]:
    """The parameter vector of one tyre of a version, in model order: FNOMIN, SIDE (+1 left, -1 right),
    DPI (MF 6.x: (INFLPRES - NOMPRES) / NOMPRES), then the scaling factors and lateral coefficients."""
    if version == "5.2":
        return ("FNOMIN", "SIDE", *SCALING_52, *LATERAL_52)
    if version in ("6.1", "6.2"):
        return ("FNOMIN", "SIDE", "DPI", *SCALING_61, *LATERAL_61)
    raise InputError(f"Magic Formula version {version!r}: expected one of 5.2, 6.1, 6.2")


@dataclass(frozen=True)
class MagicFormulaCoefficients:
    """The pure-slip lateral part of one ``.tir`` file (SI, the file's TYDEX/ISO signs).

    Attributes
    ----------
    source
        The file it was read from (for messages).
    fittyp
        ``[MODEL] FITTYP`` (6, 21, 61, 62).
    coefficients
        Parameter name -> value for every name of `parameter_names` of the version: FNOMIN [N],
        SIDE [-], DPI [-] (MF 6.x), the scaling factors and the lateral coefficients [-].
    """

    source: str
    fittyp: int
    coefficients: Mapping[str, float] = field(repr=False)

    def __post_init__(self) -> None:
        if self.fittyp not in VERSIONS:
            raise InputError(f"{self.source}: FITTYP = {self.fittyp!r}: {_SUPPORTED}")
        names = parameter_names(self.version)
        missing = [name for name in names if name not in self.coefficients]
        if missing:
            raise InputError(f"{self.source}: missing coefficient {missing[0]} (FITTYP {self.fittyp})")
        values = {name: float(self.coefficients[name]) for name in names}
        for name, value in values.items():
            if not math.isfinite(value):
                raise InputError(f"{self.source}: {name} = {value}: expected a finite number")
        object.__setattr__(self, "coefficients", MappingProxyType(values))
        self._check_ranges()

    def _check_ranges(self) -> None:
        c = self.coefficients
        checks = (
            ("FNOMIN", c["FNOMIN"], c["FNOMIN"] > 0, "expected a nominal load > 0 N"),
            ("LFZO", c["LFZO"], c["LFZO"] > 0, "expected a scaling factor > 0"),
            ("SIDE", c["SIDE"], c["SIDE"] in (-1.0, 1.0), "expected +1 (left) or -1 (right)"),
            (
                "PCY1 * LCY",
                c["PCY1"] * c["LCY"],
                1 < c["PCY1"] * c["LCY"] < 2,
                "expected 1 < C_y < 2 (a lateral force curve with a peak)",
            ),
            ("PDY1 * LMUY", c["PDY1"] * c["LMUY"], c["PDY1"] * c["LMUY"] > 0, "expected a friction coefficient > 0"),
            (
                "PKY1 * LKY",
                c["PKY1"] * c["LKY"],
                c["PKY1"] * c["LKY"] < 0,
                "expected < 0 (TYDEX/ISO signs: a positive slip angle gives a negative F_y)",
            ),
            ("PKY2", c["PKY2"], c["PKY2"] > 0, "expected > 0 (the load scale of the cornering stiffness)"),
        )
        for name, value, ok, expected in checks:
            if not ok:
                raise InputError(f"{self.source}: {name} = {value:g}: {expected}")
        if self.version != "5.2" and not c["DPI"] > -1:
            raise InputError(f"{self.source}: INFLPRES / NOMPRES - 1 = {c['DPI']:g}: expected a pressure > 0")

    @property
    def version(self) -> str:
        """``"5.2"`` (MF 5.2 / PAC2002), ``"6.1"`` or ``"6.2"`` (same pure-slip lateral force)."""
        return VERSIONS[self.fittyp]

    @property
    def family(self) -> str:
        """The equation set: ``"5.2"`` or ``"6.1"`` (MF 6.2 uses the lateral force of 6.1)."""
        return "5.2" if self.version == "5.2" else "6.1"

    @property
    def nominal_load(self) -> float:
        """F_z0 = FNOMIN [N]."""
        return self.coefficients["FNOMIN"]

    def values(self) -> list[float]:
        """The parameter values in `parameter_names` order (the model's tyre vector of one axle)."""
        return [self.coefficients[name] for name in parameter_names(self.family)]

    def __getitem__(self, name: str) -> float:
        return self.coefficients[name]


_SUPPORTED = (
    "unsupported Magic Formula version (supported: FITTYP 6 or 21 = MF 5.2 / PAC2002, 61 = MF 6.1, 62 = MF 6.2)"
)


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
        raise InputError(f"{path}:{entry.line}: [MODEL] FITTYP = {value:g}: {_SUPPORTED}")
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


@dataclass(frozen=True)
class MagicFormulaTyres:
    """The ``.tir`` tyres of both axles (``[tyre] file = ...`` or ``[tyre.front]``/``[tyre.rear]``)."""

    front: MagicFormulaCoefficients
    rear: MagicFormulaCoefficients

    def __post_init__(self) -> None:
        for axle in ("front", "rear"):
            if not isinstance(getattr(self, axle), MagicFormulaCoefficients):
                raise InputError(f"tyre.{axle} = {getattr(self, axle)!r}: expected the coefficients of read_tir")

    @property
    def families(self) -> tuple[str, str]:
        """The equation families (``"5.2"``/``"6.1"``) of the front and the rear tyre."""
        return self.front.family, self.rear.family

    def values(self) -> list[float]:
        """Front then rear parameters, each in `parameter_names` order (the model's tyre vector)."""
        return [*self.front.values(), *self.rear.values()]
