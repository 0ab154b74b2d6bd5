"""File I/O between stages: every file appears complete or not at all (`pipeline.atomic`).

Arrays go to `.npz` (loaded without pickle), scalars and small records to JSON.
"""

from __future__ import annotations

import dataclasses
import json
import zipfile
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.atomic import atomic_write, write_text
from stages.errors import InputError
from stages.vocabulary import (
    ArrivalBand,
    BalancePolicy,
    Demonstration,
    Evaluation,
    LearnerState,
    PendulumLosses,
    Plan,
    Target,
    TaskModel,
    TrialRecord,
)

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


def write_database(path: Path, rows: np.ndarray, hand_from: str,
                   hand_residuals: Sequence[float] = (np.nan, np.nan)) -> None:
    """The training database: the rows, what their u is (`model.hand_from`; auto until the
    first trial decides) and the Eq. 1 residuals (commands, encoders) auto decided on."""
    write_npz(path, rows=rows, hand_from=hand_from,
              hand_residuals=np.asarray(hand_residuals, dtype=float))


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
    """Write a plan with its target (and the catchable band it was chosen from, if any)."""
    target, band = plan.target, plan.target.band
    banded = {} if band is None else {
        "band_parameter": band.parameter, "band_values": np.asarray(band.values),
        "band_caught": np.asarray(band.caught),
        "band_ends": np.array([np.nan if v is None else v for v in (
            band.low, band.high, band.energy_low, band.energy_high, band.centre)])}
    write_npz(path, kind=plan.kind, accel=plan.accel, states=plan.states,
              target_states=target.states, target_accel=target.accel,
              delta_theta=target.delta_theta, c=target.c,
              terminal_velocity=target.terminal_velocity, base_c=target.base_c,
              base_delta_theta=target.base_delta_theta,
              aim_energy=np.nan if target.aim_energy is None else target.aim_energy,
              knots=plan.knots, cost=plan.cost, iterations=plan.iterations,
              reaches_capture=plan.reaches_capture, **banded)


def load_plan(path: Path) -> Plan:
    """Read a plan."""
    d = read_npz(path)
    # Read first: a file that is no plan at all is named by the arrays every plan has.
    states, accel = d["target_states"], d["target_accel"]
    band = None
    if "band_values" in d:
        ends = [None if np.isnan(v) else float(v) for v in d["band_ends"]]
        band = ArrivalBand(str(d["band_parameter"]), tuple(d["band_values"].tolist()),
                           tuple(d["band_caught"].tolist()), *ends)
    aim = float(d["aim_energy"])
    target = Target(states=states, accel=accel,
                    delta_theta=float(d["delta_theta"]), c=float(d["c"]),
                    terminal_velocity=float(d["terminal_velocity"]), base_c=float(d["base_c"]),
                    base_delta_theta=float(d["base_delta_theta"]),
                    aim_energy=None if np.isnan(aim) else aim, band=band)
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


def load_estimator_losses(path: Path) -> PendulumLosses:
    """Read the estimator pendulum's losses the fit stage chose from the model JSON."""
    return PendulumLosses(**read_json(path)["estimator_losses"])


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
