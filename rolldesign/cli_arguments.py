"""The argument types of the ``rolldesign`` command line: one-line usage errors (exit 2), whole numbers
in a range, and values that are SI numbers or unit strings."""

from __future__ import annotations

import argparse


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
