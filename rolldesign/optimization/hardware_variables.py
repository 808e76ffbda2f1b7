"""Suspension hardware as study variables (theory section 12): a variable named
``suspension.<axle>.<quantity>`` (``suspension.front.anti_roll_bar_wheel_rate``,
``suspension.rear.lower_inner_z``, ...) moves one hardware quantity of the study's car, and the roll
parameters that hardware determines follow it inside the NLP (`Problem`), through the same SX
equations (`rolldesign.car.suspension`) that turn the car file's hardware into its design.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ..car.suspension import Suspension, is_hardware_variable, quantity_info, split_variable_name
from ..car.suspension.specs import all_quantities
from ..errors import InputError, suggest
from ..params import Design, Vehicle

if TYPE_CHECKING:
    from .variables import Variable

#: Hardware-determined roll parameters that the derived roll-stiffness variables also set.
_STIFFNESS = ("roll_stiffness_front", "roll_stiffness_rear")
_DERIVED_STIFFNESS = ("roll_stiffness_total", "roll_stiffness_split")


def units(name: str) -> tuple[str, str, str, tuple]:
    """(SI unit, display unit, description, admissible check) of a hardware variable.

    Raises
    ------
    InputError
        A name not of the form ``suspension.<front|rear>.<quantity>`` or an unknown quantity.
    """
    axle, quantity = split_variable_name(name)
    try:
        unit, display, description, check = quantity_info(quantity)
    except KeyError:
        raise InputError(
            f"variables: {name!r}: {quantity!r} is not a hardware quantity{suggest(quantity, all_quantities())}"
        ) from None
    return unit, display, f"{axle} {description}", check


def check_bounds(name: str, lower: float, upper: float) -> None:
    """Both bounds admissible for the quantity; a swing arm's bounds may not straddle 0 (the instant
    centre passing through the contact point, where (12.6)-(12.7) divide by zero)."""
    _, _, _, (ok, expected) = units(name)
    for label, value in (("lower", lower), ("upper", upper)):
        if not ok(value):
            raise InputError(f"variables.{name} = [{lower:g}, {upper:g}]: the {label} bound: {expected}")
    if name.endswith(".swing_arm_length") and lower < 0 < upper:
        raise InputError(
            f"variables.{name} = [{lower:g}, {upper:g}]: expected bounds of one sign (L = 0 puts the instant "
            "centre at the contact point)"
        )


def check_study(
    variables: tuple[Variable, ...], vehicle: Vehicle, design: Design, suspension: Suspension | None
) -> None:
    """A study's hardware variables exist on its car, no variable also sets what the hardware
    determines, and the baseline design is the one its hardware implies."""
    names = [v.name for v in variables]
    hardware = [name for name in names if is_hardware_variable(name)]
    if suspension is None:
        if hardware:
            axle = split_variable_name(hardware[0])[0]
            raise InputError(f"variables: {hardware[0]!r} needs a car with [suspension.{axle}] hardware")
        return
    for name in hardware:
        suspension.value(name)  # an InputError naming the nearest quantity the car has
    implied = suspension.design_fields(vehicle, design=design)
    for name in names:
        stiffness = name in _DERIVED_STIFFNESS and any(field in implied for field in _STIFFNESS)
        if name in implied or stiffness:
            field = name if name in implied else next(f for f in _STIFFNESS if f in implied)
            axle = field.rsplit("_", 1)[1]
            raise InputError(
                f"variables: {name!r} is set by the hardware of [suspension.{axle}]: vary its hardware "
                f"({', '.join(suspension.variable_names()[:3])}, ...) instead"
            )
    for field, value in implied.items():
        given = getattr(design, field)
        if abs(given - value) > 1e-9 * max(abs(value), 1e-9):
            raise InputError(
                f"study.design.{field} = {given:g}: expected {value:g}, the value its hardware implies (theory 12)"
            )


def baseline(name: str, suspension: Suspension | None) -> float:
    """The value of a hardware variable on the car (SI)."""
    if suspension is None:
        raise InputError(f"{name!r}: the car has no suspension hardware")
    return suspension.value(name)


def decoded(variables: tuple[Variable, ...], z: Any, suspension: Suspension | None) -> Suspension | None:
    """The car's hardware at a scaled decision vector ``z`` (a validated copy; None without hardware)."""
    if suspension is None:
        return None
    values = {
        v.name: v.lower + v.scale * float(zi)
        for v, zi in zip(variables, z, strict=True)
        if is_hardware_variable(v.name)
    }
    return suspension.with_quantities(values) if values else suspension


def flattened(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A ``[variables]`` table with nested tables (``[variables.suspension.front]`` or dotted keys)
    flattened to dotted names: ``{"suspension": {"front": {"wheel_rate": [a, b]}}}`` ->
    ``{"suspension.front.wheel_rate": [a, b]}``."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flattened(value, f"{name}."))
        else:
            out[name] = value
    return out
