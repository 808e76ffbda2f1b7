"""What a ``.tir`` file's dialect means: its version, units, tyre side and axis system (docs/tyres.md).

The tables here are the ones docs/tyres.md documents: `PROPERTY_FILE_FORMATS` (the version a file
without ``FITTYP`` implies), `UNIT_DIMENSIONS` (``[UNITS]`` keys), `SIDES` (``TYRESIDE``) and
`AXIS_SYSTEMS` with the odd coefficients each maps (MF.0a). The functions read them off a parsed file
(`rolldesign.tir_format.PropertyFile`) and raise one-line `InputError` s naming the file, line and key.
"""

from __future__ import annotations

import math
import re

import pint

from ..errors import InputError
from ..units import registry
from .mf_coefficients import SUPPORTED, VERSIONS
from .tir_format import PropertyFile

#: ``[MODEL] PROPERTY_FILE_FORMAT`` (upper case, without ``_``, ``-``, ``.`` and spaces) -> the FITTYP it
#: implies for a file without one; None: the format needs a FITTYP.
PROPERTY_FILE_FORMATS: dict[str, int | None] = {
    "PAC2002": 6,  # MSC Adams PAC2002: the MF 5.2 equations
    "MF05": 5,  # MF-Tyre 5.x property files (Adams 'MF_05')
    "MF5": 5,
    "MF52": 52,
    "MF61": 61,
    "MF62": 62,
    "MF6": 61,
    "USER": None,  # a user tyre: the version is FITTYP's
    "MFTYRE": None,
}
#: Formats of other tyre models (not the MF 5.x / 6.x coefficient set): refused by name.
OTHER_MODELS = ("PAC89", "PAC94", "PACTIME", "PACMC", "FIALA", "UA", "FTIRE", "SWIFT", "PAC96")

#: ``[UNITS]`` key -> the SI unit its values are converted to.
UNIT_DIMENSIONS = {"LENGTH": "m", "FORCE": "N", "ANGLE": "rad", "MASS": "kg", "TIME": "s", "PRESSURE": "Pa"}

#: ``TYRESIDE`` -> SIDE of the model (+1: as measured, -1: mirrored first (MF.0')); UNKNOWN and
#: SYMMETRIC mean the file does not say, and are read as measured (LEFT), as MF-Tyre does.
SIDES = {"LEFT": 1.0, "RIGHT": -1.0, "UNKNOWN": 1.0, "SYMMETRIC": 1.0, "": 1.0}

#: Axis system -> (a, b): F_y,ISO(alpha, gamma) = a F_y,file(b alpha, gamma) (MF.0a).
AXIS_SYSTEMS = {"ISO": (1, 1), "adapted ISO": (1, -1), "SAE": (-1, -1), "adapted SAE": (-1, 1)}
#: Negated when b = -1 (the slip angle's sign reversed): K, the horizontal shifts and E_y's sgn term.
SLIP_ODD = ("PKY1", "PHY1", "PHY2", "PHY3", "PEY3", "PEY4")
#: Negated when a = -1 (the force's sign reversed): K, the vertical shifts and K_y,gamma0 (MF.13).
FORCE_ODD = ("PKY1", "PVY1", "PVY2", "PVY3", "PVY4", "PKY6", "PKY7")

_DECLARATIONS = (  # (pattern, axis system), the first that matches a line wins
    (re.compile(r"adapted[\s_-]*sae", re.I), "adapted SAE"),
    (re.compile(r"adapted[\s_-]*iso", re.I), "adapted ISO"),
    (re.compile(r"\bsae\b", re.I), "SAE"),
    (re.compile(r"\biso\b|\btydex\b|\b[wc][\s_-]*axis", re.I), "ISO"),
)


def _norm(text: str) -> str:
    return re.sub(r"[\s_.\-]", "", text).upper()


def version(parsed: PropertyFile) -> tuple[int, str, list[str]]:
    """(FITTYP, how the file told it, notes) from ``[MODEL] FITTYP`` or, without it, PROPERTY_FILE_FORMAT."""
    path, notes = parsed.path, []
    fittyp = parsed.number("MODEL", "FITTYP")
    written = parsed.value("MODEL", "PROPERTY_FILE_FORMAT")
    written = None if written is None else str(written)
    implied = None if written is None else PROPERTY_FILE_FORMATS.get(_norm(written), -1)
    if fittyp is not None:
        line = parsed.line_of("MODEL", "FITTYP")
        if fittyp != int(fittyp) or int(fittyp) not in VERSIONS:
            raise InputError(f"{path}:{line}: [MODEL] FITTYP = {fittyp:g}: {SUPPORTED}")
        fittyp = int(fittyp)
        if implied not in (None, -1) and VERSIONS[implied] != VERSIONS[fittyp]:
            notes.append(
                f"PROPERTY_FILE_FORMAT = {written!r} (MF {VERSIONS[implied]}) and FITTYP = {fittyp} "
                f"(MF {VERSIONS[fittyp]}) disagree: FITTYP, the version number the Magic Formula reads, is used"
            )
        told = f"FITTYP = {fittyp}" + (f", PROPERTY_FILE_FORMAT = {written!r}" if written is not None else "")
        return fittyp, told, notes
    if written is None:
        line = parsed.line_of("MODEL")
        if line is None:
            raise InputError(f"{path}: missing section [MODEL] (needed for FITTYP or PROPERTY_FILE_FORMAT)")
        raise InputError(f"{path}:{line}: [MODEL] is missing FITTYP (and PROPERTY_FILE_FORMAT): {SUPPORTED}")
    line = parsed.line_of("MODEL", "PROPERTY_FILE_FORMAT")
    if _norm(written) in OTHER_MODELS:
        raise InputError(
            f"{path}:{line}: [MODEL] PROPERTY_FILE_FORMAT = {written!r}: another tyre model than the Magic Formula "
            "5.x / 6.x (supported: 'PAC2002', 'MF_05', 'MF_52', 'MF_61', 'MF_62', or a FITTYP)"
        )
    if implied is None or implied == -1:
        raise InputError(
            f"{path}:{line}: [MODEL] PROPERTY_FILE_FORMAT = {written!r} without FITTYP: the version is unknown "
            "(expected 'PAC2002', 'MF_05', 'MF_52', 'MF_61', 'MF_62', or a FITTYP next to it)"
        )
    return implied, f"PROPERTY_FILE_FORMAT = {written!r} (no FITTYP)", notes


def unit_factors(parsed: PropertyFile) -> dict[str, float]:
    """``[UNITS]`` dimension -> the factor to SI of the file's values (1 without [UNITS]: the TYDEX default)."""
    factors = dict.fromkeys(UNIT_DIMENSIONS, 1.0)
    for key, si in UNIT_DIMENSIONS.items():
        value = parsed.value("UNITS", key)
        if value is None:
            continue
        line = parsed.line_of("UNITS", key)
        factors[key] = _factor(str(value), si, key) if str(value) else math.nan
        if not (math.isfinite(factors[key]) and factors[key] > 0):
            raise InputError(
                f"{parsed.path}:{line}: [UNITS] {key} = {value!r}: not a unit of {key.lower()} "
                f"(expected e.g. {si!r} or a multiple of it)"
            )
    return factors


def _factor(unit: str, si: str, key: str) -> float:
    names = [unit, unit.lower()]
    if key == "MASS" and unit.lower() in ("g", "gram", "grams"):
        names = ["gram"]  # rolldesign's registry reads a lone g as standard gravity
    for name in names:
        try:
            return float(registry().Quantity(1.0, name).to(si).magnitude)
        except (pint.errors.PintError, AttributeError, TypeError, ValueError, AssertionError):
            continue
    return math.nan


def side(parsed: PropertyFile) -> tuple[float, str]:
    """(SIDE, TYRESIDE as written) from ``[MODEL] TYRESIDE`` (LEFT without it)."""
    value = parsed.value("MODEL", "TYRESIDE")
    written = "LEFT" if value is None else str(value)
    if written.upper() not in SIDES:
        line = parsed.line_of("MODEL", "TYRESIDE")
        raise InputError(
            f"{parsed.path}:{line}: [MODEL] TYRESIDE = {value!r}: expected 'LEFT' or 'RIGHT' (or 'UNKNOWN')"
        )
    return SIDES[written.upper()], written


def declared_axis_system(parsed: PropertyFile) -> tuple[str, int] | None:
    """(axis system, line) a file states in a comment or header line that speaks of an axis (or None).

    Two lines that state two different systems are an `InputError` naming both.
    """
    found: tuple[str, int] | None = None
    for line, text in parsed.free_text:
        if not re.search(r"axis|axes|coordinate", text, re.I):
            continue
        system = next((name for pattern, name in _DECLARATIONS if pattern.search(text)), None)
        if system is None:
            continue
        if found is not None and found[0] != system:
            raise InputError(
                f"{parsed.path}:{line}: states the {system} axis system, line {found[1]} the {found[0]}: "
                "expected one axis system"
            )
        found = found or (system, line)
    return found


def to_iso(values: dict[str, float], system: str) -> list[str]:
    """Map the lateral coefficients of ``system`` to TYDEX/ISO signs in place (MF.0a); the names negated."""
    a, b = AXIS_SYSTEMS[system]
    negated = {name for name in SLIP_ODD if b < 0} ^ {name for name in FORCE_ODD if a < 0}
    negated &= set(values)
    for name in negated:
        values[name] = -values[name]
    return sorted(negated)
