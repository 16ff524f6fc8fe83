"""The decision rule of certify.validate (decide.py) and its helpers, on hand-made pieces."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from certify.check import run_check
from certify.spec.reader import read_plant
from certify.validate.bounds import float_down, float_up
from certify.validate.claims import ClaimResult, ClaimStatus, not_applicable
from certify.validate.decide import REL_ROUNDING, ClaimSides, Piece, decide
from certify.validate.simulation import run_switched, switching_constants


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
    assert decide("x", "eq. (x)", full, half).status is ClaimStatus.HOLDS
    # a stated extra bound counts too
    assert decide("x", "", _sides([5.0], [4.0], extra=1.5), None).status is ClaimStatus.HOLDS
    assert decide("x", "", _sides([5.0], [4.0], extra=0.5), None).status is \
        ClaimStatus.VIOLATED


def test_no_half_step_value_means_no_violation_there() -> None:
    full = _sides([1, 5, 2], [4, 4, 4])
    half = ClaimSides(())  # the half-step run has no such piece: err is infinite
    r = decide("x", "eq. (x)", full, half)
    # lhs 5 > rhs 4 with no error estimate there: not violated, but not "holds" either
    assert r.status is ClaimStatus.NOT_APPLICABLE and "unresolved" in r.reason
    below = decide("x", "eq. (x)", _sides([1, 3, 2], [4, 4, 4]), half)
    assert below.status is ClaimStatus.HOLDS and below.error_estimate is None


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
    assert [s.value for s in ClaimStatus] == ["holds", "violated", "not-applicable"]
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
