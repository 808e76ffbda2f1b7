"""Files written by rolldesign appear whole or not at all (temp file in the same folder + os.replace)."""

from __future__ import annotations

import io
import json
import os
import sys
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .errors import InputError


def output_folder(path: str | Path) -> Path:
    """Create ``path`` (and parents); an existing non-folder is an `InputError`."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"--out {folder}: exists and is not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"--out {folder}: cannot create folder ({exc.strerror})") from None
    return folder


@contextmanager
def silenced_output() -> Iterator[None]:
    """Discard, meanwhile, what C libraries write to file descriptors 1 and 2 and what CasADi writes
    through Python's ``sys.stdout`` / ``sys.stderr`` (not thread-safe). The null device is opened once a
    process (a solve is silenced every time: ~10 us of system calls, not ~60)."""
    sys.stdout.flush()
    sys.stderr.flush()
    null, discard = _null_device()
    saved = [os.dup(1), os.dup(2)]
    streams = sys.stdout, sys.stderr
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        sys.stdout = sys.stderr = discard
        yield
    finally:
        sys.stdout, sys.stderr = streams
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)


class _Discard(io.TextIOBase):
    """A text stream that keeps nothing (Python-level writes while silenced); its descriptor is the null
    device's, for a caller that asks for one."""

    def __init__(self, descriptor: int):
        super().__init__()
        self._descriptor = descriptor

    def fileno(self) -> int:
        return self._descriptor

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        return len(text)


_NULL: dict[int, tuple[int, _Discard]] = {}  # process id -> (null device descriptor, a discarding stream)


def _null_device() -> tuple[int, _Discard]:
    """This process's open null device descriptor and a discarding text stream (a forked child opens its own)."""
    pid = os.getpid()
    if pid not in _NULL:
        null = os.open(os.devnull, os.O_WRONLY)
        _NULL[pid] = null, _Discard(null)
    return _NULL[pid]


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically."""
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    handle, temp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as file:
            file.write(payload)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual permissions
        os.replace(temp, path)
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise
    return path


def write_json(path: str | Path, value: Any) -> Path:
    """JSON (NaN-free: callers pass JSON-safe values) written atomically."""
    return write_atomic(path, json.dumps(value, indent=2, allow_nan=False) + "\n")


def save_figure(figure, path: str | Path, close: bool = True, **kwargs: Any) -> Path:
    """Save a matplotlib figure atomically (format from the suffix) and, unless told not to, close it."""
    import io

    import matplotlib.pyplot as plt

    path = Path(path)
    buffer = io.BytesIO()
    figure.savefig(buffer, format=path.suffix.lstrip("."), bbox_inches="tight", **kwargs)
    if close:
        plt.close(figure)
    return write_atomic(path, buffer.getvalue())


def write_csv(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """A CSV file (header row, then one row per entry) written atomically.

    Numbers are written with Python's shortest round-tripping repr (NaN and inf as empty cells);
    ``None`` is an empty cell; everything else as its string.

    Raises
    ------
    InputError
        A path whose folder does not exist or that cannot be written (one line).
    """
    import csv
    import io
    import math

    def cell(value: Any) -> str:
        if value is None or (isinstance(value, float) and not math.isfinite(value)):
            return ""
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, float):
            return repr(value)
        return str(value)

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([cell(value) for value in row])
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: is a directory, expected a CSV file name")
    try:
        return write_atomic(path, buffer.getvalue())
    except FileNotFoundError:
        raise InputError(f"{path}: the folder {path.parent} does not exist") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot write the file ({exc.strerror or exc})") from None
