"""The exploration commands: ``rolldesign sweep`` (metrics over a grid of design quantities: CSV, a line
or carpet figure, a table) and ``rolldesign pareto`` (the trade-off between two metrics of a study:
CSV, figure, table). Each is one function (``args`` -> exit status); `add_parsers` adds their
parsers to the command line's."""

from __future__ import annotations

import argparse
import tomllib

from ..errors import InputError

#: Top-level tables and keys that make a TOML file a study rather than a car.
STUDY_KEYS = frozenset({"variables", "target", "constraint", "objective", "case", "car"})

#: What `rolldesign sweep` evaluates on a car file without ``--metrics``.
DEFAULT_SWEEP_METRICS = (
    "understeer_gradient",
    "roll_gradient",
    "yaw_natural_frequency",
    "yaw_damping_ratio",
    "yaw_rate_overshoot",
)

#: Points of a ``--vary NAME`` taken from a study's bounds.
DEFAULT_POINTS = 21

#: Most grid points a command-line sweep evaluates (the CSV has one row each).
MAX_GRID = 1_000_000


def _is_study(path: str) -> bool:
    try:
        with open(path, "rb") as handle:
            return bool(STUDY_KEYS & set(tomllib.load(handle)))
    except (OSError, tomllib.TOMLDecodeError):
        return False  # the loader names the file and what is wrong with it


def _points(text: str, where: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise InputError(f"{where}: points = {text!r}: expected a whole number >= 2") from None
    if n < 2:
        raise InputError(f"{where}: points = {n}: expected a whole number >= 2")
    return n


def parse_vary(text: str, bounds: dict[str, tuple[float, float]]) -> tuple[str, list[object]]:
    """``NAME=LO:HI:N`` (SI numbers or unit strings) -> (NAME, N values from LO to HI); ``NAME`` alone
    (or ``NAME=N``) takes a study variable's bounds (``bounds``, SI) and `DEFAULT_POINTS` (or N)."""
    import numpy as np

    where = f"--vary {text!r}"
    name, _, spec = (part.strip() for part in text.partition("="))
    if not name:
        raise InputError(f"{where}: expected NAME=LO:HI:N (e.g. roll_steer_rear=-0.1:0.15:11)")
    parts = [p.strip() for p in spec.split(":")] if spec else []
    if len(parts) <= 1:
        if name not in bounds:
            known = f" (the study's variables: {', '.join(bounds)})" if bounds else ""
            raise InputError(f"{where}: expected NAME=LO:HI:N; NAME alone needs a study variable{known}")
        n = _points(parts[0], where) if parts else DEFAULT_POINTS
        return name, list(np.linspace(*bounds[name], n))
    if len(parts) != 3:
        raise InputError(f"{where}: expected NAME=LO:HI:N (three parts after '=', got {len(parts)})")
    low, high, n = parts[0], parts[1], _points(parts[2], where)
    from ..params import car_field_info
    from ..units import to_si

    try:
        unit = car_field_info(name)["unit"]
    except KeyError:
        from ..analysis.parameter_sweep import grid_axes

        grid_axes({name: [0.0]})  # raises the sweep's own message: not a field, and the nearest one
        raise
    lo, hi = (to_si(_number(x), unit, f"--vary {name}") for x in (low, high))
    return name, list(np.linspace(lo, hi, n))


def _number(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text


def _cmd_sweep(args: argparse.Namespace) -> int:
    from ..analysis.parameter_sweep import sweep
    from ..car.files import load
    from ..output import output_folder, save_figure

    bounds: dict[str, tuple[float, float]] = {}
    if _is_study(args.file):
        from ..optimization import load_study

        study = load_study(args.file)
        vehicle, design = study.vehicle, study.design
        bounds = {v.name: (v.lower, v.upper) for v in study.variables}
        default_metrics = tuple(dict.fromkeys(r.metric for r in (*study.targets, *study.constraints)))
    else:
        vehicle, design = load(args.file)
        default_metrics = DEFAULT_SWEEP_METRICS
    if not args.vary:
        raise InputError("--vary: give at least one NAME=LO:HI:N (e.g. --vary roll_steer_rear=-0.1:0.15:11)")
    grid = dict(parse_vary(text, bounds) for text in args.vary)
    size = 1
    for values in grid.values():
        size *= len(values)
    if size > MAX_GRID:
        raise InputError(f"--vary: {size:,} grid points: expected at most {MAX_GRID:,} (the CSV has one row each)")
    metrics = [m.strip() for m in args.metrics.split(",")] if args.metrics else list(default_metrics)
    progress = False if args.quiet else None  # a bar on a terminal for a big grid
    result = sweep(vehicle, design, args.speed, grid, metrics, args.lateral_acceleration, progress=progress)
    print(result.table())
    if args.out:
        from ..plots.carpet import sweep_figure

        folder = output_folder(args.out)
        written = [result.to_csv(folder / "sweep.csv")]
        if len(grid) <= 2:
            written.append(save_figure(sweep_figure(result, metrics), folder / "sweep.png", dpi=120))
        else:
            print(f"note: no figure of a sweep over {len(grid)} quantities (a line takes 1, a carpet 2)")
        print(f"\nwrote {', '.join(str(p) for p in written)}")
    return 0


def _objective(text: str, args: argparse.Namespace, where: str):
    """``METRIC``, ``max:METRIC`` or ``min:METRIC`` -> an `Objective` read at ``--speed`` /
    ``--lateral-acceleration`` where the metric depends on them."""
    from ..model.registry import metric_info
    from ..optimization import Objective

    sense, _, metric = text.rpartition(":")
    senses = {"": "minimize", "min": "minimize", "max": "maximize", "minimize": "minimize", "maximize": "maximize"}
    if sense not in senses:
        raise InputError(f"{where} {text!r}: expected METRIC, max:METRIC or min:METRIC")
    try:
        info = metric_info(metric)
    except KeyError:
        from ..errors import suggest
        from ..optimization.study import KNOWN_METRICS

        raise InputError(f"{where}: unknown metric {metric!r}{suggest(metric, KNOWN_METRICS)}") from None
    speed = args.speed if info.needs_speed else None
    a_y = args.lateral_acceleration if info.needs_lateral_acceleration else None
    if info.needs_speed and speed is None:
        raise InputError(f"{where} {metric}: depends on the speed: give --speed (e.g. --speed '100 km/h')")
    return Objective(metric=metric, sense=senses[sense], speed=speed, lateral_acceleration=a_y)


def _cmd_pareto(args: argparse.Namespace) -> int:
    from ..optimization import load_study
    from ..optimization.pareto_front import pareto
    from ..output import output_folder, save_figure, write_csv

    study = load_study(args.study)
    first = _objective(args.first, args, "--first")
    second = _objective(args.second, args, "--second")
    front = pareto(study, first, second, points=args.points, progress=False if args.quiet else None)
    print(front_table(front))
    if args.out:
        from ..plots.front import pareto_figure

        folder = output_folder(args.out)
        header, rows = front_rows(front)
        written = [write_csv(folder / "pareto.csv", header, rows)]
        written.append(save_figure(pareto_figure(front), folder / "pareto.png", dpi=120))
        print(f"\nwrote {', '.join(str(p) for p in written)}")
    return 0 if front.success.all() else 1


def front_rows(front) -> tuple[list[str], list[list[object]]]:
    """The CSV of a front: one row a point, both metrics, whether it solved and every variable (SI)."""
    from ..model.registry import metric_info
    from ..optimization.variables import variable_units

    first, second = front.first_objective.metric, front.second_objective.metric
    variables = front.results[0].variables if front.results else ()
    header = ["point", f"{first} [{metric_info(first).unit or '1'}]", f"{second} [{metric_info(second).unit or '1'}]"]
    header += ["success", *(f"{name} [{variable_units(name)[0] or '1'}]" for name in variables)]
    rows = [
        [k + 1, float(front.first[k]), float(front.second[k]), bool(front.success[k]),
         *(r.variable_value(name) for name in variables)]
        for k, r in enumerate(front.results)
    ]  # fmt: skip
    return header, rows


def front_table(front) -> str:
    """The front as a text table in display units (what `rolldesign pareto` prints)."""
    from ..model.registry import metric_info
    from ..optimization.variables import variable_units
    from ..report import display_value, format_number, format_table

    first, second = front.first_objective, front.second_objective
    variables = front.results[0].variables if front.results else ()
    shown = lambda metric, x: format_number(display_value(x, metric_info(metric).unit, metric_info(metric).display))  # noqa: E731
    header = ["point", *(f"{o.metric} [{metric_info(o.metric).display or '-'}]" for o in (first, second)), ""]
    header += [f"{name} [{variable_units(name)[1] or '-'}]" for name in variables]
    rows = []
    for k, r in enumerate(front.results):
        cells = [str(k + 1), shown(first.metric, front.first[k]), shown(second.metric, front.second[k])]
        cells.append("solved" if front.success[k] else "NOT SOLVED")
        for name in variables:
            unit, display, _ = variable_units(name)
            cells.append(format_number(display_value(r.variable_value(name), unit, display)))
        rows.append(tuple(cells))
    where = lambda o: f" at {o.point.label()}" if o.point.label() else ""  # noqa: E731
    head = (
        f"Pareto front of {first.metric} ({first.sense}{where(first)}) against {second.metric} "
        f"({second.sense}{where(second)}): {len(rows)} points, {int(front.success.sum())} solved"
    )
    return head + "\n" + format_table(rows, tuple(header))


def add_parsers(subcommands, debug: argparse.ArgumentParser, quantity, whole_number) -> None:
    """The ``sweep`` and ``pareto`` parsers (``debug``: the parent with ``--debug``/``--quiet``)."""
    sw = subcommands.add_parser(
        "sweep", parents=[debug], help="metrics over a grid of design quantities: table, CSV, line or carpet figure"
    )
    sw.add_argument("file", help="car TOML file, or a study (its baseline; NAME alone in --vary takes its bounds)")
    sw.add_argument(
        "--vary",
        action="append",
        metavar="NAME=LO:HI:N",
        help="a Vehicle or Design field from LO to HI in N points (SI or unit strings: "
        "'roll_stiffness_front=40 kNm/rad:90 kNm/rad:11'); repeat for a grid",
    )
    sw.add_argument("--speed", required=True, type=quantity, help="forward speed: m/s or a unit string ('100 km/h')")
    sw.add_argument(
        "--lateral-acceleration", default=0.0, type=quantity, help="steady lateral acceleration ('0.5 g'); default 0"
    )
    sw.add_argument(
        "--metrics", help=f"comma-separated metrics (default: a study's, else {','.join(DEFAULT_SWEEP_METRICS)})"
    )
    sw.add_argument("--out", metavar="DIR", help="write sweep.csv (SI, one row a grid point) and sweep.png to DIR")
    sw.set_defaults(run=_cmd_sweep)

    pa = subcommands.add_parser(
        "pareto", parents=[debug], help="the trade-off between two metrics over a study's variables and constraints"
    )
    pa.add_argument("study", help="study TOML file (its targets and objective are set aside)")
    pa.add_argument("--first", required=True, metavar="METRIC", help="METRIC (minimised), max:METRIC or min:METRIC")
    pa.add_argument("--second", required=True, metavar="METRIC", help="METRIC, max:METRIC or min:METRIC")
    pa.add_argument("--speed", type=quantity, help="where speed-dependent metrics are read ('100 km/h')")
    pa.add_argument("--lateral-acceleration", type=quantity, help="where per-a_y metrics are read ('0.5 g')")
    pa.add_argument("--points", type=whole_number(2, 200), default=9, help="points on the front, ends included (9)")
    pa.add_argument("--out", metavar="DIR", help="write pareto.csv (SI, one row a point) and pareto.png to DIR")
    pa.set_defaults(run=_cmd_pareto)


__all__ = ["add_parsers", "parse_vary"]
