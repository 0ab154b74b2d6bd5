"""summary.json and the DVC metrics of a job, read from its trial folders."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config
from pipeline.project import code_digest
from pipeline.steps import layout
from pipeline.steps.skip import trials_that_ran
from stages.evaluate.energy import plan_end_energies
from stages.vocabulary import Plan


def trial_summary(job: Path, k: int) -> dict:
    """The per-trial entry of summary.json of a trial that ran."""
    job = Path(job)
    evaluation = io.read_json(job / layout.evaluation(k))
    model = io.read_json(job / layout.model(k))["task_model"]
    the_plan = io.load_plan(job / layout.plan(k))
    return {
        "trial": k, "kind": the_plan.kind, "success": evaluation["success"],
        "outcome": evaluation["outcome"], "max_height": evaluation["max_height"],
        "alpha1": model["alpha1"], "alpha2": model["alpha2"],
        **{f"bandwidth_{name}": value for name, value in (model.get("bandwidths") or {}).items()},
        **{f"cv_bandwidth_{name}": value
           for name, value in (model.get("cv_bandwidths") or {}).items()},
        "cv_rmse": model.get("cv_rmse"),
        "delta_theta": the_plan.target.delta_theta, "c": the_plan.target.c,
        "terminal_velocity": the_plan.target.terminal_velocity,
        "cost": evaluation["cost"], "plan_cost": None if np.isnan(the_plan.cost) else the_plan.cost,
        "transition_deviation": evaluation["transition_deviation"],
        "balanced_s": evaluation["balanced_s"],
        **learner_entry(job, k),
        "plan_reaches_capture": the_plan.reaches_capture,
        **arrival_entry(job, k, the_plan),
    }


def arrival_entry(job: Path, k: int, plan: Plan) -> dict:
    """Trial k's arrival: the catchable band its target was chosen from (the task parameter,
    the band's ends and their arrival energies, its centre; None where the plan ended at the
    demonstrated transition, or for the imitation), the target's aim, and the arrival energy
    the plan predicted and the learner then estimated at the plan's end."""
    length = io.load_estimator_length(Path(job) / layout.model(k))
    planned, arrived = plan_end_energies(plan, io.load_record(Path(job) / layout.record(k)),
                                         length)
    band = plan.target.band
    fields = ("low", "high", "energy_low", "energy_high", "centre")
    return {"band_parameter": None if band is None else band.parameter,
            **{f"band_{name}": None if band is None else getattr(band, name) for name in fields},
            "base_c": plan.target.base_c, "base_delta_theta": plan.target.base_delta_theta,
            "aim_energy": plan.target.aim_energy,
            "planned_energy": planned, "arrival_energy": arrived}


def learner_entry(job: Path, k: int) -> dict:
    """Trial k's verdicts from the learner history: stalled, why, the plan change, the task
    parameter the search moved for this trial (`searched`), and, on the trial after which
    adjust=auto chose one, that parameter (`chosen`) and each candidate's score."""
    history = io.read_json(Path(job) / layout.learner(k))["history"]
    entry = next((h for h in history if h["trial"] == k), {})
    choice = entry.get("choice") or {}
    return {"stalled": entry.get("stalled", False),
            "stall_reasons": ",".join(entry.get("stall_reasons", [])),
            "plan_change": entry.get("plan_change"),
            "searched": entry.get("searched"), "chosen": choice.get("parameter"),
            "arrival_miss": entry.get("arrival_miss"),
            **{f"choice_score_{name}": score
               for name, score in (choice.get("scores") or {}).items()}}


def summarize(config: Config, job: Path, n_trials: int) -> dict:
    """summary.json and the DVC metrics file of a job from its trial folders (the metrics
    rounded as `io.printed` gives them: the file is committed)."""
    trials = [trial_summary(job, k) for k in trials_that_ran(job, list(range(1, n_trials + 1)))]
    success = next((t["trial"] for t in trials if t["success"]), None)
    summary = {
        "config": config.as_dict(), "config_digest": config.digest(),
        "code_digest": code_digest(),
        "success": success is not None, "trials_to_success": success, "trials": trials,
    }
    job = Path(job)
    io.write_json(job / layout.SUMMARY, summary)
    last = trials[-1] if trials else {}
    metrics = {
        "success": summary["success"], "trials_to_success": success,
        "trials_run": len(trials), "final_max_height": last.get("max_height"),
        "final_alpha1": last.get("alpha1"), "final_alpha2": last.get("alpha2"),
        "final_delta_theta": last.get("delta_theta"), "final_c": last.get("c"),
        "final_terminal_velocity": last.get("terminal_velocity"),
        "imitation_max_height": trials[0]["max_height"] if trials else None,
    }
    io.write_json(job / layout.METRICS, {name: io.printed(v) for name, v in metrics.items()})
    return summary
