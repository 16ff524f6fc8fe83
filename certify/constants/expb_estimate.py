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

#: steps of the stepping phase of estimate_sup
_STEPS = 2000
#: |G| beyond this counts as unbounded; below _SMALL later values cannot reach the maximum
_HUGE, _SMALL = 1e12, 1e-3
#: G_k is converged when |G_k - G_{k-1}|_F < _CONVERGED * max(1, |G_k|), past the horizon
_CONVERGED = 1e-14
#: the blocked Frobenius norms differ from np.linalg.norm's by a few ulps (a sum of at most
#: n^2 squares in another order: relative error <= n^2 * 2^-52 ~ 2e-13 for n = 32): within this
#: slack of the threshold the test is repeated with np.linalg.norm itself
_SLACK = 1e-9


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
    numpy calls instead of m (steering only)."""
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


def _powers(E: FloatMat, G: FloatMat, m: int) -> NDArray[np.float64]:
    """E G, E^2 G, ..., E^m G, one product at a time (the floats of a plain loop)."""
    out = np.empty((m, *G.shape))
    with np.errstate(over="ignore", invalid="ignore"):  # past a stop, powers may overflow
        for i in range(m):
            G = E @ G
            out[i] = G
    return out


def _block_norms(Gs: NDArray[np.float64],
                 best: float) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """|G| for each G of a block where the stepping's tests may depend on it, else an upper
    bound; and where the value is |G| itself.  Above 2 x 2 the SVD is skipped where
    |G|_F / sqrt(n) <= |G| <= min(|G|_F, sqrt(|G|_1 |G|_inf)) already decides every test: the
    bound is at most ``best`` (the best before the block: no new maximum, not beyond _HUGE) and
    |G| >= _SMALL (no early stop).  The 1e-12 slack covers the bounds' float rounding."""
    n = Gs.shape[1]
    exact = np.ones(Gs.shape[0], dtype=bool)
    if n <= 2:  # the closed form costs no more than the bounds
        return estimate_norms2(Gs), exact
    with np.errstate(over="ignore", invalid="ignore"):
        aG = np.abs(Gs)
        fro = np.sqrt(np.sum(Gs * Gs, axis=(1, 2)))
        holder = np.sqrt(aG.sum(axis=1).max(axis=1) * aG.sum(axis=2).max(axis=1))
        up = np.minimum(fro, holder) * (1 + 1e-12)
        known = np.isfinite(fro) & (up <= min(best, _HUGE)) \
            & (fro * (1 - 1e-12) >= _SMALL * math.sqrt(n))
    exact &= ~known
    v = up.copy()
    v[exact] = estimate_norms2(Gs[exact])
    return v, exact


def _converged(Gs: NDArray[np.float64], prev: FloatMat, v: NDArray[np.float64],
               exact: NDArray[np.bool_], late: NDArray[np.bool_]) -> int | None:
    """The first i where ``late`` holds and |G_i - G_{i-1}|_F < _CONVERGED max(1, |G_i|),
    exactly as ``float(np.linalg.norm(G_i - G_{i-1}))`` and estimate_norm2(G_i) decide it (the
    blocked norms and, where not ``exact``, the upper bounds ``v`` only preselect); None if
    there is none."""
    if not late.any():
        return None
    prevs = np.concatenate([prev[None], Gs[:-1]])
    with np.errstate(over="ignore", invalid="ignore"):
        diff = Gs - prevs
        frob = np.sqrt(np.sum(diff * diff, axis=(1, 2)))
    thr = _CONVERGED * np.maximum(1.0, v)
    for i in np.flatnonzero(late & (frob < thr * (1 + _SLACK))):
        t = thr[i] if exact[i] else _CONVERGED * max(1.0, estimate_norm2(Gs[i]))
        if float(np.linalg.norm(diff[i])) < t:
            return int(i)
    return None


def _step(E: FloatMat, n: int, h: float, horizon: float) -> tuple[float, float, int, FloatMat]:
    """The stepping phase: G_k = E^k for k = 1, 2, ... until |G_k| is small, or G_k has
    converged past the horizon, or _STEPS; (best |G_k| (1 at k = 0), its first k times h, the
    last k, G_k), or best = inf when some |G_k| is not finite or beyond _HUGE first."""
    G = np.eye(n)
    best, tbest, k0, block = 1.0, 0.0, 0, 16
    while k0 < _STEPS:
        m = min(block, _STEPS - k0)
        Gs = _powers(E, G, m)
        v, exact = _block_norms(Gs, best)
        ks = np.arange(k0 + 1, k0 + m + 1)
        stop = ~np.isfinite(v) | (v > _HUGE)
        brk = v < _SMALL
        conv = _converged(Gs, G, v, exact, ~stop & ~brk & (ks * h > horizon))
        if conv is not None:
            brk[conv] = True
        first = np.flatnonzero(stop | brk)
        j = int(first[0]) if first.size else m - 1
        if stop[j]:
            return math.inf, math.inf, k0 + j + 1, Gs[j]
        # the first maximum, as a strict "v > best" keeps it (a bound is <= best: never taken)
        i = int(np.argmax(v[: j + 1]))
        if v[i] > best:
            best, tbest = float(v[i]), (k0 + i + 1) * h
        if first.size:
            return best, tbest, k0 + j + 1, Gs[j]
        G, k0, block = Gs[-1], k0 + m, min(2 * block, 512)
    return best, tbest, _STEPS, G


def estimate_sup(Ff: FloatMat) -> tuple[float, float]:
    """(estimated S, estimated argmax t; inf when the limit dominates) by stepping + refinement."""
    n = Ff.shape[0]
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
    best, tbest, k, G = _step(estimate_expm(Ff * h), n, h, horizon)
    if not math.isfinite(best):
        return math.inf, math.inf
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
