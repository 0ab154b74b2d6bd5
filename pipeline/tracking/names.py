"""Display names of a job's trials, shared by the Rerun tabs and the MLflow runs."""

from __future__ import annotations


def trial_title(trial: dict) -> str:
    """A trial's name from its summary entry, e.g. 'trial 2 · planned · success'."""
    # kind and outcome are left out when absent (a trial not yet evaluated), never guessed
    words = [f"trial {trial['trial']}"]
    words += [str(trial[key]) for key in ("kind", "outcome") if trial.get(key)]
    return " · ".join(words)
