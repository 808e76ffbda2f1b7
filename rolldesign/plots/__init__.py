"""Figures (matplotlib, Agg backend, PNG) in display units."""

from .transient import bode_figure, modes_over_speed_figure, root_locus_figure, save_response_figures, step_figure

__all__ = ["bode_figure", "modes_over_speed_figure", "root_locus_figure", "save_response_figures", "step_figure"]
