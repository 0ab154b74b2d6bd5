"""File I/O between stages: every file appears complete or not at all (write, then rename).

Arrays go to `.npz` (loaded without pickle), scalars and small records to JSON.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import shutil
import tempfile
import zipfile
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.errors import signals_deferred
from stages.vocabulary import (
    BalancePolicy,
    Demonstration,
    Evaluation,
    InputError,
    LearnerState,
    Plan,
    Target,
    TaskModel,
    TrialRecord,
)


def _umask() -> int:
    """The process's file-creation mask (reading it means setting it: set back at once)."""
    umask = os.umask(0)
    os.umask(umask)
    return umask


@contextlib.contextmanager
def atomic_output(path: Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; on success rename it over `path`, else remove it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        # mkstemp makes the file private (0600); give it the permissions of an ordinary file.
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def replaced_folder(folder: Path, whole: bool = True) -> Iterator[Path]:
    """Yield a staging folder beside `folder`; on success its contents replace `folder`'s:
    the whole folder, or with `whole=False` item by item, other items of `folder` kept.

    Moving into place and removing the staging folder hold SIGINT and SIGTERM back, so a second
    Ctrl-C cannot leave a half-moved folder or a stray staging folder.
    """
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}.staging."))
    # mkdtemp makes the folder private (0700); the folder it becomes is an ordinary one.
    os.chmod(staging, 0o777 & ~_umask())
    try:
        yield staging
        with signals_deferred():
            if whole:
                if folder.exists():
                    shutil.rmtree(folder)
                staging.replace(folder)
            else:
                folder.mkdir(parents=True, exist_ok=True)
                for item in staging.iterdir():
                    target = folder / item.name
                    if target.is_dir():
                        shutil.rmtree(target)
                    item.replace(target)
    finally:
        with signals_deferred():
            shutil.rmtree(staging, ignore_errors=True)


def atomic_write(path: Path, write) -> None:
    """Write a file through `write(handle)` so that it appears complete or not at all."""
    with atomic_output(path) as tmp, open(tmp, "wb") as handle:
        write(handle)


def write_bytes(path: Path, data: bytes) -> None:
    """Atomically write a file."""
    atomic_write(path, lambda f: f.write(data))


def write_text(path: Path, text: str) -> None:
    """Atomically write a text file."""
    write_bytes(path, text.encode())


# The DVC metrics and plot files are committed to git, and results differ in their last bits
# between CPUs, so those files print numbers to this precision: `make repro` elsewhere keeps
# the tree clean.
PRINTED_DIGITS = 6


def printed(value: Any) -> Any:
    """A finite float to PRINTED_DIGITS significant digits (-0.0 as 0.0); others unchanged."""
    if isinstance(value, float) and np.isfinite(value):
        return float(f"{value:.{PRINTED_DIGITS}g}") + 0.0
    return value


def printed_fixed(value: float) -> str:
    """A sample of a time series to PRINTED_DIGITS decimals (its values cross zero, where
    significant digits would print noise), -0 as 0."""
    return f"{round(float(value), PRINTED_DIGITS) + 0.0:.{PRINTED_DIGITS}f}"


def write_json(path: Path, value: Any) -> None:
    """Atomically write JSON (NaN becomes null)."""
    write_text(path, json.dumps(_jsonable(value), indent=2, sort_keys=False) + "\n")


def read_json(path: Path) -> Any:
    """Read a JSON file written by `write_json`."""
    return json.loads(Path(path).read_text())


def write_npz(path: Path, **arrays: Any) -> None:
    """Atomically write arrays to an `.npz`."""
    atomic_write(path, lambda f: np.savez(f, **{k: np.asarray(v) for k, v in arrays.items()}))


# What numpy raises for a file that is not an intact archive of plain arrays.
_NPZ_ERRORS = (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error)


class NpzArrays(dict):
    """The arrays of one `.npz` by name; a missing name is an InputError naming the file."""

    def __init__(self, path: Path, arrays: dict[str, np.ndarray]) -> None:
        """Arrays read from `path`."""
        super().__init__(arrays)
        self.path = path

    def __missing__(self, key: str) -> np.ndarray:
        raise InputError(f"{self.path}: no array {key!r}, expected one in this .npz")


def read_npz(path: Path) -> NpzArrays:
    """Read an `.npz` without pickle: anything but an intact archive of arrays is an InputError."""
    try:
        data = np.load(path, allow_pickle=False)
        if isinstance(data, np.lib.npyio.NpzFile):
            with data:
                return NpzArrays(Path(path), {k: data[k] for k in data.files})
    except _NPZ_ERRORS as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InputError(f"{path}: not a readable .npz of arrays without pickle ({reason})"
                         ) from None
    raise InputError(f"{path}: a single .npy array, expected an .npz archive of arrays")


def _jsonable(value: Any) -> Any:
    """Plain JSON types for dataclasses, numpy scalars/arrays and NaN."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return _jsonable(dataclasses.asdict(value))
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        return _jsonable(value.item())
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def save_demonstration(path: Path, demo: Demonstration) -> None:
    """Write an ingested demonstration."""
    write_npz(path, source=demo.source, t=demo.t, states=demo.states, accel=demo.accel,
              transition=demo.transition)


def load_demonstration(path: Path) -> Demonstration:
    """Read an ingested demonstration."""
    d = read_npz(path)
    return Demonstration(source=str(d["source"]), t=d["t"], states=d["states"], accel=d["accel"],
                         transition=int(d["transition"]))


def save_plan(path: Path, plan: Plan) -> None:
    """Write a plan with its target."""
    write_npz(path, kind=plan.kind, accel=plan.accel, states=plan.states,
              target_states=plan.target.states, target_accel=plan.target.accel,
              delta_theta=plan.target.delta_theta, c=plan.target.c,
              terminal_velocity=plan.target.terminal_velocity, knots=plan.knots,
              cost=plan.cost, iterations=plan.iterations, reaches_capture=plan.reaches_capture)


def load_plan(path: Path) -> Plan:
    """Read a plan."""
    d = read_npz(path)
    target = Target(states=d["target_states"], accel=d["target_accel"],
                    delta_theta=float(d["delta_theta"]), c=float(d["c"]),
                    terminal_velocity=float(d["terminal_velocity"]))
    return Plan(kind=str(d["kind"]), accel=d["accel"], states=d["states"], target=target,
                knots=d["knots"], cost=float(d["cost"]), iterations=int(d["iterations"]),
                reaches_capture=bool(d["reaches_capture"]))


def save_record(path: Path, record: TrialRecord) -> None:
    """Write a trial record."""
    write_npz(path, **record.arrays())


def load_record(path: Path) -> TrialRecord:
    """Read a trial record."""
    d = read_npz(path)
    fields = {f.name for f in dataclasses.fields(TrialRecord)}
    values = {k: d[k] for k in fields}
    values["switch_frame"] = int(values["switch_frame"])
    values["open_loop_frames"] = int(values["open_loop_frames"])
    return TrialRecord(**values)


def load_model(path: Path) -> TaskModel:
    """Read a task model from its JSON."""
    d = read_json(path)["task_model"]
    return TaskModel(**d)


def load_estimator_length(path: Path) -> float:
    """Read the estimator's pendulum length (m) the fit stage chose from the model JSON."""
    return float(read_json(path)["estimator_length_m"])


def load_balance(path: Path) -> BalancePolicy:
    """Read the balance policy from the model JSON."""
    d = read_json(path)["balance"]
    servo, hold = d.get("servo"), d.get("hold_gain")
    return BalancePolicy(coefficients=np.array(d["coefficients"]), gain=np.array(d["gain"]),
                         servo=None if servo is None else np.array(servo),
                         hold_gain=None if hold is None else np.array(hold),
                         hold_after_frames=int(d.get("hold_after_frames", 0)))


def load_evaluation(path: Path) -> Evaluation:
    """Read an evaluation."""
    d = read_json(path)
    return Evaluation(**{f.name: d[f.name] for f in dataclasses.fields(Evaluation)})


def load_learner(path: Path) -> LearnerState:
    """Read the learner state carried between trials."""
    return LearnerState(**read_json(path))
