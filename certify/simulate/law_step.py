"""The control law at one grid time, shared by every scheme (dispatch on the law's code).

A scheme forms the predictor integral term K J (of q2(u/mu) or of u, its own quadrature); here
the state term K e^{AD} q1(X/mu) (or K e^{AD} X) is added and the law of
:mod:`certify.laws` applied.  Also the saturation flags of the quantizers at that time.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from certify.laws import fixed, switched_input, switched_state, unquantized
from certify.laws.quantizer import estimate_q_mu_inv
from certify.simulate.schedule import QPar, Zoom, quantizes_measurements

__all__ = ["state_term", "control", "saturation_bits", "dot", "dot_acc"]

_UNQ = unquantized.CODE
_FIX = fixed.CODE
_SWS = switched_state.CODE
_SWI = switched_input.CODE


@njit(cache=True, inline="always")
def dot(c: np.ndarray, X: np.ndarray) -> float:
    """sum_a c_a X_a (left to right; n = 2 written out: a runtime n is not unrolled)."""
    if X.shape[0] == 2:
        return float(c[0] * X[0] + c[1] * X[1])
    s = 0.0
    for a in range(X.shape[0]):
        s += c[a] * X[a]
    return s


@njit(cache=True, inline="always")
def dot_acc(acc: float, c: np.ndarray, X: np.ndarray) -> float:
    """acc + c_0 X_0 + c_1 X_1 + ... (left to right)."""
    if X.shape[0] == 2:
        return float(acc + c[0] * X[0] + c[1] * X[1])
    for a in range(X.shape[0]):
        acc += c[a] * X[a]
    return acc


@njit(cache=True, inline="always")
def state_term(law: int, KeAD: np.ndarray, X: np.ndarray, z: Zoom, qp: QPar) -> float:
    """K e^{AD} q_{1 mu}(X) for the laws quantizing the state, K e^{AD} X otherwise."""
    if quantizes_measurements(law):
        s = 0.0
        for a in range(X.shape[0]):
            s += KeAD[a] * estimate_q_mu_inv(X[a], z.mu, z.imu, qp.M, qp.step, qp.pf,
                                             qp.layer)
        return s
    return dot(KeAD, X)


@njit(cache=True, inline="always")
def control(law: int, closed: bool, KeX: float, KJ: float, mu: float, qp: QPar) -> float:
    """U(t) of the law from its state term and integral term."""
    if law == _UNQ:
        return unquantized.estimate_control(KeX, KJ)
    if law == _FIX:
        return fixed.estimate_control(KeX, KJ)
    if law == _SWS:
        return switched_state.estimate_control(closed, KeX, KJ)
    return switched_input.estimate_control(closed, KeX + KJ, mu, qp.M, qp.step, qp.pf,
                                           qp.layer)


@njit(cache=True, inline="always")
def saturation_bits(law: int, X: np.ndarray, sup_u: float, unom: float, z: Zoom,
                    qp: QPar) -> int:
    """Bit 0: some |X_a / mu| > M (q1); bit 1: ||u||_inf / mu > M (q2), for the laws that
    quantize the measurements; bit 2: |U_nom / mu| > M (qbar, Theorem 2 after t0; ``unom`` is
    NaN at t = 0, where no control is formed)."""
    bits = 0
    if quantizes_measurements(law):
        for a in range(X.shape[0]):
            if abs(X[a] * z.imu) > qp.M:
                bits |= 1
        if sup_u * z.imu > qp.M:
            bits |= 2
    elif law == _SWI and z.closed and abs(unom / z.mu) > qp.M:
        bits |= 4
    return bits
