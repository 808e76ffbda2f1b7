"""`rolldesign.compute.fast_call`: a Function through its call buffer gives the ordinary call's values, bit
for bit, dense, by name with the Function's defaults, and per thread."""

from __future__ import annotations

import threading

import casadi as ca
import numpy as np
import pytest
from conftest import SEDAN

import rolldesign as rd
from rolldesign.compute.fast_call import FastFunction
from rolldesign.model import evaluation
from rolldesign.model.symbols import design_values, vehicle_values


def test_the_buffered_call_equals_the_ordinary_call_bit_for_bit():
    vehicle, design = rd.load(SEDAN)
    names = evaluation._needed("linear", tuple(rd.METRICS))
    function = evaluation._evaluation("linear", names)
    fast = evaluation._one_car("linear", names)
    rng = np.random.default_rng(3)
    for _ in range(20):
        d = design.replace(roll_stiffness_front=rng.uniform(2e4, 9e4), roll_steer_rear=rng.uniform(-0.1, 0.1))
        rows = (vehicle_values(vehicle), design_values(d), [])
        speed = rng.uniform(10, 50)
        ours = fast(rows[0], rows[1], speed, 0.0, rows[2])
        theirs = [np.asarray(x) for x in function(rows[0], rows[1], speed, 0.0, rows[2])]
        for a, b in zip(ours, theirs):
            assert a.shape == b.shape
            np.testing.assert_array_equal(a, b)


def test_a_sparse_output_comes_back_dense_and_shaped():
    x = ca.SX.sym("x", 3)
    jacobian = ca.Function("j", [x], [ca.jacobian(ca.vertcat(x[0] * x[1], x[2] ** 2), x)])
    assert not jacobian.sparsity_out(0).is_dense()
    (value,) = FastFunction(jacobian)([2.0, 3.0, 5.0])
    np.testing.assert_array_equal(value, [[3.0, 2.0, 0.0], [0.0, 0.0, 10.0]])


def test_named_inputs_take_the_function_defaults_and_unknown_names_fail():
    x, p = ca.SX.sym("x"), ca.SX.sym("p")
    solver = ca.nlpsol("s", "sqpmethod", {"x": x, "p": p, "f": (x - p) ** 2}, _quiet_sqp())
    fast = FastFunction(solver)
    out = fast.named(x0=0.0, p=1.5)  # lbx, ubx: -inf, inf by default
    assert out["x"].item() == pytest.approx(1.5, abs=1e-12)
    assert fast.stats()["success"]
    with pytest.raises(KeyError, match="no input 'lbz'"):
        fast.named(lbz=0.0)


def test_each_thread_has_its_own_buffer():
    x = ca.SX.sym("x")
    fast = FastFunction(ca.Function("f", [x], [ca.sin(x) * x]))
    values = np.linspace(0, 3, 2000)
    wrong = []

    def work(offset: float) -> None:
        for v in values + offset:
            if fast(v)[0].item() != np.sin(v) * v:
                wrong.append(v)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert wrong == []


def _quiet_sqp() -> dict:
    return {
        "print_time": False,
        "print_header": False,
        "print_iteration": False,
        "print_status": False,
        "qpsol": "qrqp",
        "qpsol_options": {"print_iter": False, "print_header": False, "print_info": False},
    }
