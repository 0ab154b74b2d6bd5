"""Each stage's settings built from its config node: the one place config meets the stages.

Values derived from other inputs are computed here, once: the hand's limits from the robot's
model, the catch's hand motion from the balance policy, the robot's pendulum length, the
rescaling ratio of a demonstration, the estimator's calibrated length.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from pipeline.colors import parse_color
from pipeline.config import Config, StateWeights, plain
from pipeline.project import user_path

# The stage packages load a module when a name of it is first used (lazy_loader): a step's
# process imports the libraries of the settings it builds, not of every stage's.
from stages import evaluate, execute, fit, ingest, plan
from stages.execute.world import FORCE_SHARE, World, build_world, pendulum_length
from stages.ingest.feasibility import HandLimits
from stages.robot import RobotSettings
from stages.task import Eq6Weights
from stages.vocabulary import FRAME_DT, BalancePolicy, PendulumLosses

# The balance phase runs this much longer than success needs, so a catch that is then lost
# shows as lost.
BALANCE_MARGIN_S = 1.5


def robot(config: Config, estimator_length_m: float | None = None,
          losses: PendulumLosses | None = None) -> RobotSettings:
    """The robot with a user's model file made absolute (relative paths are the project's),
    and the estimator pendulum's length and losses replaced where they were calibrated."""
    r = config.robot
    if r.path:
        r = dataclasses.replace(r, path=str(user_path(r.path)))
    if estimator_length_m is not None:
        r = dataclasses.replace(r, estimator=dataclasses.replace(r.estimator,
                                                                 length_m=estimator_length_m))
    if losses is not None:
        r = dataclasses.replace(r, estimator=dataclasses.replace(
            r.estimator, damping_per_s=losses.damping_per_s,
            friction_rad_s2=losses.friction_rad_s2))
    return r


def robot_pendulum_length(config: Config) -> float:
    """The robot's pendulum length (its Kalman filter's, or its model's I / (m l_c))."""
    return pendulum_length(robot(config))


def demo_pendulum_length(config: Config) -> float:
    """The length of the demonstrated swing-up's pendulum (Eq. 1's l of its dynamics)."""
    d = config.demo
    return d.demonstrator.length_m if d.length_m is None else d.length_m


def demo_length_ratio(config: Config) -> float:
    """How many times the demonstration's pendulum the one it is rescaled to is (1: none)."""
    d = config.demo
    if not d.rescale:
        return 1.0
    target = robot_pendulum_length(config) if d.rescale_to_m is None else d.rescale_to_m
    return target / demo_pendulum_length(config)


def video(config: Config) -> ingest.VideoSettings:
    """How the video of `demo.video.path` is tracked (colours validated with the config)."""
    v = config.demo.video

    def marker(value: object) -> ingest.MarkerColor:
        """One marker's colour and what counts as its pixel."""
        rgb = parse_color(value)
        assert rgb is not None  # the config's validation refused any other value
        return ingest.MarkerColor(rgb, v.hue_tolerance_deg, v.min_saturation, v.min_value,
                           v.min_area_px)

    return ingest.VideoSettings(hand=marker(v.hand_color), tip=marker(v.tip_color),
                         marker_distance_m=v.marker_distance_m,
                         max_lost_fraction=v.max_lost_fraction,
                         max_distance_variation=v.max_distance_variation,
                         start_s=v.start_s, end_s=v.end_s)


def balancing_length(config: Config) -> float:
    """The pendulum the synthetic balancing data are recorded with: the robot's (§5)."""
    human = config.demo.demonstrator
    return robot_pendulum_length(config) if human.balance_length_m is None \
        else human.balance_length_m


def hand_limits(config: Config, world: World | None = None) -> HandLimits:
    """What the robot's hand gives (from `world`, the robot's own, if given), and whence."""
    world = world or build_world(robot(config))
    if config.robot.hand.accel_limit_m_s2 is not None or world.force_limit is None:
        origin = "robot.hand.accel_limit_m_s2"
    else:
        origin = f"{FORCE_SHARE:.0%} of {world.force_limit:g} N over {world.moving_mass:.3g} kg"
    return HandLimits(accel=world.accel_limit, workspace=world.workspace, origin=origin)


def capture(config: Config) -> tuple[float, float]:
    """§5's capture region: (angle, velocity) bounds."""
    return config.capture.angle_rad, config.capture.velocity_rad_s


def _in_state_order(weights: StateWeights) -> np.ndarray:
    """State weights in state order (theta, theta_dot, x, x_dot)."""
    return np.array([weights.theta, weights.theta_dot, weights.x, weights.x_dot])


def reward(config: Config) -> Eq6Weights:
    """The Eq. 6 weights of the planner config (the plan's objective and the reported cost)."""
    p = config.planner
    return Eq6Weights(state=_in_state_order(p.weights), control=p.control_weight,
                      transition=_in_state_order(p.transition_weights))


def trial_smoothing(config: Config) -> fit.TrialSmoothing:
    """How the robot's trials are smoothed into the task model's training rows; the camera's
    noise is the robot's own (`robot.vision`)."""
    m, vision = config.model, config.robot.vision
    return fit.TrialSmoothing(smoother=plain(m.trial_smoother), lam=m.trial_smoothing,
                              jerk_psd=tuple(m.trial_jerk_psd),
                              noise_sd=(vision.angle_noise_rad, vision.position_noise_m))


def local_model(config: Config) -> fit.LocalModelSettings:
    """The nonparametric model's settings."""
    m = config.model.lwr
    search = fit.BandwidthSearch(tuple(m.search.multipliers), m.search.folds, m.search.sweeps,
                             plain(m.search.split), plain(m.search.rule))
    fixed = None if m.bandwidths is None else tuple(m.bandwidths)
    return fit.LocalModelSettings(ridge=m.ridge, cutoff=m.cutoff, oversmoothing=m.oversmoothing,
                              search=search, bandwidths=fixed, inputs=tuple(plain(m.inputs)),
                              required=tuple(plain(m.required)), local_form=plain(m.local_form))


def planner(config: Config, balance: BalancePolicy | None = None) -> plan.PlannerSettings:
    """The planner's settings, the hand's limits from the robot's model, and with `balance`
    the hand's motion in its catch (over `planner.catch_horizon_s`)."""
    p = config.planner
    world = build_world(robot(config))
    catch = ()
    if balance is not None and p.catch_horizon_s > 0:
        frames = round(p.catch_horizon_s / FRAME_DT)
        catch = tuple(map(tuple, fit.catch_hand_response(balance, frames).tolist()))
    return plan.PlannerSettings(
        knot_spacing_frames=p.knot_spacing_frames, reward=reward(config),
        workspace_m=world.workspace, workspace_margin_m=p.workspace_margin_m,
        workspace_weight=p.workspace_weight, accel_limit=world.accel_limit,
        braking_accel=p.braking_fraction * world.accel_limit,
        max_iterations=p.max_iterations, capture_angle=config.capture.angle_rad,
        capture_velocity=config.capture.velocity_rad_s,
        support=plan.DataSupport(weight=p.support.weight, min_relative=p.support.min_relative),
        step_weight=p.step_weight, catch_response=catch,
    )


def execution(config: Config) -> execute.ExecutionSettings:
    """How a trial runs: the capture region and the length of the balancing phase."""
    return execute.ExecutionSettings(
        capture_angle=config.capture.angle_rad, capture_velocity=config.capture.velocity_rad_s,
        balance_s=config.success.hold_s + BALANCE_MARGIN_S,
    )


def evaluation(config: Config) -> evaluate.EvaluationSettings:
    """The success criterion and the Eq. 6 weights of the reported cost."""
    return evaluate.EvaluationSettings(
        hold_s=config.success.hold_s, success_angle=config.success.angle_rad,
        capture_angle=config.capture.angle_rad, reward=reward(config),
    )


def adjust(config: Config) -> evaluate.AdjustSettings:
    """The direct task-level learning settings."""
    a = config.adjust
    return evaluate.AdjustSettings(
        strategy=plain(a.strategy), initial=a.initial, step=a.step,
        min_height_gain=a.stall.min_height_gain,
        min_parameter_change=a.stall.min_parameter_change,
        min_plan_change=a.stall.min_plan_change,
        candidates={plain(name): evaluate.SearchSettings(c.initial, c.step)
                    for name, c in a.candidates.items()})
