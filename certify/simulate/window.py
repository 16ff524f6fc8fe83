"""Sliding maxima over the delay window: monotone deques, O(1) amortised per step.

The window at step k holds the stream indices k .. k + N (node i carries stream k + i).  Three
deques ride on it: the maximum and minimum of u (so that, q being nondecreasing,
||q(u/mu)||_inf = max(|q(max u/mu)|, |q(min u/mu)|) and ||u||_inf = max(|max u|, |min u|)) and
the maximum of |w| (eq. backstepping_direct_transformation: w is transported like u, so a value
entering at x = D stays the node value of its stream index).  Each deque is a ring of
``len(values)`` slots; :class:`Window` carries the heads and counts between steps.

The per-step functions take the arrays themselves, not the :class:`Deques` tuple: numba
reference-counts every member of a tuple of arrays handed to a function, which in the time loop
costs more than the step (plain calls, inlined by LLVM, keep the loop free of it).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from certify.simulate.borrow import borrowed

__all__ = ["Window", "Deques", "new_deques", "borrow_deques", "window_start", "window_push",
           "window_evict", "push_max", "push_min", "evict", "push_w"]


class Window(NamedTuple):
    """Head slot and length of the max-u, min-u and max-|w| deques."""

    hmax: int
    nmax: int
    hmin: int
    nmin: int
    hw: int
    nw: int


class Deques(NamedTuple):
    """Values and stream indices of the three deques (``cap`` slots each)."""

    vmax: np.ndarray
    imax: np.ndarray
    vmin: np.ndarray
    imin: np.ndarray
    vw: np.ndarray
    iw: np.ndarray


@njit(cache=True)
def new_deques(cap: int) -> Deques:
    """Two allocations (values, indices), cut into the three deques."""
    v = np.empty(3 * cap)
    i = np.empty(3 * cap, dtype=np.int64)
    return Deques(v[0:cap], i[0:cap], v[cap:2 * cap], i[cap:2 * cap], v[2 * cap:],
                  i[2 * cap:])


@njit(cache=True, inline="always")
def borrow_deques(d: Deques) -> Deques:
    """The same deques as borrowed views (:func:`certify.simulate.borrow.borrowed`)."""
    return Deques(borrowed(d.vmax), borrowed(d.imax), borrowed(d.vmin), borrowed(d.imin),
                  borrowed(d.vw), borrowed(d.iw))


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
def evict(di: np.ndarray, h: int, cnt: int, k: int) -> tuple[int, int]:
    """Drop the front if its stream index left the window (< k): one per step suffices."""
    if cnt > 0 and di[h] < k:
        h += 1
        cnt -= 1
        if h == di.shape[0]:
            h = 0
    return h, cnt


@njit(cache=True)
def window_start(d: Deques, R: np.ndarray) -> Window:
    """The u deques over the initial node values R[0..N] (stream indices 0..N)."""
    nmax = 0
    nmin = 0
    for j in range(R.shape[0]):
        v = R[j]
        nmax = push_max(d.vmax, d.imax, 0, nmax, v, j)
        nmin = push_min(d.vmin, d.imin, 0, nmin, v, j)
    return Window(0, nmax, 0, nmin, 0, 0)


@njit(cache=True, inline="always")
def window_push(vmax: np.ndarray, imax: np.ndarray, vmin: np.ndarray, imin: np.ndarray,
                w: Window, v: float, j: int) -> Window:
    """u(D, t_k) = v enters as stream index j = k + N."""
    nmax = push_max(vmax, imax, w.hmax, w.nmax, v, j)
    nmin = push_min(vmin, imin, w.hmin, w.nmin, v, j)
    return Window(w.hmax, nmax, w.hmin, nmin, w.hw, w.nw)


@njit(cache=True, inline="always")
def push_w(vw: np.ndarray, iw: np.ndarray, w: Window, absw: float, j: int) -> Window:
    """|w| of stream index j enters the |w| deque."""
    return Window(w.hmax, w.nmax, w.hmin, w.nmin, w.hw, push_max(vw, iw, w.hw, w.nw, absw, j))


@njit(cache=True, inline="always")
def window_evict(imax: np.ndarray, imin: np.ndarray, iw: np.ndarray, w: Window, k: int,
                 with_w: bool) -> Window:
    """Step k: stream index k - 1 leaves the window."""
    hmax, nmax = evict(imax, w.hmax, w.nmax, k)
    hmin, nmin = evict(imin, w.hmin, w.nmin, k)
    hw, nw = w.hw, w.nw
    if with_w:
        hw, nw = evict(iw, hw, nw, k)
    return Window(hmax, nmax, hmin, nmin, hw, nw)
