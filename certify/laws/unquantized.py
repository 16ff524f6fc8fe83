"""Nominal (unquantized) predictor feedback, eq. nominalU.

U_nom(t) = K int_0^D e^{A(D-y)} B u(y,t) dy + K e^{AD} X(t), applied for every t > 0.  After
t = D the closed loop obeys dX/dt = (A + BK) X exactly (the delay is compensated), which the
convergence tests use as the exact solution.
"""

from __future__ import annotations

from typing import Final

from numba import njit

__all__ = ["CODE", "PAPER_REF", "estimate_control"]

CODE: Final = 0
PAPER_REF: Final = "eq. nominalU"


@njit(cache=True, inline="always")
def estimate_control(KeAD_X: float, KJ: float) -> float:
    """U_nom = K e^{AD} X + K J with J the predictor integral (eq. nominalU)."""
    return KeAD_X + KJ
