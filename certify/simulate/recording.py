"""What a kernel records at a grid time (shared by every scheme).

:class:`Sample` holds a grid time's scalars; :func:`record` writes the always-recorded ones
(X, U, mu, |X| + ||u||_inf) and those the plan's flags ask for (:class:`certify.simulate.state.
Signal`) into sample r of trajectory b.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from certify.simulate.state import SATURATION, U_SUP, W_SUP, X_NORM, Rec

__all__ = ["Sample", "norm2", "record", "finish", "rec_step"]


class Sample(NamedTuple):
    """U = u(D, t); mu; norm = |X| + ||u||_inf; nx = |X|; sup_u = ||u||_inf; w_inf =
    ||w||_inf (sliding); sat: the quantizers' saturation bits since the previous sample."""

    U: float
    mu: float
    norm: float
    nx: float
    sup_u: float
    w_inf: float
    sat: int


@njit(cache=True, inline="always")
def rec_step(r: int, steps: int, n_rec: int) -> int:
    """The grid step of recorded sample r: (r steps) // n_rec for r = 0..n_rec (the first and
    the last grid time included, spacings differing by at most one step; uniform when n_rec
    divides steps); -1 (no step) after the last."""
    if r > n_rec:
        return -1
    if n_rec == 0:
        return 0
    return (r * steps) // n_rec


@njit(cache=True, inline="always")
def norm2(X: np.ndarray) -> float:
    """|X| (n = 2 written out: a runtime n is not unrolled)."""
    if X.shape[0] == 2:
        return math.sqrt(X[0] * X[0] + X[1] * X[1])
    s = 0.0
    for a in range(X.shape[0]):
        s += X[a] * X[a]
    return math.sqrt(s)


@njit(cache=True, inline="always")
def record(rec: Rec, flags: int, b: int, r: int, X: np.ndarray, s: Sample) -> None:
    """Recorded sample r of trajectory b."""
    for a in range(X.shape[0]):
        rec.X[b, r, a] = X[a]
    rec.U[b, r] = s.U
    rec.mu[b, r] = s.mu
    rec.norm[b, r] = s.norm
    if flags & X_NORM:
        rec.x_norm[b, r] = s.nx
    if flags & U_SUP:
        rec.u_sup[b, r] = s.sup_u
    if flags & W_SUP:
        rec.w_inf[b, r] = s.w_inf
    if flags & SATURATION:
        for c in range(3):
            rec.sat[b, r, c] = (s.sat >> c) & 1


@njit(cache=True, inline="always")
def finish(rec: Rec, b: int, X: np.ndarray, R: np.ndarray, head: int, nm: float,
           t0: float, nsw: int) -> None:
    """Final state and node values (node i at ring slot (head + i) mod (N + 1)), the largest
    norm, t0 and the switch count."""
    N1 = R.shape[0]
    for a in range(X.shape[0]):
        rec.X_end[b, a] = X[a]
    for i in range(N1):
        rec.u_end[b, i] = R[(head + i) % N1]
    rec.norm_max[b] = nm
    rec.t0[b] = t0
    rec.sw_n[b] = nsw
