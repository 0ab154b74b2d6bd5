"""How the balance policy is designed (§5): its settings, apart from the LQR that uses them.

A module of its own so that the steps that only read the settings (evaluate's trial smoothing,
say) do not load python-control.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BalanceDesign:
    """How the balance policy is designed: Eq. 4 weights for the catch (and, optionally,
    others for holding the pendulum once the catch is over) and the form of Eq. 3's fit."""

    q: list[float]
    r: float
    hand_state_terms: bool  # fit Eq. 3's x and x_dot terms (the paper's), or hold them at 0
    hold_q: list[float] | None = None  # Eq. 4 weights from hold_after_frames on; None: q
    hold_after_frames: int = 0
