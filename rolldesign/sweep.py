"""Vectorised sweeps of designs over grids, and carpet plots.

Every point is evaluated from the model's compiled SX graph replayed with numpy (`NumpyFunction`),
in chunks that stay in cache: about 0.4 us per design for all metrics (`benchmarks/sweep_speed.py`).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np

from .errors import InputError
from .files import suggest
from .model.metrics import CompiledModel, compiled_model, metric_info, model_for, operating_point, tyre_values
from .model.symbols import design_values, vehicle_values
from .params import Design, Vehicle, car_field_info
from .units import to_si
from .vectorize import NumpyFunction

CHUNK = 10_000


@cache
def _numpy_model(kind: str, names: tuple[str, ...]) -> NumpyFunction:
    """Numpy replay of the model pruned to ``names`` (cheap metrics do not pay for expensive ones)."""
    return NumpyFunction(compiled_model(kind).subset(names))


@dataclass(frozen=True)
class Sweep:
    """Metrics over a grid of parameter values.

    ``axes`` maps each swept parameter to its 1-D values (SI); ``metrics`` maps each metric name to an
    array of shape ``tuple(len(values) for values in axes.values())`` (SI). Points where the design is
    statically unstable in roll (K_phi' <= 0) are NaN in every metric and False in ``roll_stable``.
    """

    axes: dict[str, np.ndarray]
    metrics: dict[str, np.ndarray]
    roll_stable: np.ndarray
    speed: float
    lateral_acceleration: float


def _progress_bar(done: int, total: int) -> None:
    width = 30
    filled = int(width * done / total)
    sys.stderr.write(f"\rsweep [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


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
        True draws a progress bar on stderr; a callable gets (points done, total). Default: a bar
        only for grids of more than a million points.
    """
    speed, a_y = operating_point(speed, lateral_acceleration)
    model: CompiledModel = model_for(vehicle)
    names = list(model.names) if metrics is None else list(metrics)
    for name in names:
        if name not in model.names:
            raise InputError(f"metrics: unknown metric {name!r}{suggest(name, model.names)}")
    vehicle_fields, design_fields = Vehicle.field_names(), Design.field_names()
    axes: dict[str, np.ndarray] = {}
    for name, values in grid.items():
        if name not in vehicle_fields and name not in design_fields:
            raise InputError(
                f"grid: {name!r} is not a Vehicle or Design field{suggest(name, (*vehicle_fields, *design_fields))}"
            )
        array = np.atleast_1d(
            np.asarray([to_si(x, car_field_info(name)["unit"], f"grid.{name}") for x in np.ravel(values)])
        )
        axes[name] = array
    shape = tuple(len(v) for v in axes.values())
    total = int(np.prod(shape)) if shape else 1
    mesh = np.meshgrid(*axes.values(), indexing="ij") if axes else []
    flat = {name: m.ravel() for name, m in zip(axes, mesh)}
    base_v, base_d = np.array(vehicle_values(vehicle)), np.array(design_values(design))
    replay = _numpy_model(model.kind, (*names, "effective_roll_stiffness"))
    rows = list(range(len(names)))
    stability_row = len(names)
    out = np.empty((len(names), total))
    stiffness = np.empty(total)
    tyre = np.asarray(tyre_values(vehicle), dtype=float)
    report = _progress_bar if progress is True or (progress is None and total > 1_000_000) else progress or None
    for start in range(0, total, CHUNK):
        stop = min(total, start + CHUNK)
        v = _columns(base_v, vehicle_fields, flat, start, stop)
        d = _columns(base_d, design_fields, flat, start, stop)
        values = replay(v, d, speed, a_y, tyre)[0]
        values = values if values.ndim == 2 else values[:, None]
        out[:, start:stop] = values[rows]
        stiffness[start:stop] = values[stability_row]
        if report:
            report(stop, total)
    stable = stiffness > 0
    out[:, ~stable] = np.nan
    return Sweep(axes, {n: out[i].reshape(shape) for i, n in enumerate(names)}, stable.reshape(shape), speed, a_y)


def _columns(base: np.ndarray, fields: tuple[str, ...], flat: Mapping[str, np.ndarray], start: int, stop: int):
    """Input block: the base values, with swept rows replaced by their slice of the grid."""
    swept = [name for name in fields if name in flat]
    if not swept:
        return base
    block = np.repeat(base[:, None], stop - start, axis=1)
    for name in swept:
        block[fields.index(name)] = flat[name][start:stop]
    return block


def carpet_figure(result: Sweep, metrics: Sequence[str]):
    """Contour ("carpet") plots of metrics over a two-parameter sweep, in display units."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .report import display_value

    if len(result.axes) != 2:
        raise InputError(f"carpet_figure: needs a sweep over 2 parameters, got {len(result.axes)}")
    (x_name, x), (y_name, y) = result.axes.items()
    fig, axes = plt.subplots(1, len(metrics), figsize=(5.2 * len(metrics), 4.4), squeeze=False)
    for ax, name in zip(axes[0], metrics):
        info = metric_info(name)
        z = display_value(result.metrics[name], info.unit, info.display)
        xs, x_unit = _display_axis(x_name, x)
        ys, y_unit = _display_axis(y_name, y)
        filled = ax.contourf(xs, ys, z.T, levels=14, cmap="viridis")
        lines = ax.contour(xs, ys, z.T, levels=7, colors="k", linewidths=0.6)
        ax.clabel(lines, fontsize=7, fmt="%.3g")
        fig.colorbar(filled, ax=ax, label=f"{name} [{info.display or '-'}]")
        ax.set_xlabel(f"{x_name} [{x_unit}]")
        ax.set_ylabel(f"{y_name} [{y_unit}]")
        ax.set_title(info.description, fontsize=9)
    fig.suptitle(f"at {result.speed * 3.6:.0f} km/h")
    fig.tight_layout()
    return fig


def _display_axis(name: str, values: np.ndarray) -> tuple[np.ndarray, str]:
    from .report import display_value

    info = car_field_info(name)
    return display_value(values, info["unit"], info["display"]), info["display"]
