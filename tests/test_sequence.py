"""The step sequence: one definition for the in-process loop and DVC's unrolled trials."""

from __future__ import annotations

import shutil

from pipeline import io
from pipeline.steps.layout import trial_dir, trials_that_ran
from pipeline.steps.sequence import STEPS, TRIAL_STEPS, run_trial_step, trial_needed
from pipeline.steps.summary import summarize


def test_the_trial_steps_are_the_papers_order():
    assert list(STEPS) == ["demonstrate", "ingest", "fit", "plan", "execute", "evaluate"]


def test_a_trial_after_success_stands_in_for_its_outputs(job, config, tmp_path):
    """DVC's trial stages after the success write skip markers and carry the learner's state,
    and the summary is the in-process loop's."""
    folder, summary = job
    k = summary["trials_to_success"] + 1
    copy = tmp_path / "job"
    shutil.copytree(folder, copy)
    assert not trial_needed(config, copy, k)
    for step in TRIAL_STEPS:
        run_trial_step(config, copy, step, k)
    done = trial_dir(copy, k)
    assert io.read_json(done / "evaluation.json") == {"skipped": True}
    assert io.read_npz(done / "record.npz")["skipped"]
    for carried in ("learner.json", "database.npz"):
        assert (done / carried).read_bytes() == (trial_dir(copy, k - 1) / carried).read_bytes()
    assert trials_that_ran(copy, list(range(1, k + 1))) == list(range(1, k))
    assert summarize(config, copy, k)["trials"] == summary["trials"]
