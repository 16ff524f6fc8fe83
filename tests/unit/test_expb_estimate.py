"""The blocked stepping phase of ``estimate_sup`` gives the floats of the plain loop it replaced
(the float estimate steers the exp_bound evidence, which certificates record: the same floats
keep certificates byte-identical)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants.expb_estimate import estimate_norm2, estimate_norms2, estimate_sup
from tests.reference.plain_sup import plain_sup
from tests.reference.profile import examples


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
    assert estimate_sup(F) == plain_sup(F)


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
    assert estimate_sup(Ff) == plain_sup(Ff)


@pytest.mark.parametrize("F", [
    [[0.0, 1.0], [0.0, -1.0]],  # converged past the horizon, in the sixth block
    [[0.0, 1.0], [0.0, -0.01]],  # the whole step budget, over seven blocks
])
def test_blocks_end_where_the_loop_ended(F: list[list[float]]) -> None:
    """The preselection by the blocked Frobenius norms never hides the first converged step,
    and the last block stops at the budget."""
    Ff = np.array(F)
    assert estimate_sup(Ff) == plain_sup(Ff)


@settings(max_examples=examples(40))
@given(st.integers(2, 4), st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64),
                                   min_size=3 * 16, max_size=3 * 16))
def test_stacked_norms_are_the_single_norms(n: int, xs: list[float]) -> None:
    Gs = np.array(xs[: 3 * n * n]).reshape(3, n, n)
    with np.errstate(all="ignore"):
        single = np.array([estimate_norm2(G) for G in Gs])
    np.testing.assert_array_equal(estimate_norms2(Gs), single)  # nan where both are nan
