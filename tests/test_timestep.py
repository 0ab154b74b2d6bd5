"""A model's own timestep: kept where it divides the 60 Hz frame, else replaced, and learning."""

from __future__ import annotations

import mujoco
import pytest

from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from stages.errors import InputError
from stages.execute.world import build_world, frame_timestep
from stages.vocabulary import FRAME_DT

# dm_control's cart-pole as published: timestep 0.01 s, RK4, a 10 N motor, a 1 m pole.
DM_CARTPOLE = PROJECT_ROOT / "tests" / "models" / "dm_cartpole.xml"
ROBOT = ["robot=mjcf", "robot.hinge=hinge_1"]


def _model(tmp_path, timestep: str):
    """The dm_control cart-pole's file with `timestep` (its own: 0.01), as a robot config."""
    path = DM_CARTPOLE
    if timestep != "0.01":
        path = tmp_path / f"cartpole_{timestep}.xml"
        path.write_text(DM_CARTPOLE.read_text().replace('timestep="0.01"',
                                                        f'timestep="{timestep}"'))
    return [*ROBOT, f"robot.path={path}"], path


@pytest.mark.parametrize("timestep, substeps", [
    (0.01, 2), (0.005, 4), (0.0025, 7), (0.002, 9), (0.02, 1), (FRAME_DT / 10, 10),
    (FRAME_DT, 1), (0.00166666666666667, 10),
])
def test_the_step_is_the_longest_that_divides_the_frame_and_is_not_longer(timestep, substeps):
    assert frame_timestep(timestep) == pytest.approx(FRAME_DT / substeps, rel=1e-9)
    assert frame_timestep(timestep) <= timestep * (1 + 1e-6)


def test_a_step_that_divides_the_frame_is_kept_as_written():
    """The built robot's 1/600 s and a file's 0.00166666666666667 s are their own floats."""
    for timestep in (1.0 / 600, 0.00166666666666667):
        assert frame_timestep(timestep) == timestep
    world = build_world(compose([]).robot)
    assert world.timestep == world.model_timestep == 1.0 / 600 and world.timestep_note is None


@pytest.mark.parametrize("timestep, used, substeps", [("0.01", "1/120", 2),
                                                      ("0.002", "1/540", 9)])
def test_a_published_models_timestep_is_replaced_saying_so(tmp_path, timestep, used, substeps):
    overrides, path = _model(tmp_path, timestep)
    world = build_world(compose(overrides).robot)
    assert world.substeps == substeps and world.timestep == pytest.approx(FRAME_DT / substeps)
    assert world.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4  # the model's own
    note = world.timestep_note
    assert note.startswith(f"{path}: timestep {timestep} s replaced by {used} s")
    assert "\n" not in note


@pytest.mark.slow
@pytest.mark.parametrize("timestep", ["0.01", "0.002"])
def test_an_unmodified_model_learns_at_its_timestep(tmp_path, capsys, timestep):
    """The two-pump demonstration, rescaled to the 1 m pole, learns on trial 2 (seed 0); the
    replaced timestep is said once, and the demonstration fits the 4.5 m/s^2 hand (no
    warning)."""
    from pipeline.steps.loop import run_trials

    overrides, path = _model(tmp_path, timestep)
    config = compose([*overrides, "demo=two_pump", "demo.rescale=true", "seed=0",
                      "tracking=off"])
    summary = run_trials(config, tmp_path / "job")
    assert summary["success"] and summary["trials_to_success"] <= 3, summary["trials"]
    lines = capsys.readouterr().out.splitlines()
    assert [line for line in lines if "replaced by" in line] == [
        build_world(config.robot).timestep_note]
    assert not [line for line in lines if line.startswith("warning:")]


@pytest.mark.parametrize("timestep", ["0", "-0.01"])
def test_a_timestep_that_is_not_positive_is_refused_naming_the_file(tmp_path, timestep):
    overrides, path = _model(tmp_path, timestep)
    with pytest.raises(InputError, match=f"^{path}: timestep {timestep} s: expected a positive"):
        build_world(compose(overrides).robot)
