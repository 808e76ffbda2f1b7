"""The ``rolldesign`` command line: bad input exits 2 with one line on stderr, never a traceback."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from .diagram import DEFAULT_POINTS, handling_diagram
from .errors import RolldesignError
from .files import load
from .model.metrics import evaluate, operating_point
from .report import json_safe, metrics_report
from .units import convert


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _cmd_evaluate(args: argparse.Namespace) -> int:
    vehicle, design = load(args.file)
    speed, a_y = operating_point(args.speed, args.lateral_acceleration)
    result = evaluate(vehicle, design, speed, a_y)
    if args.json:
        print(json.dumps(json_safe(result), indent=2))
    else:
        print(metrics_report(result, speed, a_y))
    return 0


def _cmd_handling(args: argparse.Namespace) -> int:
    vehicle, design = load(args.file)
    speed, _ = operating_point(args.speed)
    if args.max_lateral_acceleration is None:
        diagram = handling_diagram(vehicle, design, speed, points=args.points)
    else:
        _, top = operating_point(speed, args.max_lateral_acceleration)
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


def _points(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 2:
        raise argparse.ArgumentTypeError(f"expected at least 2, got {value}")
    return value


def _quantity(text: str) -> float | str:
    """A command-line value: a plain number (SI) or a unit string."""
    try:
        return float(text)
    except ValueError:
        return text


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rolldesign", description="Design a car's roll behaviour (Abe ch. 6 model).")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ev = commands.add_parser("evaluate", help="print every metric of a car at a speed")
    ev.add_argument("file", help="TOML file with [vehicle] and [design]")
    ev.add_argument("--speed", required=True, type=_quantity, help="forward speed: m/s or a unit string ('100 km/h')")
    ev.add_argument(
        "--lateral-acceleration",
        default=0.0,
        type=_quantity,
        help="steady lateral acceleration: m/s^2 or a unit string ('0.5 g'); default 0",
    )
    ev.add_argument("--json", action="store_true", help="one JSON object of SI values instead of the table")
    ev.set_defaults(run=_cmd_evaluate)

    hd = commands.add_parser("handling", help="steady-state handling diagram (delta - l/R against a_y) up to the limit")
    hd.add_argument("file", help="TOML file with [vehicle], [design] and optionally [tyre]")
    hd.add_argument("--speed", required=True, type=_quantity, help="forward speed: m/s or a unit string ('100 km/h')")
    hd.add_argument("--out", required=True, help="directory for handling.png, handling.csv and handling.json")
    hd.add_argument(
        "--max-lateral-acceleration",
        default=None,
        type=_quantity,
        help="last a_y of the diagram: m/s^2 or a unit string ('0.8 g'); default 0.995 of the limit (1 g if linear)",
    )
    hd.add_argument(
        "--points", default=DEFAULT_POINTS, type=_points, help=f"number of a_y values (default {DEFAULT_POINTS})"
    )
    hd.set_defaults(run=_cmd_handling)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except RolldesignError as exc:
        print(f"rolldesign {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
