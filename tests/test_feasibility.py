"""A demonstration against the robot's hand: the warning before trial 1, and pumps=auto."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from pipeline.steps.demonstrate import demonstrate, demonstrated_pumps, designed_swing_up
from pipeline.steps.ingest import ingest
from stages.errors import InputError
from stages.ingest.feasibility import HandLimits, hand_demand, pumping_work, shortfall
from stages.vocabulary import Demonstration

# dm_control's cart-pole: a 10 N motor on 1.1 kg (a 4.5 m/s^2 hand), a 1 m pole, a +-1.8 m rail.
WEAK = ["robot=mjcf", f"robot.path={PROJECT_ROOT / 'tests' / 'models' / 'dm_cartpole.xml'}",
        "robot.hinge=hinge_1", "demo.rescale=true", "seed=0", "tracking=off"]


def _swing(accel: np.ndarray) -> Demonstration:
    """A swing-up whose every frame turns the pendulum at 1 rad/s near hanging (cos = -1) under
    the hand's `accel`, the hand at rest at 0."""
    n = accel.size
    states = np.zeros((n + 1, 4))
    states[:, 0], states[:, 1] = -np.pi, -1.0
    states[:, 2] = np.linspace(0.0, 0.3, n + 1)
    return Demonstration(source="test", t=np.arange(n + 1) / 60.0, states=states,
                         accel=np.append(accel, 0.0), transition=n)


def test_the_demand_is_the_limit_that_keeps_the_share_of_the_pumping_work():
    """Work theta_dot cos(theta) x_ddot = x_ddot a frame: 9 frames at 2, one at 20 (38 in
    all); clipped at 2 they do 20, 0.53 of it, so a larger share takes the next of the
    swing's own levels, 20."""
    demo = _swing(np.array([2.0] * 9 + [20.0]))
    assert pumping_work(demo, 100.0) == pytest.approx(38.0)
    assert pumping_work(demo, 2.0) == pytest.approx(20.0)
    demand = hand_demand(demo, 0.5)
    assert (demand.accel, demand.peak_accel, demand.travel) == (2.0, 20.0, pytest.approx(0.3))
    assert hand_demand(demo, 0.55).accel == 20.0  # no level between 2 and 20 is a sample's
    assert hand_demand(demo, 1.0).accel == 20.0


def test_the_line_names_the_demand_the_limits_and_the_remedies():
    demo = _swing(np.array([2.0] * 9 + [20.0]))
    demand = hand_demand(demo, 0.9)
    roomy = HandLimits(accel=25.0, workspace=0.5, origin="robot.hand.accel_limit_m_s2")
    assert shortfall(demand, roomy, ["demo=two_pump"]) is None
    tight = HandLimits(accel=4.5, workspace=0.2, origin="50% of 10 N over 1.1 kg")
    line = shortfall(demand, tight, ["demo=two_pump", "a longer workspace"])
    assert line == ("warning: the demonstration asks the hand for 20.0 m/s² (peak 20.0) and "
                    "0.30 m of travel; the robot gives 4.5 m/s² (50% of 10 N over 1.1 kg) and "
                    "±0.2 m: try demo=two_pump or a longer workspace")


@pytest.mark.parametrize("value", ["3", "0", "1.0", "true", "many"])
def test_pumps_is_a_count_or_auto(value):
    with pytest.raises(InputError, match=r"^config demo\.demonstrator\.pumps = .*: expected 1, "
                                         r"2 or auto"):
        compose([f"demo.demonstrator.pumps={value}"])
    assert compose(["demo.demonstrator.pumps=auto"]).demo.demonstrator.pumps == "auto"
    assert compose([]).as_dict()["demo"]["demonstrator"]["pumps"] == 1  # recorded as before


def test_auto_takes_one_pump_where_the_hand_allows_it():
    config = compose(["demo.demonstrator.pumps=auto"])
    pumps, line = demonstrated_pumps(config)
    assert pumps == 1 and line.startswith("demo.demonstrator.pumps=auto: 1, the fewest that fit")


@pytest.mark.parametrize("preset, fitted", [("two_pump", True), ("one_pump", False)])
def test_auto_takes_two_pumps_on_a_weak_hand(preset, fitted):
    """The two-pump preset pumps at 6.5 m/s^2, which gives no one-pump swing-up; the one-pump
    preset pumps as hard as each count allows, and neither of its swing-ups fits the hand. The
    swing-up is the two-pump one, from the motion cache under the count 2."""
    config = compose([*WEAK, f"demo={preset}", "demo.demonstrator.pumps=auto"])
    pumps, line = demonstrated_pumps(config)
    assert pumps == 2 and "\n" not in line
    assert ("the fewest that fit" in line) == fitted
    assert ("; no 1-pump swing-up at this pump_accel_m_s2" if fitted else "; 1 asks ") in line
    two = compose([*WEAK, f"demo={preset}", "demo.demonstrator.pumps=2"])
    motion, twice = designed_swing_up(config), designed_swing_up(two)
    assert np.array_equal(motion.x, twice.x) and np.array_equal(motion.theta, twice.theta)


def test_the_warning_comes_before_trial_1(tmp_path, capsys):
    """The one-pump demonstration on the weak hand: one warning line, printed by the steps
    before the trials (nothing of trial 1 written yet), with the remedies that apply."""
    config = compose(WEAK)
    demonstrate(config, tmp_path)
    assert not capsys.readouterr().out.count("warning")
    ingest(config, tmp_path)
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 1 and not (tmp_path / "trials" / "1").exists()
    assert lines[0].startswith("warning: the demonstration asks the hand for ")
    assert "the robot gives 4.5 m/s² (50% of 10 N over 1.1 kg) and ±1.8 m" in lines[0]
    assert lines[0].endswith("try demo=two_pump (or demo.demonstrator.pumps=auto)")


def test_the_default_job_fits_its_robot(demo):
    """The built robot (30 m/s^2, +-0.5 m) and the one-pump demonstration: no warning."""
    from pipeline.steps.ingest import feasibility_warning

    assert feasibility_warning(compose(["seed=0"]), demo) is None


@pytest.mark.slow
def test_auto_learns_on_the_weak_hand(tmp_path, capsys):
    """pumps=auto on the one-pump preset takes two pumps there and learns (seed 0: trial 3),
    where the one-pump demonstration stalls at 0.68 of the height for all 8 trials."""
    from pipeline.steps.loop import run_trials

    config = compose([*WEAK, "demo.demonstrator.pumps=auto"])
    summary = run_trials(config, tmp_path)
    assert summary["success"], summary["trials"]
    out = capsys.readouterr().out
    assert "demo.demonstrator.pumps=auto: 2," in out
