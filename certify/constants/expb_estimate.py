"""Float estimates for eq. (expABK) (steering only, never deciding)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from certify.constants.expb_numbers import FloatMat
from certify.numeric.float_expm import estimate_expm

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = ["estimate_sup", "estimate_norm2", "estimate_norms2"]

#: steps of the march whose cheap norm bounds are computed together (numpy on a stack)
_CHUNK = 64
#: at most this many SVDs in one stacked call (steps in a row that all need the value)
_SVD_BATCH = 16
#: the march's step count (h = horizon / _STEPS at most)
_STEPS = 2000


def estimate_norm2(G: FloatMat) -> float:
    """Float 2-norm (largest singular value); closed form for 2 x 2 (steering only); inf for a
    matrix with an overflowed (inf or nan) entry, where the SVD would not converge."""
    if not np.all(np.isfinite(G)):
        return math.inf
    if G.shape == (2, 2):
        with np.errstate(over="ignore", invalid="ignore"):  # huge entries: inf, no warning
            f2 = float(np.sum(G * G))
            det = float(G[0, 0] * G[1, 1] - G[0, 1] * G[1, 0])
        disc = max(f2 * f2 - 4 * det * det, 0.0)
        return math.sqrt(max((f2 + math.sqrt(disc)) / 2, 0.0))
    return float(np.linalg.norm(G, 2))


def estimate_norms2(Gs: NDArray[np.float64]) -> NDArray[np.float64]:
    """estimate_norm2 of each matrix of a stack of shape (m, n, n), the same floats, in a few
    numpy calls instead of m (steering only; a stacked SVD runs the same LAPACK routine on
    each matrix as ``np.linalg.norm(G, 2)``)."""
    out = np.full(Gs.shape[0], math.inf)
    finite = np.isfinite(Gs).all(axis=(1, 2))
    G = Gs[finite]
    if G.shape[0] == 0:
        return out
    if G.shape[1:] == (2, 2):
        with np.errstate(over="ignore", invalid="ignore"):  # huge entries: inf, no warning
            f2 = np.sum(G * G, axis=(1, 2))
            det = G[:, 0, 0] * G[:, 1, 1] - G[:, 0, 1] * G[:, 1, 0]
            disc = np.maximum(f2 * f2 - 4 * det * det, 0.0)
            out[finite] = np.sqrt(np.maximum((f2 + np.sqrt(disc)) / 2, 0.0))
    else:
        out[finite] = np.linalg.norm(G, 2, axis=(1, 2))
    return out


def _norm2_many(S: FloatMat) -> list[float]:
    """estimate_norm2 of each matrix of the stack S, with the same values."""
    values: list[float] = estimate_norms2(S).tolist()
    return values


class _March:
    """G_k = E^k for k = 1, 2, ..., a chunk of steps at a time, with cheap bounds of |G_k|_2
    computed for the whole chunk: ``up`` >= |G_k| (Frobenius, Hölder) and ``low`` <= |G_k|
    (Frobenius / sqrt(n), and |G_k x| for a unit x near the top right singular vector, one
    power step per chunk).  In floats the bounds hold up to rounding (~1e-15 relative), which
    the 1e-12 margins of :func:`_walk` absorb."""

    def __init__(self, E: FloatMat) -> None:
        n = E.shape[0]
        self.E, self.n = E, n
        self.S = np.empty((_CHUNK, n, n))
        self.before = np.eye(n)  # the G of the step before the chunk in ``S``
        self.x = np.full(n, 1.0 / math.sqrt(n))

    def next_chunk(self, first: bool) -> tuple[list[float], list[float], list[bool]]:
        """The next _CHUNK steps into ``S`` (the same products, in the same order, as
        ``G = E @ G``); (up, low, finite) of each."""
        S = self.S
        if not first:
            self.before = S[-1].copy()
        prev = self.before
        with np.errstate(all="ignore"):  # past a stop, the powers may overflow
            for i in range(_CHUNK):
                np.matmul(self.E, prev, out=S[i])
                prev = S[i]
            fro = np.sqrt(np.einsum("kij,kij->k", S, S))
            aS = np.abs(S)
            up = np.minimum(fro, np.sqrt(aS.sum(axis=1).max(axis=1) * aS.sum(axis=2).max(axis=1)))
            w = S @ self.x
            low = np.maximum(fro / math.sqrt(self.n), np.sqrt(np.einsum("ki,ki->k", w, w)))
            y = S[-1].T @ (S[-1] @ self.x)
            ny = float(np.linalg.norm(y))
            if math.isfinite(ny) and ny > 0:
                self.x = y / ny
            finite = np.isfinite(fro) & np.isfinite(low)
        return up.tolist(), low.tolist(), finite.tolist()


def _walk(Ff: FloatMat, h: float, horizon: float) -> tuple[float, float, int, FloatMat] | None:
    """March |e^{F k h}| for k = 1 .. _STEPS: (best, its t, the last k, the last G); None when
    a value leaves float range or passes 1e12.

    The exact value (an SVD) is taken only where it can change a test: a step whose upper
    bound is below the best so far cannot raise it, and one whose lower bound is >= 1e-3
    cannot end the march; the result is that of taking every value exactly.
    """
    march = _March(estimate_expm(Ff * h))
    best, tbest, k = 1.0, 0.0, 0
    G = march.before
    while k < _STEPS:
        up, low, finite = march.next_chunk(k == 0)
        S = march.S
        bar = min(best, 1e12)  # the running best only grows: a superset of the steps to solve
        need = [not (f and u * (1 + 1e-12) <= bar and lo * (1 - 1e-12) >= 1e-3)
                for u, lo, f in zip(up, low, finite, strict=True)]
        exact: dict[int, float] = {}
        run = 1
        for i in range(min(_CHUNK, _STEPS - k)):
            k += 1
            prev, G = G, S[i]
            known = finite[i] and up[i] * (1 + 1e-12) <= min(best, 1e12) \
                and low[i] * (1 - 1e-12) >= 1e-3
            if known:
                v = up[i] * (1 + 1e-12)  # an upper bound only
                run = 1
            else:
                if i not in exact:
                    j = i + 1
                    while j < len(need) and j - i < run and need[j]:
                        j += 1
                    exact.update(zip(range(i, j), _norm2_many(S[i:j]), strict=True))
                    run = min(2 * run, _SVD_BATCH)
                v = exact[i]
            if not math.isfinite(v) or v > 1e12:
                return None
            if v > best:
                best, tbest = v, k * h
            if v < 1e-3:  # later values are <= best * v < best
                return best, tbest, k, G.copy()
            if k * h > horizon:
                d = float(np.linalg.norm(G - prev))
                if known and d < 1e-14 * max(1.0, v):  # decided by the upper bound: take the value
                    v = estimate_norm2(G)
                if d < 1e-14 * max(1.0, v):
                    return best, tbest, k, G.copy()
        G = G.copy()  # ``S`` is overwritten by the next chunk
    return best, tbest, k, G


def estimate_sup(Ff: FloatMat) -> tuple[float, float]:
    """(estimated S, estimated argmax t; inf when the limit dominates) by stepping + refinement."""
    ev = np.linalg.eigvals(Ff)
    nu = max(estimate_norm2(Ff), 1e-300)
    if float(np.max(ev.real)) > 1e-9 * max(1.0, nu):
        return math.inf, math.inf
    if float(np.max(np.linalg.eigvalsh((Ff + Ff.T) / 2))) <= 0.0:
        return 1.0, 0.0  # log-norm <= 0: |e^{Ft}| is non-increasing, the sup is 1 at t = 0
    stable = ev.real[ev.real < -1e-9 * max(1.0, nu)]
    decay = float(-np.max(stable)) if stable.size else 1.0
    horizon = 40.0 / decay + 4.0 / nu
    h = max(0.1 / nu, horizon / _STEPS)
    walked = _walk(Ff, h, horizon)
    if walked is None:
        return math.inf, math.inf
    best, tbest, k, G = walked
    if tbest >= (k - 1) * h:  # still increasing at the end: the limit dominates
        return max(best, estimate_norm2(G)), math.inf
    lo, hi = max(0.0, tbest - h), tbest + h

    def f(t: float) -> float:
        return estimate_norm2(estimate_expm(Ff * t))

    g = (math.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    fa, fb = f(a), f(b)
    for _ in range(32):  # interval 0.618^32 ~ 2e-7 of 2h: the value is flat to ~1e-14
        if fa > fb:
            hi, b, fb = b, a, fa
            a = hi - g * (hi - lo)
            fa = f(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + g * (hi - lo)
            fb = f(b)
    t = (lo + hi) / 2
    return max(best, f(t)), t
