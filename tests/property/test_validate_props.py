"""Every applicable claim of the paper holds along simulated trajectories of plants that are
certified by construction (certify.strategies), steered toward tight ratios with target().

Known erratum allowed: ``thm_bound_printed`` fails for small N0 (E4: the printed gamma N0^p
is below N0 at t = 0 when Mbar3 N0 < 1); there the corrected bound must hold instead.
"""

from __future__ import annotations

import math
import os
from fractions import Fraction

from hypothesis import given, target

from certify.campaign.cases import MAX_STEPS, with_sim
from certify.check import run_check
from certify.result import Verdict
from certify.strategies import certified_plants, plant_from_doc
from certify.validate import ClaimStatus, ValidationOptions, validate_plant

# ci: n <= 4, D <= 1 (the campaign's default profile; run_check costs ~0.1-0.8 s CPU there);
# the soak profile draws the full range n <= 6, D <= 5 (the campaign's "wide" profile), where
# the candidate finding E12-i9b lives (proofs/errata.md, tests/regression)
SOAK = os.environ.get("HYPOTHESIS_PROFILE") == "soak"
PLANTS = certified_plants(n_max=6 if SOAK else 4, D_max=Fraction(5 if SOAK else 1))


def _e4_regime(result) -> bool:
    """Mbar3 N0 < 1: the printed bound is not the corrected one (errata E4)."""
    m3, n0 = result.constants["Mbar3"], result.constants["norm_initial"]
    return m3.upper * n0.upper < 1


@given(PLANTS)
def test_every_applicable_claim_holds_on_certified_plants(c) -> None:
    plant = plant_from_doc(with_sim(c.doc))
    result = run_check(plant)
    assert result.verdict is Verdict.CERTIFIED, result.reason  # the construction's promise
    report = validate_plant(plant, result, ValidationOptions(max_steps=MAX_STEPS))
    applicable = [cl for cl in report.claims if cl.status is not ClaimStatus.NOT_APPLICABLE]
    assert applicable, "a certified plant must have claims to check"
    tight = [cl.max_ratio for cl in applicable if cl.id != "thm_bound_printed"
             and cl.max_ratio is not None and math.isfinite(cl.max_ratio)]
    if tight:
        target(max(tight), label="largest claim ratio")
    for cl in report.claims:
        if cl.id == "thm_bound_printed" and _e4_regime(result):
            continue  # E4 (proofs/errata.md); thm_bound_corrected is checked instead
        assert cl.status is not ClaimStatus.VIOLATED, (cl, c.doc)
