"""Reading ``[suspension.front]`` / ``[suspension.rear]`` tables into `Suspension` (theory section 12)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ...errors import InputError, suggest
from ...params import checked
from .equations import anti_roll_bar_wheel_rate, wheel_rate_of_spring
from .hardware import AxleHardware, Springs, Suspension
from .linkages import DoubleWishbone, Geometry, MacPherson, SwingArm
from .specs import AXLES, DOUBLE_WISHBONE_POINTS, OTHER, SPRING_PARTS, SPRINGS, SWING_ARM, _point, _Spec


def check_keys(table: Mapping[str, Any], valid: tuple[str, ...], where: str) -> None:
    """Reject a key of ``table`` not in ``valid``, suggesting the nearest (as `rolldesign.car.files` does)."""
    for key in table:
        if key not in valid:
            raise InputError(f"{where}: unknown key {key!r}{suggest(key, valid)}")


KEYS = (*SPRINGS, *SPRING_PARTS, *SWING_ARM, *DOUBLE_WISHBONE_POINTS, "top_mount", "strut_point", *OTHER)


def key_info(key: str) -> _Spec | None:
    """Unit and description of a scalar ``[suspension.<axle>]`` key (None for a hardpoint)."""
    return (SPRINGS | SPRING_PARTS | SWING_ARM | OTHER).get(key)


def axle_from_table(table: Any, where: str) -> AxleHardware:
    """The `AxleHardware` of one ``[suspension.<axle>]`` table; errors name ``where`` and the key.

    Raises
    ------
    InputError
        Unknown key (with the nearest valid one), a value with a wrong unit or impossible, a part
        given half (``spring_rate`` without ``spring_motion_ratio``), two geometry forms at once.
    """
    if not isinstance(table, Mapping):
        raise InputError(f"[{where}] must be a table of key = value pairs, got {table!r}")
    check_keys(table, KEYS, f"[{where}]")
    values = {}
    for key, value in table.items():
        spec = key_info(key)
        if spec is None:
            values[key] = _point(value, f"{where}.{key}")
        elif key == "swing_arm_length" and isinstance(value, float) and math.isinf(value):
            values[key] = value
        else:
            values[key] = checked(value, spec.unit, spec.check, f"{where}.{key}")
    return AxleHardware(
        springs=_springs(values, where),
        geometry=_geometry(values, where),
        bump_steer=values.get("bump_steer"),
        unsprung_mass=values.get("unsprung_mass"),
        unsprung_cg_height=_unsprung_height(values, where),
    )


def _one_of(values: Mapping[str, Any], direct: str, parts: tuple[str, ...], where: str) -> Any:
    """The value of ``direct`` or the tuple of ``parts`` (all of them), or None; never both."""
    given = [part for part in parts if part in values]
    if direct in values and given:
        raise InputError(f"[{where}] gives both {direct} and {given[0]}: expected one or the other")
    if given and len(given) < len(parts):
        missing = next(part for part in parts if part not in values)
        raise InputError(f"[{where}] gives {given[0]} without {missing}: expected {', '.join(parts)} together")
    if given:
        return tuple(values[part] for part in parts)
    return values.get(direct)


def _springs(values: Mapping[str, Any], where: str) -> Springs | None:
    wheel = _one_of(values, "wheel_rate", ("spring_rate", "spring_motion_ratio"), where)
    bar = _one_of(
        values,
        "anti_roll_bar_wheel_rate",
        ("anti_roll_bar_torsional_rate", "anti_roll_bar_lever_arm", "anti_roll_bar_motion_ratio"),
        where,
    )
    tyres = values.get("tyre_vertical_stiffness")
    if wheel is None:
        extra = next((k for k in (*SPRINGS, *SPRING_PARTS) if k in values), None)
        if extra is not None:
            raise InputError(f"[{where}] gives {extra} without wheel_rate (or spring_rate and spring_motion_ratio)")
        return None
    if isinstance(wheel, tuple):
        wheel = wheel_rate_of_spring(*wheel)
    if isinstance(bar, tuple):
        bar = anti_roll_bar_wheel_rate(*bar)
    return Springs(wheel, 0.0 if bar is None else bar, tyres)


def _geometry(values: Mapping[str, Any], where: str) -> Geometry | None:
    forms = {
        "swing arm (swing_arm_length, instant_centre_height)": [k for k in SWING_ARM if k in values],
        "double wishbone (upper_inner, upper_outer, lower_inner, lower_outer)": [
            k for k in ("upper_inner", "upper_outer") if k in values
        ],
        "MacPherson strut (top_mount, lower_inner, lower_outer, strut_point)": [
            k for k in ("top_mount", "strut_point") if k in values
        ],
    }
    chosen = [form for form, keys in forms.items() if keys]
    lower = [k for k in ("lower_inner", "lower_outer") if k in values]
    if len(chosen) > 1:
        first, second = (forms[form][0] for form in chosen[:2])
        raise InputError(
            f"[{where}] gives {first} and {second}: expected one front-view geometry, a {chosen[0]} or a {chosen[1]}"
        )
    if not chosen:
        if lower:
            raise InputError(f"[{where}] gives {lower[0]} without upper_inner/upper_outer or top_mount")
        return None
    form = chosen[0]
    if form.startswith("swing"):
        if lower:
            raise InputError(f"[{where}] gives {lower[0]} with swing_arm_length: expected a swing arm or hardpoints")
        if "swing_arm_length" not in values:
            raise InputError(f"[{where}] gives instant_centre_height without swing_arm_length")
        length = values["swing_arm_length"]
        if "instant_centre_height" not in values and not math.isinf(length):
            raise InputError(f"[{where}] gives swing_arm_length without instant_centre_height")
        return SwingArm(length, values.get("instant_centre_height", 0.0))
    points = DOUBLE_WISHBONE_POINTS if form.startswith("double") else ("top_mount", "lower_inner", "lower_outer")
    missing = [k for k in points if k not in values]
    if missing:
        raise InputError(f"[{where}] is missing {missing[0]!r} of the {form}")
    try:
        if form.startswith("double"):
            return DoubleWishbone(*(values[k] for k in points))
        return MacPherson(*(values[k] for k in points), strut_point=values.get("strut_point"))
    except InputError as exc:
        raise InputError(f"[{where}]: {exc}") from None


def _unsprung_height(values: Mapping[str, Any], where: str) -> float | None:
    mass, height = values.get("unsprung_mass"), values.get("unsprung_cg_height")
    if (mass is None) != (height is None):
        given, missing = (
            ("unsprung_mass", "unsprung_cg_height") if height is None else ("unsprung_cg_height", "unsprung_mass")
        )
        raise InputError(f"[{where}] gives {given} without {missing}: expected both or neither")
    return height


def suspension_from_table(table: Any) -> Suspension:
    """The `Suspension` of a ``[suspension]`` table (sub-tables ``front`` and/or ``rear``)."""
    if not isinstance(table, Mapping):
        raise InputError(f"[suspension] must hold tables [suspension.front] and/or [suspension.rear], got {table!r}")
    check_keys(table, AXLES, "[suspension]")
    return Suspension(**{axle: axle_from_table(table[axle], f"suspension.{axle}") for axle in AXLES if axle in table})
