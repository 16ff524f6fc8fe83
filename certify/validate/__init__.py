"""The paper's claims along simulated trajectories (``certify validate``).

Between :mod:`certify.check` (the rigorous constants) and :mod:`certify.simulate` (the closed
loop): given a plant, its check result and a simulated trajectory, each claim of Theorems 1/2
and Lemmas 1-4 is evaluated at every recorded time as a named :class:`ClaimResult`.  This is a
float estimate: a claim is ``violated`` only when it fails by more than the simulation's own
error estimate.  See docs/validation.md.
"""

from __future__ import annotations

from certify.validate.claims import CLAIM_IDS, ClaimResult, ClaimStatus
from certify.validate.run import (
    ValidationCurves,
    ValidationOptions,
    ValidationReport,
    validate_plant,
)

__all__ = ["CLAIM_IDS", "ClaimResult", "ClaimStatus", "ValidationCurves", "ValidationOptions",
           "ValidationReport", "validate_plant"]
