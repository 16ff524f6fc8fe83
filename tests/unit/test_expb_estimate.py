"""The blocked stepping phase of ``estimate_sup`` gives the floats of the plain loop it replaced
(the float estimate steers the exp_bound evidence, which certificates record: the same floats
keep certificates byte-identical)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants.expb_estimate import estimate_norm2, estimate_norms2, estimate_sup
from certify.numeric.float_expm import estimate_expm
from tests.reference.profile import examples


def _plain_loop(Ff: np.ndarray) -> tuple[float, float]:
    """The one-matrix-at-a-time loop estimate_sup used before (the reference)."""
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
def _matrices(draw: st.DrawFn) -> np.ndarray:
    """A random F shifted to a given spectral abscissa: decaying, slowly decaying, or with an
    eigenvalue at 0 (the supremum approached as t -> oo), some strongly non-normal."""
    n = draw(st.integers(2, 6))
    entries = draw(st.lists(st.floats(-1, 1), min_size=n * n, max_size=n * n))
    A = np.array(entries).reshape(n, n) * draw(st.sampled_from([0.1, 1.0, 10.0, 100.0]))
    if draw(st.booleans()):  # a marginal mode: A = V diag(0, negative ...) V^-1
        V = A + np.eye(n) * (1 + np.abs(A).sum())
        d = -np.array([0.0] + [draw(st.floats(0.05, 5)) for _ in range(n - 1)])
        return V @ np.diag(d) @ np.linalg.inv(V)
    shift = draw(st.sampled_from([0.0, 1e-3, 0.5, 3.0]))
    return A - (float(np.max(np.linalg.eigvals(A).real)) + shift) * np.eye(n)


@settings(max_examples=examples(60))
@given(_matrices())
def test_blocked_stepping_gives_the_plain_loop_floats(F: np.ndarray) -> None:
    assert estimate_sup(F) == _plain_loop(F)


@pytest.mark.parametrize("F", [
    [[0.0, 1.0], [0.0, -1.0]],  # the paper's A + BK + I: S = sqrt 2 as t -> oo
    [[-1.0, 1e8], [0.0, -1.0]],  # overshoot beyond 1e12: "unbounded" (inf)
    [[-1e-6, 1e3], [0.0, -2e-6]],  # slow decay: the stepping ends at the step budget
    [[-1.0, 30.0, 0.0], [0.0, -1.0, 30.0], [0.0, 0.0, -1.0]],  # n = 3: the SVD path
    [[-1.0, 3.0, 0.0, 0.0], [0.0, -2.0, 0.25, 0.0], [0.0, 0.0, -1.0, 3.0],
     [0.0, 0.0, 0.0, -2.0]],  # a chain of non-normal blocks: most steps decided by the bounds
])
def test_cases_at_each_exit_of_the_stepping(F: list[list[float]]) -> None:
    Ff = np.array(F)
    assert estimate_sup(Ff) == _plain_loop(Ff)


@pytest.mark.parametrize("F", [
    [[0.0, 1.0], [0.0, -1.0]],  # converged past the horizon, in the sixth block
    [[0.0, 1.0], [0.0, -0.01]],  # the whole step budget, over seven blocks
])
def test_blocks_end_where_the_loop_ended(F: list[list[float]]) -> None:
    """The preselection by the blocked Frobenius norms never hides the first converged step,
    and the last block stops at the budget."""
    Ff = np.array(F)
    assert estimate_sup(Ff) == _plain_loop(Ff)


@settings(max_examples=examples(40))
@given(st.integers(2, 4), st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64),
                                   min_size=3 * 16, max_size=3 * 16))
def test_stacked_norms_are_the_single_norms(n: int, xs: list[float]) -> None:
    Gs = np.array(xs[: 3 * n * n]).reshape(3, n, n)
    with np.errstate(all="ignore"):
        single = np.array([estimate_norm2(G) for G in Gs])
    np.testing.assert_array_equal(estimate_norms2(Gs), single)  # nan where both are nan
