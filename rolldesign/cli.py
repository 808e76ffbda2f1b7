"""The ``rolldesign`` command line.

Exit status: 0 success; 1 a study not solved (infeasible or IPOPT not converged: the report is still
printed), a requirement that fails ``check``, or an internal error; 2 bad input; 130 interrupted
(Ctrl-C). Every error is one line on stderr, never a traceback, unless ``--debug`` is given
(``rolldesign --debug evaluate ...``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Sequence

from .cli_arguments import MAX_POINTS, _Parser, _quantity, _whole_number
from .errors import InputError, RolldesignError, one_line, show_warnings_on_one_line

# The model (CasADi, pint, matplotlib) is imported when the parser is built and the commands run,
# inside `main`'s error handling, so a Ctrl-C while it loads exits 130 with one line like any other.


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from .files import load
    from .model.evaluation import evaluate
    from .model.guards import operating_point
    from .report import json_safe, metrics_report

    vehicle, design = load(args.file)
    speed, a_y = operating_point(args.speed, args.lateral_acceleration)
    result = evaluate(vehicle, design, speed, a_y)
    if args.json:
        print(json.dumps(json_safe(result), indent=2))
    else:
        from .tyre_input import tyre_file_report

        print(metrics_report(result, speed, a_y))
        print("\n".join(["", *tyre_file_report(vehicle)]) if vehicle.tyre is not None else "", end="")
    return 0


def _cmd_optimize(args: argparse.Namespace) -> int:
    from importlib.resources import files

    from .optimization import load_study, optimize
    from .output import output_folder, save_figure, write_json

    path = args.study or str(files("rolldesign") / "examples" / "default_study.toml")
    study = load_study(path)
    folder = output_folder(args.out) if args.out else None
    result = optimize(
        study,
        starts=args.starts,
        seed=args.seed,
        verbose=args.verbose,
        workers=args.workers,
        method=args.method,
        progress=False if args.quiet else None,  # a bar of the starts on a terminal
    )
    data = result.to_dict(timing=False)  # byte-identical output for the same study
    written = [result.to_csv(args.csv)] if args.csv else []
    if folder is not None:
        from .carfile import save
        from .plots.comparison import save_comparison_figures
        from .plots.optimum import design_change_figure

        title = f"{study.name}: the study's car with the design optimize returned ({result.design_status})"
        written += [write_json(folder / "result.json", data), save(folder / "car.toml", *result.car, title=title)]
        written.append(save_figure(design_change_figure(study, result), folder / "design_change.png", dpi=120))
        written += save_comparison_figures(result, folder)
    if args.json:
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print(f"study: {path}")
        print(result.report())
        if written:
            print(f"\nwrote {', '.join(str(path) for path in written)}")
    return 0 if result.success else 1


def _cmd_check(args: argparse.Namespace) -> int:
    from .optimization.requirements import check

    result = check(args.study, args.design)
    print(json.dumps(result.to_dict(), indent=2, allow_nan=False) if args.json else result.table())
    return 0 if result.passed else 1


DEFAULT_SENSITIVITY_METRICS = ("understeer_gradient", "damping_ratio", "natural_frequency", "roll_gradient")


def _cmd_sensitivity(args: argparse.Namespace) -> int:
    from .analysis.local_sensitivity import sensitivity
    from .files import load
    from .output import output_folder, save_figure, write_json

    vehicle, design = load(args.file)
    metrics = [m.strip() for m in args.metrics.split(",")] if args.metrics else list(DEFAULT_SENSITIVITY_METRICS)
    folder = output_folder(args.out) if args.out else None
    result = sensitivity(vehicle, design, args.speed, metrics=metrics, lateral_acceleration=args.lateral_acceleration)
    if folder is not None:
        write_json(folder / "sensitivity.json", result.to_dict())
        save_figure(
            result.figure(metrics, top=args.top, parameters=args.parameters), folder / "sensitivity.png", dpi=120
        )
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        print("\n\n".join(result.table(m, args.top, args.parameters) for m in metrics))
        if folder is not None:
            print(f"\nwrote {folder / 'sensitivity.json'} and {folder / 'sensitivity.png'}")
    return 0


def _cmd_response(args: argparse.Namespace) -> int:
    from .analysis.transient import modes, transient_metrics
    from .files import load
    from .model.guards import operating_point
    from .output import output_folder, write_json
    from .report import json_safe, response_report

    vehicle, design = load(args.file)
    speed, a_y = operating_point(args.speed, args.lateral_acceleration)
    mode = modes(vehicle, design, speed, a_y)
    metrics = transient_metrics(vehicle, design, speed, a_y)
    print(response_report(mode, metrics))
    if args.out is not None:
        from .plots import save_response_figures

        out = output_folder(args.out)
        figures = save_response_figures(vehicle, design, speed, out, a_y)
        data = {
            "speed": speed,
            "lateral_acceleration": a_y,
            "metrics": json_safe(metrics),
            "two_dof_natural_frequency": mode.two_dof_natural_frequency,
            "two_dof_damping_ratio": mode.two_dof_damping_ratio,
            "eigenvalues": [[z.real, z.imag] for z in mode.eigenvalues.astype(complex)],
            "yaw_mode_participation": mode.yaw_mode_participation,
            "figures": [p.name for p in figures],
        }
        write_json(out / "response.json", json_safe(data))
        print(f"wrote {', '.join(p.name for p in figures)} and response.json to {out}")
    return 0


def _cmd_handling(args: argparse.Namespace) -> int:
    from .analysis.diagram import handling_diagram
    from .files import load
    from .model.guards import operating_point
    from .units import convert

    vehicle, design = load(args.file)
    speed, _ = operating_point(args.speed)
    if args.max_lateral_acceleration is None:
        diagram = handling_diagram(vehicle, design, speed, points=args.points)
    else:
        _, top = operating_point(speed, args.max_lateral_acceleration)
        if top <= 0:
            raise InputError(
                f"--max-lateral-acceleration = {args.max_lateral_acceleration!r}: expected a lateral acceleration > 0"
            )
        diagram = handling_diagram(vehicle, design, speed, [top * i / (args.points - 1) for i in range(args.points)])
    written = diagram.save(args.out)
    g = lambda a: convert(a, "m/s**2", "g")
    a_y = diagram.lateral_acceleration
    print(
        f"handling diagram at V = {convert(speed, 'm/s', 'km/h'):.4g} km/h ({diagram.kind} tyres): "
        f"{a_y.size} points, a_y = {g(a_y.min()):.3g} to {g(a_y.max()):.3g} g"
    )
    print(
        f"understeer gradient at 0 g: {convert(diagram.linear_understeer_gradient, 'rad/(m/s**2)', 'deg/g'):.4g} deg/g"
    )
    if diagram.lateral_acceleration_limit is None:
        print("lateral acceleration limit: none (linear tyres do not saturate)")
    else:
        behaviour = "limit understeer" if diagram.limit_axle == "front" else "limit oversteer"
        print(
            f"lateral acceleration limit: {g(diagram.lateral_acceleration_limit):.4g} g "
            f"({diagram.limit_axle} axle saturates first: {behaviour}; limit_balance = {diagram.limit_balance:.3g})"
        )
    print("wrote " + ", ".join(str(path) for path in written))
    return 0


def _cmd_tyre(args: argparse.Namespace) -> int:
    from .analysis.tyre_data import tyre_report
    from .plots.tyre import save_tyre_figure

    curves, text = tyre_report(args.file, args.loads)
    print(text)
    if args.out:
        print(f"wrote {save_tyre_figure(curves, args.out)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from .analysis.diagram import DEFAULT_POINTS

    parser = _Parser(
        prog="rolldesign",
        description="Design a car's roll behaviour (Abe ch. 6 model).",
        epilog="exit status: 0 success, 1 study not solved or internal error, 2 bad input, 130 interrupted",
    )
    from . import __version__

    parser.add_argument("--version", action="version", version=f"rolldesign {__version__}")
    parser.add_argument("--debug", action="store_true", help="show the traceback of any error (for bug reports)")
    parser.add_argument(
        "--quiet",
        action="store_true",
        help="no warnings (implausible values, ignored study entries) and no progress bar on stderr",
    )
    # `--debug` and `--quiet` are also accepted after the command; SUPPRESS keeps the global value when not given there
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    debug.add_argument("--quiet", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    # what every command on one car takes: the car file and a speed (and, for steady-state ones, an a_y)
    car = argparse.ArgumentParser(add_help=False)
    car.add_argument("file", help="TOML file with [vehicle], [design] and optionally [tyre]")
    car.add_argument("--speed", required=True, type=_quantity, help="forward speed: m/s or a unit string ('100 km/h')")
    steady = argparse.ArgumentParser(add_help=False)
    steady.add_argument(
        "--lateral-acceleration",
        default=0.0,
        type=_quantity,
        help="steady lateral acceleration: m/s^2 or a unit string ('0.5 g'); default 0",
    )
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ev = commands.add_parser("evaluate", parents=[debug, car, steady], help="print every metric of a car at a speed")
    ev.add_argument("--json", action="store_true", help="one JSON object of SI values instead of the table")
    ev.set_defaults(run=_cmd_evaluate)

    op = commands.add_parser(
        "optimize", parents=[debug], help="solve a design study with IPOPT (default: the bundled study)"
    )
    op.add_argument("study", nargs="?", help="study TOML file (default: the bundled passenger-car study)")
    op.add_argument("--json", action="store_true", help="print one JSON object (SI) instead of the report")
    op.add_argument("--out", metavar="DIR", help="write result.json, car.toml and design_change.png to DIR")
    op.add_argument("--csv", metavar="FILE", help="write the targets, constraints and variables as CSV (SI)")
    op.add_argument("--verbose", action="store_true", help="show IPOPT's iteration log")
    op.add_argument("--starts", type=_whole_number(1), default=1, help="number of starting points (multi-start)")
    op.add_argument(
        "--seed", type=_whole_number(0), default=0, help="seed of the multi-start points (a whole number >= 0)"
    )
    op.add_argument("--workers", type=_whole_number(1), default=1, help="processes for the starts (many starts only)")
    op.add_argument(
        "--method",
        choices=("ipopt", "sqp"),
        default="sqp",
        help="NLP solver: sqp (default: SQP first, IPOPT where its answer does not hold) or ipopt (IPOPT alone)",
    )
    op.set_defaults(run=_cmd_optimize)

    ch = commands.add_parser("check", parents=[debug], help="check a design against a study's requirements")
    ch.add_argument("study", help="study TOML file (its targets need a tolerance, default 5 %%)")
    ch.add_argument("--design", metavar="FILE", help="car file with the design to check (default: the baseline)")
    ch.add_argument("--json", action="store_true", help="print one JSON object (SI) instead of the table")
    ch.set_defaults(run=_cmd_check)

    se = commands.add_parser(
        "sensitivity",
        parents=[debug, car, steady],
        help="rank what each metric is most sensitive to (exact derivatives)",
    )
    se.add_argument("--metrics", help=f"comma-separated metrics (default: {','.join(DEFAULT_SENSITIVITY_METRICS)})")
    se.add_argument("--top", type=_whole_number(1), default=12, help="rows per metric (default 12)")
    se.add_argument(
        "--parameters",
        choices=("design", "vehicle", "all"),
        default="design",
        help="which parameters to rank: the roll design (default), the fixed vehicle, or all",
    )
    se.add_argument("--json", action="store_true", help="all derivatives and elasticities as JSON (SI)")
    se.add_argument("--out", metavar="DIR", help="write sensitivity.json and sensitivity.png to DIR")
    se.set_defaults(run=_cmd_sensitivity)

    resp = commands.add_parser(
        "response",
        parents=[debug, car, steady],
        help="3-DOF transient response: modes, step steer, bandwidth, figures (linearised at --lateral-acceleration)",
    )
    resp.add_argument("--out", help="directory for step/Bode/root-locus/modes PNGs and response.json")
    resp.set_defaults(run=_cmd_response)

    hd = commands.add_parser(
        "handling", parents=[debug, car], help="steady-state handling diagram (delta - l/R against a_y) up to the limit"
    )
    hd.add_argument("--out", required=True, help="directory for handling.png, handling.csv and handling.json")
    hd.add_argument(
        "--max-lateral-acceleration",
        default=None,
        type=_quantity,
        help="last a_y of the diagram: m/s^2 or a unit string ('0.8 g'); default 0.995 of the limit (1 g if linear)",
    )
    hd.add_argument(
        "--points",
        default=DEFAULT_POINTS,
        type=_whole_number(2, MAX_POINTS),
        help=f"number of a_y values (default {DEFAULT_POINTS})",
    )
    hd.set_defaults(run=_cmd_handling)

    ty = commands.add_parser("tyre", parents=[debug], help="a .tir tyre: stiffness and friction by load, F_y curves")
    ty.add_argument("file", help="Magic Formula tyre property file (.tir: MF 5.2 / PAC2002, MF 6.1 / 6.2; SI)")
    ty.add_argument("--out", metavar="DIR", help="write tyre.png (F_y against slip at each load) to DIR")
    ty.add_argument("--loads", nargs="+", type=_quantity, metavar="LOAD", help="N or '4 kN' (default: 0.5-1.5 FNOMIN)")
    ty.set_defaults(run=_cmd_tyre)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``rolldesign`` command; returns the exit status (see the module docstring).

    Parameters
    ----------
    argv
        The arguments after the program name (default: ``sys.argv[1:]``).
    """
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2, one line already printed)
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt:  # while the model loads
        print("rolldesign: interrupted", file=sys.stderr)
        return 130
    name = f"rolldesign {args.command}"
    try:
        with warnings.catch_warnings():
            show_warnings_on_one_line(name, quiet=args.quiet)
            if getattr(args, "speed", None) is not None:
                from .plausibility import warn_if_implausible_speed

                warn_if_implausible_speed(args.speed, "--speed")
            return args.run(args)
    except RolldesignError as exc:
        if args.debug:
            raise
        message = one_line(exc)
        car = getattr(args, "file", None)
        if car and not isinstance(exc, InputError) and str(car) not in message:
            message = f"{car}: {message}"  # the car in that file has no answer (roll-unstable, beyond its limit)
        print(f"{name}: error: {message}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into e.g. `head`: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        if args.debug:
            raise
        print(f"{name}: interrupted", file=sys.stderr)  # outputs are written whole or not at all
        return 130
    except Exception as exc:  # a bug: say so in one line and how to see more
        if args.debug:
            raise
        print(
            f"{name}: internal error: {type(exc).__name__}: {one_line(exc)} (run with --debug for the traceback)",
            file=sys.stderr,
        )
        return 1


def run() -> None:
    """The ``rolldesign`` program: `main`, exiting with its status.

    After Ctrl-C the exit is immediate (``os._exit``, streams flushed): CPython re-raises SIGINT at
    exit (status -2 instead of 130) when the interrupt landed in code a C extension ran through
    ``PyRun`` while loading, even though `main` handled it; outputs are atomic, so nothing is lost.
    """
    status = main()
    if status == 130:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(130)
    sys.exit(status)


if __name__ == "__main__":
    run()
