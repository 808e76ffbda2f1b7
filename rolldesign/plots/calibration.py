"""Correlation overlays of a calibration (docs/calibration.md): every channel of a test, measured against
the model before and after calibration, one axes per channel, and the residual below each."""

from __future__ import annotations

from ..car.test_files import DISPLAY_UNITS, SI_UNITS
from ..units import convert
from .style import GRID, axis_label, figure, figure_legend, kmh

#: Abscissa of each test kind: (quantity, SI unit, display unit).
ABSCISSA = {
    "steady_state": ("lateral acceleration", "m/s**2", "m/s**2"),
    "step_steer": ("time", "s", "s"),
    "frequency_response": ("frequency", "rad/s", "Hz"),
}


def overlay_figure(name: str, result):
    """Measured vs model (before and after calibration) for every channel of one test, with residuals.

    Parameters
    ----------
    name
        The test's name (the title).
    result
        Its `rolldesign.calibration.TestResult`.
    """
    channels = result.channels
    fig, axes = figure(2, len(channels), size=(4.2 * len(channels), 5.6), squeeze=False, sharex="col")
    quantity, si, shown = ABSCISSA[result.test.kind]
    x = result.x * convert(1.0, si, shown)
    for k, channel in enumerate(channels):
        unit = DISPLAY_UNITS[channel]
        factor = convert(1.0, SI_UNITS[channel], unit)
        top, bottom = axes[0, k], axes[1, k]
        style = "o" if result.test.kind != "step_steer" else "-"
        top.plot(x, result.measured[channel] * factor, style, color="0.3", ms=3, lw=1, label="measured")
        top.plot(x, result.before[channel] * factor, "--", color="tab:red", label="model before")
        top.plot(x, result.after[channel] * factor, "-", color="tab:blue", label="model after")
        bottom.plot(x, (result.before[channel] - result.measured[channel]) * factor, "--", color="tab:red")
        bottom.plot(x, (result.after[channel] - result.measured[channel]) * factor, "-", color="tab:blue")
        top.set_ylabel(axis_label(channel.replace("_", " "), unit))
        bottom.set_ylabel(axis_label("model - measured", unit))
        bottom.set_xlabel(axis_label(quantity, shown))
        if result.test.kind == "frequency_response":
            top.set_xscale("log")
        for ax in (top, bottom):
            ax.grid(**GRID)
    speed = f" at {kmh(result.test.speed)}" if result.test.speed else ""
    kind = result.test.kind.replace("_", " ")
    fig.suptitle(f"{kind} {name!r}{speed}: measured vs model before and after calibration")
    figure_legend(fig, axes[0, 0])
    return fig
