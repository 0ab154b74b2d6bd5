"""The demonstrator's motion cache: the same bytes with and without it, one entry per setting."""

from __future__ import annotations

import numpy as np

from pipeline import motion_cache
from pipeline.seeds import DEMO_SEED, rng_for
from pipeline.settings.task import capture
from pipeline.steps.demonstrate import demonstrate, write_recording
from stages.ingest.demonstrator import demonstrate_swing_up


def test_a_job_records_the_same_files_with_a_cold_and_a_warm_cache(config, tmp_path,
                                                                    monkeypatch):
    """A cold cache computes and stores both motions; the next job reads them back, and both
    jobs write the same demonstration files byte for byte; the swing-up is the one the
    demonstrator records without any cache."""
    cache = tmp_path / "cache"
    monkeypatch.setattr(motion_cache, "CACHE", cache)
    cold = demonstrate(config, tmp_path / "cold")
    entries = sorted(cache.iterdir())
    assert len(entries) == 2 and all(p.suffix == ".npz" for p in entries)
    warm = demonstrate(config, tmp_path / "warm")
    assert sorted(cache.iterdir()) == entries  # read, not written again
    for a, b in zip(cold, warm, strict=True):
        assert a.read_bytes() == b.read_bytes()
    human = config.demo.demonstrator
    direct = demonstrate_swing_up(human.pumps, human.length_m, human.hand_range_m,
                                  capture(config), human.balance_after_s, human.angle_noise_rad,
                                  human.position_noise_m, rng_for(config, DEMO_SEED, 0),
                                  human.pump_accel_m_s2)
    write_recording(tmp_path / "direct.csv", direct)
    assert (tmp_path / "direct.csv").read_bytes() == cold[0].read_bytes()


def test_the_key_changes_with_every_input_and_only_with_them():
    """Equal inputs give one key; a changed scalar, array element or name gives another."""
    motion_key = motion_cache.motion_key
    args = {"args": (1, 0.18, 0.4, [0.5, 3.0], 2.0, None), "freq": np.arange(3.0)}
    key = motion_key("swing_up", **args)
    assert motion_key("swing_up", **args) == key
    assert motion_key("balancing", **args) != key
    assert motion_key("swing_up", args=(2, *args["args"][1:]), freq=args["freq"]) != key
    assert motion_key("swing_up", args=args["args"], freq=np.arange(3.0) + 1e-15) != key


def test_a_damaged_entry_is_computed_again(tmp_path):
    """An entry that is not an intact archive (a disk that filled elsewhere) is recomputed
    and replaced, never read as a motion."""
    from stages.ingest.demonstrator import Recording

    (tmp_path / "k.npz").write_bytes(b"not an archive")
    motion = Recording(t=np.arange(3.0), theta=np.zeros(3), x=np.ones(3))
    got = motion_cache.cached_motion("k", lambda: motion, tmp_path)
    assert got is motion
    again = motion_cache.cached_motion("k", lambda: None, tmp_path)
    assert np.array_equal(again.x, motion.x)
