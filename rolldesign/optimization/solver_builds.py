"""Building CasADi solvers: Ctrl-C held, output silenced on request, and the opt-in jit (issue 17).

CasADi's jit (``"jit": True`` with the ``shell`` compiler) writes the generated C of each function as
``jit_tmp*.c`` into the process's working folder and does not remove it; the objects go to the
importer's ``directory``. `build_jit_solver` puts the objects into the user cache folder (CasADi removes
them when the solver is unloaded) and removes the C files the build left in the working folder, so a
user's ``optimize(jit=True)`` leaves nothing behind there.
"""

from __future__ import annotations

import os
from contextlib import nullcontext
from pathlib import Path

import casadi as ca

from .. import native
from ..interrupts import deferred_interrupt
from ..output import silenced_output


def build_solver(name: str, plugin: str, nlp: dict, options: dict, quiet: bool = False) -> ca.Function:
    """Build a solver, holding Ctrl-C meanwhile (CasADi's C++ may drop it); ``quiet``: its output discarded."""
    with deferred_interrupt(), silenced_output() if quiet else nullcontext():
        return ca.nlpsol(name, plugin, nlp, options)


def jit_options() -> dict | None:
    """CasADi's jit through the system C compiler (``$CC``, else ``cc``; ``-O1``: the NLP's functions
    compile in ~2 s and run ~2x faster than CasADi's virtual machine), or None without one or with
    ``ROLLDESIGN_COMPILE=0`` (the bulk path's switch, `rolldesign.native`)."""
    found = native.compiler()
    if native.mode() == "0" or found is None:
        return None
    command, _ = found
    options = {"compiler": " ".join(command), "flags": ["-O1"], "directory": _jit_folder() + os.sep}
    return {"jit": True, "compiler": "shell", "jit_options": options}


def _jit_folder() -> str:
    """The jit's folder for its objects: ``jit`` in the user cache folder (`rolldesign.native.cache_folder`;
    CasADi gives its files unique names and removes them when the solver is unloaded)."""
    folder = native.cache_folder() / "jit"
    folder.mkdir(parents=True, exist_ok=True)
    return str(folder)


def _stray_sources() -> set[Path]:
    """The jit's C files in the working folder (CasADi writes them there whatever its options)."""
    return set(Path.cwd().glob("jit_tmp*.c"))


def build_jit_solver(name: str, plugin: str, nlp: dict, options: dict) -> ca.Function | None:
    """`build_solver` with `jit_options`; None (with a one-line note on stderr) where it cannot build."""
    jit = jit_options()
    if jit is None:
        native.note("jit: no C compiler (or ROLLDESIGN_COMPILE=0): the NLP's functions run uncompiled")
        return None
    before = _stray_sources()
    try:
        return build_solver(name, plugin, nlp, {**options, **jit}, quiet=True)
    except RuntimeError as exc:
        native.note(f"jit: compiling the NLP's functions failed ({str(exc).splitlines()[0][:120]}): uncompiled")
        return None
    finally:
        for path in _stray_sources() - before:  # only those this build wrote
            path.unlink(missing_ok=True)
