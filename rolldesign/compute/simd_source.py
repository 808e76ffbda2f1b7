"""C for an SX `casadi.Function` that runs it on many designs at once: CasADi's generated code in SIMD loops.

CasADi's code generator (`casadi.CodeGenerator`) writes the body of an SX Function as a list of scalar
statements reading ``arg[i][j]`` and writing ``res[i][j]``. `source` moves that body into loops over the
designs of a block (``#pragma omp simd``): the reads and writes become design ``k`` of each input and
output row, so the compiler vectorises across designs. `rolldesign.compute.native` compiles, caches and loads
the result.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import platform
import re
import sys

import casadi as ca
import numpy as np

#: Designs per pass of the compiled loop: the broadcast inputs are blocks of this many copies, so that
#: every input is read with unit stride.
BLOCK = 256
_TEMPLATE_VERSION = 2  # bump when the C below changes meaning


_INPUT = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")
_OUTPUT = re.compile(r"if \(res\[(\d+)\]!=0\) res\[\1\]\[(\d+)\]=")
_NOT_SCALAR = re.compile(r"\b(arg|res|w|iw)\[|\bfor \(|\bwhile\b|\breturn\b|\bcasadi_f\d")
_HELPER = re.compile(r"^casadi_real (casadi_\w+)\(", re.MULTILINE)


class CodeError(RuntimeError):
    """CasADi generated C this module cannot put in its loop (a construct other than scalar statements)."""


def source(function: ca.Function) -> str:
    """C for ``function``: CasADi's code (`casadi.CodeGenerator`), its body run once per design in a SIMD
    loop.

    The generated body of an SX Function is a list of scalar statements reading ``arg[i][j]`` and writing
    ``res[i][j]``; those become reads and writes of design ``k`` of each row (``in_r[k]``, ``out_r[k]``,
    pointers hoisted out of the loop), so the compiler vectorises the loop across designs. Its helpers
    (``casadi_sq``, ``casadi_fmin``, ...) become ``static inline``.
    ``rolldesign_loop(in, is_array, out, n)``: ``in`` holds one pointer per input row (inputs in order,
    rows in order), ``is_array[r]`` says whether row r holds ``n`` values (else `BLOCK` copies of one);
    ``out`` one pointer per output row, each to ``n`` values written.

    Raises
    ------
    CodeError
        When the generated body holds anything but scalar statements (then the replay is used).
    """
    generator = ca.CodeGenerator(f"{function.name()}.c", {"with_header": False})
    generator.add(function)
    code = generator.dump()
    head = "static int casadi_f0(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {"
    head += "\n"
    begin = code.find(head)
    finish = code.find("  return 0;\n}\n", begin)
    if begin < 0 or finish < 0:
        raise CodeError(f"{function.name()}: no casadi_f0 body in the generated C")
    body = code[begin + len(head) : finish]
    offsets_in = np.cumsum([0] + [function.nnz_in(i) for i in range(function.n_in())]).tolist()
    offsets_out = np.cumsum([0] + [function.nnz_out(i) for i in range(function.n_out())]).tolist()
    body = _INPUT.sub(lambda m: f"in{offsets_in[int(m[1])] + int(m[2])}[k]", body)
    body = _OUTPUT.sub(lambda m: f"out{offsets_out[int(m[1])] + int(m[2])}[k]=", body)
    if _NOT_SCALAR.search(body):
        raise CodeError(f"{function.name()}: the generated body is not a list of scalar statements")
    rows_in, rows_out = offsets_in[-1], offsets_out[-1]
    hoist = [f"  const casadi_real* in{r} = p[{r}];" for r in range(rows_in)]
    hoist += [f"  casadi_real* out{r} = q[{r}];" for r in range(rows_out)]
    helpers = _HELPER.sub(r"static inline casadi_real \1(", code[:begin])
    loops, temps = _stages([line.strip() for line in body.splitlines() if not line.strip().startswith("casadi_real ")])
    helpers = helpers.replace("#include <math.h>\n", "#include <math.h>\n#include <stdlib.h>\n" + _VECTOR_LIBM, 1)
    return f"""{helpers}
/* rolldesign (native.py, template {_TEMPLATE_VERSION}): the body of {function.name()} once per design,
   in {len(loops)} SIMD loop(s) of at most {STAGE} statements; values live across loops wait in t[] */
#define RD_BLOCK {BLOCK}
static void rd_kernel(const casadi_real* const* p, casadi_real* const* q, long m, casadi_real* t) {{
{chr(10).join(hoist)}
{chr(10).join(loops)}
}}

CASADI_SYMBOL_EXPORT void rolldesign_loop(const casadi_real* const* in, const int* is_array,
                                          casadi_real* const* out, long n) {{
  const casadi_real* p[{max(rows_in, 1)}];
  casadi_real* q[{max(rows_out, 1)}];
  casadi_real* t = (casadi_real*) malloc(sizeof(casadi_real) * RD_BLOCK * {max(temps, 1)});
  if (t == 0) {{ for (int r = 0; r < {rows_out}; ++r) for (long k = 0; k < n; ++k) out[r][k] = NAN; return; }}
  for (long start = 0; start < n; start += RD_BLOCK) {{
    long m = n - start < RD_BLOCK ? n - start : RD_BLOCK;
    for (int r = 0; r < {rows_in}; ++r) p[r] = is_array[r] ? in[r] + start : in[r];
    for (int r = 0; r < {rows_out}; ++r) q[r] = out[r] + start;
    rd_kernel(p, q, m, t);
  }}
  free(t);
}}
"""


#: Statements per SIMD loop. gcc 12 stops vectorising a loop body of ~10^4 statements (the transient graph
#: has ~2.8 10^4); a body cut into loops of this many (the values that live across a cut kept in per-block
#: arrays) lets it try each, but on the transient graph most loops still stay scalar (their if-converted
#: branches) while the per-block arrays add memory traffic: 0.7x the single loop's speed measured
#: (`benchmarks/bulk.py`). So a body is cut only beyond this many statements (the tests cut finely).
STAGE = 1_000_000
_VARIABLE = re.compile(r"\ba\d+\b")


def _stages(statements: list[str]) -> tuple[list[str], int]:
    """SIMD loops running ``statements`` (``aN=...;`` and ``outR[k]=...;``) in order, at most `STAGE` per
    loop, and the number of temporary rows (``t``) they pass values through."""
    cuts = list(range(0, len(statements), STAGE)) + [len(statements)]
    live_at = {}  # cut -> variables read at or after it before being written (live-in)
    live: set[str] = set()
    for index in range(len(statements) - 1, -1, -1):
        target, _, value = statements[index].partition("=")
        if _VARIABLE.fullmatch(target):
            live.discard(target)
        live.update(_VARIABLE.findall(value))
        if index in cuts:
            live_at[index] = sorted(live)
    slots: dict[str, int] = {}
    for names in live_at.values():
        for name in names:
            slots.setdefault(name, len(slots))
    loops = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        used = sorted(set(_VARIABLE.findall("\n".join(statements[a:b]))) | set(live_at.get(a, [])))
        lines = [f"    casadi_real {', '.join(used)};"] if used else []
        lines += [f"    {name} = t[{slots[name]} * RD_BLOCK + k];" for name in live_at.get(a, []) if a > 0]
        lines += [f"    {statement}" for statement in statements[a:b]]
        lines += [f"    t[{slots[name]} * RD_BLOCK + k] = {name};" for name in live_at.get(b, [])]
        loops.append("#pragma omp simd\n  for (long k = 0; k < m; ++k) {\n" + "\n".join(lines) + "\n  }")
    return loops, len(slots)


def _vector_libm() -> str:
    """Declarations that let gcc call glibc's vector math (libmvec) in the SIMD loops; glibc's math.h
    makes them only under -ffast-math, which NaN rules out. Empty where there is no libmvec."""
    if not sys.platform.startswith("linux") or platform.machine() != "x86_64" or not ctypes.util.find_library("mvec"):
        return ""
    lines = [
        f'extern double {f}(double) __attribute__((__simd__("notinbranch")));' for f in ("exp", "log", "sin", "cos")
    ]
    lines.append('extern double pow(double, double) __attribute__((__simd__("notinbranch")));')
    return "#if defined(__GNUC__) && !defined(__FAST_MATH__)\n" + "\n".join(lines) + "\n#endif\n"


_VECTOR_LIBM = _vector_libm()
