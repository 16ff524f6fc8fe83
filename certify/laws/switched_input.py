"""Switched predictor feedback under input quantization (Theorem 2).

U(t) = 0 for 0 <= t <= t0bar and U(t) = mu(t) qbar(U_nom(t)/mu(t)) for t > t0bar (eq.
control_quantizerinput), U_nom of eq. nominalU from the unquantized X and u, mu of eq.
switching_parameterinput (same schedule as :mod:`certify.laws.zoom`), and t0bar the first grid
time at which eq. bound_in_time_t0input holds:

    |X| + ||u||_inf <= (M Mbar / M3) mu.
"""

from __future__ import annotations

from typing import Final

from numba import njit

from certify.laws.quantizer import estimate_q_mu

__all__ = ["CODE", "PAPER_REF", "estimate_control", "estimate_event"]

CODE: Final = 3
PAPER_REF: Final = "eqs. control_quantizerinput, switching_parameterinput, bound_in_time_t0input"


@njit(cache=True, inline="always")
def estimate_control(closed: bool, U_nom: float, mu: float, M: float, step: float,
                     paper_floor: bool, layer: float) -> float:
    """Eq. control_quantizerinput: 0 up to t0bar, qbar_mu(U_nom) afterwards."""
    if not closed:
        return 0.0
    return estimate_q_mu(U_nom, mu, M, step, paper_floor, layer)


@njit(cache=True, inline="always")
def estimate_event(norm_X: float, sup_u: float, mu: float, coeff: float) -> bool:
    """Eq. bound_in_time_t0input with ``coeff`` = M Mbar / M3."""
    return norm_X + sup_u <= coeff * mu
