"""For a refuted (✗) or undecided (?) hypothesis: what would make it pass, in one sentence.

Quantities come from the rigorous margin (the enclosure of right side - left side) or from
the check's own detail; factors computed in floats are marked "(estimate)".
"""

from __future__ import annotations

from fractions import Fraction

from certify.numeric.truth import Truth
from certify.report.numbers import directed
from certify.result import Basis, CheckItem, CheckResult

__all__ = ["fix_for"]

_STRUCTURAL = {
    "stabilizable": "no K can work: (A, B) is not stabilizable, the theorems do not apply",
    "hurwitz": "choose K with A + BK Hurwitz (pole placement, LQR)",
    "norm_A_positive": "not coverable: A = 0 makes the zoom-out constant (proofs/errata.md E5)",
    "norm_K_positive": "not coverable: K = 0 makes Omega = 0 and T infinite (proofs/errata.md "
                       "E11)",
    "exp_bound": 'set "M_sigma": "auto", or at least the supremum given in the detail',
    "small_gain": 'increase lambda (or set "lambda": "auto")',
    "phi_lt_1": 'decrease epsilon and nu or increase lambda (or set them to "auto")',
    "varphi1_lt_1": 'decrease epsilon and nu or increase lambda (or set them to "auto")',
    "small_gain2": 'decrease epsilon and nu or increase lambda (or set them to "auto")',
    "quantizer_P1": "a quantizer with a smaller error bound Delta",
    "quantizer_P2": "a larger range M",
    "quantizer_P3": "a smaller dead-zone bound M_hat",
    "M_gt_Delta": "a finer quantizer step or a larger range M",
    "Omega_lt_1": "a finer quantizer (Omega is proportional to Delta_P / M)",
}


def _shortfall(c: CheckItem) -> str:
    """The rigorous amount by which the left side must decrease (from the margin)."""
    if c.margin_upper is None or c.margin_upper >= 0:
        return ""
    need = directed(-c.margin_upper, up=False, digits=6)
    return f"; the left side must decrease by more than {need.md}"


def _delta_factor(r: CheckResult) -> str:
    thr, dp = r.constants.get("threshold"), r.constants.get("Delta_P")
    if thr is None or dp is None or thr.lower is None or dp.lower is None or thr.lower <= 0:
        return ""
    factor = dp.lower / (r.params["M"] * thr.upper) if thr.upper else Fraction(0)
    if factor <= 1:
        return ""
    return f" by a factor of at least {directed(factor, up=False, digits=6).md}"


def fix_for(c: CheckItem, r: CheckResult) -> str:
    """Empty for a proved check; otherwise what would make it pass."""
    if c.verdict is Truth.TRUE:
        return ""
    if c.basis is Basis.SKIPPED:
        return "not decided: an earlier hypothesis failed; fix that one first"
    if c.verdict is Truth.UNKNOWN:
        return ("undecided at the precision cap: raise --max-prec, or move the parameters away "
                "from the boundary")
    if c.id == "delta_over_M":
        return "shrink the quantizer step (Delta_P / M)" + _delta_factor(r)
    base = _STRUCTURAL.get(c.id, "see the detail")
    if c.id in ("exp_bound",) or c.id.startswith("quantizer_") or c.id in _NO_MARGIN:
        return base
    return base + _shortfall(c)


_NO_MARGIN = frozenset({"stabilizable", "hurwitz", "norm_A_positive", "norm_K_positive"})
