"""Parsing a rolldesign TOML file: one-line errors for a missing, unreadable or malformed file
(``file:line:column: not valid TOML: ...``), and key checks that suggest the nearest valid key."""

from __future__ import annotations

import os
import re
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError, suggest

#: Top-level tables a rolldesign file may hold; a study adds its own to this set.
KNOWN_TABLES = {
    "car",
    "vehicle",
    "design",
    "tyre",
    "suspension",
    "variables",
    "case",
    "target",
    "constraint",
    "objective",
}


def check_keys(table: Mapping[str, Any], valid: Iterable[str], where: str) -> None:
    """Reject any key of ``table`` that is not in ``valid``, suggesting the nearest one."""
    valid = list(valid)
    for key in table:
        if key not in valid:
            raise InputError(f"{where}: unknown key {key!r}{suggest(key, valid)}")


_TOML_POSITION = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")
_TOML_AT_END = re.compile(r"\s*\(at end of document\)\s*$")


def _toml_error(path: Path, text: str, exc: tomllib.TOMLDecodeError) -> InputError:
    """``file:line:column: not valid TOML: <what tomllib says>`` (the position moved to the front)."""
    message = str(exc)
    position = _TOML_POSITION.search(message)
    if position:
        line, column = position.groups()
        message = message[: position.start()]
    else:
        at_end = _TOML_AT_END.search(message)
        if at_end:
            message = message[: at_end.start()] + " at the end of the file"
        line, column = str(max(text.count("\n") + (not text.endswith("\n")), 1)), None
    where = f"{path}:{line}" + (f":{column}" if column else "")
    return InputError(f"{where}: not valid TOML: {' '.join(message.split())}")


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file.

    Raises
    ------
    InputError
        One line naming the file: missing file, a folder, unreadable, not UTF-8, empty, or a syntax
        error (``file:line:column: not valid TOML: ...``).
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise InputError(f"path = {path!r}: expected the path of a TOML file (a string)")
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        resolved = path.resolve()
        shown = "" if str(resolved) == str(path) else f" ({resolved})"
        raise InputError(f"{path}: no such file{shown}") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, expected a TOML file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    except ValueError:  # e.g. a NUL character: no file can have that name
        raise InputError(f"{str(path)!r}: not a usable file name") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError(
            f"{path}:{line}: byte 0x{raw[exc.start]:02x} is not UTF-8 text: expected a TOML file (UTF-8)"
        ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _toml_error(path, text, exc) from None
    if not data:
        raise InputError(f"{path}: the file is empty: expected [vehicle] and [design] tables (or car = ...)")
    check_keys(data, KNOWN_TABLES, str(path))
    return data
