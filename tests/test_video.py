"""Demonstrations from video: tracking accuracy on rendered H.264 videos, bad videos, the job.

The videos are drawn from the synthetic demonstrator's noise-free one-pump swing-up
(`pipeline.video_render`) and encoded with PyAV (`tests/videos.py`) or, as
`python -m pipeline.demos video` does, with OpenCV; the tracked θ and x are compared with it
at 60 Hz.
"""

from __future__ import annotations

import dataclasses
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from rerun.chunk import RrdReader
from videos import encode, rms

from pipeline import io
from pipeline.colors import parse_color
from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from pipeline.settings.video import video as video_settings
from pipeline.steps import layout
from pipeline.steps.demonstrate import demonstrate, designed_swing_up
from pipeline.steps.loop import run_trials
from pipeline.tracking.recording import write_recordings
from pipeline.tracking.video_view import mp4_asset
from pipeline.video_render import HAND_RGB, TIP_RGB, Scene, frame_at, write_video
from stages.errors import InputError
from stages.ingest.recording import read_recording
from stages.ingest.video import track_video

HARD = Scene(blur=True, noise_std=8.0, clutter=True)  # the acceptance video, as made here
ACCURACY = {  # name: the scene, the container, the seconds of the swing-up filmed
    "plain_30fps": (Scene(), "mp4", None),
    "blur_noise_clutter_30fps": (HARD, "mp4", None),
    "blur_noise_120fps": (Scene(fps=120.0, blur=True, noise_std=8.0), "mp4", 1.5),
    "lost_tip_30fps": (Scene(blur=True, noise_std=8.0, hidden_tip=frozenset(range(20, 26))),
                       "mp4", None),
    "avi_mpeg4_30fps": (Scene(blur=True, noise_std=8.0), "avi", None),
}
THETA_RMS_RAD, X_RMS_M = 0.02, 0.003  # what each must meet (the issue asks 0.05 rad, 5 mm)


@pytest.fixture(scope="session")
def truth(config):
    """The swing-up the videos are drawn from (noise-free, 60 Hz)."""
    return designed_swing_up(config)


def film(folder: Path, name: str, truth, scene: Scene, suffix: str = "mp4",
         seconds: float | None = None) -> Path:
    """A video of the first `seconds` (all: None) of the swing-up."""
    keep = truth.t <= (seconds if seconds is not None else truth.t[-1]) + 1e-9
    return encode(folder / f"{name}.{suffix}", scene, truth.t[keep], truth.theta[keep],
                  truth.x[keep])


@pytest.fixture(scope="session")
def hard_video(truth, tmp_path_factory) -> Path:
    """Side-on, 30 fps, 640x480, H.264, blur, noise and a cluttered background."""
    return film(tmp_path_factory.mktemp("video"), "hard", truth, HARD)


def with_video(config, path: Path, **video):
    """The config with `demo.video.path` (and other demo.video fields) set."""
    return dataclasses.replace(config, demo=dataclasses.replace(
        config.demo, video=dataclasses.replace(config.demo.video, path=str(path), **video)))


@pytest.mark.parametrize("name", ACCURACY)
def test_tracked_theta_and_x_match_the_trajectory_that_made_the_video(name, config, truth,
                                                                      hard_video, tmp_path):
    scene, suffix, seconds = ACCURACY[name]
    path = hard_video if scene == HARD else film(tmp_path, name, truth, scene, suffix, seconds)
    tracked = track_video(path, video_settings(with_video(config, path)))
    assert tracked.tracks.fps == scene.fps
    assert int(tracked.tracks.tip_lost.sum()) == len(scene.hidden_tip)
    n = tracked.t.size
    assert n >= (seconds or truth.t[-1]) * 60 - 2
    theta_rms = rms(tracked.theta, truth.theta[:n])
    x_rms = rms(tracked.x, truth.x[:n] - truth.x[0])
    print(f"{name}: theta RMS {theta_rms:.4f} rad, x RMS {1000 * x_rms:.2f} mm")
    assert theta_rms < THETA_RMS_RAD and x_rms < X_RMS_M


def test_colours_are_hex_strings_or_rgb_lists():
    assert parse_color("#2ca02c") == parse_color([44, 160, 44]) == HAND_RGB
    assert parse_color("#FF7F0E") == TIP_RGB
    for bad in ("2ca02c", "#2ca02", [255, 127], [256, 0, 0], [1.5, 2, 3], True, None):
        assert parse_color(bad) is None


@pytest.mark.parametrize(("override", "field"), [
    ("demo.video.hand_color='#12345'", "demo.video.hand_color"),
    ("demo.video.tip_color=[255,127]", "demo.video.tip_color"),
    ("demo.video.max_lost_fraction=1.5", "demo.video.max_lost_fraction"),
])
def test_a_bad_video_setting_names_the_field(override, field):
    with pytest.raises(InputError) as caught:
        compose([override])
    assert field in str(caught.value) and "\n" not in str(caught.value)


def test_a_video_and_a_csv_swing_up_together_are_refused():
    with pytest.raises(InputError, match="demo.video.path"):
        compose(["demo.video.path=a.mp4", "demo.path=b.csv"])


BAD_VIDEOS = {  # case: (scene or file contents, demo.video overrides, what the line says)
    "not_a_video": (b"t,theta,x\n0,0,0\n", {}, "cannot read as a video"),
    "no_tip_marker": (Scene(), {"tip_color": "#9467bd"}, "no tip marker"),
    "tip_lost_too_often": (Scene(hidden_tip=frozenset(range(10, 40))), {}, "lost in"),
    "not_rigid": (Scene(stretch=0.2), {}, "distance varies"),
}


@pytest.mark.parametrize("case", BAD_VIDEOS)
def test_a_bad_video_is_refused_naming_the_file_and_nothing_written(case, config, truth,
                                                                    tmp_path):
    made, fields, mentions = BAD_VIDEOS[case]
    path = tmp_path / f"{case}.mp4"
    if isinstance(made, bytes):
        path.write_bytes(made)
    else:
        film(tmp_path, case, truth, made, seconds=1.5)
    with pytest.raises(InputError) as caught:
        demonstrate(with_video(config, path, **fields), tmp_path / "job")
    message = str(caught.value)
    assert str(path) in message and mentions in message and "\n" not in message, message
    assert not (tmp_path / "job").exists()


def _cli(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """`python -m pipeline.run ARGS` from `cwd` (its outputs/ there)."""
    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    return subprocess.run([sys.executable, "-m", "pipeline.run", *args, "tracking=off"],
                          capture_output=True, text=True, cwd=cwd, env=env, timeout=600)


def test_cli_refuses_a_video_without_the_markers_with_one_line_exit_2(truth, tmp_path):
    path = film(tmp_path, "plain", truth, Scene(), seconds=1.0)
    result = _cli([f"demo.video.path={path}", "demo.video.hand_color=[148,103,189]"], tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr
    assert result.stderr.strip().count("\n") == 0 and str(path) in result.stderr
    assert "no hand marker" in result.stderr
    assert not [p for p in (tmp_path / "outputs").rglob("*")]


def test_the_job_writes_the_tracked_demonstration_and_its_recording_shows_the_video(
        config, hard_video, tmp_path):
    job = tmp_path / "job"
    summary = run_trials(with_video(config, hard_video), job)
    t, theta, _ = read_recording(job / "demo" / "demonstration.csv")
    assert abs(theta[0] + np.pi) < 0.1 and t[1] == pytest.approx(1 / 60, abs=1e-6)
    record = io.read_json(job / layout.VIDEO_JSON)
    assert record["path"] == str(hard_video.resolve()) and record["fps"] == 30.0
    write_recordings(job, [entry["trial"] for entry in summary["trials"]])
    entities: dict[str, set[str]] = {}
    for chunk in RrdReader(job / "swingup.rrd").stream():
        entities.setdefault(chunk.entity_path, set()).update(
            chunk.to_record_batch().to_pydict())
    video, markers = entities["/demonstration/video"], entities["/demonstration/markers"]
    assert any("AssetVideo:blob" in c for c in video), video
    assert any("VideoFrameReference:timestamp" in c for c in video), video
    assert any("Points2D:positions" in c for c in markers), markers
    trial_file = job / "trials" / "1" / "trial.rrd"
    assert not [c for c in RrdReader(trial_file).stream()
                if c.entity_path.startswith("/demonstration")]


@pytest.mark.slow
def test_the_default_learner_swings_up_from_a_video_by_trial_3(hard_video, tmp_path):
    result = _cli([f"demo.video.path={hard_video}"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "demonstrate: " in result.stdout and "84 frames at 30 fps" in result.stdout
    summary = io.read_json(next((tmp_path / "outputs").rglob("summary.json")))
    assert summary["trials_to_success"] is not None and summary["trials_to_success"] <= 3


# --- `python -m pipeline.demos video`: the renderer for users (OpenCV) ------------------------

STILL = PROJECT_ROOT / "docs" / "video-frame.png"
STILL_AT_S = 0.6  # docs/video.md's frame: the pendulum near horizontal, both markers apart


def _demos_video(args: list[str], cwd: Path = PROJECT_ROOT) -> subprocess.CompletedProcess:
    """`python -m pipeline.demos video ARGS` as a user runs it."""
    return subprocess.run([sys.executable, "-m", "pipeline.demos", "video", *args],
                          capture_output=True, text=True, cwd=cwd, timeout=600)


@pytest.mark.parametrize("suffix", ["mp4", "avi"])
def test_the_demos_video_command_renders_a_video_the_default_settings_track(config, truth,
                                                                           tmp_path, suffix):
    path = tmp_path / f"swing.{suffix}"
    result = _demos_video([str(path)])
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(f"{path}: the one_pump demonstration, 84 frames at 30 fps")
    assert f"python -m pipeline.run demo.video.path={path}" in result.stdout
    tracked = track_video(path, video_settings(with_video(config, path)))
    assert int(tracked.tracks.hand_lost.sum()) == int(tracked.tracks.tip_lost.sum()) == 0
    n = tracked.t.size
    theta_rms, x_rms = rms(tracked.theta, truth.theta[:n]), rms(tracked.x, truth.x[:n] - truth.x[0])
    print(f"pipeline.demos video .{suffix}: theta RMS {theta_rms:.4f} rad, "
          f"x RMS {1000 * x_rms:.2f} mm")
    assert theta_rms < THETA_RMS_RAD and x_rms < X_RMS_M


def test_the_rendered_markers_are_the_ones_the_default_settings_look_for(config):
    video = config.demo.video
    assert (parse_color(video.hand_color), parse_color(video.tip_color)) == (HAND_RGB, TIP_RGB)
    assert Scene().length_m == video.marker_distance_m


def test_a_video_type_opencv_cannot_write_is_one_line_exit_2(tmp_path):
    result = _demos_video([str(tmp_path / "swing.webm")])
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip() == (f"error: {tmp_path / 'swing.webm'}: cannot write a video "
                                     "of this type, expected a file name ending in .mp4, .m4v, "
                                     ".mov, .avi")
    assert list(tmp_path.iterdir()) == []


def test_rerun_gets_an_opencv_mp4_as_images_and_an_h264_one_as_a_video(truth, hard_video,
                                                                        tmp_path):
    """Rerun decodes no MPEG-4 part 2 (OpenCV's MP4 codec): such an MP4 goes as images."""
    opencv = write_video(tmp_path / "opencv.mp4", Scene(), truth.t, truth.theta, truth.x)
    assert mp4_asset(opencv) is None
    found = mp4_asset(hard_video)
    assert found is not None and found[1].size == 84  # a frame reference per frame


def test_the_frame_docs_video_md_shows_is_the_renderers():
    """`python -m pipeline.demos video outputs/swing.mp4 --still docs/video-frame.png
    --still-at 0.6` wrote it; the same frame drawn now is identical, pixel for pixel."""
    config = compose(["tracking=off"])
    swing = designed_swing_up(config)
    drawn = frame_at(Scene(), swing.t, swing.theta, swing.x, STILL_AT_S)
    shown = cv2.cvtColor(cv2.imread(str(STILL)), cv2.COLOR_BGR2RGB)
    assert np.array_equal(shown, drawn)


def _readme_video_commands() -> list[list[str]]:
    """The README's video commands, as the shell splits them (continuations joined)."""
    text = (PROJECT_ROOT / "README.md").read_text()
    [block] = [b for b in text.split("```bash\n")[1:] if "pipeline.demos video" in b]
    lines = block.split("```")[0].replace("\\\n", " ").splitlines()
    return [shlex.split(line, comments=True) for line in lines if line.strip()]


@pytest.mark.slow
def test_the_readmes_video_commands_run_as_printed_in_a_fresh_copy(tmp_path):
    """Rendered, then learnt from with tracking on (the default): a success, and the job's
    Rerun recording shows the video."""
    copy = tmp_path / "clone"
    for name in ("pipeline", "stages", "conf"):
        shutil.copytree(PROJECT_ROOT / name, copy / name,
                        ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(copy), "MPLBACKEND": "Agg"}
    commands = _readme_video_commands()
    assert [c[:3] for c in commands] == [["python", "-m", "pipeline.demos"],
                                         ["python", "-m", "pipeline.run"]]
    for command in commands:
        result = subprocess.run([sys.executable, *command[1:]], capture_output=True, text=True,
                                cwd=copy, env=env, timeout=900)
        assert result.returncode == 0, result.stderr
    assert "success on trial" in result.stdout, result.stdout
    [recording] = (copy / "outputs" / "runs").glob("*/swingup.rrd")
    video = {column for chunk in RrdReader(recording).stream()
             if chunk.entity_path == "/demonstration/video"
             for column in chunk.to_record_batch().to_pydict()}
    assert any("EncodedImage:blob" in c for c in video), video
