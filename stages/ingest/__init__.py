"""Stage `ingest`: read a recorded demonstration, estimate velocities, segment the swing-up.

A demonstration is a CSV with header `t,theta,x` (s, rad with 0 upright and -pi hanging, m)
sampled at 60 Hz, positions only, as the vision system records them (§2). Velocities and the
hand acceleration are estimated with smoothing splines (penalty from the `smoothing` config);
the swing-up ends where the demonstration enters the capture region (§5).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.interpolate import make_smoothing_spline

from stages.task import in_capture_region
from stages.vocabulary import FRAME_DT, BalanceData, Demonstration, InputError

COLUMNS = ("t", "theta", "x")
MIN_SWING_S = 0.3


def read_recording(path: Path | str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read and check a `t,theta,x` CSV; raise InputError naming the file and the problem."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8-sig")  # a spreadsheet's byte-order mark is fine
    except OSError as error:
        raise InputError(f"{path}: cannot read ({error.strerror})") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file (binary content)") from None
    if "\x00" in text:
        raise InputError(f"{path}: not a text CSV file (binary content)")
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        raise InputError(f"{path}: empty file, expected a header t,theta,x and 60 Hz samples")
    header = [name.strip() for name in lines[0].split(",")]
    if _numbers(header):
        raise InputError(f"{path}: no header line, expected the first line to be t,theta,x")
    missing = [name for name in COLUMNS if name not in header]
    if missing:
        raise InputError(
            f"{path}: missing column {', '.join(missing)}; expected a header with t,theta,x"
        )
    index = [header.index(name) for name in COLUMNS]
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(header):
            raise InputError(
                f"{path}: line {number} has {len(cells)} fields, expected {len(header)}"
            )
        try:
            rows.append([float(cells[i]) for i in index])
        except ValueError:
            raise InputError(
                f"{path}: line {number}: expected numbers, got {line.strip()!r}"
            ) from None
    data = np.array(rows, dtype=float).reshape(-1, 3)
    if len(data) < 30:
        raise InputError(f"{path}: {len(data)} samples, expected at least 30 (0.5 s at 60 Hz)")
    if not np.all(np.isfinite(data)):
        row = int(np.argwhere(~np.isfinite(data))[0, 0]) + 2
        raise InputError(f"{path}: line {row}: NaN or infinite value, expected finite numbers")
    t, theta, x = data.T
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.argmax(steps <= 0)) + 3
        raise InputError(f"{path}: line {row}: time not increasing, expected increasing t")
    dt = float(np.median(steps))
    if np.max(np.abs(steps - dt)) > 0.05 * dt:
        raise InputError(f"{path}: irregular sampling, expected a uniform time step")
    if abs(dt - FRAME_DT) > 0.02 * FRAME_DT:
        raise InputError(f"{path}: sampled at {1 / dt:.1f} Hz, expected 60 Hz")
    if np.max(np.abs(theta)) > 4 * np.pi:
        raise InputError(
            f"{path}: theta reaches {np.max(np.abs(theta)):.0f}, expected radians (degrees?)"
        )
    if np.max(np.abs(x)) > 5.0:
        raise InputError(f"{path}: x reaches {np.max(np.abs(x)):.1f}, expected metres")
    return t - t[0], theta, x


def _numbers(cells: list[str]) -> bool:
    """Whether every cell of a CSV line parses as a number."""
    try:
        for cell in cells:
            float(cell)
    except ValueError:
        return False
    return True


def smooth(
    t: np.ndarray,
    theta: np.ndarray,
    x: np.ndarray,
    at: np.ndarray | None = None,
    lam: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """States (theta, theta_dot, x, x_dot) and hand acceleration from noisy positions.

    Smoothing splines (scipy), evaluated at `at` (default: the sample times). `lam` is the
    smoothing penalty, the same for both signals; None chooses it per signal by generalised
    cross-validation.
    """
    at = t if at is None else at
    theta_spline = make_smoothing_spline(t, theta, lam=lam)
    x_spline = make_smoothing_spline(t, x, lam=lam)
    states = np.stack(
        [theta_spline(at), theta_spline.derivative()(at), x_spline(at), x_spline.derivative()(at)],
        axis=1,
    )
    return states, x_spline.derivative(2)(at)


def froude_rescaled(t: np.ndarray, theta: np.ndarray, x: np.ndarray, length_ratio: float,
                    lam: float | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times, states and hand accelerations of a swing-up moved to a pendulum `length_ratio`
    times as long (§7: a demonstration with another pendulum), sampled at 60 Hz.

    Froude scaling keeps Eq. 1's dynamics, theta_ddot = (g sin theta + x_ddot cos theta) / l,
    unchanged for l -> r l: time stretches by sqrt(r), hand positions by r, angles stay, so
    angular velocities divide by sqrt(r), hand velocities multiply by sqrt(r) and hand
    accelerations stay. The smoothing splines (penalty `lam`) are fitted on the demonstration's
    own clock and read at the robot's frames.
    """
    stretch = float(np.sqrt(length_ratio))
    frames = int(np.floor(t[-1] * stretch / FRAME_DT + 1e-9)) + 1
    robot_t = np.arange(frames) * FRAME_DT
    states, accel = smooth(t, theta, x, at=robot_t / stretch, lam=lam)
    states *= [1.0, 1.0 / stretch, length_ratio, stretch]
    return robot_t, states, accel


def ingest_demonstration(
    path: Path | str, capture_angle: float, capture_velocity: float, lam: float | None = 1e-5,
    length_ratio: float = 1.0,
) -> Demonstration:
    """Stage `ingest`: the demonstration with estimated states and its swing-up segment.

    With `length_ratio` other than 1 the swing-up is Froude-rescaled to a pendulum that many
    times as long (`froude_rescaled`) before it is segmented.
    """
    t, theta, x = read_recording(path)
    if abs(theta[0] + np.pi) > 0.6:
        raise InputError(
            f"{path}: starts at theta = {theta[0]:.2f} rad, expected hanging at -pi "
            "(theta = 0 upright)"
        )
    if length_ratio == 1.0:
        states, accel = smooth(t, theta, x, lam=lam)
    else:
        t, states, accel = froude_rescaled(t, theta, x, length_ratio, lam)
    # The robot's hand starts at the centre of its workspace: positions relative to the start.
    states[:, 2] -= states[0, 2]
    captured = np.flatnonzero(in_capture_region(states, capture_angle, capture_velocity))
    if captured.size == 0:
        raise InputError(
            f"{path}: never enters the capture region (within {capture_angle} rad of upright, "
            f"|theta_dot| < {capture_velocity} rad/s): not a swing-up"
        )
    transition = int(captured[0])
    if t[transition] < MIN_SWING_S:
        raise InputError(
            f"{path}: swing-up of {t[transition]:.2f} s, expected at least {MIN_SWING_S} s"
        )
    return Demonstration(source=str(path), t=t, states=states, accel=accel,
                         transition=transition)


def ingest_balancing(path: Path | str, lam: float | None) -> BalanceData:
    """Balancing data (§5): estimated states and hand accelerations near upright.

    A one-step regression on smoothed data suffers from errors in its inputs: with the
    per-signal cross-validated smoothing the Eq. 3 fit is biased badly, so balancing data are
    smoothed with one explicit penalty `lam` for both signals (a human's balancing hand
    moves below about 3 Hz, which that penalty keeps).
    """
    t, theta, x = read_recording(path)
    if np.max(np.abs(theta)) > 1.0:
        raise InputError(
            f"{path}: theta reaches {np.max(np.abs(theta)):.2f}, expected balancing data in "
            "radians near upright (|theta| < 1; degrees?)"
        )
    states, accel = smooth(t, theta, x, lam=lam)
    return BalanceData(source=str(path), states=states, accel=accel)
