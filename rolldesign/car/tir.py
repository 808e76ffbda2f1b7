"""Reading Magic Formula tyre property files (``.tir``, TYDEX/MF-Tyre format and its dialects): an input layer.

`read_tir` turns a file into a frozen, validated `MagicFormulaCoefficients`: the version (from
``[MODEL] FITTYP`` or, without it, ``PROPERTY_FILE_FORMAT``: MF-Tyre 5.0/5.1, MF 5.2 / PAC2002,
MF 6.1, 6.2), the nominal load, the tyre side, the inflation pressure and the scaling and lateral
coefficients that the version's pure-slip lateral force uses (docs/tyres.md, "Magic Formula tyres"; the
equations are in `rolldesign.model.magic_formula`), in TYDEX/ISO signs. The text is parsed by
`rolldesign.tir_format`, the dialect tables (versions, units, sides, axis systems) are
`rolldesign.tir_dialects`. An omitted coefficient reads as 0 and a scaling factor as 1 (the MF
convention; listed in ``defaulted``), except those the force needs (`REQUIRED_52`, `REQUIRED_61`).
Every error is one `InputError` line naming the file, the line and the key.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ..errors import InputError
from . import tir_dialects
from .mf_coefficients import (
    LATERAL_52,
    LATERAL_61,
    REQUIRED_52,
    REQUIRED_61,
    SCALING_52,
    SCALING_61,
    VERSIONS,
    MagicFormulaCoefficients,
    MagicFormulaTyres,
    parameter_names,
)
from .tir_format import PropertyFile, parse, read_text

__all__ = ["MagicFormulaCoefficients", "MagicFormulaTyres", "describe", "parameter_names", "read_tir"]


def _pressure_ratio(parsed: PropertyFile, factor: float) -> float:
    """dp_i = (INFLPRES - NOMPRES) / NOMPRES from [OPERATING_CONDITIONS] (or [VERTICAL]); 0 without them."""
    found: dict[str, tuple[float, int]] = {}
    for name in ("OPERATING_CONDITIONS", "VERTICAL"):
        for key in ("INFLPRES", "NOMPRES"):
            if key not in found and parsed.has(name, key):
                found[key] = (parsed.number(name, key) * factor, parsed.line_of(name, key))
    for key, (value, line) in found.items():
        if not value > 0:
            raise InputError(f"{parsed.path}:{line}: {key} = {value:g} Pa: expected a pressure > 0 Pa")
    if "NOMPRES" not in found:
        return 0.0
    nominal = found["NOMPRES"][0]
    return (found.get("INFLPRES", (nominal, 0))[0] - nominal) / nominal


def _header_checks(parsed: PropertyFile) -> None:
    file_type = parsed.value("MDI_HEADER", "FILE_TYPE")
    if file_type is not None and str(file_type).lower() != "tir":
        line = parsed.line_of("MDI_HEADER", "FILE_TYPE")
        raise InputError(f"{parsed.path}:{line}: [MDI_HEADER] FILE_TYPE = {file_type!r}: expected 'tir'")
    lmuv = parsed.number("SCALING_COEFFICIENTS", "LMUV")
    if lmuv not in (None, 0.0):
        line = parsed.line_of("SCALING_COEFFICIENTS", "LMUV")
        raise InputError(
            f"{parsed.path}:{line}: [SCALING_COEFFICIENTS] LMUV = {lmuv:g}: expected 0 (slip-speed friction "
            "decay is not modelled)"
        )


def _coefficients(parsed: PropertyFile, fittyp: int, why: str) -> tuple[dict[str, float], list[str]]:
    """The scaling factors (1 when omitted) and lateral coefficients (0 when omitted, unless required)."""
    family = "5.2" if VERSIONS[fittyp] in ("5.0", "5.2") else "6.1"
    values, defaulted = {}, []
    for key in SCALING_52 if family == "5.2" else SCALING_61:
        value = parsed.number("SCALING_COEFFICIENTS", key)
        values[key] = 1.0 if value is None else value
        defaulted += [key] if value is None else []
    required = REQUIRED_52 if family == "5.2" else REQUIRED_61
    for key in LATERAL_52 if family == "5.2" else LATERAL_61:
        value = parsed.number("LATERAL_COEFFICIENTS", key)
        if value is None and key in required:
            line = parsed.line_of("LATERAL_COEFFICIENTS")
            if line is None:
                raise InputError(f"{parsed.path}: missing section [LATERAL_COEFFICIENTS] (needed for {key}{why})")
            raise InputError(f"{parsed.path}:{line}: [LATERAL_COEFFICIENTS] is missing {key}{why}")
        values[key] = 0.0 if value is None else value
        defaulted += [key] if value is None else []
    return values, defaulted


def _axis_system(parsed: PropertyFile, values: dict[str, float], notes: list[str]) -> str:
    """Map the file's axis system to ISO signs (MF.0a); refuse a positive PKY1 nothing explains."""
    declared = tir_dialects.declared_axis_system(parsed)
    system = declared[0] if declared else "ISO"
    negated = tir_dialects.to_iso(values, system)
    if negated:
        notes.append(f"{system} axis system: {', '.join(negated)} read with the other sign (MF.0a)")
    stiffness = values["PKY1"] * values["LKY"]
    if stiffness >= 0 and values["LKY"] > 0:
        line = parsed.line_of("LATERAL_COEFFICIENTS", "PKY1")
        written = values["PKY1"] * (-1 if "PKY1" in negated else 1)
        if declared:
            raise InputError(
                f"{parsed.path}:{line}: PKY1 = {written:g}: the file states the {system} axis system "
                f"(line {declared[1]}), where PKY1 {'>' if 'PKY1' in negated else '<'} 0 (a tyre's K has one sign)"
            )
        raise InputError(
            f"{parsed.path}:{line}: PKY1 * LKY = {stiffness:g}: expected < 0 (TYDEX/ISO signs, the .tir default: a "
            "positive slip angle gives a negative F_y); nothing in the file states another axis system (a comment "
            "line such as '! axis system: adapted ISO' or 'adapted SAE' does; TYRESIDE does not change K's sign)"
        )
    return f"{system} (stated at line {declared[1]})" if declared else "ISO (the .tir default)"


def _mf50_friction_sign(fittyp: int, values: dict[str, float], notes: list[str]) -> None:
    """MF-Tyre 5.0 writes D_y with the sign of K_y (B_y > 0): (PDY1, PDY2) -> -(PDY1, PDY2) leaves F_y0 as
    it is (MF.3b), so such a file is read with a positive friction coefficient."""
    if fittyp == 5 and values["PDY1"] * values["LMUY"] < 0 and values["PKY1"] * values["LKY"] < 0:
        notes.append(
            f"PDY1 = {values['PDY1']:g} < 0 with PKY1 < 0 (MF-Tyre 5.0's sign of D_y): PDY1, PDY2 read with the "
            "other sign, which leaves F_y unchanged (MF.3b)"
        )
        values["PDY1"], values["PDY2"] = -values["PDY1"], -values["PDY2"]


def read_tir(path: str | os.PathLike) -> MagicFormulaCoefficients:
    """Read the pure-slip lateral force of a Magic Formula property file.

    Parameters
    ----------
    path
        A ``.tir`` file (TYDEX/MF-Tyre format: FITTYP 5, 6, 21, 52, 61 or 62, or without FITTYP a
        PROPERTY_FILE_FORMAT such as 'PAC2002' or 'MF_05'; any [UNITS]; docs/tyres.md "Dialects").

    Returns
    -------
    MagicFormulaCoefficients
        SI, TYDEX/ISO signs; ``dialect``, ``side``, ``axis_system``, ``defaulted`` and ``notes`` say
        how the file was read.

    Raises
    ------
    InputError
        One line naming the file, the line and the key: unreadable or not a property file, an unknown
        unit, an unsupported version, a missing section or required coefficient, a value that is not a
        number, a used key given twice with two values, an impossible coefficient.
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path = {path!r}: expected the path of a tyre property file (.tir)")
    path = Path(path)
    parsed = parse(path, read_text(path))
    _header_checks(parsed)
    factors = tir_dialects.unit_factors(parsed)
    fittyp, dialect, notes = tir_dialects.version(parsed)
    told = f"FITTYP {fittyp}" if dialect.startswith("FITTYP") else dialect.split(" (")[0]
    why = f" (required by {told}, MF {VERSIONS[fittyp]})"
    fnomin = parsed.number("VERTICAL", "FNOMIN")
    if fnomin is None:
        line = parsed.line_of("VERTICAL")
        where = f"{path}:{line}: [VERTICAL] is" if line else f"{path}: [VERTICAL] (section) is"
        raise InputError(f"{where} missing FNOMIN{why}")
    side, side_written = tir_dialects.side(parsed)
    if side_written.upper() not in ("LEFT", "RIGHT"):
        notes.append(f"TYRESIDE = {side_written!r}: read as LEFT (as measured, not mirrored)")
    values, defaulted = _coefficients(parsed, fittyp, why)
    values["FNOMIN"], values["SIDE"] = fnomin * factors["FORCE"], side
    if VERSIONS[fittyp] in ("6.1", "6.2"):
        values["DPI"] = _pressure_ratio(parsed, factors["PRESSURE"])
    system = _axis_system(parsed, values, notes)
    _mf50_friction_sign(fittyp, values, notes)
    described = {"dialect": dialect, "side": side_written, "axis_system": system}
    try:
        return MagicFormulaCoefficients(
            str(path), fittyp, values, **described, defaulted=tuple(defaulted), notes=tuple(notes)
        )
    except InputError as exc:
        raise InputError(_with_line(str(exc), parsed)) from None


def _with_line(message: str, parsed: PropertyFile) -> str:
    """Put the line of the first coefficient a range error names after the file name."""
    prefix = f"{parsed.path}: "
    if not message.startswith(prefix):
        return message
    rest = message[len(prefix) :]
    key = re.match(r"[A-Z0-9_]+", rest)
    for section, entries in parsed.sections.items():
        if key and key.group(0) in entries:
            return f"{parsed.path}:{parsed.line_of(section, key.group(0))}: {rest}"
    return message


def describe(coefficients: MagicFormulaCoefficients) -> list[str]:
    """How a file was read, one line each (``rolldesign tyre`` and a car's tyre report): the dialect and
    version, the side and axis system, the scaling factors that are not 1, the defaulted coefficients and
    the reader's notes."""
    c = coefficients
    lines = [
        f"dialect: {c.dialect or f'FITTYP = {c.fittyp}'} -> MF {c.version}"
        + (f" (the pure-slip lateral force of MF {c.family})" if c.family != c.version else ""),
        f"tyre side: TYRESIDE = {c.side!r}"
        + (" (mirrored to the left, (MF.0'))" if c["SIDE"] < 0 else "")
        + f"; axis system: {c.axis_system}",
    ]
    scaling = c.scaling_not_one()
    lines.append(
        "scaling factors not 1: " + (", ".join(f"{k} = {v:g}" for k, v in scaling.items()) if scaling else "none")
    )
    zero = [k for k in c.defaulted if not k.startswith("L")]
    one = [k for k in c.defaulted if k.startswith("L")]
    parts = ([", ".join(zero) + " = 0"] if zero else []) + ([", ".join(one) + " = 1"] if one else [])
    lines.append("defaulted (omitted in the file): " + ("; ".join(parts) if parts else "none"))
    lines += [f"note: {note}" for note in c.notes]
    return lines
