"""The nonparametric task model (§4): LWR on the training rows, its settings and its fit.

LWR (`stages.fit.lwr`) predicts theta_dot[k+1] from (theta, theta_dot, x, x_dot, x_ddot)
without Eq. 1's structure, its bandwidths tuned by cross-validation and then widened by the
oversmoothing factor the planner needs (§7).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from stages.fit.parametric import model_angle
from stages.fit.rows import THETA_DOT_K, THETA_DOT_NEXT, THETA_K, TRIAL, U_K
from stages.vocabulary import LWR_INPUTS, TaskModel

if TYPE_CHECKING:
    from stages.fit.lwr import BandwidthSearch, LocallyWeightedRegression


# The nonparametric model's inputs are LWR_INPUTS, in the order of its bandwidths; theta is
# an angle.
LWR_PERIODIC = (0,)


@dataclass(frozen=True)
class LocalModelSettings:
    """The nonparametric model's hyperparameters and search (conf/model/lwr/default.yaml)."""

    ridge: float
    cutoff: float
    oversmoothing: float
    search: BandwidthSearch
    bandwidths: tuple[float, ...] | None  # fixed instead of cross-validated
    inputs: tuple[str, ...]  # the candidate inputs; the others are left out
    required: tuple[str, ...]  # inputs cross-validation may not leave out
    local_form: str  # "control_affine" or "linear" (see `affine_input`)


def lwr_data(rows: np.ndarray, angle_at: str) -> tuple[np.ndarray, np.ndarray]:
    """LWR inputs (theta, theta_dot, x, x_dot, u) and targets theta_dot[k+1] - theta_dot[k].

    The model predicts theta_dot[k+1] as theta_dot[k] plus the locally weighted estimate of
    the change, so that shrinking a local fit (ridge, oversmoothing) shrinks it towards "the
    velocity stays" rather than towards the mean velocity of the neighbours. The angle input
    is taken where `angle_at` says (`stages.fit.model_angle`): a frame's change of velocity
    comes from the forces over the frame, and in the fast upswing the angle moves by a tenth
    of a radian within one.
    """
    inputs = rows[:, THETA_K:U_K + 1].copy()  # theta, theta_dot, x, x_dot, u: adjacent columns
    inputs[:, 0] = model_angle(inputs[:, 0], inputs[:, 1], angle_at)
    return inputs, rows[:, THETA_DOT_NEXT] - rows[:, THETA_DOT_K]


def local_model(model: TaskModel, rows: np.ndarray) -> LocallyWeightedRegression:
    """The fitted LWR estimator of a nonparametric task model on its training rows."""
    # Imported here: stages.fit.lwr loads scikit-learn (1.1 s), which Eq. 1 never needs.
    from stages.fit.lwr import LocallyWeightedRegression

    inputs, targets = lwr_data(rows, model.angle_at)
    # JSON has no infinity: an input left out is stored as null.
    bandwidths = tuple(np.inf if model.bandwidths[name] is None else model.bandwidths[name]
                       for name in LWR_INPUTS)
    return LocallyWeightedRegression(
        bandwidths=bandwidths, periodic=LWR_PERIODIC, ridge=model.ridge, cutoff=model.cutoff,
        affine_in=affine_input(model.local_form),
    ).fit(inputs, targets)


def affine_input(local_form: str | None) -> int | None:
    """The LWR input the local models are affine in: the control u, for "control_affine".

    A generic assumption about a mechanical system driven by a force or acceleration (its
    response is affine in the drive, with a gain that depends on the state), not Eq. 1: a
    local linear model takes the hand's effect as the same wherever its neighbours are,
    and beyond the data, where the planner goes, that is wrong: it mispredicts the energy
    the next trial's commands bring at the transition more than a control-affine one does.
    """
    if local_form in (None, "linear"):
        return None
    if local_form == "control_affine":
        return LWR_INPUTS.index("u")
    raise ValueError(f"unknown local model form {local_form!r}")


def fit_nonparametric(rows: np.ndarray, settings: LocalModelSettings, angle_at: str
                      ) -> TaskModel:
    """§4: LWR bandwidths by cross-validation (or fixed), times the oversmoothing factor (§7),
    on the angle taken where `angle_at` says (`lwr_data`)."""
    # Imported here: stages.fit.lwr loads scikit-learn (1.1 s), which Eq. 1 never needs.
    from stages.fit.lwr import tune_bandwidths

    inputs, targets = lwr_data(rows, angle_at)
    if settings.bandwidths is None:
        used = np.isin(LWR_INPUTS, settings.inputs)
        tuned, rmse = tune_bandwidths(inputs, targets, LWR_PERIODIC, settings.ridge,
                                      settings.search, groups=rows[:, TRIAL], used=used,
                                      required=np.isin(LWR_INPUTS, settings.required),
                                      affine_in=affine_input(settings.local_form))
    else:
        tuned, rmse = np.asarray(settings.bandwidths, dtype=float), None
    return TaskModel(
        kind="nonparametric", alpha1=None, alpha2=None, n_frames=int(len(rows)), angle_at=angle_at,
        cv_bandwidths=dict(zip(LWR_INPUTS, tuned.tolist(), strict=True)),
        bandwidths=dict(zip(LWR_INPUTS, (tuned * settings.oversmoothing).tolist(), strict=True)),
        cv_rmse=rmse, ridge=settings.ridge, cutoff=settings.cutoff,
        local_form=settings.local_form,
    )
