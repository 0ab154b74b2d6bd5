"""Step `evaluate`: the verdict on trial k, the next learner state and the training database."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config, plain
from pipeline.settings.evaluate import adjust as adjust_settings
from pipeline.settings.evaluate import evaluation as evaluation_settings
from pipeline.settings.fit import trial_smoothing
from pipeline.settings.task import reward as reward_weights
from pipeline.steps import layout
from pipeline.steps.plan import planning_inputs
from stages.evaluate.adjust import ParameterChoice
from stages.evaluate.choice import choose_parameter
from stages.evaluate.evaluation import evaluate_trial
from stages.evaluate.search import next_learner_state
from stages.fit.hand_source import hand_source
from stages.fit.rows import training_rows


def evaluate(config: Config, job: Path, k: int) -> None:
    """Trial k's evaluation.json, learner.json and database.npz."""
    job = Path(job)
    previous = io.read_npz(job / layout.database(k - 1))
    previous_db, hand = previous["rows"], str(previous["hand_from"])
    record = io.load_record(job / layout.record(k))
    the_plan = io.load_plan(job / layout.plan(k))
    model = io.load_model(job / layout.model(k))
    evaluation = evaluate_trial(record, the_plan, evaluation_settings(config))
    adjust = adjust_settings(config)
    chooser = None
    if adjust.strategy == "auto":

        def chooser(direction: float) -> ParameterChoice:
            """auto's choice after trial k: replans of trial k for perturbed task parameters."""
            inputs = planning_inputs(config, job, k)
            return choose_parameter(inputs.replan, the_plan, record, inputs.model, inputs.rows,
                                    adjust, reward_weights(config), direction)

    learner = next_learner_state(io.load_learner(job / layout.learner(k - 1)), k, the_plan,
                                 model, record, evaluation, adjust, config.capture.angle_rad,
                                 chooser, io.load_estimator_length(job / layout.model(k)))
    io.write_json(job / layout.evaluation(k), evaluation)
    io.write_json(job / layout.learner(k), learner)
    m = config.model
    residuals = previous["hand_residuals"]
    smoothing = trial_smoothing(config)
    if hand == "auto":  # decided on the first trial the robot ran
        hand, measured = hand_source(record, smoothing, m.after_plan_s,
                                     plain(m.angle_at), m.window_frames, m.auto_residual_ratio)
        residuals = [measured["commands"], measured["encoders"]]
    rows = training_rows(record, k, smoothing, m.after_plan_s, hand)
    io.write_database(job / layout.database(k), np.vstack([previous_db, rows]), hand, residuals)
