"""The sliding predictor sum of the characteristics schemes, and w entering at x = D.

S = sum_i dx e^{A(D - x_i)} B Q_i over the nodes (unit weights: a scheme adds its own end
corrections) is advanced in O(n^2) per step instead of O(N n): drop node 0, multiply by
e^{A dx}, add the new node N.  The same sum over the unquantized values gives w(D, t) of eq.
backstepping_direct_transformation, which the transport then carries along the window.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from certify.simulate.context import Ctx
from certify.simulate.law_step import dot

__all__ = ["slide", "add_in", "w_entering", "slide2", "add_in2"]


@njit(cache=True, inline="always")
def slide2(s0: float, s1: float, E: np.ndarray, G0: np.ndarray,
           qout: float) -> tuple[float, float]:
    """:func:`slide` at n = 2 on scalars: (Sp_0, Sp_1) from (S_0, S_1)."""
    t0 = s0 - G0[0] * qout
    t1 = s1 - G0[1] * qout
    return E[0, 0] * t0 + E[0, 1] * t1, E[1, 0] * t0 + E[1, 1] * t1


@njit(cache=True, inline="always")
def add_in2(p0: float, p1: float, B: np.ndarray, qin: float) -> tuple[float, float]:
    """:func:`add_in` at n = 2 on scalars: (S_0, S_1) from (Sp_0, Sp_1)."""
    return p0 + B[0] * qin, p1 + B[1] * qin


@njit(cache=True, inline="always")
def slide(S: np.ndarray, Sp: np.ndarray, tmp: np.ndarray, E: np.ndarray, G0: np.ndarray,
          qout: float) -> None:
    """Sp = e^{A dx} (S - G_0 qout): drop node 0 (qout = dx Q_0) and advance the sum."""
    if S.shape[0] == 2:
        p0, p1 = slide2(S[0], S[1], E, G0, qout)
        Sp[0] = p0
        Sp[1] = p1
        return
    n = S.shape[0]
    for a in range(n):
        tmp[a] = S[a] - G0[a] * qout
    for a in range(n):
        s = 0.0
        for c in range(n):
            s += E[a, c] * tmp[c]
        Sp[a] = s


@njit(cache=True, inline="always")
def add_in(S: np.ndarray, Sp: np.ndarray, B: np.ndarray, qin: float) -> None:
    """S = Sp + B qin: node N (qin = dx Q_N) joins the sum."""
    if S.shape[0] == 2:
        s0, s1 = add_in2(Sp[0], Sp[1], B, qin)
        S[0] = s0
        S[1] = s1
        return
    for a in range(S.shape[0]):
        S[a] = Sp[a] + B[a] * qin


@njit(cache=True, inline="always")
def w_entering(cx: Ctx, X: np.ndarray, W: np.ndarray, K: np.ndarray, KeAD: np.ndarray,
               u_head: float, U: float) -> float:
    """w(D, t_k) = U - K e^{AD} X - K (trapezoid of e^{A(D-y)} B u over [0, D], u(D) = U),
    W the unit-weight sum over nodes 0..N-1 of the unquantized values."""
    return float(U - dot(KeAD, X) - dot(K, W) + cx.kG02 * u_head - cx.kB2 * U)
