"""The arguments of the ``rolldesign`` command line: the parser of every command, one-line usage errors
(exit 2), whole numbers in a range, and values that are SI numbers or unit strings."""

from __future__ import annotations

import argparse

from . import commands, exploration


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


#: Most a_y values a handling diagram may have (each is a steady-state solve).
MAX_POINTS = 100_000


def _whole_number(minimum: int, maximum: int | None = None):
    """An argparse type: a whole number in [minimum, maximum], with a one-line message otherwise."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} must be at least {minimum}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"{value} must be at most {maximum}")
        return value

    return parse


def _quantity(text: str) -> float | str:
    """A command-line value: a plain number (SI) or a unit string."""
    try:
        return float(text)
    except ValueError:
        return text


def build_parser() -> argparse.ArgumentParser:
    from ..analysis.diagram import DEFAULT_POINTS

    parser = _Parser(
        prog="rolldesign",
        description="Design a car's roll behaviour (Abe ch. 6 model).",
        epilog="exit status: 0 success, 1 study not solved or internal error, 2 bad input, 130 interrupted",
    )
    from .. import __version__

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
    subcommands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ev = subcommands.add_parser("evaluate", parents=[debug, car, steady], help="print every metric of a car at a speed")
    ev.add_argument("--json", action="store_true", help="one JSON object of SI values instead of the table")
    ev.set_defaults(run=commands._cmd_evaluate)

    op = subcommands.add_parser(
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
    op.set_defaults(run=commands._cmd_optimize)

    ch = subcommands.add_parser("check", parents=[debug], help="check a design against a study's requirements")
    ch.add_argument("study", help="study TOML file (its targets need a tolerance, default 5 %%)")
    ch.add_argument("--design", metavar="FILE", help="car file with the design to check (default: the baseline)")
    ch.add_argument("--json", action="store_true", help="print one JSON object (SI) instead of the table")
    ch.set_defaults(run=commands._cmd_check)

    se = subcommands.add_parser(
        "sensitivity",
        parents=[debug, car, steady],
        help="rank what each metric is most sensitive to (exact derivatives)",
    )
    se.add_argument(
        "--metrics", help=f"comma-separated metrics (default: {','.join(commands.DEFAULT_SENSITIVITY_METRICS)})"
    )
    se.add_argument("--top", type=_whole_number(1), default=12, help="rows per metric (default 12)")
    se.add_argument(
        "--parameters",
        choices=("design", "vehicle", "all"),
        default="design",
        help="which parameters to rank: the roll design (default), the fixed vehicle, or all",
    )
    se.add_argument("--json", action="store_true", help="all derivatives and elasticities as JSON (SI)")
    se.add_argument("--out", metavar="DIR", help="write sensitivity.json and sensitivity.png to DIR")
    se.set_defaults(run=commands._cmd_sensitivity)

    resp = subcommands.add_parser(
        "response",
        parents=[debug, car, steady],
        help="3-DOF transient response: modes, step steer, bandwidth, figures (linearised at --lateral-acceleration)",
    )
    resp.add_argument("--out", help="directory for step/Bode/root-locus/modes PNGs and response.json")
    resp.set_defaults(run=commands._cmd_response)

    hd = subcommands.add_parser(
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
    hd.set_defaults(run=commands._cmd_handling)

    ty = subcommands.add_parser("tyre", parents=[debug], help="a .tir tyre: stiffness and friction by load, F_y curves")
    ty.add_argument("file", help="Magic Formula tyre property file (.tir: MF 5.2 / PAC2002, MF 6.1 / 6.2; SI)")
    ty.add_argument("--out", metavar="DIR", help="write tyre.png (F_y against slip at each load) to DIR")
    ty.add_argument("--loads", nargs="+", type=_quantity, metavar="LOAD", help="N or '4 kN' (default: 0.5-1.5 FNOMIN)")
    ty.set_defaults(run=commands._cmd_tyre)

    exploration.add_parsers(subcommands, debug, _quantity, _whole_number)
    return parser
