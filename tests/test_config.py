"""Configuration: `conf/` composes and validates; impossible values fail naming the field."""

from __future__ import annotations

import dataclasses
import typing

import pytest

from pipeline.config import Config, RobustnessConfig, compose, validate
from pipeline.project import PROJECT_ROOT
from stages.errors import InputError


def test_default_config_composes_and_validates():
    config = compose()
    assert isinstance(config, Config)
    # The paper's numbers where conf/ carries them.
    assert config.balance.q == [1200.0, 25.0, 125.0, 50.0]  # Eq. 4
    assert config.balance.r == 1.5
    assert (config.capture.angle_rad, config.capture.velocity_rad_s) == (0.5, 3.0)  # §5
    assert config.robot.vision.delay_s == pytest.approx(0.12)  # §3
    assert config.robot.estimator.length_m == pytest.approx(0.29)  # §4
    assert (config.adjust.initial, config.adjust.step) == (0.5, 0.2)  # §6.3
    assert config.demo.demonstrator.pumps == 1
    # Its plain-dict form validates back to the same config.
    assert validate(config.as_dict()).digest() == config.digest()


def test_overrides_reach_the_config():
    config = compose(["seed=3", "trials.max=2", "adjust=none"])
    assert (config.seed, config.trials.max, config.adjust.strategy) == (3, 2, "none")
    assert config.digest() != compose().digest()


def _message(overrides: list[str]) -> str:
    with pytest.raises(InputError) as caught:
        compose(overrides)
    message = str(caught.value)
    assert "\n" not in message
    return message


@pytest.mark.parametrize(("override", "field"), [
    ("trials.max=0", "trials.max"),
    ("robot.pendulum.rod_length_m=-1", "robot.pendulum.rod_length_m"),
    ("robot.physics_hz=0", "robot.physics_hz"),
    ("robot.physics_hz=100", "robot.physics_hz"),
    ("smoothing.balance=0", "smoothing.balance"),
    ("smoothing.swing=0", "smoothing.swing"),
    ("balance.smoothing=0", "balance.smoothing"),  # moved to smoothing.balance: unknown now
    ("trials.max=abc", "trials.max"),
    ("model.lwr.bandwidths=[0.5,0,1,1,1]", "model.lwr.bandwidths[1]"),
    ("model.lwr.bandwidths=[0.5,1]", "model.lwr.bandwidths"),
    ("model.lwr.oversmoothing=0", "model.lwr.oversmoothing"),
    ("model.lwr.search.multipliers=[1,-2]", "model.lwr.search.multipliers[1]"),
    ("model.lwr.search.folds=1", "model.lwr.search.folds"),
    ("planner.support.min_relative=0", "planner.support.min_relative"),
    ("planner.braking_fraction=0", "planner.braking_fraction"),
    ("planner.catch_horizon_s=-1", "planner.catch_horizon_s"),
    ("adjust.strategy=sideways", "adjust.strategy"),
    ("adjust.initial=-0.1", "adjust.initial"),
    ("adjust=c adjust.initial=0.5", "adjust.initial"),
    ("adjust=terminal_velocity adjust.step=-1", "adjust.step"),
    ("adjust=auto adjust.candidates.c.initial=0.5", "adjust.candidates.c.initial"),
    ("adjust=auto adjust.candidates.terminal_velocity.step=-1",
     "adjust.candidates.terminal_velocity.step"),
    ("adjust=auto +adjust.candidates.speed.initial=1", "adjust.candidates"),
    ("adjust=auto ~adjust.candidates", "adjust.candidates"),
    ("adjust=delta_theta +adjust.candidates.c.initial=0.3", "adjust.candidates"),
    ("model.lwr.inputs=[theta,speed]", "model.lwr.inputs"),
    ("model.lwr.search.split=sideways", "model.lwr.search.split"),
    ("model.lwr.search.rule=worst", "model.lwr.search.rule"),
    ("model.lwr.local_form=quadratic", "model.lwr.local_form"),
    ("model.lwr.required=[speed]", "model.lwr.required"),
    ("model.lwr.search.multipliers=[inf]", "model.lwr.search.multipliers"),
    ("robot.estimator.hand_from=guess", "robot.estimator.hand_from"),
    ("model.trial_smoothing=0", "model.trial_smoothing"),
    ("model.trial_smoother=kalman", "model.trial_smoother"),
    ("model.trial_jerk_psd=[1000]", "model.trial_jerk_psd"),
    ("model.trial_jerk_psd=[0,1]", "model.trial_jerk_psd"),
    ("model.after_plan_s=-1", "model.after_plan_s"),
    ("model.hand_from=guess", "model.hand_from"),
    ("model.auto_residual_ratio=0.5", "model.auto_residual_ratio"),
    ("robot.estimator.calibrate_tolerance=1.5", "robot.estimator.calibrate_tolerance"),
    ("robot.estimator.damping_per_s=-0.1", "robot.estimator.damping_per_s"),
    ("robot.estimator.friction_rad_s2=-0.1", "robot.estimator.friction_rad_s2"),
    ("robot.estimator.calibrate_losses=maybe", "robot.estimator.calibrate_losses"),
    ("robot.estimator.losses_window_frames=0", "robot.estimator.losses_window_frames"),
    ("planner.step_weight=-1", "planner.step_weight"),
    ("robot.servo.force_limit_n=0", "robot.servo.force_limit_n"),
    ("robot.pendulum.air_density_kg_m3=-1", "robot.pendulum.air_density_kg_m3"),
    ("demo.demonstrator.pump_accel_m_s2=0", "demo.demonstrator.pump_accel_m_s2"),
    ("+foo=1", "foo"),
])
def test_impossible_value_names_the_field(override, field):
    assert field in _message(override.split())


def test_unknown_option_of_a_config_group_names_the_group():
    message = _message(["model=nosuch"])
    assert "model" in message and "nosuch" in message


@pytest.mark.parametrize("where", [(), ("robot",), ("robot", "vision")])
def test_unknown_key_names_the_key(where):
    raw = compose().as_dict()
    node = raw
    for key in where:
        node = node[key]
    node["nosuch"] = 1
    with pytest.raises(InputError) as caught:
        validate(raw)
    message = str(caught.value)
    assert ".".join([*where, "nosuch"]) in message
    assert "\n" not in message


def _schema_fields(schema: type, where: str = "") -> list[tuple[str, dataclasses.Field]]:
    """Every field of a schema dataclass tree, by dotted name."""
    found = []
    for f in dataclasses.fields(schema):
        name = f"{where}.{f.name}" if where else f.name
        found.append((name, f))
        kind = typing.get_type_hints(schema)[f.name]
        if dataclasses.is_dataclass(kind):
            found += _schema_fields(kind, name)
    return found


@pytest.mark.parametrize("schema", [Config, RobustnessConfig])
def test_the_schema_has_no_defaults_of_its_own(schema):
    """Every value is in conf/'s YAML, once: the schema only types and bounds it."""
    defaults = [name for name, f in _schema_fields(schema)
                if f.default is not dataclasses.MISSING
                or f.default_factory is not dataclasses.MISSING]
    assert not defaults


GROUP_OPTIONS = sorted(
    (path.parent.relative_to(PROJECT_ROOT / "conf").as_posix(), path.stem)
    for path in (PROJECT_ROOT / "conf").glob("*/**/*.yaml")
    if path.parent.name not in ("launcher", "sweep") and "models" not in path.parts
    and "recordings" not in path.parts)


@pytest.mark.parametrize(("group", "option"), GROUP_OPTIONS,
                         ids=[f"{g}={o}" for g, o in GROUP_OPTIONS])
def test_every_option_of_every_group_composes_into_the_schema(group, option):
    """Composing any option leaves no field MISSING (the YAML gives every value)."""
    extra = ["robot.path=conf/robot/models/cartpole.xml"] if (group, option) == ("robot", "mjcf") \
        else []
    config = compose([f"{group}={option}", *extra])
    assert validate(config.as_dict()).digest() == config.digest()


def test_the_stall_rule_is_written_once():
    """Every adjust strategy takes the one stall block of conf/adjust/stall/default.yaml."""
    stall = {compose([f"adjust={name}"]).adjust.stall.min_plan_change
             for name in ("none", "delta_theta", "c", "terminal_velocity", "auto")}
    assert stall == {0.02}
    assert not any("\nstall:" in yaml_path.read_text()
                   for yaml_path in (PROJECT_ROOT / "conf" / "adjust").glob("*.yaml"))
