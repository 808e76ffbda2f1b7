"""The coefficients of a Magic Formula tyre file (frozen, validated): what `rolldesign.car.tir` reads.

`MagicFormulaCoefficients` holds one ``.tir`` file's pure-slip lateral part (docs/tyres.md, "Magic
Formula tyres"), `MagicFormulaTyres` those of both axles of a car; `parameter_names` is the order of
one tyre's parameters in the model's tyre vector (`rolldesign.model.magic_formula`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from ..errors import InputError

#: FITTYP -> version label (docs/tyres.md, "Dialects"). MF-Tyre 5.0/5.1 (FITTYP 5) has the pure-slip
#: lateral force of MF 5.2; 52 is the FITTYP MF-Tyre/MF-Swift 6.x write for MF 5.2.
VERSIONS = {5: "5.0", 6: "5.2", 21: "5.2", 52: "5.2", 61: "6.1", 62: "6.2"}
#: Version label -> the equation family that evaluates it.
FAMILIES = {"5.0": "5.2", "5.2": "5.2", "6.1": "6.1", "6.2": "6.1"}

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


#: The coefficients without which the force does not exist (an omitted one is refused, naming it);
#: every other lateral coefficient an omitted one reads as 0 and a scaling factor as 1 (the MF convention).
REQUIRED_52 = ("PCY1", "PDY1", "PKY1", "PKY2")
REQUIRED_61 = (*REQUIRED_52, "PKY4")


def parameter_names(version: str) -> tuple[str, ...]:
    """The parameter vector of one tyre of a version, in model order: FNOMIN, SIDE (+1 left, -1 right),
    DPI (MF 6.x: (INFLPRES - NOMPRES) / NOMPRES), then the scaling factors and lateral coefficients."""
    if FAMILIES.get(version) == "5.2":
        return ("FNOMIN", "SIDE", *SCALING_52, *LATERAL_52)
    if FAMILIES.get(version) == "6.1":
        return ("FNOMIN", "SIDE", "DPI", *SCALING_61, *LATERAL_61)
    raise InputError(f"Magic Formula version {version!r}: expected one of 5.0, 5.2, 6.1, 6.2")


@dataclass(frozen=True, eq=False)
class MagicFormulaCoefficients:
    """The pure-slip lateral part of one ``.tir`` file (SI, the file's TYDEX/ISO signs).

    Attributes
    ----------
    source
        The file it was read from (for messages).
    fittyp
        ``[MODEL] FITTYP`` (5, 6, 21, 52, 61, 62), or the one its ``PROPERTY_FILE_FORMAT`` implies.
    coefficients
        Parameter name -> value for every name of `parameter_names` of the version: FNOMIN [N],
        SIDE [-], DPI [-] (MF 6.x), the scaling factors and the lateral coefficients [-], in
        TYDEX/ISO signs (a file in another axis system is mapped on reading, docs/tyres.md (MF.0a)).
    dialect
        How the version was told (``"FITTYP = 61"``, ``"PROPERTY_FILE_FORMAT = 'PAC2002'"``); for people.
    side, axis_system
        ``TYRESIDE`` as the file wrote it and the axis system it was read in (for people).
    defaulted
        The coefficients the file omits, read as 0 (scaling factors as 1).
    notes
        What else the reader did to the file's numbers (one sentence each; for people).
    """

    source: str
    fittyp: int
    coefficients: Mapping[str, float] = field(repr=False)
    dialect: str = field(default="", repr=False, compare=False)
    side: str = field(default="LEFT", repr=False, compare=False)
    axis_system: str = field(default="ISO", repr=False, compare=False)
    defaulted: tuple[str, ...] = field(default=(), repr=False, compare=False)
    notes: tuple[str, ...] = field(default=(), repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.fittyp not in VERSIONS:
            raise InputError(f"{self.source}: FITTYP = {self.fittyp!r}: {SUPPORTED}")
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
            ("SIDE", c["SIDE"], c["SIDE"] in (-1.0, 1.0), "expected +1 (left) or -1 (right)"),
            *((name, c[name], c[name] > 0, "expected a scaling factor > 0") for name in ("LFZO", "LCY", "LMUY", "LKY")),
            (
                "PCY1 * LCY",
                c["PCY1"] * c["LCY"],
                0 < c["PCY1"] * c["LCY"] < 2,
                "expected 0 < C_y < 2 (C_y >= 2 reverses the force at large slip)",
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
        if self.family == "6.1" and not c["DPI"] > -1:
            raise InputError(f"{self.source}: INFLPRES / NOMPRES - 1 = {c['DPI']:g}: expected a pressure > 0")

    def _key(self) -> tuple:
        return self.source, self.fittyp, tuple(self.coefficients.items())

    def __eq__(self, other: object) -> bool:
        return isinstance(other, MagicFormulaCoefficients) and self._key() == other._key()

    def __hash__(self) -> int:  # hashable like every input (memoised evaluations key on the Vehicle)
        return hash(self._key())

    def __reduce__(self):  # picklable (worker processes of a multi-start): the mapping as a dict
        described = (self.dialect, self.side, self.axis_system, self.defaulted, self.notes)
        return type(self), (self.source, self.fittyp, dict(self.coefficients), *described)

    @property
    def version(self) -> str:
        """``"5.0"`` (MF-Tyre 5.0/5.1), ``"5.2"`` (MF 5.2 / PAC2002), ``"6.1"`` or ``"6.2"``."""
        return VERSIONS[self.fittyp]

    @property
    def family(self) -> str:
        """The equation set: ``"5.2"`` (MF 5.0 to 5.2) or ``"6.1"`` (MF 6.2 uses the lateral force of 6.1)."""
        return FAMILIES[self.version]

    @property
    def shape_factor(self) -> float:
        """C_y = PCY1 LCY (MF.4); the curve has a peak only for C_y > 1."""
        return self.coefficients["PCY1"] * self.coefficients["LCY"]

    def scaling_not_one(self) -> dict[str, float]:
        """The scaling factors of the version's lateral force that are not 1 (name -> value)."""
        names = SCALING_52 if self.family == "5.2" else SCALING_61
        return {name: self.coefficients[name] for name in names if self.coefficients[name] != 1.0}

    @property
    def nominal_load(self) -> float:
        """F_z0 = FNOMIN [N]."""
        return self.coefficients["FNOMIN"]

    def values(self) -> list[float]:
        """The parameter values in `parameter_names` order (the model's tyre vector of one axle)."""
        return [self.coefficients[name] for name in parameter_names(self.family)]

    def __getitem__(self, name: str) -> float:
        return self.coefficients[name]


SUPPORTED = (
    "unsupported Magic Formula version (supported: FITTYP 5 = MF-Tyre 5.0/5.1, 6, 21 or 52 = MF 5.2 / PAC2002, "
    "61 = MF 6.1, 62 = MF 6.2)"
)


@dataclass(frozen=True)
class MagicFormulaTyres:
    """The ``.tir`` tyres of both axles (``[tyre] file = ...`` or ``[tyre.front]``/``[tyre.rear]``)."""

    front: MagicFormulaCoefficients
    rear: MagicFormulaCoefficients

    def __post_init__(self) -> None:
        for axle in ("front", "rear"):
            tyre = getattr(self, axle)
            if not isinstance(tyre, MagicFormulaCoefficients):
                raise InputError(f"tyre.{axle} = {tyre!r}: expected the coefficients of read_tir")
            if not tyre.shape_factor > 1:
                raise InputError(
                    f"{tyre.source}: PCY1 * LCY = {tyre.shape_factor:g}: a lateral force without a peak "
                    f"(C_y <= 1) cannot be the {axle} tyre of a car, whose limit is the peak (expected 1 < C_y < 2)"
                )

    @property
    def families(self) -> tuple[str, str]:
        """The equation families (``"5.2"``/``"6.1"``) of the front and the rear tyre."""
        return self.front.family, self.rear.family

    def values(self) -> list[float]:
        """Front then rear parameters, each in `parameter_names` order (the model's tyre vector)."""
        return [*self.front.values(), *self.rear.values()]
