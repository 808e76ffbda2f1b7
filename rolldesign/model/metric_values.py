"""What `evaluate` returns: `Metrics`, a dict of SI values that also shows itself as a table.

It stays a plain ``dict`` for every existing use (``m["understeer_gradient"]``, ``json.dumps``, ``|``,
pickling); in Jupyter it draws a table in display units with the flags shown (`_repr_html_`), its
``repr`` is one short line with the operating point and the headline numbers, and `to_pandas` turns
it into a DataFrame with one row a design (bulk evaluation: the varied inputs as columns too).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..params import car_field_info
from ..rich_display import flag_cell, flag_problems, format_number, html_sections, html_table, optional
from ..units import convert
from .flags import FLAGS
from .registry import metric_info

#: The metrics the short ``repr`` names, when present (the first figures an engineer reads).
HEADLINE = ("understeer_gradient", "roll_gradient", "yaw_natural_frequency", "yaw_damping_ratio", "yaw_rate_overshoot")


def _display(name: str, value: Any) -> Any:
    """``value`` of metric ``name`` (SI) in its display unit, and that unit."""
    info = metric_info(name)
    if info.unit == info.display:
        return value, info.display
    return value * convert(1.0, info.unit or "dimensionless", info.display or "dimensionless"), info.display


def point_label(speed: Any, lateral_acceleration: Any) -> str:
    """``"V = 100 km/h, a_y = 0.5 g"`` (or "varied" for an array)."""
    v = f"{convert(float(speed), 'm/s', 'km/h'):.4g} km/h" if np.ndim(speed) == 0 else "varied"
    a = (
        f"{convert(float(lateral_acceleration), 'm/s**2', 'g'):.3g} g"
        if np.ndim(lateral_acceleration) == 0
        else "varied"
    )
    return f"V = {v}, a_y = {a}"


class Metrics(dict):
    """Metric name -> SI value (then the flags of `FLAGS`, 1.0/0.0), as `evaluate` returns them.

    A ``dict`` in every respect; in addition ``speed`` [m/s] and ``lateral_acceleration`` [m/s^2] say
    where the values were read, and for bulk evaluation ``inputs`` holds the array-valued inputs
    (field name -> array of the broadcast shape, SI).
    """

    speed: Any = None
    lateral_acceleration: Any = None
    inputs: dict[str, np.ndarray] | None = None

    @classmethod
    def read_at(cls, values: dict, speed: Any, lateral_acceleration: Any, inputs: dict | None = None) -> Metrics:
        """The values with their operating point (and, for arrays, the varied inputs)."""
        result = cls(values)
        result.speed, result.lateral_acceleration, result.inputs = speed, lateral_acceleration, inputs
        return result

    @property
    def is_batch(self) -> bool:
        """True for bulk evaluation (every value an array)."""
        return any(np.ndim(v) > 0 for v in self.values())

    def _metric_names(self) -> list[str]:
        return [n for n in self if n not in FLAGS]

    def __repr__(self) -> str:
        names = self._metric_names()
        flags = [f for f in self if f in FLAGS]
        head = (
            f"Metrics at {point_label(self.speed, self.lateral_acceleration)}: {len(names)} metrics, {len(flags)} flags"
        )
        if self.is_batch:
            shape = np.shape(next(iter(self.values())))
            return f"<{head}, arrays of shape {shape}; .to_pandas() for a table>"
        problems = flag_problems({f: self[f] for f in flags})
        shown = []
        for name in HEADLINE:
            if name in self:
                value, unit = _display(name, self[name])
                shown.append(f"{name} {format_number(value)}{' ' + unit if unit else ''}")
        tail = f" ({', '.join(problems)})" if problems else ""
        return f"<{head}{tail}; {'; '.join(shown)}>"

    def _repr_html_(self) -> str:
        caption = f"Metrics at {point_label(self.speed, self.lateral_acceleration)} (display units; SI inside)"
        if self.is_batch:
            rows = []
            for name in self._metric_names():
                values, unit = _display(name, np.asarray(self[name], dtype=float))
                finite = values[np.isfinite(values)]
                low, high = (format_number(finite.min()), format_number(finite.max())) if finite.size else ("-", "-")
                rows.append((name, low, high, f"{values.size - finite.size}", unit, metric_info(name).description))
            header = ("metric", "least", "largest", "undefined", "unit", "meaning")
            flags = [(f, f"{np.mean(np.asarray(self[f]) > 0):.1%}", FLAGS[f]) for f in self if f in FLAGS]
            table = html_table(header, rows, caption + f", {np.size(self[self._metric_names()[0]])} designs")
            return html_sections(table, html_table(("flag", "share true", "meaning"), flags, "Flags"))
        rows = []
        for name in self._metric_names():
            value, unit = _display(name, self[name])
            rows.append((name, format_number(value), unit, metric_info(name).description))
        flags = [(f, flag_cell(f, self[f]), FLAGS[f]) for f in self if f in FLAGS]
        problems = flag_problems({f: self[f] for f in self if f in FLAGS})
        return html_sections(
            html_table(("metric", "value", "unit", "meaning"), rows, caption),
            html_table(("flag", "value", "meaning (1 = true)"), flags, "Flags"),
            notes=[f"warning: {p}: {FLAGS[p.split(' = ')[0]]}" for p in problems],
        )

    def to_pandas(self):
        """A DataFrame with one row a design: the varied inputs (bulk evaluation), every metric and
        flag, SI; ``frame.attrs["units"]`` gives each column's SI unit. Needs pandas (the ``notebook``
        extra)."""
        pd = optional("pandas", "Metrics.to_pandas")
        columns: dict[str, Any] = {}
        units: dict[str, str] = {}
        shape = np.shape(next(iter(self.values()))) if self else ()
        for name, values in (self.inputs or {}).items():
            columns[name] = np.ravel(np.broadcast_to(values, shape))
            units[name] = _input_unit(name)
        for name, values in self.items():
            columns[name] = np.ravel(np.broadcast_to(values, shape))
            units[name] = "1" if name in FLAGS else (metric_info(name).unit or "1")
        frame = pd.DataFrame(columns)
        frame.attrs["units"] = units
        frame.attrs["speed"], frame.attrs["lateral_acceleration"] = self.speed, self.lateral_acceleration
        return frame


def _input_unit(name: str) -> str:
    if name in ("speed", "lateral_acceleration"):
        return {"speed": "m/s", "lateral_acceleration": "m/s**2"}[name]
    return car_field_info(name)["unit"] or "1"


__all__ = ["HEADLINE", "Metrics", "point_label"]
