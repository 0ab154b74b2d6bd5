"""Names of `stages.fit`, loaded on first use (`lazy_loader`): see `__init__.py`."""

from .balance import balance_gain, fit_balance
from .bandwidths import BandwidthSearch
from .closed_loop import balance_system, catch_hand_response
from .hand_source import HAND_SOURCES, hand_source
from .losses import fit_losses
from .nonparametric import (
    LWR_PERIODIC,
    LocalModelSettings,
    affine_input,
    fit_nonparametric,
    local_model,
    lwr_data,
)
from .parametric import (
    eq1_regression_data,
    eq1_residual,
    fit_parametric,
    model_angle,
    window_sums,
)
from .regression import linear_coefficients
from .rows import (
    FRAME,
    ROW_COLUMNS,
    THETA_DOT_K,
    THETA_DOT_NEXT,
    THETA_K,
    THETA_NEXT,
    TRIAL,
    U_K,
    TrialSmoothing,
    training_rows,
)
from .servo import fit_servo, plannable_servo
from .task_model import fit_task_model

__all__ = [
    "FRAME", "HAND_SOURCES", "LWR_PERIODIC", "BandwidthSearch", "LocalModelSettings",
    "ROW_COLUMNS",
    "THETA_DOT_K", "THETA_DOT_NEXT", "THETA_K", "THETA_NEXT", "TRIAL", "TrialSmoothing", "U_K",
    "affine_input",
    "balance_gain", "balance_system", "catch_hand_response", "eq1_regression_data",
    "eq1_residual", "fit_balance", "fit_losses", "fit_nonparametric", "fit_parametric", "fit_servo",
    "fit_task_model", "hand_source", "linear_coefficients", "local_model", "lwr_data",
    "model_angle", "plannable_servo", "training_rows", "window_sums",
]
