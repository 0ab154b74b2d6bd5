"""How a trial is named where people look at it: MLflow run names and Rerun tab names."""

from __future__ import annotations

SEPARATOR = " · "


def outcome_words(outcome: str) -> str:
    """A trial's outcome as words ('workspace_hit' becomes 'workspace hit')."""
    return str(outcome).replace("_", " ")


def trial_title(trial: dict) -> str:
    """'trial 2 · planned · success': the trial's number, kind and outcome."""
    return SEPARATOR.join([f"trial {trial['trial']}", str(trial["kind"]),
                           outcome_words(trial["outcome"])])
