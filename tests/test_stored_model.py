"""The linear model's compiled graph is stored in the user cache folder and loaded by later processes
(`rolldesign.compute.store.stored_function`): the same numbers, cold or warm, and a damaged file is
rebuilt, never read as a wrong graph."""

from __future__ import annotations

import os
import subprocess
import sys

from conftest import SEDAN

import rolldesign as rd
from rolldesign.compute.store import source_key

PROGRAM = f"""
import rolldesign as rd
vehicle, design = rd.load({str(SEDAN)!r})
metrics = rd.evaluate(vehicle, design, 100 / 3.6, 3.0)
print(repr(sorted(metrics.items())))
"""


def _run(cache) -> str:
    env = {**os.environ, "XDG_CACHE_HOME": str(cache)}
    done = subprocess.run([sys.executable, "-c", PROGRAM], capture_output=True, text=True, env=env, check=True)
    return done.stdout


def test_a_stored_model_gives_the_numbers_of_a_built_one_and_a_damaged_one_is_rebuilt(tmp_path):
    stored = tmp_path / "rolldesign" / "models" / f"rolldesign_metrics-linear-{source_key()}.casadi"
    cold = _run(tmp_path)  # builds the graph and stores it
    assert stored.is_file() and stored.stat().st_size > 10**6
    assert [p.name for p in stored.parent.iterdir()] == [stored.name]  # (no temporary file left)
    warm = _run(tmp_path)  # loads it
    assert warm == cold
    vehicle, design = rd.load(SEDAN)
    here = rd.evaluate(vehicle, design, 100 / 3.6, 3.0)
    assert cold == repr(sorted(here.items())) + "\n"
    stored.write_text("not a casadi function")  # e.g. damaged on disk
    assert _run(tmp_path) == cold
    assert stored.stat().st_size > 10**6  # stored again, whole
