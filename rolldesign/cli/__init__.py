"""The ``rolldesign`` command line.

Exit status: 0 success; 1 a study not solved (infeasible or IPOPT not converged: the report is still
printed), a requirement that fails ``check``, or an internal error; 2 bad input; 130 interrupted
(Ctrl-C). Every error is one line on stderr, never a traceback, unless ``--debug`` is given
(``rolldesign --debug evaluate ...``).
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Sequence

from ..errors import InputError, RolldesignError, one_line, show_warnings_on_one_line
from .arguments import build_parser

# The model (CasADi, pint, matplotlib) is imported when the commands run, inside `main`'s error
# handling, so a Ctrl-C while it loads exits 130 with one line like any other.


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
                from ..car.plausibility import warn_if_implausible_speed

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


__all__ = ["main", "run"]
