"""Float estimates for eq. (expABK) (steering only, never deciding)."""

from __future__ import annotations

import math

import numpy as np

from certify.constants.expb_numbers import FloatMat
from certify.numeric.float_expm import estimate_expm

__all__ = ["estimate_sup", "estimate_norm2"]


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
    h = max(0.1 / nu, horizon / 2000.0)
    E = estimate_expm(Ff * h)
    G = np.eye(n)
    best, tbest = 1.0, 0.0
    prev = G
    for k in range(1, 2001):
        G = E @ G
        # fro / sqrt(n) <= |G|_2 <= up: the SVD only where the tests below can depend on it
        fro = float(np.linalg.norm(G))
        aG = np.abs(G)
        up = min(fro, math.sqrt(float(aG.sum(axis=0).max()) * float(aG.sum(axis=1).max())))
        known = math.isfinite(fro) and up * (1 + 1e-12) <= min(best, 1e12) \
            and fro * (1 - 1e-12) >= 1e-3 * math.sqrt(n)
        v = up * (1 + 1e-12) if known else estimate_norm2(G)  # known: an upper bound only
        if not math.isfinite(v) or v > 1e12:
            return math.inf, math.inf
        if v > best:
            best, tbest = v, k * h
        if v < 1e-3:  # later values are <= best * v < best
            break
        if k * h > horizon:
            d = float(np.linalg.norm(G - prev))
            if known and d < 1e-14 * max(1.0, v):  # decided by the upper bound: take the value
                v = estimate_norm2(G)
            if d < 1e-14 * max(1.0, v):
                break
        prev = G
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
