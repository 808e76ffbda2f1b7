"""Analyses of one car on the compiled evaluation (`rolldesign.model`): the transient response
(`transient`), the handling diagram (`diagram`), local sensitivities (`local_sensitivity`) and
parameter sweeps (`parameter_sweep`). Their figures live in `rolldesign.plots`.

The public functions are reached from the top level (``rd.sensitivity``, ``rd.sweep``,
``rd.handling_diagram``, ``rd.modes``, ...); no module here is named like one of them.
"""
