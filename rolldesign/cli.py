"""The ``rolldesign`` command line: bad input exits 2 with one line on stderr, never a traceback."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from .errors import RolldesignError
from .files import load
from .model.metrics import evaluate, operating_point
from .report import json_safe, metrics_report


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


def _write_json_atomically(path: Path, data: object) -> None:
    """Write JSON to a temporary file in the same directory, then os.replace it into place."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            json.dump(data, handle, indent=2)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _cmd_response(args: argparse.Namespace) -> int:
    from .report import response_report
    from .transient import modes, transient_metrics

    vehicle, design = load(args.file)
    speed, _ = operating_point(args.speed)
    mode = modes(vehicle, design, speed)
    metrics = transient_metrics(vehicle, design, speed)
    print(response_report(mode, metrics))
    if args.out is not None:
        from .plots import save_response_figures

        out = Path(args.out)
        if out.exists() and not out.is_dir():
            raise RolldesignError(f"--out {out}: exists and is not a directory")
        figures = save_response_figures(vehicle, design, speed, out)
        data = {
            "speed": speed,
            "metrics": json_safe(metrics),
            "two_dof_natural_frequency": mode.two_dof_natural_frequency,
            "two_dof_damping_ratio": mode.two_dof_damping_ratio,
            "eigenvalues": [[z.real, z.imag] for z in mode.eigenvalues.astype(complex)],
            "yaw_mode_participation": mode.yaw_mode_participation,
            "figures": [p.name for p in figures],
        }
        _write_json_atomically(out / "response.json", json_safe(data) | {"metrics": json_safe(metrics)})
        print(f"wrote {', '.join(p.name for p in figures)} and response.json to {out}")
    return 0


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

    resp = commands.add_parser("response", help="3-DOF transient response: modes, step steer, bandwidth, figures")
    resp.add_argument("file", help="TOML file with [vehicle] and [design]")
    resp.add_argument("--speed", required=True, type=_quantity, help="forward speed: m/s or a unit string ('100 km/h')")
    resp.add_argument("--out", default=None, help="directory for step/Bode/root-locus/modes PNGs and response.json")
    resp.set_defaults(run=_cmd_response)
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
