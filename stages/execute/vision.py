"""When the delayed camera's image of each frame was taken, in physics steps."""

from __future__ import annotations


def vision_timing(delay_steps: int, substeps: int) -> tuple[int, int]:
    """When the camera's image of frame k was taken: (frames before k, physics step in it).

    Vision at frame k sees the state `delay_steps` physics steps before it, after step
    substeps * k - delay_steps: step `seen_after` (1 to substeps) of frame k - `frames_back`
    (before the trial, the robot at rest where it starts). Only that step of each frame is
    recorded.
    """
    seen_after = -delay_steps % substeps or substeps
    return (delay_steps + seen_after) // substeps, seen_after
