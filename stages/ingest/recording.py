"""Reading a recorded `t,theta,x` CSV, checked, with every refusal naming the file (§2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from stages.errors import InputError
from stages.vocabulary import FRAME_DT

# The columns a recording must have (others are ignored).
COLUMNS = ("t", "theta", "x")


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
