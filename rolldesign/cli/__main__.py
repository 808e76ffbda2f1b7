"""``python -m rolldesign.cli``: the ``rolldesign`` program."""

from . import run

run()
