"""What a study may vary: every `Design` field, the derived roll-stiffness pair, the vehicle's roll
damping and the suspension hardware's quantities (theory section 12) — `Variable`, with its bounds —
their units and their baseline values."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..car.suspension import Suspension, is_hardware_variable
from ..errors import InputError, suggest
from ..params import Design, Vehicle, car_field_info
from ..units import shown, to_si
from . import hardware_variables

#: Quantities a study can vary: every Design field, the derived roll-stiffness pair, and roll damping.
DERIVED_VARIABLES = {
    "roll_stiffness_total": ("N*m/rad", "kN*m/rad", "total roll stiffness K_phi = K_phi_f + K_phi_r"),
    "roll_stiffness_split": ("", "%", "front share of roll stiffness K_phi_f / K_phi"),
}
VEHICLE_VARIABLES = ("roll_damping",)


def variable_units(name: str) -> tuple[str, str, str]:
    """(SI unit, display unit, description) of a design variable (hardware ones too, theory 12)."""
    if is_hardware_variable(name):
        return hardware_variables.units(name)[:3]
    if name in DERIVED_VARIABLES:
        return DERIVED_VARIABLES[name]
    info = car_field_info(name)
    return info["unit"], info["display"], info["description"]


def variable_names() -> tuple[str, ...]:
    return (*Design.field_names(), *DERIVED_VARIABLES, *VEHICLE_VARIABLES)


def baseline_value(name: str, vehicle: Vehicle, design: Design, suspension: Suspension | None = None) -> float:
    """The baseline value of a variable (derived ones from the design, hardware ones from ``suspension``)."""
    if is_hardware_variable(name):
        return hardware_variables.baseline(name, suspension)
    return getattr(vehicle if name in VEHICLE_VARIABLES else design, name)


@dataclass(frozen=True)
class Variable:
    """A design quantity the optimiser may move within [lower, upper] (SI or unit strings)."""

    name: str
    lower: float
    upper: float

    def __post_init__(self) -> None:
        if is_hardware_variable(self.name):
            hardware_variables.units(self.name)  # an InputError for an unknown quantity
        elif not isinstance(self.name, str) or self.name not in variable_names():
            raise InputError(f"variables: {self.name!r} is not a design quantity{suggest(self.name, variable_names())}")
        unit = variable_units(self.name)[0]
        lower = to_si(self.lower, unit, f"variables.{self.name}[0]")
        upper = to_si(self.upper, unit, f"variables.{self.name}[1]")
        if not lower < upper:
            raise InputError(
                f"variables.{self.name} = [{shown(self.lower, lower)}, {shown(self.upper, upper)}]: "
                "expected lower < upper"
            )
        admissible = {
            "roll_stiffness_split": (0.0, 1.0),
            "roll_stiffness_total": (0.0, math.inf),
            "roll_stiffness_front": (0.0, math.inf),
            "roll_stiffness_rear": (0.0, math.inf),
            "roll_damping": (0.0, math.inf),
        }.get(self.name)
        if admissible and not (admissible[0] <= lower and upper <= admissible[1]):
            raise InputError(
                f"variables.{self.name} = [{lower:g}, {upper:g}]: expected bounds within "
                f"[{admissible[0]:g}, {admissible[1]:g}]"
            )
        if is_hardware_variable(self.name):
            hardware_variables.check_bounds(self.name, lower, upper)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)

    @property
    def scale(self) -> float:
        """upper - lower: the optimiser works in (value - lower) / scale, in [0, 1]."""
        return self.upper - self.lower
