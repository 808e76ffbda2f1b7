"""Unit strings at the edges: pint turns "65 kN*m/rad", "520 mm" or "4 deg/g" into SI floats.

Two conventions differ from pint's defaults, because they are what a chassis engineer means:

- ``g`` standing alone is standard gravity (9.80665 m/s²), never the gram: "0.5 g", "4 deg/g".
- ``Hz`` is cycles per second, so "1.1 Hz" converts to 2π·1.1 rad/s for an angular frequency
  (pint's plain ``Hz`` is 1/s and would silently drop the 2π).

And the compact spellings of `ALIASES` ("Nm", "Nms", "Nmm", "kph", "kmh", with SI prefixes: "kNm")
are pint unit definitions.
"""

from __future__ import annotations

import logging
import math
import numbers
import re
from functools import lru_cache

import pint

from .errors import InputError

_STANDALONE_G = re.compile(r"(?<![A-Za-z_])g(?![A-Za-z_0-9])")
_STANDALONE_HZ = re.compile(r"(?<![A-Za-z_])(k|M|m)?Hz(?![A-Za-z_0-9])")


def _engineering_units(text: str) -> str:
    text = _STANDALONE_G.sub("g_n", text)
    return _STANDALONE_HZ.sub(lambda m: f"({m.group(1) or ''}cycle/s)", text)


#: Compact spellings engineers type, fed to pint as unit definitions (symbol -> (pint name, definition)).
#: pint's SI prefixes then apply to them too ("65 kNm/rad"). A symbol pint already reads with the same
#: meaning is left to pint; one it reads differently ("Nm" is pint's number-metre, "Nms" its plural)
#: is redefined.
ALIASES: dict[str, tuple[str, str]] = {
    "Nm": ("newton_metre", "newton * meter"),  # torque, roll stiffness: "1135 Nm/deg", "65 kNm/rad"
    "Nms": ("newton_metre_second", "newton * meter * second"),  # roll damping: "6000 Nms/rad"
    "Nmm": ("newton_millimetre", "newton * millimeter"),  # "1.1e6 Nmm/rad"
    "kph": ("kilometre_per_hour", "kilometer / hour"),  # speed: "100 kph"
    "kmh": ("kilometre_per_hour_", "kilometer / hour"),  # "100 kmh"
}


def _define_aliases(units: pint.UnitRegistry) -> None:
    for symbol, (name, definition) in ALIASES.items():
        wanted = units.Quantity(1.0, definition)
        try:
            known = units.Quantity(1.0, symbol)
            if known.dimensionality == wanted.dimensionality and math.isclose(
                known.to(wanted.units).magnitude, 1.0, rel_tol=1e-12
            ):
                continue
        except pint.errors.UndefinedUnitError:
            pass
        pint_log = logging.getLogger("pint")  # pint logs a redefinition of a symbol it knew (Nm): wanted here
        level = pint_log.level
        pint_log.setLevel(logging.ERROR)
        try:
            units.define(f"{name} = {definition} = {symbol}")
        finally:
            pint_log.setLevel(level)


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The one unit registry of rolldesign (standalone ``g`` = standard gravity, ``Hz`` = cycle/s,
    the compact spellings of `ALIASES`)."""
    units = pint.UnitRegistry(preprocessors=[_engineering_units], autoconvert_offset_to_baseunit=True)
    _define_aliases(units)
    return units


def _describe(unit: str) -> str:
    dims = registry().Quantity(1.0, unit).dimensionality
    return "a dimensionless number" if not dims else f"a quantity of dimension {dims}"


def to_si(value: object, unit: str, field: str) -> float:
    """Convert a number (already SI) or a unit string to a float in ``unit``.

    Parameters
    ----------
    value
        A finite real number in SI (int, float or a NumPy scalar; not a bool), or a string such as
        ``"65 kN*m/rad"``.
    unit
        The SI unit the result is expressed in, as a pint expression (``"N*m/rad"``).
    field
        The name reported in the error message, e.g. ``"vehicle.mass"``.

    Raises
    ------
    InputError
        For booleans, non-numbers, unparsable strings, wrong dimensions and NaN/inf.
    """
    if type(value) is float and math.isfinite(value):  # the common case, without the ABC checks below
        return value
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, str)):
        raise InputError(f"{field} = {value!r}: expected a number (SI, {unit}) or a unit string")
    if isinstance(value, str):
        try:
            quantity = registry().Quantity(value)
        except Exception:  # pint raises several unrelated types for bad strings
            raise InputError(f"{field} = {value!r}: not a number with a unit (e.g. '1.5 m', expected {unit})") from None
        try:
            number = float(quantity.to(unit).magnitude)
        except pint.DimensionalityError:
            raise InputError(f"{field} = {value!r}: wrong unit, expected {_describe(unit)} such as {unit!r}") from None
        except (TypeError, ValueError, OverflowError):  # e.g. a complex magnitude
            raise InputError(f"{field} = {value!r}: expected a finite real number with a unit") from None
    else:
        try:
            number = float(value)
        except OverflowError:  # an int beyond the float range
            number = math.inf
    if not math.isfinite(number):
        raise InputError(f"{field} = {shown(value, number)}: expected a finite number")
    return number


def shown(value: object, number: float) -> str:
    """How an error message shows a value: a string as the user wrote it, a number as ``%g``."""
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, numbers.Integral) and not math.isfinite(number):
        return "<an integer beyond the float range>"
    return f"{number:g}"


def convert(value: float, from_unit: str, to_unit: str) -> float:
    """Convert a float between two units (e.g. SI to a display unit; every unit here is a pure scale)."""
    return value * _factor(from_unit, to_unit)


@lru_cache(maxsize=256)
def _factor(from_unit: str, to_unit: str) -> float:
    return float(registry().Quantity(1.0, from_unit).to(to_unit).magnitude)
