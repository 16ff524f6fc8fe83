"""The derived P1-P3 constants of the uniform quantizer hold on exact rational inputs."""

from __future__ import annotations

import math
from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

from certify.numeric.truth import Truth
from certify.quantizers.pair import pair_constants
from certify.spec.plant import Floor, Quantizer, QuantMode, QuantType


def q_exact(s: Fraction, M: Fraction, step: Fraction, paper_floor: bool) -> Fraction:
    """eq. quantizer_simus in exact arithmetic (independent of certify's code)."""
    if s > M:
        return M
    if s < -M:
        return -M
    h = s / step + Fraction(1, 2)
    k = math.floor(h)
    if paper_floor and k == h:
        k -= 1  # the paper's floor: max{k : k < h}
    return step * k


def _pc(mode: QuantMode, n: int, floor: Floor = Floor.STANDARD):
    q = Quantizer(mode, QuantType.UNIFORM, Fraction(2), Fraction(1, 50), None, floor, None)
    return pair_constants(q, n)


def test_delta_p_values() -> None:
    s = _pc(QuantMode.STATE, 2)
    assert (s.scale, s.root) == (Fraction(1, 100), 2)
    i = _pc(QuantMode.INPUT, 2)
    assert (i.scale, i.root) == (Fraction(1, 100), 0)
    assert s.p1[0] is Truth.TRUE and s.p2[0] is Truth.TRUE and s.p3[0] is Truth.TRUE


vals = st.fractions(min_value=-3, max_value=3, max_denominator=400)


@given(st.lists(vals, min_size=1, max_size=4), st.lists(vals, min_size=1, max_size=5),
       st.booleans())
def test_P1_P2_P3_hold_on_exact_points(X, u, paper) -> None:
    M, step = Fraction(2), Fraction(1, 50)
    n = len(X)
    floor = Floor.PAPER if paper else Floor.STANDARD
    pc = _pc(QuantMode.STATE, n, floor)
    dp = float(pc.scale) * (math.sqrt(n) + 1)
    ex = [q_exact(x, M, step, paper) - x for x in X]
    eu = [q_exact(v, M, step, paper) - v for v in u]
    norm_X = math.sqrt(sum(float(x) ** 2 for x in X))
    norm = norm_X + max(abs(float(v)) for v in u)
    # float evaluation of exact rationals with 1e-12 slack: values here are O(1), so double
    # rounding (1e-16 relative) cannot move a point across the bound by more than that
    if norm <= float(M):
        err = math.sqrt(sum(float(e) ** 2 for e in ex)) + max(abs(float(e)) for e in eu)
        assert err <= dp + 1e-12
    else:
        qn = math.sqrt(sum(float(q_exact(x, M, step, paper)) ** 2 for x in X)) + max(
            abs(float(q_exact(v, M, step, paper))) for v in u)
        assert qn > float(M) - dp - 1e-12
    if all(abs(x) <= pc.M_hat for x in X) and all(abs(v) <= pc.M_hat for v in u):
        assert all(q_exact(x, M, step, paper) == 0 for x in X + u)


def test_user_M_hat_too_large_is_refuted() -> None:
    q = Quantizer(QuantMode.STATE, QuantType.UNIFORM, Fraction(2), Fraction(1, 50),
                  Fraction(1, 100), Floor.STANDARD, None)
    assert pair_constants(q, 2).p3[0] is Truth.FALSE  # q(1/100) = 1/50 != 0
    assert q_exact(Fraction(1, 100), Fraction(2), Fraction(1, 50), False) != 0
