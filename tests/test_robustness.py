"""The robustness study (`python -m pipeline.robustness`): drawn plants, the model-free
baseline's real trials, the files the CLI writes and the input it refuses."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from pipeline.cem import CemSettings, cem_search
from pipeline.config import compose_robustness
from pipeline.plants import apply_plant, draw_plants
from pipeline.robustness import main
from pipeline.study import CEM, LARGE, learner_configs
from stages.errors import InputError


def test_plants_are_deterministic_inside_their_ranges_and_nested():
    """Same seed, same plants; the first plants of a larger study are the same; in range."""
    study = compose_robustness(["plants=20"])
    plants = draw_plants(study)
    assert plants == draw_plants(compose_robustness(["plants=20"]))
    assert draw_plants(compose_robustness(["plants=5"])) == plants[:5]
    assert draw_plants(compose_robustness(["plants=5", "seed=1"])) != plants[:5]
    assert len({p.seed for p in plants}) == 20
    for name, (low, high) in study.ranges.as_items():
        values = [getattr(p, name) for p in plants]
        assert all(low <= v <= high for v in values), name
        assert max(values) - min(values) > 0.5 * (high - low), name  # spread over the range


def test_a_plant_is_applied_to_the_robot_config(config):
    """The drawn values land in the robot config; the balancing demo uses its pendulum."""
    plant = draw_plants(compose_robustness(["plants=1", "seed=3"]))[0]
    drawn = apply_plant(config, plant)
    base, robot = config.robot, drawn.robot
    assert robot.pendulum.rod_length_m == pytest.approx(
        base.pendulum.rod_length_m * plant.length_scale)
    assert robot.pendulum.tip_mass_kg == pytest.approx(
        base.pendulum.tip_mass_kg * plant.tip_mass_scale)
    assert robot.pendulum.frictionloss_nm == pytest.approx(
        base.pendulum.frictionloss_nm * plant.friction_scale)
    assert (robot.servo.lag_s, robot.vision.delay_s) == (plant.servo_lag_s, plant.vision_delay_s)
    assert robot.vision.angle_noise_rad == pytest.approx(
        base.vision.angle_noise_rad * plant.vision_noise_scale)
    assert robot.vision.position_noise_m == pytest.approx(
        base.vision.position_noise_m * plant.vision_noise_scale)
    assert drawn.demo.demonstrator.balance_length_m == robot.pendulum.effective_length_m
    assert drawn.seed == plant.seed
    # What the designer set a priori stays: the estimator's idealised pendulum (§3).
    assert robot.estimator == base.estimator
    with pytest.raises(InputError, match="robot.path"):
        apply_plant(dataclasses.replace(config, robot=dataclasses.replace(
            base, path="my_robot.xml")), plant)


@pytest.mark.parametrize("override, named", [
    ("plants=-1", "plants = -1"),
    ("ranges.length_scale=[1.2,0.8]", "ranges.length_scale"),
    ("ranges.servo_lag_s=[-0.01,0.02]", "ranges.servo_lag_s[0]"),
    ("cem.elites=4", "cem.elites"),
    ("large.plants=-1", "large.plants"),
    ("n_jobs=0", "n_jobs"),
])
def test_bad_study_values_are_refused_naming_the_field(override, named):
    """An impossible value of conf/robustness.yaml fails with one line naming it."""
    with pytest.raises(InputError) as caught:
        compose_robustness([override])
    assert named in str(caught.value) and "\n" not in str(caught.value)


def test_a_bad_learner_override_is_refused_naming_the_learner():
    """A learner configuration's overrides are composed and validated up front."""
    with pytest.raises(InputError, match="learners.bad: config"):
        learner_configs(compose_robustness(['+learners.bad=["model.kind=bogus"]']))


def test_cem_runs_real_trials_on_a_tiny_budget(config, job, tmp_path):
    """Three real trials: the demonstration's knots (near the learner's imitation), then
    draws; each one a different motion of the MuJoCo pendulum."""
    settings = CemSettings(trials=3, population=2, elites=1, sigma=3.0, std_smoothing=0.5)
    result = cem_search(config, tmp_path / "cem", settings)
    trials = result["trials"]
    assert [t["trial"] for t in trials] == [1, 2, 3]
    assert [t["generation"] for t in trials] == [1, 1, 2]
    assert result["trials_to_success"] is None  # the demonstration's motion fails (§7)
    imitation = job[1]["trials"][0]
    assert imitation["kind"] == "imitation"
    # The spline through the knots is close to the demonstrated motion, not equal to it.
    assert trials[0]["max_height"] == pytest.approx(imitation["max_height"], abs=0.05)
    heights = [t["max_height"] for t in trials]
    assert len(set(heights)) == 3 and all(0 < h <= 1 for h in heights)
    assert all(np.isfinite(t["cost"]) and t["outcome"] for t in trials)
    assert cem_search(config, tmp_path / "again", settings) == result  # deterministic


def test_cli_writes_its_files(tmp_path, capsys):
    """Two plants, two trials: robustness.json (plants, parameters, methods), .md, .png."""
    out = tmp_path / "robustness"
    main(["plants=2", "trials=2", "n_jobs=1", "large.plants=1", "large.trials=3",
          "large.population=2", "large.elites=1", "~learners.paper",
          "~learners.through_servo", "--out", str(out)])
    assert sorted(p.name for p in out.iterdir()) == ["robustness.json", "robustness.md",
                                                     "robustness.png"]
    results = json.loads((out / "robustness.json").read_text())
    assert results["methods"] == ["default", CEM, LARGE]
    assert len(results["plants"]) == 2
    for plant in results["plants"]:
        assert set(plant["parameters"]) == {name for name, _ in
                                            compose_robustness().ranges.as_items()}
        assert set(plant["methods"]) == ({"default", CEM, LARGE} if plant["index"] == 0
                                         else {"default", CEM})
        for method, budget in (("default", 2), (CEM, 2)):
            run = plant["methods"][method]
            assert 1 <= len(run["trials"]) <= budget
            assert run["trials_to_success"] in (None, len(run["trials"]))
    learner = [p["methods"]["default"]["trials_to_success"] for p in results["plants"]]
    assert results["summary"]["default"]["succeeded"] == sum(v is not None for v in learner)
    text = (out / "robustness.md").read_text()
    assert "learner: default" in text and "CEM, no model (3 trials)" in text
    assert "robustness.png" in text
    assert "default:" in capsys.readouterr().out


def test_cli_refuses_bad_input_with_one_line_and_writes_nothing(tmp_path, capsys):
    """A bad override: exit status 2, one line naming it, no output folder."""
    out = tmp_path / "robustness"
    with pytest.raises(SystemExit) as stopped:
        main(["ranges.tip_mass_scale=[1.5,0.5]", "--out", str(out)])
    assert stopped.value.code == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "ranges.tip_mass_scale" in error
    assert not out.exists() and not list(tmp_path.iterdir())
