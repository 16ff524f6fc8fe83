"""Whole-buffer operations of the characteristics kernel (O(N) each, called rarely).

The ring buffer holds node i of the grid x_i = i dx at slot (head + i) mod (N + 1).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from certify.laws.quantizer import estimate_q_mu

__all__ = ["full_sum", "requantize", "w_sup", "push_max", "push_min", "record", "finish"]


@njit(cache=True)
def full_sum(S: np.ndarray, G: np.ndarray, Q: np.ndarray, head: int, count: int,
              dx: float) -> None:
    """S = sum_{i<count} dx G_i Q[(head+i) mod (N+1)]."""
    n = S.shape[0]
    L = Q.shape[0]
    for a in range(n):
        S[a] = 0.0
    for i in range(count):
        v = dx * Q[(head + i) % L]
        for a in range(n):
            S[a] += G[i, a] * v


@njit(cache=True)
def requantize(R: np.ndarray, Q: np.ndarray, mu: float, M: float, step: float, pf: bool,
                layer: float) -> None:
    for j in range(R.shape[0]):
        Q[j] = estimate_q_mu(R[j], mu, M, step, pf, layer)


@njit(cache=True)
def w_sup(R: np.ndarray, head: int, X: np.ndarray, E: np.ndarray, Bv: np.ndarray,
           Kv: np.ndarray, dx: float, Icum: np.ndarray, Y: np.ndarray,
           tmp: np.ndarray) -> float:
    """||w||_inf of eq. backstepping_direct_transformation on the nodes (trapezoid per cell)."""
    n = X.shape[0]
    L = R.shape[0]
    for a in range(n):
        Icum[a] = 0.0
        Y[a] = X[a]
    best = 0.0
    u_prev = 0.0
    for i in range(L):
        u = R[(head + i) % L]
        if i > 0:
            # Icum <- e^{A dx} (Icum + dx/2 B u_prev) + dx/2 B u ;  Y <- e^{A dx} Y.
            # tmp holds Icum + dx/2 B u_prev until every row of the product has read it (it
            # used to be overwritten row by row with e^{A dx} Y, which corrupted ||w|| whenever
            # e^{A dx} has an entry below the diagonal)
            for a in range(n):
                tmp[a] = Icum[a] + 0.5 * dx * Bv[a] * u_prev
            for a in range(n):
                s = 0.0
                for b in range(n):
                    s += E[a, b] * tmp[b]
                Icum[a] = s + 0.5 * dx * Bv[a] * u
            for a in range(n):
                s2 = 0.0
                for b in range(n):
                    s2 += E[a, b] * Y[b]
                tmp[a] = s2
            for a in range(n):
                Y[a] = tmp[a]
        w = u
        for a in range(n):
            w -= Kv[a] * (Icum[a] + Y[a])
        if abs(w) > best:
            best = abs(w)
        u_prev = u
    return best


@njit(cache=True, inline="always")
def push_max(dv: np.ndarray, di: np.ndarray, h: int, cnt: int, v: float, j: int) -> int:
    """Push (v, stream index j) on a monotone max-deque (ring of len(dv) slots from h);
    returns the new count.  The front then holds the window maximum."""
    cap = dv.shape[0]
    while cnt > 0:
        pos = h + cnt - 1
        if pos >= cap:
            pos -= cap
        if dv[pos] <= v:
            cnt -= 1
        else:
            break
    pos = h + cnt
    if pos >= cap:
        pos -= cap
    dv[pos] = v
    di[pos] = j
    return cnt + 1


@njit(cache=True, inline="always")
def push_min(dv: np.ndarray, di: np.ndarray, h: int, cnt: int, v: float, j: int) -> int:
    """As :func:`push_max` for the window minimum."""
    cap = dv.shape[0]
    while cnt > 0:
        pos = h + cnt - 1
        if pos >= cap:
            pos -= cap
        if dv[pos] >= v:
            cnt -= 1
        else:
            break
    pos = h + cnt
    if pos >= cap:
        pos -= cap
    dv[pos] = v
    di[pos] = j
    return cnt + 1


@njit(cache=True, inline="always")
def record(b: int, r: int, X: np.ndarray, U: float, mu: float, norm: float,
           rec_X: np.ndarray, rec_U: np.ndarray, rec_mu: np.ndarray,
           rec_norm: np.ndarray) -> None:
    """Recorded sample r of trajectory b (the kernels' common output)."""
    for a in range(X.shape[0]):
        rec_X[b, r, a] = X[a]
    rec_U[b, r] = U
    rec_mu[b, r] = mu
    rec_norm[b, r] = norm


@njit(cache=True, inline="always")
def finish(b: int, X: np.ndarray, R: np.ndarray, head: int, X_end: np.ndarray,
           u_end: np.ndarray) -> None:
    """Final state and node values (node i at ring slot (head + i) mod (N + 1))."""
    N1 = R.shape[0]
    for a in range(X.shape[0]):
        X_end[b, a] = X[a]
    for i in range(N1):
        u_end[b, i] = R[(head + i) % N1]
