"""Stage `ingest`: the documented CSV format, the synthetic demonstration, malformed files."""

from __future__ import annotations

import numpy as np
import pytest
from bad_demos import MENTIONS, SWING_UP_CASES, malformed_swing_ups

from stages.errors import InputError
from stages.ingest.demonstration import ingest_demonstration
from stages.task import in_capture_region
from stages.vocabulary import FRAME_DT

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

CAPTURE_ANGLE, CAPTURE_VELOCITY = 0.5, 3.0


def test_documented_csv_round_trips(tmp_path, clean_recording, csv_writer):
    rec = clean_recording
    # A clock that does not start at 0 and a hand that does not start at 0.
    path = csv_writer(tmp_path / "demo.csv", rec.t + 12.5, rec.theta, rec.x + 0.1)
    assert path.read_text().splitlines()[0] == "t,theta,x"
    demo = ingest_demonstration(path, CAPTURE_ANGLE, CAPTURE_VELOCITY)
    assert demo.source == str(path)
    np.testing.assert_allclose(demo.t, rec.t, atol=1e-8)
    assert demo.states.shape == (rec.t.size, 4) and demo.accel.shape == (rec.t.size,)
    np.testing.assert_allclose(demo.states[:, 0], rec.theta, atol=0.01)
    np.testing.assert_allclose(demo.states[:, 2], rec.x - rec.x[0], atol=0.01)
    assert demo.states[0, 2] == 0.0  # positions relative to the start of the hand
    # The swing-up segment ends at the first frame in the capture region.
    assert in_capture_region(demo.states[demo.transition], CAPTURE_ANGLE, CAPTURE_VELOCITY)
    assert not np.any(in_capture_region(demo.swing_states[:-1], CAPTURE_ANGLE,
                                         CAPTURE_VELOCITY))
    assert demo.swing_accel.shape == (demo.transition,)


def test_synthetic_demo_transition_is_in_the_capture_region(demo, one_pump_solution):
    assert in_capture_region(demo.states[demo.transition], CAPTURE_ANGLE, CAPTURE_VELOCITY)
    # ... and it is where the human's pendulum really entered it (within two frames).
    assert demo.t[demo.transition] == pytest.approx(one_pump_solution.t[-1], abs=2 * FRAME_DT)
    np.testing.assert_allclose(np.diff(demo.t), FRAME_DT, atol=1e-6)  # 6-decimal CSV


def test_synthetic_demo_velocities_are_close_to_the_truth(demo, one_pump_solution):
    n = demo.transition
    truth = one_pump_solution.sol(np.minimum(demo.t[: n + 1], one_pump_solution.t[-1])).T
    error = demo.states[: n + 1] - truth
    rms = np.sqrt(np.mean(error**2, axis=0))
    peak = np.max(np.abs(truth), axis=0)
    assert rms[0] < 0.02  # rad; the vision noise is 0.01 rad
    assert rms[2] < 0.01  # m
    assert rms[1] < 0.05 * peak[1]  # theta_dot, peak about 10 rad/s
    assert rms[3] < 0.05 * peak[3]  # x_dot, peak about 1.5 m/s


# --- malformed files: each an InputError naming the file, on one line ---------------------


@pytest.mark.parametrize("case", SWING_UP_CASES)
def test_malformed_file_raises_one_line_input_error(case, tmp_path, clean_recording):
    path = tmp_path / f"{case}.csv"
    rec = clean_recording
    path.write_bytes(malformed_swing_ups(rec.t, rec.theta, rec.x)[case])
    with pytest.raises(InputError) as caught:
        ingest_demonstration(path, CAPTURE_ANGLE, CAPTURE_VELOCITY)
    message = str(caught.value)
    assert str(path) in message
    assert "\n" not in message and "\r" not in message
    assert MENTIONS[case] in message.lower()


def test_missing_file_raises_input_error(tmp_path):
    path = tmp_path / "nosuch.csv"
    with pytest.raises(InputError, match="nosuch.csv"):
        ingest_demonstration(path, CAPTURE_ANGLE, CAPTURE_VELOCITY)
