"""The float views that steer the design search and the advice are the floats they replaced:
``float_matrix`` (one quotient of ints per entry), ``float_shifted`` (no fmpq matrix) and the
advice's ``shifted_floats`` (from A + BK in floats) give the bytes of the per-entry
``safe_float(frac(...))`` of ``shifted(Acl, sigma)``.  Estimates only, but the auto design and
the advice are deterministic functions of them, so they must not move."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants.expb_numbers import float_matrix, frac
from certify.constants.expb_spectrum import float_shifted, shifted
from certify.design_help.floats import SupMemo, shifted_floats
from certify.numeric.exact import closed_loop
from certify.numeric.float_view import safe_float
from tests.reference.profile import examples

#: entries of every magnitude: small rationals, beyond float range (+-inf), below it (0.0)
entries = st.one_of(
    st.fractions(max_denominator=10**6).filter(lambda q: abs(q) < 10**6),
    st.integers(-(10**400), 10**400).map(lambda k: Fraction(k, 7)),
    st.integers(-5, 5).map(lambda k: Fraction(k, 10**330)),
)


def _reference(Acl: tuple[tuple[Fraction, ...], ...], sigma: Fraction) -> np.ndarray:
    F = shifted(Acl, sigma)
    n = F.nrows()
    return np.array([[safe_float(frac(F[i, j])) for j in range(n)] for i in range(n)])


@settings(max_examples=examples(80), deadline=None)
@given(st.integers(1, 5).flatmap(lambda n: st.lists(
    st.lists(entries, min_size=n, max_size=n).map(tuple), min_size=n, max_size=n).map(tuple)),
    st.sampled_from([Fraction(0), Fraction(1, 3), Fraction(-(10**320)), Fraction(2, 10**320)]))
def test_float_views_are_the_per_entry_floats(Acl: tuple[tuple[Fraction, ...], ...],
                                              sigma: Fraction) -> None:
    ref = _reference(Acl, sigma)
    assert float_matrix(shifted(Acl, sigma)).tobytes() == ref.tobytes()
    assert float_shifted(Acl, sigma).tobytes() == ref.tobytes()


@settings(max_examples=examples(80), deadline=None)
@given(st.integers(1, 6).flatmap(lambda n: st.lists(
    st.floats(allow_nan=False, allow_infinity=False), min_size=n * n, max_size=n * n)
    .map(lambda v: np.array(v).reshape(n, n))),
    st.fractions(max_denominator=10**4).filter(lambda q: abs(q) < 100))
def test_advice_floats_are_those_of_the_exact_matrix(A: np.ndarray, sigma: Fraction) -> None:
    exact = tuple(tuple(Fraction(float(x)) for x in row) for row in A)
    ref = _reference(exact, sigma)
    assert shifted_floats(A + 0.0, sigma).tobytes() == ref.tobytes()


def test_sup_memo_keys_minus_zero_as_zero(monkeypatch: pytest.MonkeyPatch) -> None:
    """-0.0 and 0.0 are the same rational: one estimate, the same value."""
    from certify.constants import exp_bound as eb

    calls: list[bytes] = []
    real = eb.estimate_shifted_sup

    def counted(Ff: np.ndarray) -> float:
        calls.append(Ff.tobytes())
        return real(Ff)

    monkeypatch.setattr(eb, "estimate_shifted_sup", counted)
    memo = SupMemo()
    first = memo.get(np.array([[-1.0, -0.0], [0.0, -2.0]]), Fraction(1, 2))
    assert memo.get(np.array([[-1.0, 0.0], [-0.0, -2.0]]), Fraction(1, 2)) == first
    assert len(calls) == 1


def test_closed_loop_reuses_only_immutable_inputs() -> None:
    A = ((Fraction(1), Fraction(2)), (Fraction(3), Fraction(4)))
    B, K = (Fraction(1), Fraction(0)), (Fraction(-1, 2), Fraction(5))
    first = closed_loop(A, B, K)
    assert closed_loop(A, B, K) is first  # the same objects: the same exact matrix
    rows = [list(r) for r in A]
    again = closed_loop(rows, B, K)
    assert again == first and again is not first
    rows[0][0] = Fraction(7)  # a list may change between calls: never reused
    assert closed_loop(rows, B, K)[0][0] == Fraction(7) + B[0] * K[0]
