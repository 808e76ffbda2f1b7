"""The same input gives byte-identical output: across processes (different hash seeds), with a seed
for multi-start, and with the starts spread over worker processes."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from conftest import SEDAN_TYRES, STUDIES

from rolldesign.optimization import load_study, optimize

TYRE_CAR = SEDAN_TYRES.as_posix()
STUDY = (STUDIES / "understeer_and_damping.toml").as_posix()


def _cli(*argv: str, hash_seed: str) -> bytes:
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}  # a different set/dict-of-str order per process
    proc = subprocess.run([sys.executable, "-m", "rolldesign.cli", *argv], capture_output=True, env=env)
    assert proc.returncode in (0, 1), proc.stderr
    return proc.stdout


def test_evaluate_json_is_byte_identical_across_processes():
    argv = ("evaluate", TYRE_CAR, "--speed", "90 km/h", "--lateral-acceleration", "0.5 g", "--json")
    first, second = _cli(*argv, hash_seed="1"), _cli(*argv, hash_seed="2")
    assert first == second
    assert json.loads(first)["understeer_gradient"] > 0


def test_optimize_json_and_result_file_are_byte_identical_across_processes(tmp_path):
    outputs = []
    for run, hash_seed in enumerate(("3", "4")):
        folder = tmp_path / f"run{run}"
        stdout = _cli(
            "optimize", STUDY, "--json", "--starts", "3", "--seed", "7", "--out", str(folder), hash_seed=hash_seed
        )
        outputs.append((stdout, (folder / "result.json").read_bytes()))
    assert outputs[0] == outputs[1]
    data = json.loads(outputs[0][0])
    assert "solve_time" not in data and data["starts"] == 3
    assert json.loads(outputs[0][1]) == data


def test_multistart_with_a_seed_is_reproducible_also_in_worker_processes():
    study = load_study(STUDY)
    serial = optimize(study, starts=4, seed=11).to_dict(timing=False)
    assert optimize(study, starts=4, seed=11).to_dict(timing=False) == serial
    parallel = optimize(study, starts=4, seed=11, workers=2).to_dict(timing=False)
    assert json.dumps(parallel) == json.dumps(serial)


def test_to_dict_keeps_the_solve_time_for_scripts():
    result = optimize(load_study(STUDY))
    assert result.to_dict()["solve_time"] == result.solve_time
    assert "solve_time" not in result.to_dict(timing=False)
