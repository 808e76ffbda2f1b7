"""Stored compiled graphs: a CasADi Function kept in the user cache folder between processes, keyed by a
hash of rolldesign's source and CasADi's version, rebuilt when it is missing or unreadable."""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from functools import cache
from pathlib import Path

import casadi as ca

from ..output import write_atomic
from .native import cache_folder


@cache
def source_key() -> str:
    """A hash of what a stored graph depends on: rolldesign's own source (every .py file) and CasADi's
    version (any change of either stores a new graph)."""
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256(ca.__version__.encode())
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:20]


def stored_function(kind: str, build: Callable[[], ca.Function]) -> ca.Function:
    """The compiled model's Function of ``kind`` from ``<cache>/rolldesign/models`` (CasADi's
    serialisation, keyed by `source_key`), else ``build()`` and store it (atomically; a folder that
    cannot be written only means building again next time)."""
    path = cache_folder() / "models" / f"rolldesign_metrics-{kind}-{source_key()}.casadi"
    try:
        return ca.Function.deserialize(path.read_text(encoding="ascii"))
    except (OSError, RuntimeError, UnicodeDecodeError):  # not stored yet, or unreadable: build it
        pass
    function = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, function.serialize())
    except OSError:
        pass
    return function
