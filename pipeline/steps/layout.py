"""Where a job's files live, the random streams of its seed, and the training database file."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config
from stages.vocabulary import LearnerState

DEMO_SEED, TRIAL_SEED = 1, 2  # streams of the seed: demonstrator noise, trial vision noise
# A video demonstration's record (its path, frame rate, scale) and marker pixels per frame
# (`pipeline.video_demo`), for the Rerun recording.
VIDEO_JSON, VIDEO_TRACKS = "demo/video.json", "demo/video_tracks.npz"


def rng_for(config: Config, stream: int, index: int = 0) -> np.random.Generator:
    """A random generator determined by the config's seed, a stream and an index."""
    return np.random.default_rng([config.seed, stream, index])


def video_of(job: Path) -> tuple[dict, dict[str, np.ndarray]] | None:
    """A job's video record and marker tracks, None if its demonstration is no video's."""
    record = Path(job) / VIDEO_JSON
    if not record.exists():
        return None
    return io.read_json(record), io.read_npz(Path(job) / VIDEO_TRACKS)


def trial_dir(job: Path, k: int) -> Path:
    """Folder of trial k (0 holds the state before trial 1)."""
    return Path(job) / "trials" / str(k)


def trials_that_ran(job: Path, trials: list[int]) -> list[int]:
    """The trials of the list that ran, in order: their evaluation is there and no skip marker
    (DVC's unrolled trials after a success leave one), and so is their record."""
    ran = []
    for k in sorted(set(trials)):
        folder = trial_dir(job, k)
        verdict = folder / "evaluation.json"
        if verdict.exists() and (folder / "record.npz").exists() \
                and not io.read_json(verdict).get("skipped", False):
            ran.append(k)
    return ran


def learner_before(job: Path, k: int) -> LearnerState:
    """The learner state after trial k-1."""
    return io.load_learner(trial_dir(job, k - 1) / "learner.json")


def write_database(path: Path, rows: np.ndarray, hand_from: str,
                   hand_residuals: Sequence[float] = (np.nan, np.nan)) -> None:
    """The training database: the rows, what their u is (`model.hand_from`; auto until the
    first trial decides) and the Eq. 1 residuals (commands, encoders) auto decided on."""
    io.write_npz(path, rows=rows, hand_from=hand_from, hand_residuals=np.asarray(hand_residuals,
                                                                               dtype=float))
