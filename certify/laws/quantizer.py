"""The uniform quantizer of eq. quantizer_simus, in floats, for the simulator.

q(h) = M for h > M, -M for h < -M, else step * floor(h/step + 1/2), where ``floor`` is either
the usual floor or the paper's strict floor(h) = max{k in Z : k < h} (= ceil(h) - 1).  With a
layer L > 0 the jump at each rounding threshold (k + 1/2) step is replaced by a linear ramp of
width L centred on the threshold (the locally Lipschitz "almost" quantizer of Section 2,
Fig. an_approximate_quantizer); then q = 0 exactly on |h| <= (step - L)/2, as in
certify.quantizers.pair.  The dynamic quantizer is q_mu(h) = mu q(h / mu) (eq. quantizer).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["estimate_q", "estimate_q_mu", "estimate_q_mu_inv"]


@njit(cache=True, inline="always")
def estimate_q(h: float, M: float, step: float, paper_floor: bool, layer: float) -> float:
    """q(h) of eq. quantizer_simus (float estimate)."""
    if h > M:
        return M
    if h < -M:
        return -M
    # h * (1/step): the reciprocal is loop-invariant and hoisted by the compiler (a division
    # per call would dominate the kernel); the rounding differs from h/step only at exact ties
    s = h * (1.0 / step) + 0.5
    if layer > 0.0:
        # distance to the nearest threshold (integers of s) in units of h
        k = np.floor(s + 0.5)  # nearest integer of s: the threshold kind
        d = (s - k) * step  # signed distance in h to threshold k
        half = 0.5 * layer
        if -half < d < half:
            return float(step * ((k - 1.0) + (d + half) / layer))
    if paper_floor:
        return float(step * (np.ceil(s) - 1.0))
    return float(step * np.floor(s))


@njit(cache=True, inline="always")
def estimate_q_mu(v: float, mu: float, M: float, step: float, paper_floor: bool,
                  layer: float) -> float:
    """mu q(v / mu), eq. quantizer."""
    return mu * estimate_q(v / mu, M, step, paper_floor, layer)


@njit(cache=True, inline="always")
def estimate_q_mu_inv(v: float, mu: float, inv_mu: float, M: float, step: float,
                      paper_floor: bool, layer: float) -> float:
    """mu q(v inv_mu) with inv_mu = 1/mu precomputed (the kernels' hot path)."""
    return mu * estimate_q(v * inv_mu, M, step, paper_floor, layer)
