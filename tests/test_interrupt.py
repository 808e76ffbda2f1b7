"""Ctrl-C: one line, exit status 130, and no half-written file (every output goes through output.py)."""

from __future__ import annotations

import ast
import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT, STUDIES

from rolldesign import output

LONG_STUDY = (STUDIES / "transient_roll_damping.toml").as_posix()


def _wait_for(condition, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return False


def _casadi_loading(proc: subprocess.Popen) -> bool:
    """True once the process has mapped CasADi's library (it is loading the model), or after 0.25 s off Linux."""
    try:
        with open(f"/proc/{proc.pid}/maps", encoding="utf-8", errors="replace") as maps:
            return "casadi" in maps.read()
    except OSError:
        time.sleep(0.25)
        return True


def _interrupted(argv: list[str], started, delay: float) -> tuple[int, str, str]:
    """Run the command, wait until ``started(proc)`` and ``delay`` more seconds, then Ctrl-C it."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "rolldesign.cli", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, like a terminal's foreground job
    )
    try:
        assert _wait_for(lambda: started(proc), 60), "the command never started"
        time.sleep(delay)
        assert proc.poll() is None, proc.communicate()
        os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C does: the whole foreground group
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    return proc.returncode, stdout, stderr


@pytest.mark.parametrize(
    ("delay", "workers"),
    # while building the solver / between and inside solves; with worker processes: while they start
    # and while they solve (they ignore SIGINT; the parent terminates them instead of waiting)
    [(0.1, 1), (2.0, 1), (1.0, 2), (5.0, 2)],
)
def test_ctrl_c_during_a_long_optimize_exits_130_and_leaves_no_partial_file(tmp_path, delay, workers):
    out = tmp_path / "out"
    # thousands of starts take minutes: the run is certainly still solving when SIGINT arrives
    argv = ["optimize", LONG_STUDY, "--starts", "5000", "--out", str(out), "--workers", str(workers)]
    # the --out folder is made just before the solves start (inside the command's error handling)
    returncode, stdout, stderr = _interrupted(argv, lambda proc: out.is_dir(), delay)
    assert returncode == 130, stderr
    assert stderr == "rolldesign optimize: interrupted\n"
    assert stdout == ""
    files = list(out.iterdir())
    assert not [f for f in files if f.name.endswith(".tmp")], files
    if (out / "result.json").exists():  # only if it was complete
        assert json.loads((out / "result.json").read_text())["starts"] == 5000
    else:
        assert files == [], files


def test_an_interrupted_write_leaves_the_old_file_and_no_temp_file(tmp_path, monkeypatch):
    target = tmp_path / "result.json"
    output.write_json(target, {"run": 1})

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(output.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        output.write_json(target, {"run": 2})
    assert json.loads(target.read_text()) == {"run": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]


def test_an_interrupted_first_write_leaves_nothing(tmp_path, monkeypatch):
    real_fdopen = os.fdopen

    class Exploding:
        def __init__(self, *args, **kwargs):
            self.file = real_fdopen(*args, **kwargs)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.file.close()

        def write(self, data):
            self.file.write(data[: len(data) // 2])
            raise KeyboardInterrupt

    monkeypatch.setattr(output.os, "fdopen", Exploding)
    with pytest.raises(KeyboardInterrupt):
        output.write_atomic(tmp_path / "handling.csv", "a,b\n1,2\n")
    assert list(tmp_path.iterdir()) == []


WRITES = re.compile(
    r"\.savefig\(|\.write_text\(|\.write_bytes\(|savetxt\(|json\.dump\(|\.to_csv\(\s*[\"'a-z_]|"
    r"(?<![.\w])open\([^)]*[\"'][wax]b?\+?[\"']|\.open\([\"'][wax]"
)


def test_every_file_the_package_writes_goes_through_output_py():
    """A write outside rolldesign/output.py could leave a half-written file behind on Ctrl-C."""
    offenders = []
    for path in sorted((ROOT / "rolldesign").rglob("*.py")):
        if path.name == "output.py" and path.parent.name == "rolldesign":
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            found = WRITES.search(line)
            if found and not (found.group().startswith(".to_csv(") and _OWN_TO_CSV_IS_ATOMIC):
                offenders.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert offenders == []


def _package_to_csv_methods() -> list[tuple[str, ast.FunctionDef]]:
    methods = []
    for path in sorted((ROOT / "rolldesign").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and node.name == "to_csv":
                methods.append((str(path.relative_to(ROOT)), node))
    return methods


def _writes_through_output_py(method: ast.FunctionDef) -> bool:
    """A ``to_csv`` that takes a path must hand the text to output.py's atomic writers."""
    takes_path = len(method.args.args) > 1
    calls = {
        node.func.id for node in ast.walk(method) if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
    }
    return not takes_path or bool(calls & {"write_csv", "write_atomic"})


# ``x.to_csv(path)`` is a write (pandas' is not atomic); the package's own to_csv methods are exempt
# only while every one of them that takes a path writes through output.py
_TO_CSV_METHODS = _package_to_csv_methods()
_OWN_TO_CSV_IS_ATOMIC = all(_writes_through_output_py(method) for _, method in _TO_CSV_METHODS)


def test_the_package_s_own_to_csv_methods_write_through_output_py():
    methods = _TO_CSV_METHODS
    assert len(methods) >= 3  # Result, Sweep, the handling diagram
    assert [name for name, method in methods if not _writes_through_output_py(method)] == []


def test_the_write_pattern_catches_writes():
    for line in ('open(path, "w")', "Path(p).write_text(s)", "fig.savefig(p)", "np.savetxt(p, a)", "f.open('wb')"):
        assert WRITES.search(line), line
    for line in ("os.open(os.devnull, os.O_WRONLY)", "path.open('rb')", "write_atomic(p, self.to_csv())"):
        assert not WRITES.search(line), line


def test_ctrl_c_while_the_model_loads_is_one_line_exit_130():
    # `import rolldesign` is light (its names load on first use): the command line's own handling
    # covers the ~0.5 s in which CasADi, pint and the model load
    # "while the model loads": once the CasADi library is mapped into the process (Linux), else after 0.25 s;
    # a fixed delay alone can land in the interpreter's own start-up on a loaded machine, before any code of ours
    returncode, stdout, stderr = _interrupted(["optimize", LONG_STUDY, "--starts", "5000"], _casadi_loading, 0.0)
    assert returncode == 130, stderr
    assert re.fullmatch(r"rolldesign( optimize)?: interrupted\n", stderr), stderr
    assert stdout == ""
