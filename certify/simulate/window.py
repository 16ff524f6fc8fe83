"""Sliding maxima over the delay window, O(1) amortised per step and without data-dependent
branches.

The window at step k holds the stream indices k .. k + N (node i carries stream k + i), L =
N + 1 of them.  We need the maximum and minimum of u over it (so that, q being nondecreasing,
||q(u/mu)||_inf = max(|q(max u/mu)|, |q(min u/mu)|) and ||u||_inf = max(|max u|, |min u|)) and
the maximum of |w| (eq. backstepping_direct_transformation: w is transported like u, so a value
entering at x = D stays the node value of its stream index).

Cut the stream into blocks of L indices, block c = cL .. cL + N.  At a step k = cL + o the
window is the tail o .. N of block c and the first o values of block c + 1.  So when a block
is complete (o = 0: the window is exactly that block, which the ring buffer then holds in
order, node i at slot i) its suffix maxima and minima are formed once (O(L), every L steps);
in between each new value only updates the running maximum and minimum of the next block's
values (:class:`Window`).  The window's maximum is max(suffix[o], running maximum).  Maxima and
minima of the same values whatever the order: the result equals that of any other exact sliding
maximum (a monotone deque, as used before, whose pops were data-dependent branches).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from certify.simulate.borrow import borrowed

__all__ = ["Window", "Suffixes", "new_suffixes", "suffixes_in", "borrow_suffixes", "window_start",
           "window_push", "w_start", "push_w", "u_max", "u_min", "w_max"]

_INF = np.inf


class Window(NamedTuple):
    """o = k mod L, the window's offset in its block; hmax, hmin, hw: max u, min u and max |w|
    over the values of the next block entered so far (-inf / +inf when none)."""

    o: int
    hmax: float
    hmin: float
    hw: float


class Suffixes(NamedTuple):
    """Per node i of the current block: max and min of u over nodes i..N, max of |w| over
    nodes i..N; and |w| by stream index mod L (w has no ring buffer of its own)."""

    smax: np.ndarray
    smin: np.ndarray
    sw: np.ndarray
    wr: np.ndarray


@njit(cache=True)
def new_suffixes(L: int) -> Suffixes:
    """One allocation, cut into the four arrays of L slots."""
    return suffixes_in(np.empty(4 * L), L)


@njit(cache=True, inline="always")
def suffixes_in(v: np.ndarray, L: int) -> Suffixes:
    """The four arrays of L slots cut out of ``v`` (at least 4 L floats)."""
    return Suffixes(v[0:L], v[L:2 * L], v[2 * L:3 * L], v[3 * L:4 * L])


@njit(cache=True, inline="always")
def borrow_suffixes(d: Suffixes) -> Suffixes:
    """The same arrays as borrowed views (:func:`certify.simulate.borrow.borrowed`)."""
    return Suffixes(borrowed(d.smax), borrowed(d.smin), borrowed(d.sw), borrowed(d.wr))


@njit(cache=True, inline="always")  # every N + 1 steps
def _suffix_max_min(R: np.ndarray, smax: np.ndarray, smin: np.ndarray) -> None:
    """smax[i] = max(R[i..]), smin[i] = min(R[i..])."""
    L = R.shape[0]
    hi = R[L - 1]
    lo = hi
    smax[L - 1] = hi
    smin[L - 1] = lo
    for i in range(L - 2, -1, -1):
        v = R[i]
        hi = v if v > hi else hi
        lo = v if v < lo else lo
        smax[i] = hi
        smin[i] = lo


@njit(cache=True, inline="always")  # every N + 1 steps
def _suffix_max(W: np.ndarray, sw: np.ndarray) -> None:
    """sw[i] = max(W[i..])."""
    L = W.shape[0]
    hi = W[L - 1]
    sw[L - 1] = hi
    for i in range(L - 2, -1, -1):
        v = W[i]
        hi = v if v > hi else hi
        sw[i] = hi


@njit(cache=True, inline="always")
def window_start(d: Suffixes, R: np.ndarray) -> Window:
    """Step 0: the window is block 0, the initial node values R[0..N] (ring head 0)."""
    _suffix_max_min(R, d.smax, d.smin)
    return Window(0, -_INF, _INF, -_INF)


@njit(cache=True)
def w_start(d: Suffixes, w0: np.ndarray) -> None:
    """|w| at the initial nodes w0[0..N] (block 0)."""
    for i in range(w0.shape[0]):
        d.wr[i] = abs(w0[i])
    _suffix_max(d.wr, d.sw)


@njit(cache=True, inline="always")
def window_push(R: np.ndarray, smax: np.ndarray, smin: np.ndarray, w: Window,
                v: float) -> Window:
    """Step k: u(D, t_k) = v entered (already stored in the ring R, head at k mod L)."""
    o = w.o + 1
    if o == R.shape[0]:  # a block is complete: the window, in ring order from slot 0
        _suffix_max_min(R, smax, smin)
        return Window(0, -_INF, _INF, w.hw)
    return Window(o, v if v > w.hmax else w.hmax, v if v < w.hmin else w.hmin, w.hw)


@njit(cache=True, inline="always")
def push_w(wr: np.ndarray, sw: np.ndarray, w: Window, absw: float) -> Window:
    """|w| of the stream index entering at this step (after :func:`window_push`)."""
    L = wr.shape[0]
    wr[w.o - 1 if w.o > 0 else L - 1] = absw  # stream k + N sits at slot (k + N) mod L
    if w.o == 0:
        _suffix_max(wr, sw)
        return Window(0, w.hmax, w.hmin, -_INF)
    return Window(w.o, w.hmax, w.hmin, absw if absw > w.hw else w.hw)


@njit(cache=True, inline="always")
def u_max(smax: np.ndarray, w: Window) -> float:
    """max u over the window."""
    s = smax[w.o]
    return float(s if s >= w.hmax else w.hmax)


@njit(cache=True, inline="always")
def u_min(smin: np.ndarray, w: Window) -> float:
    """min u over the window."""
    s = smin[w.o]
    return float(s if s <= w.hmin else w.hmin)


@njit(cache=True, inline="always")
def w_max(sw: np.ndarray, w: Window) -> float:
    """max |w| over the window."""
    s = sw[w.o]
    return float(s if s >= w.hw else w.hw)
