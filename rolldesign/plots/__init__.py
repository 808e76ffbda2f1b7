"""Every figure of rolldesign, in one style (`style`: axis = quantity [display unit], legends outside
the data, titles that say what is compared). Each function returns a matplotlib figure; write it with
`rolldesign.output.save_figure` (atomically).

- `transient`: step steer, Bode plots, root locus and modes over speed (3-DOF vs equivalent 2-DOF);
- `handling`: the handling diagram (`HandlingDiagram.figure`);
- `elasticities`: local sensitivities (`Sensitivity.figure`);
- `carpet`: contours over a two-parameter sweep;
- `optimum`: the design change of an optimisation, baseline vs optimum;
- `front`: a Pareto front.
"""

from .carpet import carpet_figure, sweep_figure
from .elasticities import sensitivity_figure
from .front import pareto_figure
from .handling import handling_diagram_figure
from .optimum import design_change_figure
from .transient import bode_figure, modes_over_speed_figure, root_locus_figure, save_response_figures, step_figure

__all__ = [
    "bode_figure",
    "carpet_figure",
    "design_change_figure",
    "handling_diagram_figure",
    "modes_over_speed_figure",
    "pareto_figure",
    "root_locus_figure",
    "save_response_figures",
    "sensitivity_figure",
    "step_figure",
    "sweep_figure",
]
