"""``decide_stabilizable``: a full-rank Krylov matrix answers "controllable" in one rank test;
otherwise the Kalman decomposition decides from the uncontrollable block (both exact)."""

from __future__ import annotations

from fractions import Fraction

from certify.hypotheses.structural import decide_stabilizable
from certify.numeric.truth import Truth
from tests.reference.chain import chain_A

F = Fraction


def test_chain_is_controllable_from_its_last_state() -> None:
    n = 8
    B = [F(0)] * (n - 1) + [F(1)]
    d = decide_stabilizable([tuple(r) for r in chain_A(n)], B)
    assert d.truth is Truth.TRUE and "controllable (exact rank test)" in d.detail


def test_uncontrollable_modes_decide_by_their_stability() -> None:
    # x2 is not reached by the input: stable (-1) gives stabilizable, unstable (+1) does not
    for a22, truth in ((F(-1), Truth.TRUE), (F(1), Truth.FALSE)):
        A = [(F(0), F(1), F(0)), (F(0), F(0), F(0)), (F(0), F(0), a22)]
        d = decide_stabilizable(A, [F(0), F(1), F(0)])
        assert d.truth is truth
        assert "uncontrollable" in d.detail
