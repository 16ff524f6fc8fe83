"""The plain march of ``estimate_sup`` as it was written before the chunked / blocked one: one
SVD per step in a Python loop.  The reference that tests/unit/test_expb_estimate.py and
tests/property/test_expb_estimate_props.py hold the fast one to, float for float (the auto
design, the lever advice and the certificates' exp_bound evidence are deterministic functions
of these values)."""

from __future__ import annotations

import math

import numpy as np

from certify.constants.expb_estimate import estimate_norm2
from certify.numeric.float_expm import estimate_expm

__all__ = ["plain_sup"]


def plain_sup(Ff: np.ndarray) -> tuple[float, float]:
    """The reference: every step's value taken exactly unless a bound decides (as before)."""
    n = Ff.shape[0]
    ev = np.linalg.eigvals(Ff)
    nu = max(estimate_norm2(Ff), 1e-300)
    if float(np.max(ev.real)) > 1e-9 * max(1.0, nu):
        return math.inf, math.inf
    if float(np.max(np.linalg.eigvalsh((Ff + Ff.T) / 2))) <= 0.0:
        return 1.0, 0.0
    stable = ev.real[ev.real < -1e-9 * max(1.0, nu)]
    decay = float(-np.max(stable)) if stable.size else 1.0
    horizon = 40.0 / decay + 4.0 / nu
    h = max(0.1 / nu, horizon / 2000.0)
    E = estimate_expm(Ff * h)
    G = np.eye(n)
    best, tbest = 1.0, 0.0
    prev = G
    k = 0
    for k in range(1, 2001):
        G = E @ G
        v = estimate_norm2(G)
        if not math.isfinite(v) or v > 1e12:
            return math.inf, math.inf
        if v > best:
            best, tbest = v, k * h
        if v < 1e-3:
            break
        if k * h > horizon and float(np.linalg.norm(G - prev)) < 1e-14 * max(1.0, v):
            break
        prev = G
    if tbest >= (k - 1) * h:
        return max(best, estimate_norm2(G)), math.inf
    lo, hi = max(0.0, tbest - h), tbest + h

    def f(t: float) -> float:
        return estimate_norm2(estimate_expm(Ff * t))

    g = (math.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    fa, fb = f(a), f(b)
    for _ in range(32):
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
