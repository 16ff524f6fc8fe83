"""The decision rule of certify.validate (decide.py) and its helpers, on hand-made pieces."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.check import run_check
from certify.spec.reader import read_plant
from certify.validate.bounds import float_down, float_up
from certify.validate.claims import ClaimResult, ClaimStatus, not_applicable
from certify.validate.decide import REL_ROUNDING, ClaimSides, Piece, decide
from certify.validate.simulation import run_switched, switching_constants
from tests.reference.profile import examples


def _sides(lhs: list[float], rhs: list[float], extra: float = 0.0) -> ClaimSides:
    t = np.arange(len(lhs), dtype=float)
    return ClaimSides((Piece(t, np.array(lhs), np.array(rhs)),), extra_error=extra)


def test_holds_reports_the_tightest_time() -> None:
    r = decide("x", "eq. (x)", _sides([1, 3, 2], [4, 4, 4]), None)
    assert r.status is ClaimStatus.HOLDS
    assert (r.max_ratio, r.worst_t, r.lhs, r.rhs) == (0.75, 1.0, 3.0, 4.0)
    assert r.error_source == "none (no rerun)"


def test_violation_beyond_the_error_estimate() -> None:
    full = _sides([1, 5, 2], [4, 4, 4])
    half = _sides([1, 4.8, 2], [4, 4, 4])  # err = 2 |5 - 4.8| = 0.4 < 5 - 4 = 1
    r = decide("x", "eq. (x)", full, half)
    assert r.status is ClaimStatus.VIOLATED and r.worst_t == 1.0
    assert r.error_estimate == pytest.approx(0.4 + REL_ROUNDING * 9)
    assert r.error_source == "half-step rerun"


def test_excess_within_the_error_estimate_is_not_a_violation() -> None:
    full = _sides([1, 5, 2], [4, 4, 4])
    half = _sides([1, 4.0, 2], [4, 4, 4])  # err = 2 > 1
    r = decide("x", "eq. (x)", full, half)
    assert r.status is ClaimStatus.WITHIN_ERROR and r.worst_t == 1.0
    assert "within the error estimate at 1 judged time(s)" in r.reason
    # a stated extra bound counts too
    assert decide("x", "", _sides([5.0], [4.0], extra=1.5), None).status is \
        ClaimStatus.WITHIN_ERROR
    assert decide("x", "", _sides([5.0], [4.0], extra=0.5), None).status is \
        ClaimStatus.VIOLATED


# Three series at the boundary lhs / rhs = 0.9998 (the campaign's lemma1_at_t0), rhs = 1, with
# an error estimate of 2 |c - f| from the half-step run: 0.006 (30 times the margin 2e-4),
# 1e-4 (half the margin) and a failure 0.0004 beyond an estimate of 1e-4.
@pytest.mark.parametrize(("lhs", "lhs_half", "status"), [
    (0.9998, 0.9968, ClaimStatus.WITHIN_ERROR),  # ratio + err = 1.0058 > 1 >= ratio - err
    (0.9998, 0.99985, ClaimStatus.HOLDS),  # ratio + err = 0.9999 <= 1
    (1.0005, 1.00045, ClaimStatus.VIOLATED),  # ratio - err = 1.0004 > 1
])
def test_the_three_outcomes_at_the_boundary(lhs: float, lhs_half: float,
                                            status: ClaimStatus) -> None:
    r = decide("lemma1_at_t0", "", _sides([0.5, lhs], [1.0, 1.0]),
               _sides([0.5, lhs_half], [1.0, 1.0]))
    assert r.status is status, r.reason
    assert r.worst_t == 1.0 and r.max_ratio == lhs
    assert r.error_estimate == pytest.approx(2 * abs(lhs - lhs_half), rel=1e-6)
    assert r.to_json()["status"] == status.value


def test_a_one_sided_extra_guards_a_violation_only() -> None:
    """lemma1_t0: the simulated t0 is late by < dt, never early, so dt is no margin that
    "holds" needs (t0 = 0 = the bound holds), but it is one a violation must exceed."""
    def sides(lhs: float, rhs: float) -> ClaimSides:
        return ClaimSides((Piece.point(lhs, lhs, rhs),), 0.01, "event grid dt",
                          extra_one_sided=True)

    assert decide("lemma1_t0", "", sides(0.0, 0.0), sides(0.0, 0.0)).status is \
        ClaimStatus.HOLDS
    assert decide("lemma1_t0", "", sides(1.005, 1.0), None).status is \
        ClaimStatus.WITHIN_ERROR
    assert decide("lemma1_t0", "", sides(1.02, 1.0), None).status is ClaimStatus.VIOLATED
    two_sided = ClaimSides((Piece.point(0.0, 0.0, 0.0),), 0.01, "event grid dt")
    assert decide("lemma1_t0", "", two_sided, None).status is ClaimStatus.WITHIN_ERROR


def test_the_error_of_a_ratio_ignores_a_common_scale() -> None:
    """Both sides of a claim scale with the state: two runs whose states differ by a factor
    (quantizer switches on different grid times) keep their ratio, and the error estimate is
    that of the ratio (times rhs), not of the gap, which would be 2 |0.1 - 0.2| = 0.2 > rhs."""
    r = decide("equivalence", "", _sides([0.01], [0.1]), _sides([0.02], [0.2]))
    assert r.status is ClaimStatus.HOLDS
    assert r.error_estimate == pytest.approx(REL_ROUNDING * 0.11)
    gap_rule = decide("x", "", _sides([0.01], [0.0]), _sides([0.02], [0.0]))  # rhs = 0: gap
    assert gap_rule.status is ClaimStatus.WITHIN_ERROR  # 0.01 - 0 <= 0.02
    assert gap_rule.error_estimate == pytest.approx(0.02)


def test_no_half_step_value_anywhere_is_unresolved() -> None:
    """Without a single error estimate the claim neither holds nor is violated, whether or
    not lhs <= rhs there: "holds" on a single run's word would claim more than it shows."""
    half = ClaimSides(())  # the half-step run has no such piece: err is infinite
    for lhs in ([1, 5, 2], [1, 3, 2]):
        r = decide("x", "eq. (x)", _sides(lhs, [4, 4, 4]), half)
        assert r.status is ClaimStatus.NOT_APPLICABLE and r.reason.startswith("unresolved")
        assert r.judged_range is None and r.unjudged_times == 3 and r.error_estimate is None
        assert r.max_ratio == max(lhs) / 4  # still reported, for information
    assert decide("x", "", _sides([1, 5, 2], [4, 4, 4]), half, covered="not certified"
                  ).reason == "not certified"


def _tail_cut(lhs: list[float], rhs: list[float], cut: int) -> tuple[ClaimSides, ClaimSides]:
    """The run at dt at t = 0..len-1 and a half-step run with the same sides that ends at
    t = cut - 1 (its grid rounds the horizon down)."""
    full = _sides(lhs, rhs)
    return full, _sides(lhs[:cut], rhs[:cut])


def test_the_tail_past_the_half_step_run_is_trimmed_and_stated() -> None:
    full, half = _tail_cut([1, 3, 2, 3], [4, 4, 4, 4], 3)  # lhs <= rhs at the unjudged t = 3
    r = decide("x", "eq. (x)", full, half)
    assert r.status is ClaimStatus.HOLDS  # on [0, 2]: formerly "unresolved" for the tail
    assert r.judged_range == (0.0, 2.0) and r.unjudged_times == 1
    assert "judged on t in [0, 2] only" in r.reason and "first at t = 3" in r.reason
    assert (r.worst_t, r.max_ratio) == (1.0, 0.75)  # the tightest judged time, not t = 3
    d = r.to_json()
    assert d["judged_range"] == [0.0, 2.0] and d["unjudged_times"] == 1
    # the whole run judged: the range is stated, nothing left out, no scope sentence
    whole = decide("x", "", *_tail_cut([1, 3, 2, 3], [4, 4, 4, 4], 4))
    assert whole.judged_range == (0.0, 3.0) and whole.unjudged_times == 0
    assert whole.reason == ""


def test_an_excess_at_a_time_without_error_estimate_is_not_holds() -> None:
    """lhs > rhs only at t = 3, where the half-step run has no sample: the judged times hold,
    but the claim is not confirmed at t = 3, so it is within-error there, never "holds"."""
    r = decide("x", "eq. (x)", *_tail_cut([1, 3, 2, 5], [4, 4, 4, 4], 3))
    assert r.status is ClaimStatus.WITHIN_ERROR and r.unjudged_times == 1
    assert (r.worst_t, r.max_ratio) == (3.0, 1.25) and r.error_estimate is None
    assert "without an error estimate" in r.reason and "judged on t in [0, 2] only" in r.reason


def test_a_violation_inside_the_common_range_stands() -> None:
    full = _sides([1, 6, 2, 9], [4, 4, 4, 4])
    half = _sides([1, 6.1, 2], [4, 4, 4])  # err at t = 1 is 0.2 < 2; t = 3 not covered
    r = decide("x", "", full, half)
    assert r.status is ClaimStatus.VIOLATED and r.worst_t == 1.0
    assert r.judged_range == (0.0, 2.0) and r.unjudged_times == 1 and "t = 1" in r.reason


def test_an_uncovered_time_inside_the_range_is_left_out_and_counted() -> None:
    """A piece the half-step run covers only in part (its zoom-in interval starts a grid time
    later): the gap is not judged, and the count says so."""
    t = np.arange(4.0)
    full = ClaimSides((Piece(t[:2], np.array([1.0, 1]), np.array([4.0, 4])),
                       Piece(t[2:], np.array([3.0, 1]), np.array([4.0, 4]))))
    half = ClaimSides((Piece(t[:2], np.array([1.0, 1]), np.array([4.0, 4])),
                       Piece(t[3:], np.array([1.0]), np.array([4.0]))))
    r = decide("x", "", full, half)
    assert r.status is ClaimStatus.HOLDS and r.unjudged_times == 1
    assert r.judged_range == (0.0, 3.0) and "first at t = 2" in r.reason
    # an excess at that unjudged time (9 > 4) is not "holds": it is not confirmed there
    full = ClaimSides((full.pieces[0], Piece(t[2:], np.array([9.0, 1]), np.array([4.0, 4]))))
    assert decide("x", "", full, half).status is ClaimStatus.WITHIN_ERROR


_val = st.floats(min_value=-10, max_value=10, allow_nan=False)


@settings(max_examples=examples(60))
@given(st.lists(st.tuples(_val, _val, _val), min_size=1, max_size=8), st.integers(0, 8),
       st.booleans())
def test_holds_only_where_every_judged_time_is_within_its_error(
        rows: list[tuple[float, float, float]], cut: int, rerun: bool) -> None:
    """Soundness of the rule: "holds" never rests on a time without an error estimate, every
    judged time of a claim that holds has gap + err <= 0, "violated" names a judged time
    with gap > err, "within-error" a judged time with neither."""
    lhs, rhs, lhs_h = ([r[i] for r in rows] for i in range(3))
    full = _sides(lhs, rhs)
    half = _sides(lhs_h[:cut], rhs[:cut]) if rerun else None
    r = decide("x", "", full, half)
    covered = min(cut, len(rows)) if rerun else len(rows)
    assert r.unjudged_times == len(rows) - covered
    if covered == 0:
        assert r.status is ClaimStatus.NOT_APPLICABLE and r.judged_range is None
        return
    assert r.judged_range == (0.0, float(covered - 1))
    err = [(2 * _diff(a, b, c) if rerun else 0.0) + REL_ROUNDING * (abs(a) + abs(b))
           for a, b, c in rows[:covered]]
    over = [i for i in range(covered) if lhs[i] - rhs[i] > err[i]]
    unsure = [i for i in range(covered) if not lhs[i] - rhs[i] + err[i] <= 0]
    assert (r.status is ClaimStatus.VIOLATED) == bool(over)
    if over:
        assert r.worst_t in [float(i) for i in over]
    elif unsure:
        assert r.status is ClaimStatus.WITHIN_ERROR and r.worst_t in [float(i) for i in unsure]
    else:
        assert r.status is ClaimStatus.HOLDS


def _diff(a: float, b: float, c: float) -> float:
    """|c - f| of the runs' lhs a (dt) and c (dt/2) with the same rhs b: of the ratio times
    b when b > 0, else of the gap."""
    if b > 0:
        return abs(a / b - c / b) * b
    return abs((a - b) - (c - b))


def test_premise_and_coverage() -> None:
    t = np.arange(3.0)
    p = Piece(t, np.array([9.0, 9, 1]), np.array([4.0, 4, 4]), np.array([False, False, True]))
    r = decide("x", "", ClaimSides((p,), premise_reason="premise fails at 0, 1"), None)
    assert r.status is ClaimStatus.HOLDS and r.worst_t == 2.0
    assert "premise fails" in r.reason
    none = decide("x", "", ClaimSides((), premise_reason="no t0"), None)
    assert none.status is ClaimStatus.NOT_APPLICABLE and none.reason == "no t0"
    assert none.max_ratio is None
    cov = decide("x", "", _sides([9.0], [4.0]), None, covered="not certified")
    assert cov.status is ClaimStatus.NOT_APPLICABLE and cov.max_ratio == 2.25


def test_zero_right_side() -> None:
    r = decide("x", "", _sides([0.0], [0.0]), None)
    assert r.status is ClaimStatus.HOLDS and r.max_ratio is None  # 0 <= 0, no ratio
    r = decide("x", "", _sides([1.0], [0.0]), None)
    assert r.status is ClaimStatus.VIOLATED and r.max_ratio is None


def test_claim_json_and_status_values() -> None:
    assert [s.value for s in ClaimStatus] == ["holds", "violated", "within-error",
                                              "not-applicable"]
    r = ClaimResult("a", "b", ClaimStatus.HOLDS, 1 / 3, 0.5, 1.0, 3.0, math.nan, "s")
    d = r.to_json()
    assert d["max_ratio"] == 0.333333333333 and d["error_estimate"] is None
    assert not_applicable("a", "b", "why").to_json()["status"] == "not-applicable"


@pytest.mark.parametrize("q", [Fraction(1, 10), Fraction(-1, 3), Fraction(2**60 + 1),
                               Fraction(1, 2)])
def test_float_rounding_directions(q: Fraction) -> None:
    assert Fraction(float_down(q)) <= q <= Fraction(float_up(q))
    assert float_up(q) - float_down(q) <= 2 * math.ulp(float(q))


def test_u_nom_is_rebuilt_from_the_recorded_inputs() -> None:
    """Under input quantization U = mu q(U_nom / mu): unsaturated, |U - U_nom| <= mu step / 2;
    this pins the reconstruction that the no_saturation claim reads."""
    plant = read_plant("examples/input_theorem2_holds.json")
    sc, _ = switching_constants(run_check(plant))
    assert sc is not None
    s = run_switched(plant, sc, 100, 20.0).series
    assert s.U_nom is not None and s.k0 >= 0
    k = s.k0 + 1
    err = np.abs(s.U[k:] - s.U_nom[k:]) / (s.mu[k:] * float(plant.quantizer.Delta))
    assert float(err.max()) <= 0.5 + 1e-6  # rounding to the nearest step; float slack
    assert float(err.max()) > 0.1  # and it is a real comparison (not identically 0)
