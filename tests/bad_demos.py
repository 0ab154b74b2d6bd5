"""Malformed demonstration files, shared by the ingestion and the bad-input tests.

Each builder takes a clean recording (t, theta, x) and returns named file contents, each broken
in one way; `MENTIONS` holds a word the one-line error for each must contain (lower case).
"""

from __future__ import annotations

import numpy as np

from stages.vocabulary import FRAME_DT


def rows(t, theta, x) -> list[str]:
    """The documented CSV lines: header t,theta,x, then one sample a line."""
    return ["t,theta,x"] + [f"{a:.6f},{b:.6f},{c:.6f}" for a, b, c in zip(t, theta, x,
                                                                        strict=True)]


def text(lines: list[str]) -> bytes:
    """File contents of CSV lines."""
    return ("\n".join(lines) + "\n").encode()


def malformed_recordings(t, theta, x) -> dict[str, bytes]:
    """The format problems any recording can have (swing-up or balancing)."""
    good = rows(t, theta, x)
    nan = list(good)
    nan[40] = f"{t[39]:.6f},nan,{x[39]:.6f}"
    inf = list(good)
    inf[45] = f"{t[44]:.6f},{theta[44]:.6f},inf"
    back = t.copy()
    back[50], back[51] = back[51], back[50]
    jitter = t.copy()
    jitter[60:] += 0.3 * FRAME_DT
    return {
        "empty": b"",
        "binary": b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe\x00\x01",
        "missing_column": text(["t,theta"] + [f"{a:.6f},{b:.6f}" for a, b in zip(t, theta,
                                                                                strict=True)]),
        "wrong_header": text(["time,angle,position"] + good[1:]),
        "no_header": text(good[1:]),
        "nan": text(nan),
        "inf": text(inf),
        "non_increasing_time": text(rows(back, theta, x)),
        "irregular_time": text(rows(jitter, theta, x)),
        "100_hz": text(rows(np.arange(t.size) * 0.01, theta, x)),
        "degrees": text(rows(t, np.degrees(theta), x)),
        "millimetres": text(rows(t, theta, 1000.0 * x)),
        "too_short": text(good[:21]),
    }


def malformed_swing_ups(t, theta, x) -> dict[str, bytes]:
    """Swing-up recordings broken in format or in content."""
    hanging_t = np.arange(180) * FRAME_DT
    before_upright = int(round(0.6 / FRAME_DT))  # the one-pump demonstration is up at 0.8 s
    return {
        **malformed_recordings(t, theta, x),
        "never_upright": text(rows(hanging_t, -np.pi + 0.3 * np.sin(4.0 * hanging_t),
                                   0.05 * np.sin(4.0 * hanging_t))),
        "truncated_swing": text(rows(t, theta, x)[: before_upright + 1]),
        "not_hanging_at_start": text(rows(t, theta + np.pi, x)),
    }


def malformed_balancing(t, theta, x) -> dict[str, bytes]:
    """Balancing recordings broken in format or in content."""
    return {
        **malformed_recordings(t, theta, x),
        "not_near_upright": text(rows(t, theta - np.pi, x)),
    }


RECORDING_CASES = ("empty", "binary", "missing_column", "wrong_header", "no_header", "nan", "inf",
                   "non_increasing_time", "irregular_time", "100_hz", "degrees", "millimetres",
                   "too_short")
SWING_UP_CASES = (*RECORDING_CASES, "never_upright", "truncated_swing", "not_hanging_at_start")
BALANCING_CASES = (*RECORDING_CASES, "not_near_upright")

# A word of the problem each message must mention (case-insensitive).
MENTIONS = {
    "empty": "empty", "binary": "binary", "missing_column": "missing column x",
    "wrong_header": "missing column t, theta, x", "no_header": "no header", "nan": "nan",
    "inf": "infinite", "non_increasing_time": "increasing", "irregular_time": "irregular",
    "100_hz": "60 hz", "degrees": "degrees", "millimetres": "metres", "too_short": "samples",
    "never_upright": "capture region", "truncated_swing": "capture region",
    "not_hanging_at_start": "hanging", "not_near_upright": "near upright",
}
