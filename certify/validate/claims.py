"""One claim of the paper evaluated along a trajectory: its status, tightness and evidence."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any, Final

__all__ = ["ClaimStatus", "ClaimResult", "CLAIM_IDS", "PAPER_REFS", "not_applicable"]

#: Every claim, in report order.
CLAIM_IDS: Final = ("thm_bound_printed", "thm_bound_corrected", "lemma1_t0", "lemma1_at_t0",
                    "lemma2_interval", "bound_i2", "no_saturation", "equivalence")

#: theorem (1 or 2) -> claim id -> the paper's label of what the claim checks
PAPER_REFS: Final = {
    1: {"thm_bound_printed": "Theorem 1, eq. (stability_result_u), as printed",
        "thm_bound_corrected": "Theorem 1, eq. (stability_result_u) with errata E4",
        "lemma1_t0": "Lemma 1, eq. (t0)",
        "lemma1_at_t0": "Lemma 1, eq. (bound_in_time_t0)",
        "lemma2_interval": "Lemma 2, eqs. (norm_X_w), (normXu1) under (hyplemma2)",
        "bound_i2": "proof of Theorem 1, eq. (bound_Norm_X_u_i2)",
        "no_saturation": "proof of Lemma 2: P1 applies (no saturation after t0)",
        "equivalence": "eq. (equivalence) with eqs. (M1), (M2)"},
    2: {"thm_bound_printed": "Theorem 2, eq. (stability_result_uinput), as printed",
        "thm_bound_corrected": "Theorem 2, eq. (stability_result_uinput) with errata E4",
        "lemma1_t0": "Lemma 3, eq. (t0input)",
        "lemma1_at_t0": "Lemma 3, eq. (bound_in_time_t0input)",
        "lemma2_interval": "Lemma 4, eqs. (norm_X_winput), (normXu1input) under "
                           "(hyplemma4input)",
        "bound_i2": "proof of Theorem 2: eq. (bound_Norm_X_u_i2) with M2 M / M3",
        "no_saturation": "proof of Lemma 4: P1-bar applies (|U_nom| <= M mu after t0)",
        "equivalence": "eq. (equivalence) with eqs. (M1), (M2)"},
}


class ClaimStatus(enum.Enum):
    """``holds``: beyond the error estimate at every judged time; ``violated``: fails beyond it
    at some judged time; ``within-error``: neither (|lhs - rhs| within the estimate somewhere,
    no violation); ``not-applicable``: the claim does not apply or nothing could be judged."""

    HOLDS = "holds"
    VIOLATED = "violated"
    WITHIN_ERROR = "within-error"
    NOT_APPLICABLE = "not-applicable"


def _num(v: float | None) -> float | None:
    """JSON-safe float with fixed digits (deterministic output); None for NaN / missing."""
    if v is None or math.isnan(v):
        return None
    if math.isinf(v):
        return v  # the JSON writer refuses inf: callers never produce it for lhs / rhs
    return float(f"{v:.12g}")


@dataclass(frozen=True)
class ClaimResult:
    """One claim: ``max_ratio`` = max over the recorded times of lhs / rhs, reached at
    ``worst_t`` where the two sides are ``lhs`` and ``rhs``.  ``error_estimate`` bounds the
    simulation's error on lhs - rhs there (``error_source`` says how it was obtained).

    The status speaks of the *judged* times: recorded times where the claim applies and the
    error estimate is finite (both runs have a sample), from ``judged_range[0]`` to
    ``judged_range[1]``; ``unjudged_times`` applicable times without an error estimate are
    left out (the reason says so).  ``status`` is ``violated`` only when lhs - rhs >
    error_estimate at some judged time, ``holds`` only when lhs - rhs + error_estimate <= 0 at
    every judged time (for ``lemma1_t0`` without its one-sided grid term), ``within-error``
    otherwise; ``not-applicable`` (with ``reason``) when the theorem
    does not cover the plant, the claim's premise fails, or no applicable time has an error
    estimate ("unresolved"); the ratios are then still reported, for information, when they
    could be evaluated.
    """

    id: str
    paper_ref: str
    status: ClaimStatus
    max_ratio: float | None = None
    worst_t: float | None = None
    lhs: float | None = None
    rhs: float | None = None
    error_estimate: float | None = None
    error_source: str = ""
    reason: str = ""
    # the first and last recorded time the status speaks of (None: none was judged) and how
    # many applicable times were left out for want of an error estimate
    judged_range: tuple[float, float] | None = None
    unjudged_times: int = 0

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id, "paper_ref": self.paper_ref, "status": self.status.value,
            "max_ratio": _num(self.max_ratio), "worst_t": _num(self.worst_t),
            "lhs": _num(self.lhs), "rhs": _num(self.rhs),
            "error_estimate": _num(self.error_estimate), "error_source": self.error_source,
            "reason": self.reason,
            "judged_range": None if self.judged_range is None else
            [_num(v) for v in self.judged_range],
            "unjudged_times": self.unjudged_times,
        }


def not_applicable(claim_id: str, paper_ref: str, reason: str) -> ClaimResult:
    """A claim that could not even be evaluated (no ratio)."""
    return ClaimResult(claim_id, paper_ref, ClaimStatus.NOT_APPLICABLE, reason=reason)
