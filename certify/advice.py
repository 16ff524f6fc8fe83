"""What would make a failing check pass: short, concrete suggestions (estimates, marked so)."""

from __future__ import annotations

import math

from certify.numeric.truth import Truth
from certify.result import CheckResult
from certify.tuning.search import SearchResult

__all__ = ["suggestions_for"]


def _mid(result: CheckResult, name: str) -> float | None:
    c = result.constants.get(name)
    return c.mid if c is not None else None


def suggestions_for(result: CheckResult, search: SearchResult | None) -> list[str]:
    out: list[str] = []
    by_id = {c.id: c for c in result.checks}
    if by_id["hurwitz"].verdict is Truth.FALSE:
        out.append("choose K so that A + BK is Hurwitz (e.g. by pole placement or LQR)")
    if by_id["stabilizable"].verdict is Truth.FALSE:
        out.append("(A, B) is not stabilizable: no K can work; the theorems do not apply")
    if by_id["norm_A_positive"].verdict is Truth.FALSE:
        out.append("A = 0: the zoom-out of eq. (switching_parameter) never grows; the paper's "
                   "Lemma 1 does not cover this plant")
    if by_id["norm_K_positive"].verdict is Truth.FALSE:
        out.append("K = 0: no feedback (A must then be Hurwitz and the open loop is stable), but "
                   "the theorems' constants degenerate (Omega = 0, T infinite); nothing to certify")
    if by_id["exp_bound"].verdict is Truth.FALSE:
        out.append('set "M_sigma": "auto" (certify computes the smallest certified M_sigma '
                   "for this sigma), or a value at least the supremum stated in the exp_bound line")
    lam = result.params["lambda"]
    ms, sig = result.params["M_sigma"], result.params["sigma"]
    nb = _mid(result, "norm_B")
    if by_id["small_gain"].verdict is Truth.FALSE and nb is not None and math.isfinite(nb):
        need = math.e ** float(result.params["D"]) * (float(ms) * nb / float(sig) + 1) - 1
        out.append(f"small_gain needs lambda > {need:.6g} (estimate; now {float(lam):.6g})")
    if by_id["phi_lt_1"].verdict is Truth.FALSE or by_id["small_gain2"].verdict is Truth.FALSE:
        out.append('decrease epsilon and nu, or increase lambda (or set them to "auto")')
    dm = by_id["delta_over_M"]
    thr, dp = _mid(result, "threshold"), _mid(result, "Delta_P")
    if (dm.verdict is Truth.FALSE and thr is not None and dp is not None
            and math.isfinite(thr) and math.isfinite(dp) and thr > 0):
        ratio = dp / float(result.params["M"])
        out.append(f"Delta_P/M = {ratio:.6g} must be below the threshold {thr:.6g}: shrink the "
                   f"quantizer step by a factor of at least {ratio / thr:.6g} (estimate)")
    if (search is not None and not search.feasible and math.isfinite(search.shrink_factor)
            and search.best_threshold > 0):
        out.append(f"with the auto search, the best threshold found is {search.best_threshold:.6g}"
                   f"; Delta_P/M must shrink by a factor of {search.shrink_factor:.6g} "
                   "(estimate)")
    return out
