"""What the benchmark scripts share: a median timer and the command line of one benchmark."""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from importlib.resources import files
from pathlib import Path

#: Issue 17's benchmark NLP: the former default study (8 variables, the equivalent 2-DOF model's damping);
#: the default study asks the exact 3-DOF model since issue 13 and is timed beside it (`peer.py`).
EQUIVALENT_STUDY = Path(__file__).resolve().parent / "equivalent_model_study.toml"
#: The bundled default study (the exact 3-DOF step response since issue 13).
DEFAULT_STUDY = files("rolldesign") / "examples" / "default_study.toml"


def median_time(fn: Callable[[], object], repeats: int) -> tuple[float, object]:
    """The median wall time [s] of ``repeats`` calls of ``fn``, and the last call's value."""
    times, value = [], None
    for _ in range(repeats):
        tic = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - tic)
    return statistics.median(times), value


def main(doc: str, run: Callable[..., dict], report: Callable[[dict], str], **options: int) -> None:
    """``python benchmarks/X.py [--option N ...]``: run one benchmark, print its report and its JSON.

    ``options`` are the integer keyword arguments of ``run`` and their defaults.
    """
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    for name, default in options.items():
        parser.add_argument(f"--{name}", type=int, default=default)
    args = parser.parse_args()
    result = run(**{name: getattr(args, name) for name in options})
    print(report(result))
    print(json.dumps(result, indent=2))
