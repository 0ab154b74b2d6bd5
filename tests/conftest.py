"""Shared, expensive fixtures: the composed config, the synthetic demonstration, one job.

Everything here is session-scoped and built once: the seed-0 config, the synthetic
demonstrator's recordings written to CSV the way `pipeline.steps` writes them, the ingested
one-pump demonstration, and one full `run_trials` job in a temporary folder.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from mlflow_runs import running_server

from pipeline.config import Config, compose
from pipeline.pause import PAUSE_ENV

# Only a test that starts a job to interrupt it sets the pause point, for that job alone; one
# left in the shell would hold every in-process job of the suite at its pause point.
os.environ.pop(PAUSE_ENV, None)


def write_csv(path: Path, t, theta, x) -> Path:
    """A recording in the documented format: header t,theta,x; s, rad, m."""
    rows = np.column_stack([np.asarray(v, dtype=float) for v in (t, theta, x)])
    lines = ["t,theta,x"] + [",".join(f"{v:.9f}" for v in row) for row in rows]
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="session")
def csv_writer():
    """The documented-format CSV writer (a fixture so test modules need not import conftest)."""
    return write_csv


@pytest.fixture(scope="session")
def config() -> Config:
    """The default experiment, seed 0 (tracking off: it does not change any number)."""
    return compose(["seed=0", "tracking=off"])


@pytest.fixture(scope="session")
def capture(config) -> tuple[float, float]:
    """The configured capture region (conf/config.yaml `capture`): angle, angular velocity."""
    from pipeline.settings.task import capture as capture_region

    return capture_region(config)


@pytest.fixture(scope="session")
def demo_files(config, tmp_path_factory) -> tuple[Path, Path]:
    """The synthetic demonstrator's swing-up and balancing recordings, as the pipeline writes."""
    from pipeline.steps.demonstrate import demonstrate

    return demonstrate(config, tmp_path_factory.mktemp("demo"))


@pytest.fixture(scope="session")
def demo(config, demo_files, tmp_path_factory):
    """The synthetic one-pump demonstration ingested as the pipeline ingests it."""
    from pipeline import io
    from pipeline.steps.ingest import ingest

    folder = demo_files[0].parent.parent  # the job folder the demonstration files are in
    ingest(config, folder)
    return io.load_demonstration(folder / "ingest" / "demonstration.npz")


@pytest.fixture(scope="session")
def one_pump_solution(config, capture):
    """The demonstrator's noise-free one-pump swing-up (the truth behind the recording)."""
    from stages.ingest.demonstrator import design_swing_up

    human = config.demo.demonstrator
    return design_swing_up(1, human.length_m, human.hand_range_m, capture)


@pytest.fixture(scope="session")
def clean_recording(config, capture):
    """A noise-free recorded one-pump demonstration (swing-up then balancing)."""
    from stages.ingest.demonstrator import demonstrate_swing_up

    human = config.demo.demonstrator
    return demonstrate_swing_up(1, human.length_m, human.hand_range_m, capture,
                                human.balance_after_s, 0.0, 0.0, np.random.default_rng(0))


@pytest.fixture(scope="session")
def job(config, tmp_path_factory) -> tuple[Path, dict]:
    """One full trial loop (demonstrate, ingest, fit, plan, execute, evaluate) for seed 0."""
    from pipeline.steps.loop import run_trials

    folder = tmp_path_factory.mktemp("job")
    summary = run_trials(config, folder)
    return folder, summary


@pytest.fixture(scope="module")
def mlflow_server(tmp_path_factory):
    """A real `mlflow server` on 127.0.0.1 for a module's tests: its URI and artifact folder."""
    with running_server(tmp_path_factory.mktemp("server")) as server:
        yield server
