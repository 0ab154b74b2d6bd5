"""Step `ingest`: the demonstration and balancing data smoothed, and the state before trial 1."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config, plain
from pipeline.settings.ingest import demo_length_ratio, hand_limits
from pipeline.steps import layout
from stages.fit.rows import ROW_COLUMNS
from stages.ingest.balancing import ingest_balancing
from stages.ingest.demonstration import ingest_demonstration
from stages.ingest.feasibility import hand_demand, shortfall
from stages.vocabulary import BalanceData, Demonstration, LearnerState


def ingest_swing_up(config: Config, path: Path) -> Demonstration:
    """The demonstration at `path` ingested with the config's capture region and smoothing,
    Froude-rescaled to the robot's pendulum if asked (`demo.rescale`)."""
    return ingest_demonstration(path, config.capture.angle_rad, config.capture.velocity_rad_s,
                                config.smoothing.swing, demo_length_ratio(config))


def ingest_balance(config: Config, path: Path) -> BalanceData:
    """The balancing data at `path` ingested with the config's smoothing."""
    return ingest_balancing(path, config.smoothing.balance)


def feasibility_warning(config: Config, demo: Demonstration) -> str | None:
    """The line warning that the ingested swing-up asks more of the robot's hand than it gives,
    with the remedies that apply to the config; None where it fits."""
    d = config.demo
    demand = hand_demand(demo, config.feasibility.work_share)
    limits = hand_limits(config)
    remedies = []
    if not d.path and d.demonstrator.pumps == 1:
        remedies.append("demo=two_pump (or demo.demonstrator.pumps=auto)")
    if not d.rescale:
        remedies.append("demo.rescale=true")
    if demand.travel > limits.workspace:
        remedies.append("a longer workspace")
    return shortfall(demand, limits, remedies)


def ingest(config: Config, job: Path) -> None:
    """The job's demonstration files ingested, and the initial learner state, as files."""
    job = Path(job)
    demo = ingest_swing_up(config, job / layout.DEMO_SWING_UP)
    balancing = ingest_balance(config, job / layout.DEMO_BALANCING)
    warning = feasibility_warning(config, demo)
    if warning:
        print(warning, flush=True)  # the last step before trial 1: learning goes on
    io.save_demonstration(job / layout.DEMONSTRATION, demo)
    io.write_npz(job / layout.BALANCING, source=balancing.source, states=balancing.states,
                 accel=balancing.accel)
    io.write_database(job / layout.database(0), np.empty((0, len(ROW_COLUMNS))),
                      plain(config.model.hand_from))
    io.write_json(job / layout.learner(0), LearnerState())
