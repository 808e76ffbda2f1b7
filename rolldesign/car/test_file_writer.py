"""Writing a measured test as a CSV file that `rolldesign.test_files.read_test` reads back (the bundled
example's files and the tests' synthetic data are written with it)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import InputError, suggest
from ..output import write_atomic
from ..units import convert
from .test_files import DISPLAY_UNITS, KINDS, SI_UNITS


def write_test(
    path: str | os.PathLike,
    kind: str,
    channels: Mapping[str, np.ndarray],
    units: Mapping[str, str] | None = None,
    **metadata: object,
) -> Path:
    """Write a test CSV file that `read_test` reads back (channels given in SI, written in `DISPLAY_UNITS`).

    Parameters
    ----------
    path
        The file to write.
    kind
        The ``test`` metadata (a key of `KINDS`).
    channels
        Channel name -> values in SI (`SI_UNITS`), in the column order wanted.
    units
        Channel -> the unit to write it in (default `DISPLAY_UNITS`).
    **metadata
        Further ``# key: value`` lines (``speed="80 km/h"``, ``name=...``, notes).
    """
    if kind not in KINDS:
        raise InputError(f"kind = {kind!r}: unknown test{suggest(kind, KINDS)}")
    units = {**DISPLAY_UNITS, **(units or {})}
    unknown = [c for c in channels if c not in SI_UNITS]
    if unknown:
        raise InputError(f"channels: {unknown[0]!r} is not a test quantity{suggest(unknown[0], SI_UNITS)}")
    lines = [f"# test: {kind}", *(f"# {k}: {v}" for k, v in metadata.items())]
    lines.append(",".join(f"{c} [{units[c]}]" for c in channels))
    columns = [
        np.asarray(v, dtype=float) * convert(1.0, SI_UNITS[c], units[c].replace("^", "**")) for c, v in channels.items()
    ]
    lines.extend(",".join(f"{x:.10g}" for x in row) for row in zip(*columns))
    try:
        return write_atomic(path, "\n".join(lines) + "\n")
    except OSError as exc:
        raise InputError(f"write_test: {path}: cannot write the file ({exc.strerror or exc})") from None
