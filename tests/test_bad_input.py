"""Bad input: malformed demonstrations, `.npz` files with pickles, impossible config values,
overrides Hydra cannot use (each saying what to type instead).

Each is refused with one line naming the file or field and what was expected; from the CLI with
exit status 2, no traceback and nothing left in `outputs/`. The CLI cases not marked slow are
one of each path through the code (refused before Hydra starts, or inside the job).
"""

from __future__ import annotations

import ast
import dataclasses
import os
import pickle
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from bad_demos import (
    BALANCING_CASES,
    MENTIONS,
    RECORDING_CASES,
    SWING_UP_CASES,
    malformed_balancing,
    malformed_swing_ups,
    rows,
    text,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipeline import io
from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from pipeline.run import preflight
from pipeline.steps.demonstrate import check_user_files, demonstrate
from stages.errors import InputError
from stages.ingest.balancing import ingest_balancing
from stages.ingest.demonstration import ingest_demonstration
from stages.ingest.recording import read_recording
from stages.vocabulary import FRAME_DT

# Which config field names a user's file, and the malformed files for it.
FILE_FIELDS = {"path": SWING_UP_CASES, "balance_path": BALANCING_CASES}


@pytest.fixture(scope="module")
def malformed(clean_recording, demo_files) -> dict[str, dict[str, bytes]]:
    """Malformed files by config field (`path`, `balance_path`) and case."""
    rec = clean_recording
    balancing = read_recording(demo_files[1])
    return {"path": malformed_swing_ups(rec.t, rec.theta, rec.x),
            "balance_path": malformed_balancing(*balancing)}


def _bad_file(folder: Path, malformed, field: str, case: str) -> Path:
    """Write one malformed file into `folder` (a folder of its own, apart from any outputs)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{field}-{case}.csv"
    path.write_bytes(malformed[field][case])
    return path


def _assert_one_line_naming(message: str, *names: str) -> None:
    """One line that names each of `names` (case-insensitive)."""
    assert message.strip() and "\n" not in message.strip() and "\r" not in message
    for name in names:
        assert name.lower() in message.lower(), (name, message)


CASES = [(field, case) for field, cases in FILE_FIELDS.items() for case in cases]


def test_a_spreadsheet_csv_is_not_refused(tmp_path, clean_recording):
    """A byte-order mark and CRLF line ends, as spreadsheets write them, are a valid file."""
    rec = clean_recording
    path = tmp_path / "excel.csv"
    path.write_bytes(b"\xef\xbb\xbf" + text(rows(rec.t, rec.theta, rec.x)).replace(b"\n", b"\r\n"))
    demo = ingest_demonstration(path, 0.5, 3.0)
    assert demo.t.size == rec.t.size


@pytest.mark.parametrize(("field", "case"), CASES)
def test_a_bad_demo_file_is_refused_naming_the_users_file(tmp_path, config, malformed, field,
                                                           case):
    """The job checks the user's file where it lies: the error names it, not the job's copy."""
    path = _bad_file(tmp_path / "in", malformed, field, case)
    user = dataclasses.replace(config, demo=dataclasses.replace(config.demo, **{field: str(path)}))
    with pytest.raises(InputError) as caught:
        demonstrate(user, tmp_path / "job")
    _assert_one_line_naming(str(caught.value), str(path), MENTIONS[case])
    assert not (tmp_path / "job").exists()


@pytest.mark.parametrize(("field", "case"), CASES)
def test_preflight_refuses_a_badly_formatted_demo_file(tmp_path, malformed, capsys, field,
                                                       case):
    """Format errors stop a run or sweep before Hydra creates anything; the rest need the job."""
    path = _bad_file(tmp_path, malformed, field, case)
    if case not in RECORDING_CASES:  # content errors depend on the capture config: job's task
        assert preflight([f"demo.{field}={path}"]) is None
        return
    with pytest.raises(SystemExit) as caught:
        preflight([f"demo.{field}={path}", "seed=0,1"])
    assert caught.value.code == 2
    _assert_one_line_naming(capsys.readouterr().err, str(path), MENTIONS[case])


def _cli(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """`python -m pipeline.run ARGS` from `cwd`, so its default `outputs/` is under `cwd`."""
    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    return subprocess.run([sys.executable, "-m", "pipeline.run", *args], capture_output=True,
                          text=True, cwd=cwd, env=env, timeout=600)


def _assert_refused(result: subprocess.CompletedProcess, cwd: Path, *names: str) -> None:
    """Exit status 2, one line on stderr naming `names`, no traceback, nothing in outputs/."""
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    _assert_one_line_naming(result.stderr, *names)
    assert not [p for p in (cwd / "outputs").rglob("*")], "left behind in outputs/"


FAST_CLI = {("path", "never_upright"), ("balance_path", "binary")}


@pytest.mark.parametrize(("field", "case"), [
    pytest.param(field, case, marks=() if (field, case) in FAST_CLI else pytest.mark.slow)
    for field, case in CASES
])
def test_cli_refuses_a_bad_demo_file_with_one_line_exit_2(tmp_path, malformed, field, case):
    path = _bad_file(tmp_path / "in", malformed, field, case)
    cwd = tmp_path / "work"
    cwd.mkdir()
    result = _cli([f"demo.{field}={path}", "tracking=off"], cwd)
    _assert_refused(result, cwd, str(path), MENTIONS[case])


# --- config values out of range -----------------------------------------------------------

BAD_CONFIG = {  # override: the field the message must name
    "seed=-1": "seed",
    "robot.hand.workspace_m=-0.5": "robot.hand.workspace_m",
    "robot.estimator.length_m=-0.29": "robot.estimator.length_m",
    "robot.hand.workspace_m=inf": "robot.hand.workspace_m",
    "adjust.initial=nan": "adjust.initial",
    "balance.q=[1200,25,inf,50]": "balance.q[2]",
    "balance.hold.q=[1200,25,2000]": "balance.hold.q",
    "robot.physics_hz=0": "robot.physics_hz",
    "trials.max=0": "trials.max",
    "model=nonexistent": "model has no option 'nonexistent'",
    "nosuch=1": "nosuch",
    "robot.hand.nosuch=1": "robot.hand.nosuch",
}


@pytest.mark.parametrize("override", BAD_CONFIG)
def test_an_impossible_config_value_names_the_field(override):
    with pytest.raises(InputError) as caught:
        compose([override])
    _assert_one_line_naming(str(caught.value), BAD_CONFIG[override])


@pytest.mark.parametrize("override", [
    pytest.param(o, marks=() if o == "seed=-1" else pytest.mark.slow) for o in BAD_CONFIG
])
def test_cli_refuses_an_impossible_config_value_with_one_line_exit_2(tmp_path, override):
    _assert_refused(_cli([override, "tracking=off"], tmp_path), tmp_path, BAD_CONFIG[override])


# --- errors that say what to type instead ------------------------------------------------

MODEL = "conf/robot/models/cartpole.xml"
HINGE = "robot.hinge=hinge_1"  # this model's hinge joint's name (robot.hinge)
HAND_COLOR = "demo.video.hand_color='#2ca02c'"
WHAT_TO_TYPE = {  # overrides: what the one line says to type, and those overrides typed
    "model=nonparametic": ("the options are nonparametric, parametric", ["model=nonparametric"]),
    "demo.video.hand_color=#2ca02c": (f'type "{HAND_COLOR}"', [HAND_COLOR]),
    "sweep=paper": ("type +sweep=paper", ["+sweep=paper"]),
    f"robot.mjcf={MODEL}": (f"type robot=mjcf robot.path={MODEL}",
                            ["robot=mjcf", f"robot.path={MODEL}", HINGE]),
    "robot=mjcf": ("config robot.path = None: expected a MuJoCo MJCF file, which robot=mjcf "
                   "needs: type robot.path=FILE", ["robot=mjcf", f"robot.path={MODEL}", HINGE]),
    "modl=parametric": ("did you mean model=parametric?", ["model=parametric"]),
    "robot.hand.nosuch=1": ("robot.hand has no key 'nosuch'; its keys are mass_kg, workspace_m",
                            ["robot.hand.mass_kg=1"]),
}


@pytest.mark.parametrize("override", WHAT_TO_TYPE)
def test_a_config_error_says_what_to_type_and_that_works(override):
    """One line naming what to type instead; typed, it composes and validates."""
    said, typed = WHAT_TO_TYPE[override]
    with pytest.raises(InputError) as caught:
        compose(override.split())
    _assert_one_line_naming(str(caught.value), said)
    check_user_files(compose(typed))


def test_a_sweep_of_values_that_need_quotes_is_quoted_value_by_value(capsys):
    with pytest.raises(SystemExit) as caught:
        preflight(["demo.video.hand_color=#2ca02c,#ff0000"])
    assert caught.value.code == 2
    typed = "demo.video.hand_color='#2ca02c','#ff0000'"
    _assert_one_line_naming(capsys.readouterr().err, f'type "{typed}"')
    assert preflight([typed]) is None


CONF = PROJECT_ROOT / "conf"
GROUPS = sorted({path.parent.relative_to(CONF).as_posix() for path in CONF.glob("*/**/*.yaml")
                 if path.parent.name not in ("models", "recordings")})


@pytest.mark.parametrize("group", GROUPS)
def test_a_misspelt_choice_of_any_group_lists_the_groups_options(capsys, group):
    """Every group of conf/ (hydra/launcher with the launchers of Hydra's plugins too)."""
    options = sorted(p.stem for p in (CONF / group).glob("*.yaml"))
    choice = f"{'+' if group == 'sweep' else ''}{group}=nosuch"
    with pytest.raises(SystemExit) as caught:
        preflight([choice])
    assert caught.value.code == 2
    message = capsys.readouterr().err
    _assert_one_line_naming(message, f"{group} has no option 'nosuch'", "the options are")
    listed = message.split("the options are ", 1)[1].split(" (")[0].strip().split(", ")
    assert set(options) <= set(listed), (options, listed)


def test_a_missing_mjcf_file_cannot_be_read(tmp_path):
    missing = tmp_path / "robot.xml"
    with pytest.raises(InputError) as caught:
        check_user_files(compose(["robot=mjcf", f"robot.path={missing}"]))
    _assert_one_line_naming(str(caught.value), f"{missing}: cannot read the MJCF model",
                            "no such file")


FAST_TYPED = {"demo.video.hand_color=#2ca02c", "model=nonparametic", "robot=mjcf"}


@pytest.mark.parametrize("override", [
    pytest.param(o, marks=() if o in FAST_TYPED else pytest.mark.slow)
    for o in [*WHAT_TO_TYPE, "robot=mjcf robot.path=missing.xml"]])
def test_cli_says_what_to_type_with_one_line_exit_2(tmp_path, override):
    """From the CLI (refused in preflight, before Hydra writes anything)."""
    said = WHAT_TO_TYPE[override][0] if override in WHAT_TO_TYPE else \
        "missing.xml: cannot read the MJCF model"
    _assert_refused(_cli([*override.split(), "tracking=off"], tmp_path), tmp_path, said)


# --- .npz inputs: never unpickled -----------------------------------------------------------


class _Trap:
    """An object whose unpickling would create a file: proof that nothing was unpickled."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def _npz_with_object(path: Path, marker: Path) -> None:
    np.savez(path, accel=np.zeros(3), trap=np.array([_Trap(marker)], dtype=object))


def _npy_with_object(path: Path, marker: Path) -> None:
    np.save(path.with_suffix(".npy"), np.array([_Trap(marker)], dtype=object))
    path.with_suffix(".npy").rename(path)


def _pickle_file(path: Path, marker: Path) -> None:
    path.write_bytes(pickle.dumps(_Trap(marker)))


@pytest.mark.parametrize("write", [_npz_with_object, _npy_with_object, _pickle_file])
def test_a_pickled_npz_is_refused_without_unpickling(tmp_path, write):
    path, marker = tmp_path / "plan.npz", tmp_path / "unpickled"
    write(path, marker)
    with pytest.raises(InputError) as caught:
        io.load_plan(path)
    _assert_one_line_naming(str(caught.value), str(path), "pickle")
    assert not marker.exists()


@pytest.mark.parametrize(("content", "mentions"), [
    (b"", "not a readable .npz"),
    (b"PK\x03\x04 truncated zip", "not a readable .npz"),
    (b"\x93NUMPY\x01\x00", "not a readable .npz"),
    (None, "single .npy array"),
])
def test_a_broken_npz_is_refused_naming_the_file(tmp_path, content, mentions):
    path = tmp_path / "record.npz"
    if content is None:
        np.save(tmp_path / "array.npy", np.zeros(3))
        (tmp_path / "array.npy").rename(path)
    else:
        path.write_bytes(content)
    with pytest.raises(InputError) as caught:
        io.load_record(path)
    _assert_one_line_naming(str(caught.value), str(path), mentions)


def test_an_npz_missing_an_array_names_the_file_and_the_array(tmp_path):
    path = tmp_path / "plan.npz"
    io.write_npz(path, accel=np.zeros(3))
    with pytest.raises(InputError) as caught:
        io.load_plan(path)
    _assert_one_line_naming(str(caught.value), str(path), "no array 'target_states'")


def _np_load_calls(source: str) -> list[ast.Call]:
    """Every `np.load(...)` / `numpy.load(...)` call in a module's source."""
    return [node for node in ast.walk(ast.parse(source))
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr == "load" and isinstance(node.func.value, ast.Name)
            and node.func.value.id in ("np", "numpy")]


def test_every_np_load_in_the_code_refuses_pickles():
    """Audit: each np.load in pipeline/ and stages/ passes allow_pickle=False."""
    calls = {}
    for path in [*PROJECT_ROOT.glob("pipeline/**/*.py"), *PROJECT_ROOT.glob("stages/**/*.py")]:
        for call in _np_load_calls(path.read_text()):
            flags = {k.arg: k.value for k in call.keywords}
            pickles = flags.get("allow_pickle")
            calls[f"{path.relative_to(PROJECT_ROOT)}:{call.lineno}"] = (
                isinstance(pickles, ast.Constant) and pickles.value is False)
    assert calls and all(calls.values()), calls


# --- property-based: malformed files only ever raise InputError -------------------------------

# Characters that break CSVs in interesting ways.
MANGLE = st.text(alphabet=",.;-+e0123456789naifNI \t\n\r\x00\ufeff", min_size=1, max_size=12)
TIME_KINDS = ("60_hz", "other_rate", "jitter", "shuffled", "constant", "random", "reversed")


@st.composite
def mangled_csv(draw, good: bytes) -> bytes:
    """A good CSV truncated, with lines dropped, duplicated or swapped, or characters changed."""
    lines = good.decode().split("\n")
    how = draw(st.sampled_from(["truncate", "drop", "duplicate", "swap", "edit", "header"]))
    if how == "truncate":
        return good[: draw(st.integers(0, len(good)))]
    i, j = sorted(draw(st.lists(st.integers(0, len(lines) - 1), min_size=2, max_size=2,
                                unique=True)))
    if how == "drop":
        lines = lines[:i] + lines[j:]
    elif how == "duplicate":
        lines = lines[:j] + lines[i:j] + lines[j:]
    elif how == "swap":
        lines[i], lines[j] = lines[j], lines[i]
    elif how == "header":
        lines[0] = draw(st.sampled_from(["x,theta,t", "t,theta", "t,theta,x,x", "T,Theta,X",
                                         "t;theta;x", ""])) or draw(MANGLE)
    else:
        for _ in range(draw(st.integers(1, 8))):
            k = draw(st.integers(0, len(lines) - 1))
            at = draw(st.integers(0, len(lines[k])))
            lines[k] = lines[k][:at] + draw(MANGLE) + lines[k][at + draw(st.integers(0, 3)):]
    return "\n".join(lines).encode()


@st.composite
def numeric_table(draw, theta: np.ndarray, x: np.ndarray) -> bytes:
    """A `t,theta,x` table with a bad or good time column and real, scaled or random data."""
    n = draw(st.integers(0, min(theta.size, 300)))
    kind = draw(st.sampled_from(TIME_KINDS))
    dt = FRAME_DT if kind == "60_hz" else draw(st.floats(1e-4, 1.0))
    t = draw(st.floats(-1e6, 1e6)) + np.arange(n) * dt
    if kind == "jitter":
        t = t + draw(st.floats(1e-4, 0.5)) * dt * np.sin(np.arange(n) * 1.7)
    elif kind == "shuffled":
        t = np.random.default_rng(draw(st.integers(0, 99))).permutation(t)
    elif kind == "constant":
        t = np.full(n, t[0] if n else 0.0)
    elif kind == "random":
        t = np.array(draw(st.lists(st.floats(allow_nan=True, allow_infinity=True),
                                   min_size=n, max_size=n)))
    elif kind == "reversed":
        t = t[::-1]
    columns = []
    for real in (theta[:n], x[:n]):
        source = draw(st.sampled_from(["real", "scaled", "random"]))
        if source == "random":
            columns.append(np.array(draw(st.lists(st.floats(allow_nan=True, allow_infinity=True),
                                                  min_size=n, max_size=n))))
        else:
            columns.append(real * (draw(st.sampled_from([57.29578, 1000.0, -1.0, 0.01]))
                                   if source == "scaled" else 1.0))
    return text(rows(t, *columns))


def test_malformed_demo_files_only_ever_raise_input_error(tmp_path, clean_recording):
    """Random bytes and text, mangled CSVs and tables with bad time columns, fed to ingestion
    (swing-up or balancing): a result or an InputError naming the file, never another error."""
    rec = clean_recording
    good = text(rows(rec.t, rec.theta, rec.x))
    path = tmp_path / "demo.csv"
    tried: Counter[str] = Counter()

    @settings(max_examples=600, deadline=None, database=None, derandomize=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.large_base_example])
    @given(file=st.one_of(st.tuples(st.just("bytes"), st.binary(max_size=4000)),
                          st.tuples(st.just("text"), st.text(max_size=2000).map(str.encode)),
                          st.tuples(st.just("mangled_csv"), mangled_csv(good)),
                          st.tuples(st.just("table"), numeric_table(rec.theta, rec.x))),
           balancing=st.booleans())
    def ingest(file: tuple[str, bytes], balancing: bool) -> None:
        kind, content = file
        path.write_bytes(content)
        try:
            if balancing:
                ingest_balancing(path, 1e-3)
            else:
                ingest_demonstration(path, 0.5, 3.0)
        except InputError as error:
            _assert_one_line_naming(str(error), str(path))
            tried[kind, "refused"] += 1
        else:  # a mangling can leave a valid file (a line edited to another number, ...)
            tried[kind, "accepted"] += 1

    ingest()
    total = sum(tried.values())
    refused = sum(n for (_, outcome), n in tried.items() if outcome == "refused")
    print(f"\nmalformed demo files tried: {total}, refused {refused}: {sorted(tried.items())}")
    assert total >= 600 and refused > 0.8 * total, tried
    assert all(tried[kind, "refused"] > 50 for kind in ("bytes", "text", "mangled_csv", "table"))
