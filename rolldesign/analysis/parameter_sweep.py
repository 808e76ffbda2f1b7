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
from ..model.registry import metric_info
from ..output import write_csv
from ..params import Design, Vehicle, car_field_info
from ..progress import counter, progress_bar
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

    def to_csv(self, path) -> Path:
        """Write the sweep as CSV (atomically), one row per grid point in C order: the swept values, the
        operating point, every metric and ``roll_stable``, SI; the header names each column with its SI
        unit (``roll_steer_rear [rad/rad]``). NaN (no value there) is an empty cell. Returns the path."""
        grids = np.meshgrid(*self.axes.values(), indexing="ij")
        header = [f"{name} [{car_field_info(name)['unit']}]" for name in self.axes]
        header += ["speed [m/s]", "lateral_acceleration [m/s**2]"]
        header += [f"{name} [{metric_info(name).unit or '1'}]" for name in self.metrics]
        columns = [g.ravel() for g in grids]
        columns += [np.ravel(np.broadcast_to(m, self.roll_stable.shape)) for m in self.metrics.values()]
        stable = self.roll_stable.ravel()
        n = len(self.axes)
        rows = (
            [*(float(c[i]) for c in columns[:n]), self.speed, self.lateral_acceleration,
             *(float(c[i]) for c in columns[n:]), bool(stable[i])]
            for i in range(stable.size)
        )  # fmt: skip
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
