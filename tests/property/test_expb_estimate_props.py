"""The chunked march of ``estimate_sup`` (numpy stacks, an SVD only where a value can change
a test) returns exactly what the plain march returns: one SVD per step, in a Python loop.

The plain march below is the estimate as it was written before the chunking; both are float
steering (the proofs decide), but the auto design and the lever advice are deterministic
functions of these values, so they must not move."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants.expb_estimate import estimate_norm2, estimate_sup
from certify.numeric.float_expm import estimate_expm
from tests.reference.profile import examples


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


@st.composite
def stable_matrices(draw: st.DrawFn) -> np.ndarray:
    """Hurwitz float matrices, normal-ish or strongly non-normal (a large upper triangle), with
    a slow or a fast decay, n from 2 (the closed-form norm) to 12."""
    n = draw(st.integers(2, 12))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((n, n))
    X = X + np.triu(rng.standard_normal((n, n)), 1) * draw(st.sampled_from([0.0, 3.0, 20.0]))
    shift = float(np.max(np.linalg.eigvals(X).real)) + draw(st.sampled_from([0.01, 0.3, 2.0]))
    return X - shift * np.eye(n)


@settings(max_examples=examples(60), deadline=None)
@given(stable_matrices())
def test_chunked_march_is_the_plain_march(F: np.ndarray) -> None:
    with np.errstate(all="ignore"):
        assert estimate_sup(F) == plain_sup(F)


def test_chunked_march_on_a_chain_of_blocks() -> None:
    """The bench's chain (2 x 2 non-normal blocks, n = 16): a long rise, a flat top and a slow
    tail, where most steps are decided by the bounds."""
    n = 16
    A = np.zeros((n, n))
    for b in range(n // 2):
        i = 2 * b
        A[i, i], A[i, i + 1], A[i + 1, i + 1] = -1 - b / 16, 3.0, -2 - b / 16
        if i + 2 < n:
            A[i + 1, i + 2] = 0.25
    A[n - 1, n - 1] -= 0.5
    for sigma in (0.0, 0.4, 0.9):
        F = A + sigma * np.eye(n)
        assert estimate_sup(F) == plain_sup(F)
