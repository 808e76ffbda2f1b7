"""Load cases: the study's car driver-only, fully laden, on another tyre set (theory section 11, docs/tyres.md).

An input layer between the files and the model: a ``[[case]]`` table of a study names the case and
changes the study's car by

- overrides of any `Vehicle` field (``mass = "1850 kg"``, ``cg_to_front_axle = "1.25 m"``; a ``mass``
  without ``sprung_mass`` moves the sprung mass by the same amount: what is added is sprung), or
- a ``payload = [{ mass = ..., x = ..., z = ... }]`` of point masses (`rolldesign.car.payload`, section 11;
  not together with overrides of the fields a payload sets), and/or
- a ``[case.tyre]`` table overriding keys of the study's tyre.

**Tyres at the case's own static loads.** The load-sensitive tyre (docs/tyres.md) is written relative
to the axle's static tyre load F_s: K and K_c are the vehicle's cornering and camber stiffness there,
mu_0 the friction there. A case that moves the static loads to F_s' keeps *the same tyre*: what the
case does not state itself follows from the study car's curves at F_s' (equations 11.7-11.10,
theory section 11),

    K'   = K g(F_s'/F_p) / g(F_s/F_p),   g(x) = 2x / (1 + x^2)          (11.7)
    K_c' = K_c F_s' / F_s                                                 (11.8)
    mu_0' = mu_0 (1 - k (F_s'/F_s - 1))                                   (11.9)
    k'   = k (mu_0 / mu_0') (F_s' / F_s)                                  (11.10)

with F_p and the shape factor C unchanged, so that K'(F), K_c'(F) and mu'(F) written about F_s' are
the study's K(F), K_c(F), mu(F) (11.10 keeps the slope d mu / d F). A value the case states (a
``cornering_stiffness_front`` override, a ``[case.tyre]`` key) is that case's value at its own static
load. The linear tyre (no ``[tyre]``) does not depend on load: its K, K_c stay as given.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError, suggest
from ..params import Design, Tyre, TyreModel, Vehicle
from ..units import to_si
from .files import build_tyres, check_keys
from .mf_coefficients import MagicFormulaTyres
from .payload import LADEN_FIELDS, PointMass, laden, payload_from_toml
from .tyre_input import tyre_stiffnesses

#: Keys of a ``[[case]]`` table besides the `Vehicle` fields.
CASE_KEYS = ("name", "payload", "tyre")


def static_tyre_loads(vehicle: Vehicle) -> tuple[float, float]:
    """Static load of one front and one rear tyre, m g l_r / (2 l) and m g l_f / (2 l) [N] (section 4)."""
    weight = vehicle.mass * vehicle.gravity / (2 * vehicle.wheelbase)
    return weight * vehicle.cg_to_rear_axle, weight * vehicle.cg_to_front_axle


def _shape(load: float, peak_load: float) -> float:
    x = load / peak_load
    return 2 * x / (1 + x * x)


def tyre_at_load(tyre: Tyre, stiffness: float, camber_stiffness: float, load: float, new_load: float):
    """One axle's tyre re-expressed about a new static tyre load (11.7-11.10).

    Parameters
    ----------
    tyre
        The axle's `Tyre`, written about the static load ``load`` [N].
    stiffness, camber_stiffness
        The vehicle's K and K_c of that axle at ``load`` [N/rad].
    new_load
        The case's static tyre load F_s' [N].

    Returns
    -------
    (K', K_c', Tyre')
        The same physical tyre, written about ``new_load``.
    """
    ratio = new_load / load
    friction = tyre.peak_friction * (1 - tyre.friction_load_sensitivity * (ratio - 1))  # (11.9)
    if friction <= 0:
        raise InputError(
            f"tyre: at the case's static tyre load {new_load:.0f} N (study car: {load:.0f} N) the friction "
            f"mu_0 (1 - k (F/F_s - 1)) = {friction:g}: expected > 0 (friction_load_sensitivity too large)"
        )
    sensitivity = tyre.friction_load_sensitivity * (tyre.peak_friction / friction) * ratio  # (11.10)
    if not sensitivity < 1:
        raise InputError(
            f"tyre: written about the case's static tyre load {new_load:.0f} N the friction load sensitivity "
            f"is {sensitivity:g}: expected < 1 (the case loads the tyre far beyond the study car)"
        )
    peak = tyre.stiffness_peak_load
    return (
        stiffness * (_shape(new_load, peak) / _shape(load, peak)),  # (11.7)
        camber_stiffness * ratio,  # (11.8)
        tyre.replace(peak_friction=friction, friction_load_sensitivity=sensitivity),
    )


def at_case_loads(study_car: Vehicle, case_car: Vehicle, stated: frozenset[str] = frozenset()) -> Vehicle:
    """``case_car`` with its load-sensitive tyres moved to its own static loads (11.7-11.10).

    ``stated`` lists the `Vehicle` fields the case gave explicitly: those are kept as given.
    A Magic Formula car (``.tir`` tyres, written in absolute loads) gets the K, K_c of its tyres at its
    static loads (`rolldesign.car.tyre_input.tyre_stiffnesses`); a car with the linear tyre (``tyre is
    None``) is returned unchanged.
    """
    if isinstance(case_car.tyre, MagicFormulaTyres):  # written in absolute loads: read K, K_c at the case's
        moved = tyre_stiffnesses(case_car, case_car.tyre)
        return case_car.replace(**{name: value for name, value in moved.items() if name not in stated})
    if not all(
        isinstance(car.tyre, TyreModel) and isinstance(car.tyre.front, Tyre) and isinstance(car.tyre.rear, Tyre)
        for car in (study_car, case_car)
    ):
        return case_car  # the linear tyre: nothing to move
    changes: dict[str, Any] = {}
    tyres = {}
    for axle, load, new_load in zip(("front", "rear"), static_tyre_loads(study_car), static_tyre_loads(case_car)):
        stiffness, camber, tyre = tyre_at_load(
            getattr(case_car.tyre, axle),
            getattr(study_car, f"cornering_stiffness_{axle}"),
            getattr(study_car, f"camber_stiffness_{axle}"),
            load,
            new_load,
        )
        for name, value in ((f"cornering_stiffness_{axle}", stiffness), (f"camber_stiffness_{axle}", camber)):
            if name not in stated:
                changes[name] = value
        tyres[axle] = tyre
    return case_car.replace(tyre=TyreModel(**tyres), **changes)


@dataclass(frozen=True)
class LoadCase:
    """One load case of a study: its name and its car (every field resolved, SI).

    ``changes`` records what the case stated (field -> SI value, ``payload``), for reports.
    """

    name: str
    vehicle: Vehicle
    payload: tuple[PointMass, ...] = ()
    changes: Mapping[str, float] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(f"case name = {self.name!r}: expected a non-empty string")
        if not isinstance(self.vehicle, Vehicle):
            raise InputError(f"case {self.name!r}: vehicle = {self.vehicle!r}: expected a Vehicle")
        if self.vehicle.shape:
            raise InputError(f"case {self.name!r}: expected one car (plain floats), got array fields")


def load_case(
    table: Mapping[str, Any], vehicle: Vehicle, design: Design, where: str = "case", default_name: str | None = None
) -> LoadCase:
    """The `LoadCase` of a ``[[case]]`` table over the study's ``vehicle`` (and ``design``'s roll axis).

    Raises
    ------
    InputError
        A missing name, an unknown key (with the nearest `Vehicle` field), a payload together with a
        mass or CG override, an impossible value: one line naming the case and the key.
    """
    if not isinstance(table, Mapping):
        raise InputError(f"{where} must be a table, got {table!r}")
    name = table.get("name", default_name)
    if name is None:
        raise InputError(f'{where}: needs name = "..." (e.g. name = "laden")')
    if not isinstance(name, str) or not name.strip():
        raise InputError(f"{where}: name = {name!r}: expected a non-empty string")
    label = f"case {name!r}"
    check_keys(table, (*CASE_KEYS, *Vehicle.field_names()), label)
    overrides = {key: value for key, value in table.items() if key in Vehicle.field_names()}
    payload: tuple[PointMass, ...] = ()
    car = vehicle
    if "payload" in table:
        clash = [key for key in overrides if key in LADEN_FIELDS]
        if clash:
            raise InputError(
                f"{label}: payload sets {clash[0]!r} (theory section 11); give either payload or "
                f"explicit {', '.join(clash)}, not both"
            )
        payload = payload_from_toml(table["payload"], f"{label}: payload")
        car = laden(vehicle, design, payload)
    if "mass" in overrides and "sprung_mass" not in overrides:
        # mass added (or removed) is sprung, as a payload's: m_S moves with m (theory 11.1, and 12.14)
        added = to_si(overrides["mass"], "kg", f"{label}: mass") - vehicle.mass
        overrides = {**overrides, "sprung_mass": vehicle.sprung_mass + added}
    try:
        if overrides:
            car = car.replace(**overrides)
        moved = at_case_loads(vehicle, car, frozenset(overrides))
        if "tyre" in table:
            moved = moved.replace(tyre=build_tyres(table["tyre"], moved.tyre))
    except InputError as exc:
        raise InputError(f"{label}: {exc}") from None
    changes = {key: getattr(moved, key) for key in overrides if key in table}
    return LoadCase(name, moved, payload, changes)


def unique_names(cases: list[LoadCase]) -> None:
    """Every case name once (InputError naming the repeated one)."""
    seen: set[str] = set()
    for case in cases:
        if case.name in seen:
            raise InputError(f"[[case]]: the name {case.name!r} is used twice")
        seen.add(case.name)


def case_names_of(value: Any, known: list[str], where: str) -> tuple[str, ...] | None:
    """The cases a requirement names: ``case = "x"`` or ``cases = ["x", "y"]`` -> names (None: all)."""
    if value is None:
        return None
    names = [value] if isinstance(value, str) else value
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise InputError(f"{where}: cases = {value!r}: expected a case name or a non-empty list of names")
    for name in names:
        if name not in known:
            raise InputError(f"{where}: unknown case {name!r}{suggest(name, known)}")
    if len(set(names)) != len(names):
        raise InputError(f"{where}: case {next(n for n in names if names.count(n) > 1)!r} is named twice")
    return tuple(names)
