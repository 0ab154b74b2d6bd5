"""A trial that does not run: whether it runs, and the files that stand in for its outputs.

dvc.yaml unrolls a fixed number of trials, and every stage must write its declared outputs;
a trial after the success (or beyond `trials.max`) writes markers instead, and takes the
learner's state from the trial before. Standard library only: deciding, and writing the
markers, costs a DVC stage next to a bare interpreter.
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Iterable
from pathlib import Path

from pipeline import atomic
from pipeline.steps import layout
from pipeline.steps.sequence import Step

MARKER = {"skipped": True}
# What `np.savez(file, skipped=True)` writes into its archive: a 0-d bool array (.npy format
# 1.0, header padded to 64 bytes), so that a marker `.npz` is what numpy would write.
_NPY_HEADER = "{'descr': '|b1', 'fortran_order': False, 'shape': (), }"
SKIPPED_NPY = (b"\x93NUMPY\x01\x00" + (118).to_bytes(2, "little")
               + _NPY_HEADER.ljust(117).encode() + b"\n" + b"\x01")


def learner_succeeded(job: Path, k: int) -> bool:
    """Whether the learner state after trial k says a trial succeeded."""
    return bool(json.loads((Path(job) / layout.learner(k)).read_text())["succeeded"])


def trial_runs(job: Path, k: int, trials_max: int) -> bool:
    """Trial k runs unless an earlier trial succeeded or k is beyond trials.max."""
    return k <= trials_max and not learner_succeeded(job, k - 1)


def is_marker(path: Path) -> bool:
    """Whether a trial's evaluation.json is a skip marker."""
    return bool(json.loads(Path(path).read_text()).get("skipped", False))


def trials_that_ran(job: Path, trials: Iterable[int]) -> list[int]:
    """The trials of the list that ran, in order: their evaluation is there and no skip marker,
    and so is their record."""
    job = Path(job)
    return [k for k in sorted(set(trials))
            if (job / layout.evaluation(k)).exists() and (job / layout.record(k)).exists()
            and not is_marker(job / layout.evaluation(k))]


def marker_bytes(path: str) -> bytes:
    """A skip marker in the format of its file: `{"skipped": true}` as `pipeline.io` writes
    JSON, or an `.npz` of one array `skipped` as numpy writes it."""
    if not path.endswith(".npz"):
        return (json.dumps(MARKER, indent=2) + "\n").encode()
    sink = io.BytesIO()
    with zipfile.ZipFile(sink, mode="w", compression=zipfile.ZIP_STORED,
                         allowZip64=True) as archive:
        with archive.open("skipped.npy", "w", force_zip64=True) as member:
            member.write(SKIPPED_NPY)
    return sink.getvalue()


def stand_in(job: Path, step: Step, k: int) -> None:
    """Write the outputs of a trial step for trial k, which does not run: the learner's state
    (`step.carries`) copied from trial k-1, a marker for the others."""
    job = Path(job)
    carried = {carry(k): carry(k - 1) for carry in step.carries}
    for path in step.writes(k):
        data = (job / carried[path]).read_bytes() if path in carried else marker_bytes(path)
        atomic.write_bytes(job / path, data)
