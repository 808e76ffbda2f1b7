"""One style for every figure of rolldesign: axis labels, legends, titles, layout.

- an axis is labelled with its quantity and display unit, ``"roll angle [deg]"`` (`axis_label`,
  `metric_label` for a registry metric: its name and `Metric.display` unit);
- a legend sits outside the axes, to their right (`outside_legend`), so it never covers data;
- a title says what is compared (``"Step steer at 100 km/h: 3-DOF vs equivalent 2-DOF"``);
- figures use matplotlib's constrained layout (room for outside legends and colour bars) and the
  non-interactive Agg backend (the library never opens a window; `output.save_figure` writes them).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..model.registry import metric_info  # noqa: E402
from ..report import display_value  # noqa: E402

#: Grid lines: light, behind the data.
GRID = {"alpha": 0.3}


def axis_label(quantity: str, unit: str | None) -> str:
    """``"quantity [unit]"``; ``[-]`` for a dimensionless quantity (unit ``""`` or None)."""
    return f"{quantity} [{unit or '-'}]"


def metric_label(name: str) -> str:
    """Axis label of a registry metric: its name and display unit."""
    return axis_label(name, metric_info(name).display)


def metric_values(name: str, values):
    """A metric's SI values in its display unit."""
    info = metric_info(name)
    return display_value(values, info.unit, info.display)


def figure(rows: int = 1, columns: int = 1, size: tuple[float, float] = (7.0, 4.8), **kwargs):
    """A new pyplot figure and axes with constrained layout (``plt.subplots`` otherwise)."""
    return plt.subplots(rows, columns, figsize=size, layout="constrained", **kwargs)


def outside_legend(ax, **kwargs) -> None:
    """The legend of ``ax`` to the right of its axes (it never covers data); nothing without labels."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize="small", **kwargs)


def figure_legend(fig, ax, **kwargs) -> None:
    """One legend for a figure of several axes, from the labels of ``ax``, below the axes."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 3), fontsize="small", **kwargs)


def fit_titles(fig):
    """Wrap every title of ``fig`` (its suptitle, each axes' titles) whose extent leaves the figure, at
    word boundaries, until it lies inside; lines broken on purpose stay broken. Returns ``fig``."""
    import textwrap

    fig.draw_without_rendering()  # the layout places the titles
    renderer = fig._get_renderer()  # (also for a Figure made without pyplot)
    texts = [fig._suptitle] + [t for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title)]
    for text in texts:
        if text is None or not text.get_visible() or not text.get_text():
            continue
        lines = text.get_text().split("\n")
        width = max(len(line) for line in lines)
        while width > 12 and not _inside(text.get_window_extent(renderer), fig.bbox):
            width = int(width * 0.85)
            text.set_text("\n".join(textwrap.fill(line, width) for line in lines))
    return fig


def _inside(box, frame) -> bool:
    return (
        box.x0 >= frame.x0 - 0.5 and box.x1 <= frame.x1 + 0.5 and box.y0 >= frame.y0 - 0.5 and box.y1 <= frame.y1 + 0.5
    )


def release(fig) -> None:
    """Forget a figure that has been shown (pyplot keeps every figure it made until it is closed)."""
    plt.close(fig)


def kmh(speed: float) -> str:
    """A speed [m/s] as shown in titles: ``"100 km/h"``."""
    return f"{speed * 3.6:.0f} km/h"


def plain_log_ticks(axis) -> None:
    """Tick labels of a log axis as plain numbers ("5", "0.2", "20"), not "6x10^0"; of the minor ticks
    only the 2s and 5s of each decade (labels on every one run together)."""
    from matplotlib.ticker import FuncFormatter

    plain = FuncFormatter(lambda value, _: f"{value:g}")
    axis.set_major_formatter(plain)
    axis.set_minor_formatter(FuncFormatter(lambda value, _: f"{value:g}" if f"{value:.0e}"[0] in "25" else ""))
