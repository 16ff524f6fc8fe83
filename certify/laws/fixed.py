"""The quantized predictor law with a fixed zoom mu (the paper's Figs. 3 and 4).

U(t) = mu K int_0^D e^{A(D-y)} B q(u(y,t)/mu) dy + mu K e^{AD} q(X(t)/mu) for every t > 0,
i.e. eq. predictor_quantizer with a constant mu and no zoom (captions of Figs.
fixed_zoom_variable_small and fixed_zoom_variable_large, mu = 0.1 and 100).
"""

from __future__ import annotations

from typing import Final

from numba import njit

__all__ = ["CODE", "PAPER_REF", "estimate_control"]

CODE: Final = 1
PAPER_REF: Final = "captions of Figs. fixed_zoom_variable_small/large (eq. predictor_quantizer)"


@njit(cache=True, inline="always")
def estimate_control(KeAD_qX: float, KJq: float) -> float:
    """K P_mu(X, u) with q_{1 mu}(X) and the integral of q_{2 mu}(u) already formed."""
    return KeAD_qX + KJq
