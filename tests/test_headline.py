"""The paper's headline statements, on seeds no setting was tuned on, with a margin (§6).

Asserted as the paper states them, not as one machine's trial numbers: imitation does not get
the pendulum halfway up; the parametric model swings the one-pump demonstration up by trial
2; the nonparametric one, with the c search, more slowly, within the 8 trials; on the drag
robot the two-pump demonstration stalls with pure model-based learning and the Δθ search
rescues it by trial 5. The margins, measured on the 30 seeds 300-329 (docs/models.md, "The
transition target"): imitation's highest point 0.47 at most; parametric one-pump on trial 2 on
23 of 30, by trial 3 on all; nonparametric one-pump by trial 8 on 29 of 30 (by trial 5 on 23);
drag two-pump no success and a stall on all 30 without adjustment, trial 4 on all with Δθ.
`make test` runs the one-job-per-model part again as on another CPU (`-m numerics`,
tests/other_cpu.py).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from joblib import Parallel, delayed

from pipeline.config import compose
from pipeline.steps.loop import run_trials

SEEDS = (300, 301, 302)  # outside the seeds 100-129 that the settings were chosen on
ONE_PUMP = ("model=parametric", "demo=one_pump", "adjust=delta_theta")
DRAG = ("robot=drag", "demo=two_pump", "model=parametric", "trials.max=5")
CASES = {
    "one_pump": ONE_PUMP,
    "nonparametric_one_pump": ("model=nonparametric", "demo=one_pump", "adjust=c"),
    "drag_none": (*DRAG, "adjust=none"),
    "drag_delta_theta": (*DRAG, "adjust=delta_theta"),
}

pytestmark = pytest.mark.slow


def _job(overrides: tuple[str, ...], seed: int) -> dict:
    """summary.json of one job (tracking off; it changes no number) in a scratch folder."""
    with tempfile.TemporaryDirectory() as folder:
        return run_trials(compose([*overrides, f"seed={seed}", "tracking=off"]), Path(folder))


def _jobs(cases: dict[str, tuple[str, ...]], seeds: tuple[int, ...]) -> dict[tuple, dict]:
    """Every case on every seed, two processes at a time (the machine's two cores)."""
    keys = [(name, seed) for name in cases for seed in seeds]
    summaries = Parallel(n_jobs=2)(delayed(_job)(cases[name], seed) for name, seed in keys)
    return dict(zip(keys, summaries, strict=True))


@pytest.fixture(scope="module")
def jobs() -> dict[tuple, dict]:
    """The headline configurations on SEEDS."""
    return _jobs(CASES, SEEDS)


def test_imitation_does_not_get_halfway_up(jobs):
    """§6: imitating the demonstration's hand motion fails, below half the height."""
    heights = {key: s["trials"][0]["max_height"] for key, s in jobs.items()}
    assert all(s["trials"][0]["kind"] == "imitation" for s in jobs.values())
    assert all(height < 0.5 for height in heights.values()), heights


def test_parametric_one_pump_succeeds_by_trial_2(jobs):
    """§6.1: with the learned Eq. 1 model the first planned trial swings up and balances."""
    found = {seed: jobs["one_pump", seed]["trials_to_success"] for seed in SEEDS}
    assert all(k is not None and k <= 2 for k in found.values()), found


def test_nonparametric_one_pump_succeeds_within_the_trials(jobs):
    """§6.1, Figure 6: the nonparametric model needs more trials than Eq. 1, within the 8."""
    found = {seed: jobs["nonparametric_one_pump", seed]["trials_to_success"] for seed in SEEDS}
    assert all(k is not None and k <= 8 for k in found.values()), found


def test_drag_two_pump_stalls_without_adjustment(jobs):
    """§6.2: on the drag robot pure model-based learning stalls: no success, a stall found."""
    for seed in SEEDS:
        summary = jobs["drag_none", seed]
        assert summary["trials_to_success"] is None, (seed, summary["trials"])
        assert any(t["stalled"] for t in summary["trials"]), (seed, summary["trials"])


def test_delta_theta_rescues_the_drag_stall_by_trial_5(jobs):
    """§6.2: shifting the final angle (Δθ) after the stall succeeds by trial 5."""
    for seed in SEEDS:
        summary = jobs["drag_delta_theta", seed]
        k = summary["trials_to_success"]
        assert k is not None and k <= 5, (seed, summary["trials"])
        assert any(t["delta_theta"] != 0.0 for t in summary["trials"][:k]), summary["trials"]


@pytest.mark.numerics
@pytest.mark.parametrize(("model", "by_trial"), [("parametric", 2), ("nonparametric", 8)])
def test_one_job_per_model_keeps_the_papers_statements(model, by_trial):
    """One-pump, first unseen seed: imitation below halfway, then success (Eq. 1 by trial 2,
    §6.1; the nonparametric model more slowly, Figure 6, within the default 8 trials)."""
    summary = _job((f"model={model}", "demo=one_pump", "adjust=c"), SEEDS[0])
    assert summary["trials"][0]["max_height"] < 0.5
    k = summary["trials_to_success"]
    assert k is not None and k <= by_trial, summary["trials"]
