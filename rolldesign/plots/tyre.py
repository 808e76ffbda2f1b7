"""The figure of a Magic Formula tyre: lateral force against slip at several loads (`TyreCurves`)."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..analysis.tyre_data import TyreCurves  # noqa: E402
from ..output import output_folder, save_figure  # noqa: E402


def tyre_figure(curves: TyreCurves):
    """F_y [kN] and F_y / F_z [-] against slip [deg] at each load of ``curves`` (a matplotlib Figure).

    The markers are the largest leftward force of each load (D_y + S_Vy, at the peak slip).
    """
    fig, (force_ax, ratio_ax) = plt.subplots(1, 2, figsize=(11, 4.5), sharex=True)
    slips = np.degrees(curves.slips)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, curves.loads.size))
    for load, forces, mu, peak, colour in zip(
        curves.loads, curves.forces, curves.peak_friction, curves.peak_slip, colours
    ):
        label = f"F_z = {load / 1e3:.2f} kN (mu_y {mu:.2f})"
        force_ax.plot(slips, forces / 1e3, color=colour, label=label)
        ratio_ax.plot(slips, forces / load, color=colour, label=label)
        top = np.interp(peak, curves.slips, forces)
        if slips[0] <= math.degrees(peak) <= slips[-1]:
            force_ax.plot(math.degrees(peak), top / 1e3, "o", color=colour, markersize=4)
            ratio_ax.plot(math.degrees(peak), top / load, "o", color=colour, markersize=4)
    force_ax.set_ylabel("lateral force F_y [kN]")
    ratio_ax.set_ylabel("F_y / F_z [-]")
    for ax in (force_ax, ratio_ax):
        ax.set_xlabel("slip angle beta [deg] (+: leftward force, theory-sheet signs)")
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.axvline(0.0, color="0.6", linewidth=0.8)
        ax.grid(True, alpha=0.3)
    ratio_ax.legend(loc="lower right", fontsize="small", framealpha=0.9)
    camber = f", camber {math.degrees(curves.camber):.1f} deg" if curves.camber else ", zero camber"
    fig.suptitle(
        f"Lateral force against slip at {curves.loads.size} loads: {Path(curves.source).name} "
        f"(MF {curves.version}){camber}"
    )
    fig.tight_layout()
    return fig


def save_tyre_figure(curves: TyreCurves, out: str | Path) -> Path:
    """Write ``out/tyre.png`` (atomically; ``out`` is created if needed) and return its path."""
    return save_figure(tyre_figure(curves), output_folder(out) / "tyre.png", dpi=120)
