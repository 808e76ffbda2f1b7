"""Vectorised sweeps of designs over grids, and carpet plots.

A sweep is one bulk `evaluate` on an open mesh of the swept fields: the model's compiled SX graph
replayed with numpy (`rolldesign.compute.vectorize`), about 10^7 designs/s for the steady-state metrics
(`benchmarks/run.py`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, suggest
from ..model.evaluation import evaluate
from ..model.flags import FLAGS
from ..model.guards import operating_point
from ..model.metric_values import point_label
from ..model.registry import metric_info
from ..output import write_csv
from ..params import Design, Vehicle, car_field_info
from ..progress import counter, progress_bar
from ..report import display_value, format_number, format_table
from ..rich_display import html_sections, html_table, optional
from ..units import to_si


@dataclass(frozen=True)
class Sweep:
    """Metrics over a grid of parameter values.

    ``axes`` maps each swept parameter to its 1-D values (SI); ``metrics`` maps each metric name to an
    array of shape ``tuple(len(values) for values in axes.values())`` (SI). Points where the design is
    statically unstable in roll (K_phi' <= 0) are NaN in every metric and False in ``roll_stable``;
    the other flags of `evaluate` blank what they cover, as there.
    """

    axes: dict[str, np.ndarray]
    metrics: dict[str, np.ndarray]
    roll_stable: np.ndarray
    speed: float
    lateral_acceleration: float

    def _columns(self) -> tuple[list[str], list[np.ndarray]]:
        """The long table of `to_csv` / `to_pandas`: names and one flat column each (C order, SI)."""
        grids = np.meshgrid(*self.axes.values(), indexing="ij")
        names = [*self.axes, "speed", "lateral_acceleration", *self.metrics, "roll_stable"]
        n = self.roll_stable.size
        columns = [g.ravel() for g in grids] + [np.full(n, self.speed), np.full(n, self.lateral_acceleration)]
        columns += [np.ravel(np.broadcast_to(m, self.roll_stable.shape)) for m in self.metrics.values()]
        return names, [*columns, self.roll_stable.ravel()]

    def __repr__(self) -> str:
        axes = " x ".join(f"{name} ({len(values)})" for name, values in self.axes.items())
        stable = f"{int(self.roll_stable.sum())}/{self.roll_stable.size} roll-stable"
        at = point_label(self.speed, self.lateral_acceleration)
        return f"<Sweep of {axes} at {at}: {len(self.metrics)} metrics, {stable}>"

    def _repr_html_(self) -> str:
        axes = []
        for name, values in self.axes.items():
            info = car_field_info(name)
            k = display_value(1.0, info["unit"], info["display"])
            axes.append((name, len(values), format_number(values.min() * k), format_number(values.max() * k),
                         info["display"]))  # fmt: skip
        rows = []
        for name, values in self.metrics.items():
            info = metric_info(name)
            shown = display_value(np.asarray(values, dtype=float), info.unit, info.display)
            finite = shown[np.isfinite(shown)]
            low, high = (format_number(finite.min()), format_number(finite.max())) if finite.size else ("-", "-")
            rows.append((name, low, high, info.display, f"{shown.size - finite.size}"))
        at = point_label(self.speed, self.lateral_acceleration)
        stable = f"{int(self.roll_stable.sum())} of {self.roll_stable.size} points roll-stable"
        return html_sections(
            html_table(("swept", "points", "from", "to", "unit"), axes, f"Sweep at {at}: {stable}"),
            html_table(("metric", "least", "largest", "unit", "undefined points"), rows, "Metrics over the grid"),
        )

    def to_pandas(self):
        """The sweep as a DataFrame, one row per grid point (the rows of `to_csv`), SI; the column
        units are in ``attrs["units"]``. Needs pandas (the ``notebook`` extra)."""
        pd = optional("pandas", "Sweep.to_pandas")
        names, columns = self._columns()
        frame = pd.DataFrame(dict(zip(names, columns)))
        frame.attrs["units"] = {name: unit for name, unit in zip(names, self._units())}
        return frame

    def _units(self) -> list[str]:
        return [
            *(car_field_info(name)["unit"] or "1" for name in self.axes),
            "m/s",
            "m/s**2",
            *(metric_info(name).unit or "1" for name in self.metrics),
            "1",
        ]

    def to_xarray(self):
        """The sweep as an ``xarray.Dataset``: one dimension per swept quantity (its values, SI, as the
        coordinate; ``units``, ``display_units`` and ``long_name`` as attributes), every metric and
        ``roll_stable`` as variables over them, the operating point in ``attrs``. Needs xarray (the
        ``notebook`` extra)."""
        xr = optional("xarray", "Sweep.to_xarray")
        dims = tuple(self.axes)
        coords = {}
        for name, values in self.axes.items():
            info = car_field_info(name)
            attrs = {"units": info["unit"] or "1", "display_units": info["display"], "long_name": info["description"]}
            coords[name] = (name, np.asarray(values), attrs)
        variables = {}
        for name, values in self.metrics.items():
            info = metric_info(name)
            attrs = {"units": info.unit or "1", "display_units": info.display, "long_name": info.description}
            variables[name] = (dims, np.array(np.broadcast_to(values, self.roll_stable.shape)), attrs)
        variables["roll_stable"] = (dims, self.roll_stable.copy(), {"long_name": "K_phi - m_S g h_s > 0"})
        attrs = {"speed": self.speed, "speed_units": "m/s", "lateral_acceleration": self.lateral_acceleration}
        return xr.Dataset(variables, coords=coords, attrs={**attrs, "lateral_acceleration_units": "m/s**2"})

    def _where(self, index: tuple[int, ...]) -> str:
        """The swept values at a grid index, in display units: ``"roll_steer_rear = 0.15 deg/deg"``."""
        parts = []
        for (name, values), i in zip(self.axes.items(), index):
            info = car_field_info(name)
            shown = format_number(display_value(values[i], info["unit"], info["display"]))
            parts.append(f"{name} = {shown} {info['display']}".rstrip())
        return ", ".join(parts)

    def table(self) -> str:
        """What `rolldesign sweep` prints: the grid, and per metric its least and largest value over
        it and where (display units)."""
        axes = []
        for name, values in self.axes.items():
            info = car_field_info(name)
            low, high = (
                format_number(display_value(x, info["unit"], info["display"])) for x in (values[0], values[-1])
            )
            axes.append(f"{name} {low} to {high} {info['display']} ({len(values)} points)".replace("  ", " "))
        stable = f"{int(self.roll_stable.sum())} of {self.roll_stable.size} points roll-stable"
        head = f"sweep at {point_label(self.speed, self.lateral_acceleration)}: {' x '.join(axes)}; {stable}"
        rows = []
        for name, values in self.metrics.items():
            info = metric_info(name)
            shown = display_value(np.asarray(values, dtype=float), info.unit, info.display)
            if not np.isfinite(shown).any():
                rows.append((name, "undefined", "", "undefined", "", info.display))
                continue
            low, high = (np.unravel_index(f(shown), shown.shape) for f in (np.nanargmin, np.nanargmax))
            rows.append((name, format_number(shown[low]), self._where(low), format_number(shown[high]),
                         self._where(high), info.display))  # fmt: skip
        return head + "\n" + format_table(rows, ("metric", "least", "at", "largest", "at", "unit"))

    def figure(self, metrics: Sequence[str] | str | None = None):
        """Lines over one swept quantity, a carpet over two (`rolldesign.plots.sweep_figure`), titled
        with the operating point; ``metrics`` default: the first three."""
        from ..plots.carpet import sweep_figure  # figures sit above the analyses

        return sweep_figure(self, metrics or list(self.metrics)[:3])

    def to_csv(self, path) -> Path:
        """Write the sweep as CSV (atomically), one row per grid point in C order: the swept values, the
        operating point, every metric and ``roll_stable``, SI; the header names each column with its SI
        unit (``roll_steer_rear [rad/rad]``). NaN (no value there) is an empty cell. Returns the path."""
        names, columns = self._columns()
        header = [f"{name} [{unit}]" for name, unit in zip(names[:-1], self._units())]
        rows = ([float(c[i]) for c in columns[:-1]] + [bool(columns[-1][i])] for i in range(self.roll_stable.size))
        return write_csv(path, [*header, "roll_stable"], rows)


#: Grids of more points than this draw a progress bar by default (where someone watches).
BAR_FROM = 1_000_000


def grid_axes(grid: Mapping[str, Sequence[float] | np.ndarray]) -> dict[str, np.ndarray]:
    """A sweep's grid checked: parameter name (a `Vehicle` or `Design` field) -> 1-D values in SI.

    Raises
    ------
    InputError
        For a name that is not a field, or a value that is not a number or unit string of its quantity.
    """
    vehicle_fields, design_fields = Vehicle.field_names(), Design.field_names()
    axes: dict[str, np.ndarray] = {}
    for name, values in grid.items():
        if name not in vehicle_fields and name not in design_fields:
            raise InputError(
                f"grid: {name!r} is not a Vehicle or Design field{suggest(name, (*vehicle_fields, *design_fields))}"
            )
        axes[name] = np.atleast_1d(
            np.asarray([to_si(x, car_field_info(name)["unit"], f"grid.{name}") for x in np.ravel(values)])
        )
    return axes


def sweep(
    vehicle: Vehicle,
    design: Design,
    speed: object,
    grid: Mapping[str, Sequence[float] | np.ndarray],
    metrics: Sequence[str] | None = None,
    lateral_acceleration: object = 0.0,
    progress: bool | Callable[[int, int], None] | None = None,
) -> Sweep:
    """Evaluate metrics on the full grid (outer product) of the given parameter values.

    Parameters
    ----------
    vehicle, design
        The car and the design whose other values stay fixed.
    speed, lateral_acceleration
        Operating point (SI numbers or unit strings).
    grid
        Parameter name (any `Vehicle` or `Design` field) -> 1-D values (SI).
    metrics
        Names to keep (default: all).
    progress
        True draws a progress bar (tqdm, `rolldesign.progress`); False none; a callable gets (points
        done, total). Default: a bar for grids of more than a million points, where stderr is a
        terminal or in a notebook.
    """
    speed, a_y = operating_point(speed, lateral_acceleration)
    vehicle_fields, design_fields = Vehicle.field_names(), Design.field_names()
    axes = grid_axes(grid)
    shape = tuple(len(v) for v in axes.values())
    total = math.prod(shape)
    # an open mesh: axis k varies along dimension k and broadcasts along the others
    mesh = {
        name: values.reshape([-1 if k == i else 1 for k in range(len(axes))])
        for i, (name, values) in enumerate(axes.items())
    }
    swept_vehicle = vehicle.replace(**{n: m for n, m in mesh.items() if n in vehicle_fields})
    swept_design = design.replace(**{n: m for n, m in mesh.items() if n in design_fields})
    if callable(progress):
        result = evaluate(swept_vehicle, swept_design, speed, a_y, metrics=metrics, progress=progress)
    else:
        show = bool(progress) if progress is not None else (None if total > BAR_FROM else False)
        with progress_bar(total, "sweep", show) as bar:
            result = evaluate(swept_vehicle, swept_design, speed, a_y, metrics=metrics, progress=counter(bar))
    names = [n for n in result if n not in FLAGS]
    stable = np.broadcast_to(result["roll_stable"], shape) > 0
    return Sweep(axes, {n: np.broadcast_to(result[n], shape) for n in names}, stable, speed, a_y)
