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

from ..compute import native
from ..interrupts import deferred_interrupt
from ..output import silenced_output


def build_solver(name: str, plugin: str, nlp: dict, options: dict, quiet: bool = False) -> ca.Function:
    """Build a solver, holding Ctrl-C meanwhile (CasADi's C++ may drop it); ``quiet``: its output discarded."""
    with deferred_interrupt(), silenced_output() if quiet else nullcontext():
        return ca.nlpsol(name, plugin, nlp, options)


def jit_options() -> dict | None:
    """CasADi's jit through the system C compiler (``$CC``, else ``cc``; ``-O1``: the functions of issue 17's
    NLP compile in ~1 s and run ~2x faster than CasADi's virtual machine), or None without one or with
    ``ROLLDESIGN_COMPILE=0`` (the bulk path's switch, `rolldesign.compute.native`)."""
    found = native.compiler()
    if native.mode() == "0" or found is None:
        return None
    command, _ = found
    options = {"compiler": " ".join(command), "flags": ["-O1"], "directory": _jit_folder() + os.sep}
    return {"jit": True, "compiler": "shell", "jit_options": options}


def _jit_folder() -> str:
    """The jit's folder for its objects: ``jit`` in the user cache folder (`rolldesign.compute.native.cache_folder`;
    CasADi gives its files unique names and removes them when the solver is unloaded)."""
    folder = native.cache_folder() / "jit"
    folder.mkdir(parents=True, exist_ok=True)
    return str(folder)


def _stray_sources() -> set[Path]:
    """The jit's C files in the working folder (CasADi writes them there whatever its options)."""
    return set(Path.cwd().glob("jit_tmp*.c"))


#: Seconds the jit is expected to take: a fixed part and a part per instruction of the NLP's functions
#: (gcc -O1 on these 2-core machines: 0.8 s for issue 17's NLP, 2,807 instructions; 207 s for the
#: default study's exact-model NLP, 378,151, whose solve it then takes from 18 to 10 ms).
JIT_SECONDS = (0.3, 5.5e-4)
#: A jit expected to take longer than this [s] is not built: a one-line note, and the solve runs
#: uncompiled (``ROLLDESIGN_COMPILE=1`` builds it whatever its size).
JIT_LIMIT = 60.0
_NLP_FUNCTIONS = ("nlp_f", "nlp_g", "nlp_fg", "nlp_grad", "nlp_grad_f", "nlp_jac_g", "nlp_jac_fg", "nlp_hess_l")


def nlp_instructions(solver: ca.Function) -> int:
    """The instructions of a built solver's NLP functions (objective, constraints, their derivatives)."""
    return sum(solver.get_function(n).n_instructions() for n in _NLP_FUNCTIONS if solver.has_function(n))


def build_jit_solver(
    name: str, plugin: str, nlp: dict, options: dict, uncompiled: ca.Function | None = None
) -> ca.Function | None:
    """`build_solver` with `jit_options`; None (with a one-line note on stderr) where it cannot build, or
    where the build is expected to take more than `JIT_LIMIT` (estimated from ``uncompiled``, the same
    solver built without the jit, by `JIT_SECONDS`), unless ``ROLLDESIGN_COMPILE=1``."""
    jit = jit_options()
    if jit is None:
        native.note("jit: no C compiler (or ROLLDESIGN_COMPILE=0): the NLP's functions run uncompiled")
        return None
    if uncompiled is not None and native.mode() != "1":
        size = nlp_instructions(uncompiled)
        seconds = JIT_SECONDS[0] + JIT_SECONDS[1] * size
        if seconds > JIT_LIMIT:
            native.note(
                f"jit: the NLP's functions ({size:,} instructions) would take ~{seconds:.0f} s to compile, more "
                f"than {JIT_LIMIT:.0f} s: they run uncompiled (ROLLDESIGN_COMPILE=1 compiles them)"
            )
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
