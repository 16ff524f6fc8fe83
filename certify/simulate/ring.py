"""A trajectory's buffers and the whole-buffer operations on them (O(N) each, called rarely).

The ring buffer holds node i of the grid x_i = i dx at slot (head + i) mod (N + 1).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from certify.laws.quantizer import estimate_q_mu
from certify.simulate.borrow import borrowed

__all__ = ["Work", "work_in", "borrow_work", "full_sum", "ring_sum2", "requantize", "w_sup",
           "w_nodes"]


class Work(NamedTuple):
    """One trajectory's arrays: R the node values (a ring for the characteristics schemes), Q
    the quantized ones (or a second buffer), X and Xn the state, S and Sp the sliding predictor
    sum after and before the new node, SR and SRp the same for the unquantized values when Q is
    quantized (for w), scratch tmp, Icum, Y, and wbuf (w at the nodes)."""

    R: np.ndarray
    Q: np.ndarray
    X: np.ndarray
    Xn: np.ndarray
    S: np.ndarray
    Sp: np.ndarray
    SR: np.ndarray
    SRp: np.ndarray
    tmp: np.ndarray
    Icum: np.ndarray
    Y: np.ndarray
    wbuf: np.ndarray


@njit(cache=True, inline="always")
def work_in(a: np.ndarray, n: int, N1: int) -> Work:
    """The buffers cut out of ``a`` (at least 3 N1 + 9 n floats; the kernels pass a
    worker's scratch region of the call's output array, reused by its trajectories: nothing
    allocated per trajectory)."""
    v = 3 * N1
    return Work(a[0:N1], a[N1:2 * N1], a[v:v + n], a[v + n:v + 2 * n], a[v + 2 * n:v + 3 * n],
                a[v + 3 * n:v + 4 * n], a[v + 4 * n:v + 5 * n], a[v + 5 * n:v + 6 * n],
                a[v + 6 * n:v + 7 * n], a[v + 7 * n:v + 8 * n], a[v + 8 * n:v + 9 * n],
                a[2 * N1:3 * N1])


@njit(cache=True, inline="always")
def borrow_work(wk: Work) -> Work:
    """The same buffers as borrowed views (:func:`certify.simulate.borrow.borrowed`)."""
    return Work(borrowed(wk.R), borrowed(wk.Q), borrowed(wk.X), borrowed(wk.Xn),
                borrowed(wk.S), borrowed(wk.Sp), borrowed(wk.SR), borrowed(wk.SRp),
                borrowed(wk.tmp), borrowed(wk.Icum), borrowed(wk.Y), borrowed(wk.wbuf))


@njit(cache=True, inline="always")  # every N steps: at small N the call costs
def full_sum(S: np.ndarray, G: np.ndarray, Q: np.ndarray, head: int, count: int,
             dx: float) -> None:
    """S = sum_{i<count} dx G_i Q[(head+i) mod (N+1)] (summed in the order i = 0, 1, ...).

    The ring is read as its two contiguous runs (no integer division per node); n = 2 keeps
    the two sums in registers.  Same operations in the same order as the plain loop."""
    n = S.shape[0]
    if n == 2:
        s0, s1 = ring_sum2(G, Q, head, count, dx)
        S[0] = s0
        S[1] = s1
        return
    L = Q.shape[0]
    first = min(count, L - head)  # nodes i < first sit at head + i, the others at i - first
    for a in range(n):
        S[a] = 0.0
    for i in range(count):
        v = dx * Q[head + i if i < first else i - first]
        for a in range(n):
            S[a] += G[i, a] * v


@njit(cache=True, inline="always")
def ring_sum2(G: np.ndarray, Q: np.ndarray, head: int, count: int,
              dx: float) -> tuple[float, float]:
    """:func:`full_sum` at n = 2 as scalars: (S_0, S_1), the same operations in the same order."""
    L = Q.shape[0]
    first = min(count, L - head)  # nodes i < first sit at head + i, the others at i - first
    s0 = 0.0
    s1 = 0.0
    for i in range(first):
        v = dx * Q[head + i]
        s0 += G[i, 0] * v
        s1 += G[i, 1] * v
    for i in range(first, count):
        v = dx * Q[i - first]
        s0 += G[i, 0] * v
        s1 += G[i, 1] * v
    return s0, s1


@njit(cache=True)
def requantize(R: np.ndarray, Q: np.ndarray, mu: float, M: float, step: float, pf: bool,
               layer: float) -> None:
    for j in range(R.shape[0]):
        Q[j] = estimate_q_mu(R[j], mu, M, step, pf, layer)


@njit(cache=True)
def w_nodes(wk: Work, head: int, E: np.ndarray, Bv: np.ndarray, Kv: np.ndarray,
            dx: float) -> float:
    """w of eq. backstepping_direct_transformation at every node into ``wk.wbuf`` (trapezoid
    per cell, from the node values wk.R and the state wk.X); returns ||w||_inf."""
    R, X, Icum, Y, tmp = wk.R, wk.X, wk.Icum, wk.Y, wk.tmp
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
        wk.wbuf[i] = w
        if abs(w) > best:
            best = abs(w)
        u_prev = u
    return best


@njit(cache=True)
def w_sup(wk: Work, head: int, E: np.ndarray, Bv: np.ndarray, Kv: np.ndarray,
          dx: float) -> float:
    """||w||_inf of eq. backstepping_direct_transformation on the nodes (O(N n^2))."""
    return w_nodes(wk, head, E, Bv, Kv, dx)
