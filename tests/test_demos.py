"""The shipped demonstrations (conf/demo/recordings): what the demonstrator records, usable."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config import compose
from pipeline.demos import RECORDINGS, write_demos
from pipeline.project import PROJECT_ROOT
from stages.ingest.demonstrator import count_half_swings
from stages.ingest.recording import read_recording


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    """The recordings written afresh by `python -m pipeline.demos` (seed 0)."""
    folder = tmp_path_factory.mktemp("recordings")
    write_demos(folder)
    return folder


@pytest.mark.parametrize("name", ["one_pump.csv", "two_pump.csv", "balancing.csv"])
def test_shipped_recordings_are_what_the_demonstrator_records(regenerated, name):
    """Each shipped CSV is the documented format and equals a fresh recording (6 decimals)."""
    shipped, fresh = read_recording(RECORDINGS / name), read_recording(regenerated / name)
    for a, b in zip(shipped, fresh, strict=True):
        np.testing.assert_allclose(a, b, atol=2e-6)
    assert (RECORDINGS / name).read_text().startswith("t,theta,x\n")


@pytest.mark.parametrize("name, pumps", [("one_pump", 1), ("two_pump", 2)])
def test_a_shipped_demonstration_ingests_with_its_pumps(name, pumps):
    """demo.path=conf/demo/recordings/NAME.csv: the swing-up segment has its pumps."""
    from pipeline.steps.ingest import ingest_swing_up

    path = f"conf/demo/recordings/{name}.csv"
    config = compose([f"demo={name}", f"demo.path={path}"])
    demo = ingest_swing_up(config, PROJECT_ROOT / config.demo.path)
    assert count_half_swings(demo.swing_states[:, 0]) == pumps
