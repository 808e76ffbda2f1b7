"""The steady-state handling diagram: delta - l/R against lateral acceleration, up to the limit.

`handling_diagram` evaluates the car at a list of steady lateral accelerations (theory sections 4, 5
and 9) and returns the arrays and a matplotlib figure. With the linear tyre the diagram is the straight
line A' l a_y; with load-sensitive tyres it bends as load transfer and slip saturate the tyres and ends
at `lateral_acceleration_limit`.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.compiled import tyre_kind
from ..model.evaluation import evaluate
from ..model.guards import operating_point
from ..model.registry import metric_info
from ..output import output_folder, save_figure, write_atomic
from ..params import Design, Vehicle
from ..report import display_value, format_number
from ..rich_display import html_sections, html_table, optional
from ..units import convert, to_si

#: Arrays of a `HandlingDiagram`, one value per lateral acceleration (SI, see `metric_info` for units).
COLUMNS = (
    "steer_angle",
    "understeer_angle",
    "understeer_gradient",
    "front_slip_angle",
    "rear_slip_angle",
    "side_slip_angle",
    "roll_angle",
    "inner_wheel_load_front",
    "inner_wheel_load_rear",
)

#: What the diagram reads besides its columns (load-sensitive tyres only).
_LIMIT = ("lateral_acceleration_limit", "limit_balance")

#: Default number of points of a diagram, and the fraction of the limit its last point reaches.
DEFAULT_POINTS = 61
LIMIT_FRACTION = 0.995
#: The default a_y range of a car with linear tyres (it has no limit) [m/s^2].
LINEAR_RANGE = convert(1.0, "g", "m/s**2")


@dataclass(frozen=True)
class HandlingDiagram:
    """The steady-state handling diagram of a car at one speed (all arrays SI, one entry per a_y).

    Attributes
    ----------
    speed
        Forward speed V [m/s].
    lateral_acceleration
        Steady lateral accelerations a_y [m/s^2].
    values
        Column name (`COLUMNS`) -> array: steer angle, delta - l/R and slip angles [rad], local
        understeer gradient [rad per m/s^2], roll angle [rad], inner wheel loads [N].
    kind
        Tyre model: "linear", "load_sensitive" or a Magic Formula kind ("magic_formula_61", ...).
    linear_understeer_gradient
        A' l at a_y = 0 [rad per m/s^2]: the slope of the linear model's straight line.
    lateral_acceleration_limit
        Highest steady a_y [m/s^2]; None for the linear tyre (no limit).
    limit_balance
        (a*_r - a*_f) / (a*_r + a*_f) [-], > 0 when the front saturates first; None for the linear tyre.
    """

    speed: float
    lateral_acceleration: np.ndarray
    values: dict[str, np.ndarray] = field(repr=False)
    kind: str
    linear_understeer_gradient: float
    lateral_acceleration_limit: float | None = None
    limit_balance: float | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    @property
    def limit_axle(self) -> str | None:
        """ "front" (limit understeer), "rear" (limit oversteer) or None (linear tyre)."""
        if self.limit_balance is None:
            return None
        return "front" if self.limit_balance > 0 else "rear"

    def rows(self) -> list[dict[str, float]]:
        """One dict per a_y: ``lateral_acceleration`` and every column (SI)."""
        return [
            {"lateral_acceleration": float(a), **{name: float(self.values[name][i]) for name in COLUMNS}}
            for i, a in enumerate(self.lateral_acceleration)
        ]

    def __repr__(self) -> str:
        g = lambda a: convert(a, "m/s**2", "g")  # noqa: E731
        a_y = self.lateral_acceleration
        limit = "no limit (linear tyres)"
        if self.lateral_acceleration_limit is not None:
            limit = f"limit {g(self.lateral_acceleration_limit):.3g} g, the {self.limit_axle} axle saturates first"
        gradient = convert(self.linear_understeer_gradient, "rad/(m/s**2)", "deg/g")
        return (
            f"<HandlingDiagram at {convert(self.speed, 'm/s', 'km/h'):.4g} km/h ({self.kind} tyres): {a_y.size} points"
            f" {g(a_y.min()):.3g} to {g(a_y.max()):.3g} g; {gradient:.4g} deg/g at 0 g; {limit}>"
        )

    def _summary_rows(self) -> list[tuple[str, str, str]]:
        g = lambda a: format_number(convert(a, "m/s**2", "g"))  # noqa: E731
        gradient = convert(self.linear_understeer_gradient, "rad/(m/s**2)", "deg/g")
        rows = [
            ("speed", format_number(convert(self.speed, "m/s", "km/h")), "km/h"),
            ("tyres", self.kind, ""),
            ("understeer gradient at 0 g (A' l)", format_number(gradient), "deg/g"),
        ]
        if self.lateral_acceleration_limit is not None:
            rows += [
                ("lateral acceleration limit", g(self.lateral_acceleration_limit), "g"),
                ("limit balance (> 0: the front saturates first)", format_number(self.limit_balance), "-"),
                ("axle that saturates first", self.limit_axle or "", ""),
            ]
        return rows

    def _repr_html_(self, points: int = 11) -> str:
        """The summary, and the columns at ``points`` evenly picked lateral accelerations, in display units."""
        picks = np.unique(np.linspace(0, self.lateral_acceleration.size - 1, points).round().astype(int))
        header = ["a_y [g]", *(f"{n} [{metric_info(n).display or '-'}]" for n in COLUMNS)]
        rows = []
        for i in picks:
            cells = [format_number(convert(self.lateral_acceleration[i], "m/s**2", "g"))]
            for name in COLUMNS:
                info = metric_info(name)
                cells.append(format_number(display_value(self.values[name][i], info.unit, info.display)))
            rows.append(cells)
        return html_sections(
            html_table(("", "value", "unit"), self._summary_rows(), "Handling diagram"),
            html_table(header, rows, f"{len(picks)} of its {self.lateral_acceleration.size} points"),
        )

    def to_pandas(self):
        """One row per a_y: ``lateral_acceleration`` and every column (SI; ``attrs["units"]``). Needs
        pandas (the ``notebook`` extra)."""
        pd = optional("pandas", "HandlingDiagram.to_pandas")
        frame = pd.DataFrame({"lateral_acceleration": self.lateral_acceleration, **self.values})
        frame.attrs["units"] = {"lateral_acceleration": "m/s**2", **{n: metric_info(n).unit or "1" for n in COLUMNS}}
        frame.attrs["speed"] = self.speed
        return frame

    def to_json(self) -> str:
        """The diagram as JSON: scalars and SI arrays, with the units of every array."""
        data = {
            "speed": self.speed,
            "kind": self.kind,
            "linear_understeer_gradient": self.linear_understeer_gradient,
            "lateral_acceleration_limit": self.lateral_acceleration_limit,
            "limit_balance": self.limit_balance,
            "limit_axle": self.limit_axle,
            "units": {"lateral_acceleration": "m/s**2", **{name: metric_info(name).unit for name in COLUMNS}},
            "lateral_acceleration": self.lateral_acceleration.tolist(),
            **{name: self.values[name].tolist() for name in COLUMNS},
        }
        return json.dumps(data, indent=2)

    def to_csv(self) -> str:
        """The arrays as CSV, one row per a_y, SI units in the header."""
        buffer = io.StringIO()
        header = ["lateral_acceleration [m/s**2]", *(f"{name} [{metric_info(name).unit or '-'}]" for name in COLUMNS)]
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(header)
        for row in self.rows():
            writer.writerow([repr(value) for value in row.values()])
        return buffer.getvalue()

    def figure(self):
        """A matplotlib figure of delta - l/R [deg] against a_y [g], with the linear line and the limit
        (`rolldesign.plots.handling_diagram_figure`)."""
        from ..plots.handling import handling_diagram_figure  # figures sit above the analyses

        return handling_diagram_figure(self)

    def save(self, directory: str | Path, stem: str = "handling") -> list[Path]:
        """Write ``<stem>.png``, ``<stem>.csv`` and ``<stem>.json`` into ``directory`` (created), atomically.

        Returns
        -------
        list of Path
            The files written.
        """
        directory = output_folder(directory)
        return [
            save_figure(self.figure(), directory / f"{stem}.png", dpi=130),
            write_atomic(directory / f"{stem}.csv", self.to_csv()),
            write_atomic(directory / f"{stem}.json", self.to_json()),
        ]


def default_lateral_accelerations(
    vehicle: Vehicle, design: Design, speed: float, points: int = DEFAULT_POINTS
) -> np.ndarray:
    """0 to 0.995 of the limit (load-sensitive tyres) or 0 to 1 g (linear tyres, no limit) [m/s^2].

    Spaced as top sin(pi u / 2), u uniform in [0, 1]: denser near the limit, where the curve bends.
    """
    if tyre_kind(vehicle) == "linear":
        top = LINEAR_RANGE
    else:
        top = LIMIT_FRACTION * evaluate(vehicle, design, speed, metrics=_LIMIT)["lateral_acceleration_limit"]
    return top * np.sin(np.linspace(0.0, np.pi / 2, points))


def handling_diagram(
    vehicle: Vehicle,
    design: Design,
    speed: object,
    lateral_accelerations: Sequence[object] | np.ndarray | None = None,
    points: int = DEFAULT_POINTS,
) -> HandlingDiagram:
    """The steady-state handling diagram delta - l/R (a_y) of a car at one speed.

    Parameters
    ----------
    vehicle, design
        The car and its roll design (load-sensitive tyres when ``vehicle.tyre`` is set).
    speed
        Forward speed V [m/s] or a unit string ("100 km/h").
    lateral_accelerations
        Steady lateral accelerations [m/s^2] or unit strings ("0.5 g"); default: ``points`` values from
        0 to 0.995 of the limit (linear tyres: 0 to 1 g).
    points
        Number of points of the default range.

    Returns
    -------
    HandlingDiagram
        Arrays (SI) and `HandlingDiagram.figure`.

    Raises
    ------
    LimitExceededError
        When a requested a_y is beyond the car's steady-state limit.
    RollInstabilityError, InputError
        For a design unstable in roll or a bad speed / lateral acceleration.
    """
    speed, _ = operating_point(speed)
    if lateral_accelerations is None:
        if points < 2:
            raise InputError(f"points = {points}: expected at least 2")
        accelerations = default_lateral_accelerations(vehicle, design, speed, points)
    else:
        accelerations = np.array(
            [to_si(a, "m/s**2", f"lateral_accelerations[{i}]") for i, a in enumerate(lateral_accelerations)]
        )
        if accelerations.size == 0:
            raise InputError("lateral_accelerations: expected at least one value")
    kind = tyre_kind(vehicle)
    read = tuple(name for name in COLUMNS if name != "understeer_angle") + (_LIMIT if kind != "linear" else ())
    results = [evaluate(vehicle, design, speed, a, metrics=read) for a in accelerations]
    values = {name: np.array([result[name] for result in results]) for name in COLUMNS if name != "understeer_angle"}
    l_over_r = vehicle.wheelbase * accelerations / speed**2
    values["understeer_angle"] = values["steer_angle"] - l_over_r
    values = {name: values[name] for name in COLUMNS}
    first = results[0]
    linear_gradient = evaluate(vehicle, design, speed, metrics=["understeer_gradient"])["understeer_gradient"]
    limit = first.get("lateral_acceleration_limit")
    balance = first.get("limit_balance")
    return HandlingDiagram(
        speed=speed,
        lateral_acceleration=accelerations,
        values=values,
        kind=kind,
        linear_understeer_gradient=linear_gradient,
        lateral_acceleration_limit=None if limit is None or not math.isfinite(limit) else limit,
        limit_balance=balance,
    )
