"""The chunked march of ``estimate_sup`` (numpy stacks, an SVD only where a value can change
a test) returns exactly what the plain march returns: one SVD per step, in a Python loop.

The plain march below is the estimate as it was written before the chunking; both are float
steering (the proofs decide), but the auto design and the lever advice are deterministic
functions of these values, so they must not move."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants.expb_estimate import estimate_sup
from tests.reference.chain import as_float, chain_closed
from tests.reference.plain_sup import plain_sup
from tests.reference.profile import examples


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
    A = as_float(chain_closed(n))
    for sigma in (0.0, 0.4, 0.9):
        F = A + sigma * np.eye(n)
        assert estimate_sup(F) == plain_sup(F)
