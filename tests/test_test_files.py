"""Measured test files (docs/calibration.md "Test files"): metadata, units to SI, DataFrames, the writer's
round trip, and one-line errors naming file, line and column."""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

import rolldesign as rd
from rolldesign.car.test_file_writer import write_test

STEP = """# test: step_steer
# speed: 80 km/h
# steering_ratio: 16
# name: step 80
# driver: A. Test
time [s],steering_wheel_angle [deg],yaw_rate [deg/s],lateral_acceleration [g],roll_angle [deg]
"""


def _step_rows(n=12, sign=1.0):
    rows = []
    for k in range(n):
        steer = sign * min(k, 5) * 8.0
        rows.append(f"{k * 0.01:.2f},{steer:g},{sign * 0.3 * k:g},{sign * 0.01 * k:g},{sign * 0.05 * k:g}")
    return "\n".join(rows) + "\n"


def _write(tmp_path, text, name="test.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_step_file_reads_in_si_with_its_metadata(tmp_path):
    path = _write(tmp_path, STEP + _step_rows())
    test = rd.read_test(path)
    assert test.kind == "step_steer" and test.name == "step 80" and len(test) == 12
    assert test.speed == pytest.approx(80 / 3.6, rel=1e-12)
    assert test.steering_ratio == 16.0 and dict(test.notes) == {"driver": "A. Test"}
    assert test.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    # 40 deg at the steering wheel, ratio 16: 2.5 deg at the road wheels
    assert test.channels["steer_angle"][-1] == pytest.approx(math.radians(40 / 16), rel=1e-12)
    assert test.channels["steering_wheel_angle"][-1] == pytest.approx(math.radians(40), rel=1e-12)
    assert test.channels["yaw_rate"][2] == pytest.approx(math.radians(0.6), rel=1e-12)
    assert test.channels["lateral_acceleration"][3] == pytest.approx(0.03 * 9.80665, rel=1e-12)
    with pytest.raises(ValueError):
        test.channels["yaw_rate"][0] = 1.0  # read-only


def test_a_dataframe_reads_like_the_file(tmp_path):
    pandas = pytest.importorskip("pandas")
    path = _write(tmp_path, STEP + _step_rows())
    frame = pandas.read_csv(path, comment="#")
    from_frame = rd.read_test(frame, test="step_steer", speed="80 km/h", steering_ratio=16)
    from_file = rd.read_test(path)
    assert from_frame.source == "<DataFrame>" and from_frame.kind == "step_steer"
    for name, values in from_file.channels.items():
        np.testing.assert_allclose(from_frame.channels[name], values, rtol=1e-12)


def test_the_writer_round_trips_every_kind(tmp_path):
    channels = {
        "frequency": 2 * np.pi * np.array([0.2, 0.5, 1.0, 2.0]),
        "yaw_rate_gain": np.array([4.0, 4.2, 4.5, 3.0]),
        "yaw_rate_phase": np.radians([-3.0, -8.0, -20.0, -45.0]),
    }
    path = write_test(tmp_path / "f.csv", "frequency_response", channels, speed="100 km/h", name="sweep")
    test = rd.read_test(path)
    assert path.read_text().splitlines()[3] == "frequency [Hz],yaw_rate_gain [1/s],yaw_rate_phase [deg]"
    assert test.speed == pytest.approx(100 / 3.6) and test.name == "sweep"
    for name, values in channels.items():
        np.testing.assert_allclose(test.channels[name], values, rtol=1e-9)


def test_kc_and_steady_state_files(tmp_path):
    kc = {
        "roll_angle": np.radians([-2.0, -1.0, 0.0, 1.0, 2.0]),
        "roll_moment_front": 65e3 * np.radians([-2.0, -1.0, 0.0, 1.0, 2.0]),
        "roll_moment_rear": 35e3 * np.radians([-2.0, -1.0, 0.0, 1.0, 2.0]),
        "roll_centre_height_front": np.full(5, 0.08),
    }
    test = rd.read_test(write_test(tmp_path / "kc.csv", "kc_roll", kc))
    assert "roll_centre_height_front [mm]" in (tmp_path / "kc.csv").read_text()
    np.testing.assert_allclose(test.channels["roll_centre_height_front"], 0.08, rtol=1e-12)
    steady = "# test: steady_state\nspeed [km/h],steer_angle [deg],lateral_acceleration [m/s^2],yaw_rate [rad/s]\n"
    steady += "100,1.0,2.0,0.072\n100,2.0,4.0,0.144\n"
    test = rd.read_test(_write(tmp_path, steady))
    assert test.kind == "steady_state" and test.speed is None
    np.testing.assert_allclose(test.channels["speed"], 100 / 3.6)


H = "# test: step_steer\n# speed: 80 km/h\n"  # a step test's metadata, header on line 3
BAD = [
    ("# speed: 80 km/h\ntime [s]\n", "{p}: missing metadata 'test'"),
    ("# test: step_ster\ntime [s]\n", "{p}:1: test = 'step_ster': unknown test (did you mean 'step_steer'?)"),
    ("# test: step_steer\ntime [s]\n", "{p}: missing metadata 'speed' (a line '# speed: 80 km/h'), required"),
    ("# test: step_steer\n# speed: fast\ntime [s]\n", "{p}:2: speed = 'fast': not a number with a unit"),
    ("# test: step_steer\n# speed: 80 kg\ntime [s]\n", "{p}:2: speed = '80 kg': wrong unit"),
    (H + "time [s],yaw rate\n", "{p}:3:2: 'yaw rate': expected a header 'quantity [unit]'"),
    (H + "time [s],yawrate [deg/s]\n", "{p}:3:2: 'yawrate': not a quantity of a step_steer test (did you"),
    (H + "time [s],yaw_rate [deg]\n", "{p}:3:2: yaw_rate [deg]: unit 'deg': expected a unit convertible to 'rad/s'"),
    (H + "time [s],yaw_rate [furlong]\n", "{p}:3:2: yaw_rate [furlong]: unit 'furlong'"),
    (H + "time [s],time [s]\n", "{p}:3:2: 'time' appears twice"),
    (H + "time [s],yaw_rate [deg/s]\n0,0\n", "{p}: missing columns 'steer_angle [unit]', 'lateral_acc"),
    (H + "time [s],steering_wheel_angle [deg],yaw_rate [deg/s],lateral_acceleration [g]\n",
     "{p}: 'steering_wheel_angle' needs the metadata line"),
    ("# just a comment\ntime [s]\n", "{p}:1: '# just a comment': expected a metadata line '# key: value'"),
    ("# test: kc_roll\n", "{p}: no header row"),
]  # fmt: skip


@pytest.mark.parametrize(("text", "expected"), BAD)
def test_bad_headers_and_metadata_are_one_line_errors(tmp_path, text, expected):
    path = _write(tmp_path, text)
    with pytest.raises(rd.InputError) as error:
        rd.read_test(path)
    message = str(error.value)
    assert "\n" not in message
    assert message.startswith(expected.format(p=path)), message


def test_bad_cells_name_line_and_column(tmp_path):
    rows = _step_rows().splitlines()
    cases = [  # the data start on line 7
        (rows[:4] + ["0.04,32,x,0.04,0.2"] + rows[5:], ":11:3: 'x': expected a number"),
        (rows[:2] + ["0.02,16,nan,0.02,0.1"] + rows[3:], ":9:3: 'nan': expected a finite number"),
        (rows[:3] + ["0.03,24,0.9"] + rows[4:], ":10: 3 values, expected 5"),
        (rows[:5] + ["0.03,40,1.5,0.05,0.25"] + rows[6:], ":12:1: time does not increase"),
        (rows[:7] + ["0.075,40,2.1,0.07,0.35"] + rows[8:], ":14:1: time step 0.015 s differs from the mean"),
    ]
    for body, expected in cases:
        path = _write(tmp_path, STEP + "\n".join(body) + "\n")
        with pytest.raises(rd.InputError) as error:
            rd.read_test(path)
        assert str(error.value).startswith(f"{path}{expected}"), str(error.value)


def test_a_mirrored_file_is_refused_with_a_hint(tmp_path):
    # steer positive, yaw rate (and a_y, roll) negative throughout: a right turn, or a mirrored logger
    rows = [f"{k * 0.01:.2f},{min(k, 5) * 8.0:g},{-0.3 * k:g},{-0.01 * k:g},{-0.05 * k:g}" for k in range(12)]
    path = _write(tmp_path, STEP + "\n".join(rows) + "\n")
    with pytest.raises(rd.InputError, match="opposite signs throughout: a right turn, or signs mirrored"):
        rd.read_test(path)
    roll = np.radians([-2.0, -1.0, 0.0, 1.0, 2.0])
    kc = {"roll_angle": roll, "roll_moment_front": -65e3 * roll, "roll_moment_rear": -35e3 * roll}
    with pytest.raises(rd.InputError, match="both roll moments fall as the roll angle grows"):
        rd.read_test(write_test(tmp_path / "kc.csv", "kc_roll", kc))


def test_too_few_rows_and_a_missing_file(tmp_path):
    path = _write(tmp_path, STEP + _step_rows(5))
    with pytest.raises(rd.InputError, match=r": 5 rows of data: a step_steer test needs at least 10$"):
        rd.read_test(path)
    with pytest.raises(rd.InputError, match=r"nowhere\.csv: no such file$"):
        rd.read_test(tmp_path / "nowhere.csv")
    with pytest.raises(rd.InputError, match="expected the path of a test CSV file or a pandas DataFrame"):
        rd.read_test(3)
