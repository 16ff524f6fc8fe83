"""Which entries of proofs/errata.md apply to a plant, and why (decided from the check)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from certify.numeric.truth import Truth
from certify.result import CheckResult
from certify.spec.plant import QuantMode, QuantType

__all__ = ["Erratum", "applicable_errata", "TITLES"]

#: erratum id -> title, as in proofs/errata.md
TITLES = {
    "E1": "the example's M_sigma = 0.5 violates eq. (expABK)",
    "E2": "the example's printed constants are not those of eqs. (M1), (M2), (M)",
    "E3": "the example does not satisfy the theorem it illustrates",
    "E4": "the theorems' bound fails at t = 0 for small initial conditions",
    "E5": "A = 0 is not covered (Lemma 1 divides by |A|)",
    "E6": "P1 does not hold with the step Delta for the paper's quantizer",
    "E7": "the printed Omega = 0.63 and T = 2 cannot come from eqs. (Omega) and (T)",
    "E8": "the event at t0 = 0 depends on tau, which the paper never states",
    "E9": "Fig. 2 as printed does not converge for small tau",
    "E10": "eq. (eqXw2) does not follow from eq. (eqXw1) as printed",
    "E11": "K = 0 is not covered (Omega = 0, T infinite)",
}

_PAPER_ABKD = (((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(1))),
               (Fraction(0), Fraction(1)), (Fraction(0), Fraction(-3)), Fraction(1))


@dataclass(frozen=True)
class Erratum:
    id: str
    title: str
    why: str  # why it applies to this plant


def _false(r: CheckResult, check_id: str) -> bool:
    return r.check(check_id).verdict is Truth.FALSE


def applicable_errata(r: CheckResult) -> tuple[Erratum, ...]:
    p = r.plant
    out: list[tuple[str, str]] = []
    is_paper = (p.A, p.B, p.K, p.D) == _PAPER_ABKD
    ms = r.params.get("M_sigma")
    if _false(r, "exp_bound") and ms is not None and ms < 1:
        out.append(("E1", "M_sigma < 1 = |e^{(A+BK)0}| fails eq. (expABK) at t = 0"))
    if p.simulation.overrides and is_paper:
        out.append(("E2", "the plant file restates the paper's printed switching constants"))
    if is_paper and _false(r, "delta_over_M"):
        out.append(("E3", "the paper's plant with a quantizer too coarse for eq. "
                          "(conditionMDelta)"))
    bc = r.constants.get("bound_coefficient")
    if bc is not None and bc.meaningful:
        out.append(("E4", "certify reports the corrected coefficient beside the printed bound"))
    if _false(r, "norm_A_positive"):
        out.append(("E5", "A = 0"))
    if p.quantizer.type is QuantType.UNIFORM and p.quantizer.mode is QuantMode.STATE:
        out.append(("E6", "uniform quantizer in state mode: Delta_P = (sqrt(n) + 1) Delta / 2 "
                          "enters the theorem, not Delta"))
    names = {k for k, _ in p.simulation.overrides}
    if {"Omega", "T"} & names and is_paper:
        out.append(("E7", "the plant file restates the printed Omega and T"))
    if names and is_paper:
        out.append(("E8", "the as-printed run's event time depends on tau"))
        out.append(("E9", "the as-printed run may diverge for small tau"))
    out.append(("E10", "the delta rule used for T (proofs/delta.md)"))
    if _false(r, "norm_K_positive"):
        out.append(("E11", "K = 0"))
    return tuple(Erratum(i, TITLES[i], why) for i, why in out)
