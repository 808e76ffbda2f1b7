"""`explore`: turn a knob and watch the car change, in Jupyter (ipywidgets).

One slider per design quantity (a study's variables within their bounds, else the roll design about
its baseline), in display units. Each move re-evaluates the car (`rolldesign.evaluate`: the metrics
table and, for a study, its requirement rows turning pass / FAIL via `rolldesign.check`) and, at most
every ``throttle`` seconds, redraws the figures (handling diagram, step response, root locus). A
button writes the current car as ``car.toml``. Needs ipywidgets (the ``notebook`` extra).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .errors import InputError
from .model.guards import operating_point
from .params import Design, Vehicle, car_field_info
from .report import display_factor, format_number
from .rich_display import html_sections, html_table, optional

#: What the metrics table shows (with a study: these and the study's metrics).
METRICS = (
    "understeer_gradient",
    "roll_gradient",
    "yaw_rate_gain",
    "yaw_natural_frequency",
    "yaw_damping_ratio",
    "yaw_rate_overshoot",
    "yaw_rate_response_time",
    "roll_natural_frequency",
    "roll_damping_ratio",
    "load_transfer_distribution_front",
)

#: Figures `explore` can draw, by name.
FIGURES = ("handling", "step", "root_locus")

#: Slider range of a roll-design field about its baseline x without a study (SI): (how, amount).
#: "scale": [x / a, x * a]; "shift": [x - a, x + a]; both cut to the usual road-car range.
SPANS = {
    "roll_stiffness_front": ("scale", 2.5),
    "roll_stiffness_rear": ("scale", 2.5),
    "roll_centre_height_front": ("shift", 0.15),
    "roll_centre_height_rear": ("shift", 0.15),
    "camber_rate_front": ("shift", 0.8),
    "camber_rate_rear": ("shift", 0.8),
    "roll_steer_front": ("shift", 0.15),
    "roll_steer_rear": ("shift", 0.15),
}

#: Slider steps per range.
STEPS = 200


def _units(name: str) -> tuple[str, str]:
    """(SI unit, display unit) of a slider quantity (a Design field, a derived roll-stiffness pair,
    roll damping)."""
    if name == "roll_stiffness_total":
        return "N*m/rad", "kN*m/rad"
    if name == "roll_stiffness_split":
        return "", "%"
    info = car_field_info(name)
    return info["unit"], info["display"]


def _default_bounds(design: Design) -> dict[str, tuple[float, float]]:
    from .car.plausibility import RANGES

    bounds = {}
    for name, (how, amount) in SPANS.items():
        x = getattr(design, name)
        low, high = (x / amount, x * amount) if how == "scale" else (x - amount, x + amount)
        if how == "scale" and x <= 0:
            low, high = RANGES[name]
        bounds[name] = (max(low, RANGES[name][0]), min(high, RANGES[name][1]))
    return bounds


def car_with(vehicle: Vehicle, design: Design, values: dict[str, float]) -> tuple[Vehicle, Design]:
    """The car with the slider quantities set (SI): Design fields, roll damping, and the derived
    ``roll_stiffness_total`` / ``roll_stiffness_split`` (K_phi_f = lambda K_phi, K_phi_r = (1 - lambda) K_phi)."""
    values = dict(values)
    total = values.pop("roll_stiffness_total", design.roll_stiffness_total)
    split = values.pop("roll_stiffness_split", design.roll_stiffness_split)
    if split != design.roll_stiffness_split or total != design.roll_stiffness_total:
        values |= {"roll_stiffness_front": split * total, "roll_stiffness_rear": (1 - split) * total}
    if "roll_damping" in values:
        vehicle = vehicle.replace(roll_damping=values.pop("roll_damping"))
    return vehicle, design.replace(**values)


class Explorer:
    """The widgets of `explore` and the car they show.

    ``sliders``: quantity -> ``FloatSlider`` (display units); ``car``: the current (vehicle, design);
    ``metrics``: the last `evaluate` result; ``check``: the last `rolldesign.check` (a study) or None;
    ``table`` / ``requirements``: the HTML widgets; ``save(path)``: write the car file.
    """

    def __init__(self, vehicle, design, speed, lateral_acceleration, bounds, study, figures, throttle, path):
        widgets = optional("ipywidgets", "rolldesign.explore")
        self._vehicle, self._design, self.study = vehicle, design, study
        self.speed, self.lateral_acceleration = speed, lateral_acceleration
        self.figure_names, self.throttle, self.path = tuple(figures), throttle, Path(path)
        self.sliders = {}
        for name, (low, high) in bounds.items():
            unit, display = _units(name)
            k = display_factor(unit, display)
            value = _current(name, vehicle, design)
            self.sliders[name] = widgets.FloatSlider(
                value=min(max(value * k, low * k), high * k),
                min=low * k,
                max=high * k,
                step=(high - low) * k / STEPS,
                description=f"{name} [{display or '-'}]",
                continuous_update=False,  # one evaluation when the knob is let go
                readout_format=".4g",
                style={"description_width": "16em"},
                layout=widgets.Layout(width="38em"),
            )
            self.sliders[name].observe(self._changed, names="value")
        self.table, self.requirements = widgets.HTML(), widgets.HTML()
        self.figures = widgets.Output()
        self.save_button = widgets.Button(description="write car.toml", icon="save")
        self.save_button.on_click(lambda _: self.save())
        self.status = widgets.HTML()
        self._drawn_at, self._pending = -math.inf, False
        controls = widgets.VBox([*self.sliders.values(), widgets.HBox([self.save_button, self.status])])
        self.widget = widgets.VBox([controls, widgets.HBox([self.table, self.requirements]), self.figures])
        self.update()

    @property
    def values(self) -> dict[str, float]:
        """Slider quantity -> its value, SI."""
        return {name: s.value / display_factor(*_units(name)) for name, s in self.sliders.items()}

    @property
    def car(self) -> tuple[Vehicle, Design]:
        return car_with(self._vehicle, self._design, self.values)

    def _changed(self, change: dict[str, Any]) -> None:
        self.update()

    def update(self, figures: bool | None = None) -> None:
        """Evaluate the car the sliders set: the metrics table and the requirement rows now, the figures
        now (``figures=True``), never (False) or throttled (None: at most every ``throttle`` seconds,
        the last change drawn once the interval has passed)."""
        import rolldesign as rd

        vehicle, design = self.car
        try:
            self.metrics = rd.evaluate(vehicle, design, self.speed, self.lateral_acceleration)
        except rd.RolldesignError as exc:  # e.g. a design that topples in roll: say so, keep the knobs
            self.metrics, self.check = None, None
            self.table.value = f"<b style='color:#cf222e'>no answer: {exc}</b>"
            self.requirements.value = ""
            return
        names = [*METRICS, *self._study_metrics()]
        rows = [_metric_row(name, self.metrics[name]) for name in dict.fromkeys(names) if name in self.metrics]
        point = f"V = {self.speed * 3.6:.4g} km/h, a_y = {self.lateral_acceleration / 9.80665:.3g} g"
        self.table.value = html_table(("metric", "value", "unit"), rows, f"Metrics at {point}")
        self.check = rd.check(self.study.replace(vehicle=vehicle), design) if self.study is not None else None
        if self.check is not None:
            rows = [_requirement_row(r) for r in self.check.rows]
            verdict = "all pass" if self.check.passed else f"{len(self.check.failures)} FAIL"
            header = ("requirement", "at", "case", "value", "asked", "", "unit")
            self.requirements.value = html_sections(html_table(header, rows, f"{self.study.name}: {verdict}"))
        if figures or (figures is None and self.figure_names):
            self._schedule()

    def _study_metrics(self) -> list[str]:
        if self.study is None:
            return []
        return [r.metric for r in (*self.study.targets, *self.study.constraints) if r.speed is not None]

    def _schedule(self) -> None:
        wait = self.throttle - (time.monotonic() - self._drawn_at)
        if wait <= 0:
            self.redraw()
            return
        if not self._pending:
            self._pending = True
            try:
                import asyncio

                asyncio.get_event_loop().call_later(wait, self.redraw)  # the kernel's loop
            except RuntimeError:  # no running loop (a plain script): draw now
                self.redraw()

    def redraw(self) -> None:
        """Draw the figures of the current car into the figures area."""
        from IPython.display import display

        import rolldesign as rd

        from .plots.style import release
        from .plots.transient import root_locus_figure, step_figure

        self._pending, self._drawn_at = False, time.monotonic()
        vehicle, design = self.car
        with self.figures:
            self.figures.clear_output(wait=True)
            for name in self.figure_names:
                try:
                    if name == "handling":
                        fig = rd.handling_diagram(vehicle, design, self.speed).figure()
                    elif name == "step":
                        fig = step_figure(vehicle, design, self.speed, lateral_acceleration=self.lateral_acceleration)
                    else:
                        fig = root_locus_figure(vehicle, design)
                except rd.RolldesignError as exc:
                    print(f"{name}: {exc}")
                    continue
                display(fig)
                release(fig)

    def save(self, path: str | Path | None = None) -> Path:
        """Write the current car as a car file (default: ``car.toml`` in the folder of `explore`'s
        ``path``); returns its path."""
        import rolldesign as rd

        target = Path(path) if path is not None else self.path
        written = rd.save(target, *self.car, title="the car as set in rolldesign.explore")
        self.status.value = f"wrote {written}"
        return written

    def _ipython_display_(self) -> None:
        from IPython.display import display

        display(self.widget)


def _current(name: str, vehicle: Vehicle, design: Design) -> float:
    if name == "roll_damping":
        return vehicle.roll_damping
    return getattr(design, name)


def _metric_row(name: str, value: float) -> tuple[str, str, str]:
    from .model.registry import metric_info

    info = metric_info(name)
    return name, format_number(value * display_factor(info.unit, info.display)), info.display


def _requirement_row(r) -> tuple[str, ...]:
    from .model.registry import metric_info

    info = metric_info(r.metric)
    k = display_factor(info.unit, info.display)
    shown = lambda x: "-" if x is None else format_number(x * k)  # noqa: E731
    if r.kind == "target":
        asked = f"{shown(r.requested)} ± {shown(r.tolerance)}"
    else:
        asked = " ".join(p for p in (f">= {shown(r.min)}" if r.min is not None else "",
                                     f"<= {shown(r.max)}" if r.max is not None else "") if p)  # fmt: skip
    at = ", ".join(
        p
        for p in (
            f"{r.speed * 3.6:.4g} km/h" if r.speed is not None else "",
            f"{r.lateral_acceleration / 9.80665:.3g} g" if r.lateral_acceleration is not None else "",
        )
        if p
    )
    return (r.metric, at, r.case or "", shown(r.achieved), asked, "pass" if r.passed else "FAIL", info.display)


def explore(
    car: Vehicle | Any,
    design: Design | None = None,
    speed: object = "100 km/h",
    lateral_acceleration: object = 0.0,
    variables: Sequence[str] | None = None,
    figures: Sequence[str] = FIGURES,
    throttle: float = 0.5,
    path: str | Path = "car.toml",
) -> Explorer:
    """Sliders for a car's design quantities, a live metrics table and figures (Jupyter).

    Parameters
    ----------
    car, design
        A `Vehicle` and its `Design`; or a `Study` (``design`` None): its variables within their bounds
        become the sliders and its requirement rows turn pass / FAIL as they move.
    speed, lateral_acceleration
        Where the metrics table and the figures read the car (SI or unit strings).
    variables
        Which quantities get a slider (default: the study's variables, else the roll design).
    figures
        Names out of `FIGURES` ("handling", "step", "root_locus"); () for none.
    throttle
        Least seconds between two redraws of the figures (the metrics update on every move).
    path
        Where the button writes the car file.

    Returns
    -------
    Explorer
        Shown by Jupyter as its widgets; ``sliders``, ``metrics``, ``check``, ``car``, ``save()``.
    """
    import rolldesign as rd

    study = None
    if isinstance(car, rd.Study):
        if design is not None:
            raise InputError("explore: give a Study alone, or a Vehicle and a Design")
        study, vehicle, design = car, car.vehicle, car.design
        hardware = [v.name for v in study.variables if v.name.startswith("suspension.")]
        if hardware:
            raise InputError(f"explore: hardware variables ({', '.join(hardware)}) have no slider yet")
        bounds = {v.name: (v.lower, v.upper) for v in study.variables}
    elif isinstance(car, rd.Vehicle) and isinstance(design, rd.Design):
        vehicle = car
        bounds = _default_bounds(design)
    else:
        raise InputError("explore: expected explore(study) or explore(vehicle, design, speed=...)")
    if variables is not None:
        unknown = [n for n in variables if n not in bounds]
        if unknown:
            raise InputError(f"explore: variables {unknown}: expected some of {', '.join(bounds)}")
        bounds = {n: bounds[n] for n in variables}
    wrong = [f for f in figures if f not in FIGURES]
    if wrong:
        raise InputError(f"explore: figures {wrong}: expected some of {', '.join(FIGURES)}")
    speed, a_y = operating_point(speed, lateral_acceleration)
    return Explorer(vehicle, design, speed, a_y, bounds, study, figures, throttle, path)


__all__ = ["FIGURES", "METRICS", "Explorer", "car_with", "explore"]
