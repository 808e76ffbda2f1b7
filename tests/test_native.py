"""The compiled bulk path (rolldesign.compute.native): equal to the numpy replay, cached, and a fallback that
never fails. Only the steady-state graph is compiled here (~1 s), into a pytest folder."""

from __future__ import annotations

import os
import threading

import numpy as np
import pytest

import rolldesign as rd
from rolldesign.compute import native, simd_source, vectorize
from rolldesign.model import evaluation as metrics
from rolldesign.model.registry import STEADY_STATE_METRICS
from rolldesign.model.symbols import design_values, vehicle_values

NAMES = metrics._needed("linear", tuple(STEADY_STATE_METRICS))

pytestmark = pytest.mark.skipif(native.compiler() is None, reason="no C compiler (cc / $CC) on this machine")


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One cache folder for the module (the steady-state library is built once), ROLLDESIGN_COMPILE=1."""
    folder = tmp_path_factory.mktemp("cache")
    saved = {k: os.environ.get(k) for k in ("XDG_CACHE_HOME", "ROLLDESIGN_COMPILE", "CC")}
    os.environ["XDG_CACHE_HOME"] = str(folder)
    os.environ["ROLLDESIGN_COMPILE"] = "1"
    os.environ.pop("CC", None)
    metrics._bulk.cache_clear()
    yield folder / "rolldesign"
    metrics._bulk.cache_clear()
    for key, value in saved.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value


def _function():
    return metrics._evaluation("linear", NAMES)


def _designs(sedan, n: int, seed: int = 5, raw: bool = True):
    """Random designs over a wide range: statically unstable ones, understeering and oversteering, a
    split of 1; with ``raw`` (the Function, not `evaluate`, which refuses them) NaN and infinite inputs."""
    vehicle, design = sedan
    rng = np.random.default_rng(seed)
    fields = {
        name: getattr(design, name) + rng.uniform(-1.5, 1.5, n) * max(abs(getattr(design, name)), 0.05)
        for name in rd.Design.field_names()
    }
    for name in ("roll_stiffness_front", "roll_stiffness_rear"):
        fields[name] = np.abs(fields[name])
    fields["roll_stiffness_front"][:50] = 10.0  # K_phi - m_S g h_s < 0: unstable in roll
    fields["roll_stiffness_rear"][52] = 0.0  # split 1
    if raw:
        fields["roll_centre_height_rear"][50] = np.nan
        fields["roll_steer_front"][51] = np.inf
    return vehicle, fields


def _rows(vehicle, fields, speed=27.8, a_y=3.0):
    v = vehicle_values(vehicle)
    return [list(v), [fields[n] for n in rd.Design.field_names()], [speed], [a_y], []]


def test_compiled_results_equal_the_replay_bit_for_bit_nan_and_all(cache, sedan):
    vehicle, fields = _designs(sedan, 40_003)  # a ragged last block of the SIMD loop
    bulk = native.BulkFunction(_function())
    engine = bulk.engine(40_003)
    assert isinstance(engine, native.CompiledFunction)
    assert engine.path.parent == cache and engine.path.exists()
    speeds = np.linspace(5.0, 60.0, 40_003)  # above the critical speed of the oversteering ones
    got = engine.rows(*_rows(vehicle, fields, speeds))[0]
    want = bulk.replay.rows(*_rows(vehicle, fields, speeds))[0]
    # only +, -, *, /, sqrt and comparisons: no fused multiply-add (-ffp-contract=off), so identical
    np.testing.assert_array_equal(got, want)
    assert np.isnan(want).any() and np.isinf(want).any()
    stable = want[NAMES.index("effective_roll_stiffness")] > 0
    assert 0 < stable.sum() < len(stable)


def test_evaluate_flags_and_blanks_alike_compiled_or_replayed(cache, sedan, monkeypatch):
    vehicle, fields = _designs(sedan, 5000, seed=8, raw=False)
    many = sedan[1].replace(**fields)
    fast = rd.evaluate(vehicle, many, "90 km/h", "0.3 g", metrics=STEADY_STATE_METRICS)
    assert isinstance(metrics._bulk("linear", NAMES).engine(5000), native.CompiledFunction)
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "0")
    slow = rd.evaluate(vehicle, many, "90 km/h", "0.3 g", metrics=STEADY_STATE_METRICS)
    assert fast.keys() == slow.keys()
    for name in fast:
        np.testing.assert_array_equal(fast[name], slow[name], err_msg=name)
    assert 0 < fast["roll_stable"].sum() < 5000 and 0 < fast["understeering"].sum() < 5000
    # and one design equals its single-car evaluation (the casadi Function)
    k = int(np.flatnonzero(fast["roll_stable"] > 0)[0])
    one = rd.evaluate(vehicle, sedan[1].replace(**{n: float(v[k]) for n, v in fields.items()}), "90 km/h", "0.3 g")
    for name in STEADY_STATE_METRICS:
        if name in one:
            assert float(fast[name][k]) == pytest.approx(one[name], rel=1e-13, abs=1e-300), name


def test_broadcast_rows_and_threads_give_the_same_numbers(cache, sedan):
    vehicle, design = sedan
    bulk = native.BulkFunction(_function())
    engine = bulk.engine(1)
    kf = np.linspace(1e4, 9e4, 300)[:, None]
    hr = np.linspace(-0.05, 0.3, 250)[None, :]  # an open mesh: 75,000 designs from 550 numbers
    d = list(design_values(design))
    names = rd.Design.field_names()
    d[names.index("roll_stiffness_front")], d[names.index("roll_centre_height_rear")] = kf, hr
    rows = [vehicle_values(vehicle), d, [30.0], [2.0], []]
    one = engine.rows(*rows, threads=1)[0]
    two = engine.rows(*rows, threads=2)[0]
    np.testing.assert_array_equal(one, two)
    assert one.shape == (len(NAMES), 300, 250)
    np.testing.assert_array_equal(one, bulk.replay.rows(*rows)[0])


def test_a_workspace_is_reused_from_call_to_call(cache, sedan):
    vehicle, fields = _designs(sedan, 3000, raw=False)
    many = sedan[1].replace(**fields)
    workspace = vectorize.Workspace()
    first = rd.evaluate(vehicle, many, 25.0, metrics=["roll_gradient", "understeer_gradient"], out=workspace)
    fresh = rd.evaluate(vehicle, many, 25.0, metrics=["roll_gradient", "understeer_gradient"])
    np.testing.assert_array_equal(first["understeer_gradient"], fresh["understeer_gradient"])
    kept = first["roll_gradient"].copy()
    second = rd.evaluate(vehicle, many, 35.0, metrics=["roll_gradient", "understeer_gradient"], out=workspace)
    assert np.shares_memory(first["roll_gradient"], second["roll_gradient"])  # the same memory, rewritten
    np.testing.assert_array_equal(second["roll_gradient"], kept)  # (roll gradient does not depend on V)


def test_two_builders_at_once_leave_one_whole_library(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    paths = []
    threads = [threading.Thread(target=lambda: paths.append(native.build(_function()))) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(set(paths)) == 1 and paths[0] is not None
    assert [p.name for p in (tmp_path / "rolldesign").iterdir()] == [paths[0].name]  # no temporary left
    assert isinstance(native.CompiledFunction(_function(), paths[0]), native.CompiledFunction)


def test_a_cached_library_is_loaded_not_rebuilt(cache, monkeypatch):
    native.BulkFunction(_function()).engine(1)  # built (once per module)
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "auto")
    monkeypatch.setattr(native, "build", lambda *a: pytest.fail("built again"))
    assert isinstance(native.BulkFunction(_function()).engine(1), native.CompiledFunction)


def test_small_jobs_do_not_wait_for_a_build(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "auto")
    bulk = native.BulkFunction(_function())
    assert not bulk.should_build(1000) and bulk.should_build(10**9)
    assert bulk.engine(1000) is bulk.replay
    assert not (tmp_path / "rolldesign").exists()
    # the replay time spent counts: once it reaches the build time, the next call builds
    bulk._spent = bulk.build_seconds
    assert isinstance(bulk.engine(1000), native.CompiledFunction)


def test_rolldesign_compile_0_forces_the_replay(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "0")
    bulk = native.BulkFunction(_function())
    assert bulk.engine(10**9) is bulk.replay
    assert not (tmp_path / "rolldesign").exists()


def _falls_back_to_the_replay(monkeypatch, capsys, sedan) -> str:
    """Bulk rows with the compiler set up by the caller equal the replay's; what was written to stderr."""
    monkeypatch.setattr(native, "_NOTED", set())
    bulk = native.BulkFunction(_function())
    vehicle, fields = _designs(sedan, 100)
    out = bulk.rows(*_rows(vehicle, fields))[0]
    np.testing.assert_array_equal(out, bulk.replay.rows(*_rows(vehicle, fields))[0])
    return capsys.readouterr().err


def test_no_compiler_falls_back_with_one_line(tmp_path, monkeypatch, capsys, sedan):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "1")
    monkeypatch.setenv("CC", "false")  # answers nothing to --version
    err = _falls_back_to_the_replay(monkeypatch, capsys, sedan)
    assert err.count("\n") == 1 and "no C compiler (false)" in err and "numpy replay" in err


def test_a_failing_compiler_falls_back_with_one_line(tmp_path, monkeypatch, capsys, sedan):
    fake = tmp_path / "fakecc"
    fake.write_text(
        '#!/bin/sh\nif [ "$1" = --version ]; then echo fakecc 1.0; exit 0; fi\necho "fakecc: error: no"; exit 1\n'
    )
    fake.chmod(0o755)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "1")
    monkeypatch.setenv("CC", str(fake))
    err = _falls_back_to_the_replay(monkeypatch, capsys, sedan)
    assert err.count("\n") == 1 and "failed (fakecc: error: no)" in err
    assert list((tmp_path / "cache" / "rolldesign").iterdir()) == []  # nothing half-built left


def test_a_bad_setting_is_a_one_line_input_error(monkeypatch):
    monkeypatch.setenv("ROLLDESIGN_COMPILE", "yes")
    with pytest.raises(rd.InputError, match="ROLLDESIGN_COMPILE = 'yes': expected 0, 1 or auto"):
        native.mode()


@pytest.mark.parametrize("total", [1, 5000, 16383, 40_000, 100_000, 3 * 65536 + 17, 10**6])
def test_parts_cover_the_batch_and_share_medium_ones(total):
    parts = vectorize._parts(total, 65536, 2, 16384)
    assert parts[0].start == 0 and parts[-1].stop == total
    assert all(a.stop == b.start for a, b in zip(parts, parts[1:]))
    assert max(p.stop - p.start for p in parts) <= 65536
    if total >= 2 * 16384:
        assert len(parts) >= 2 and len(parts) % 2 == 0  # the two threads engage (issue 17)
    else:
        assert len(parts) == 1


def test_the_source_is_the_casadi_body_in_a_simd_loop():
    code = simd_source.source(_function())
    assert "#pragma omp simd" in code and "rolldesign_loop" in code
    assert "arg[" not in code.split("rd_kernel")[1] and "res[" not in code.split("rd_kernel")[1]


def test_a_body_cut_into_many_simd_loops_gives_the_same_numbers(tmp_path, monkeypatch, sedan):
    # the transient graph is cut into loops of simd_source.STAGE statements; cut the steady-state one finely
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(simd_source, "STAGE", 7)
    function = _function()
    code = simd_source.source(function)
    assert code.count("#pragma omp simd") > 20 and "t[" in code
    path = native.build(function, code)
    vehicle, fields = _designs(sedan, 1000)
    got = native.CompiledFunction(function, path).rows(*_rows(vehicle, fields))[0]
    np.testing.assert_array_equal(got, vectorize.NumpyFunction(function).rows(*_rows(vehicle, fields))[0])
