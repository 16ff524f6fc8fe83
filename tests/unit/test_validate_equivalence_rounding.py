"""eq. equivalence's check allows for the float rounding of ||w||_inf (a sum of terms bounded by
M1 (|X| + ||u||)): a lower side M2 (|X| + ||u||) far below that resolution against a ||w|| that
cancelled to 0.0 is not a violation; a resolvable failure still is."""

from __future__ import annotations

import dataclasses

import numpy as np

from certify.check import run_check
from certify.validate.bounds import ClaimConstants, claim_constants
from certify.validate.claims import ClaimStatus
from certify.validate.claims_invariants import equivalence_sides
from certify.validate.decide import decide
from certify.validate.series import Series
from certify.validate.simulation import run_switched, switching_constants
from tests.regression.test_lemma2_candidate import DOC


def _series_and_constants() -> tuple[Series, ClaimConstants]:
    from certify.strategies import plant_from_doc

    plant = plant_from_doc(DOC)
    result = run_check(plant)
    sc, why = switching_constants(result)
    assert sc is not None, why
    s = run_switched(plant, sc, 20, 2.0).series
    return s, claim_constants(result, plant, False)


def _zeroed(s: Series, norm_u: float) -> Series:
    z = np.zeros_like(s.norm_X)
    return dataclasses.replace(s, norm_X=z, norm_w=z, norm_u=np.full(z.shape, norm_u))


def test_underflowed_lower_side_is_not_a_violation() -> None:
    s, cc = _series_and_constants()
    # the campaign's case: lhs = M2 (|X| + ||u||) = 4.6e-163, rhs = |X| + ||w|| = 0.0
    r = decide("equivalence", "eq. (equivalence)", equivalence_sides(_zeroed(s, 1e-112), cc),
               None)
    # far below what the float evaluation resolves: neither a violation nor confirmed
    assert r.status is ClaimStatus.WITHIN_ERROR, (r.lhs, r.rhs, r.error_estimate)


def test_resolvable_failure_is_still_a_violation() -> None:
    s, cc = _series_and_constants()
    # M2 = 0.4, M1 = 2: the rounding allowance 2e-12 (|X| + ||u||) is far below M2 (|X|+||u||)
    c2 = dataclasses.replace(cc, M1_lo=2.0, M2_hi=0.4)
    r = decide("equivalence", "eq. (equivalence)", equivalence_sides(_zeroed(s, 1.0), c2), None)
    assert r.status is ClaimStatus.VIOLATED
    assert r.lhs == 0.4 and r.rhs == 0.0
