"""Switched predictor feedback under state quantization (Theorem 1).

U(t) = 0 for 0 <= t <= t0 and U(t) = K P_{mu(t)}(X(t), u(., t)) for t > t0 (eq.
control_quantizer), with P_mu of eq. predictor_quantizer and mu of eq. switching_parameter
(:mod:`certify.laws.zoom`).  t0 is the first (grid) time at which eq. first_time_t0 holds:

    |mu q1(X/mu)| + ||mu q2(u/mu)||_inf <= (M Mbar - Delta) mu,

evaluated from the *quantized* measurements only.  ``Delta`` here is the P1 constant of the pair
(X, u): Delta_P when the constants come from the theorem, the printed Delta = M/100 for an
as-printed run.
"""

from __future__ import annotations

from typing import Final

from numba import njit

__all__ = ["CODE", "PAPER_REF", "estimate_control", "estimate_event"]

CODE: Final = 2
PAPER_REF: Final = "eqs. control_quantizer, predictor_quantizer, switching_parameter, first_time_t0"


@njit(cache=True, inline="always")
def estimate_control(closed: bool, KeAD_qX: float, KJq: float) -> float:
    """Eq. control_quantizer: 0 up to t0, K P_mu afterwards."""
    if not closed:
        return 0.0
    return KeAD_qX + KJq


@njit(cache=True, inline="always")
def estimate_event(norm_qX: float, sup_qu: float, mu: float, rhs: float) -> bool:
    """Eq. first_time_t0 divided by mu > 0: |q1(X/mu)| + ||q2(u/mu)|| <= M Mbar - Delta.

    ``norm_qX`` = |q1(X/mu)|, ``sup_qu`` = ||q2(u/mu)||_inf, ``rhs`` = M Mbar - Delta.
    """
    return norm_qX + sup_qu <= rhs
