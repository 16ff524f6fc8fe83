"""The one record of every reported constant: name, symbol, paper label, formula, and which
hypotheses its definition needs (else it is reported as meaningless, with the reason).

:func:`certify.constants.formulas.theorem_constants` computes them, the check decides and
reports them in this order, the certificate writes them, the checker re-derives them; adding a
constant is one entry here plus its formula.  A mismatch fails at import (unknown hypothesis,
duplicate name) or in ``tests/unit/test_constants_registry.py`` (formulas, checker).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from certify.numeric.truth import Truth
from certify.record import Record

__all__ = ["Constant", "CONSTANTS", "BY_NAME", "HYPOTHESIS_REASONS", "needs_reason"]

#: hypothesis (check id, or "mmbar": M Mbar > 2 Delta_P) -> why a constant needing it is void
HYPOTHESIS_REASONS = MappingProxyType({
    "phi_lt_1": "phi < 1 is not proved",
    "varphi1_lt_1": "varphi1 < 1 is not proved",
    "Omega_lt_1": "Omega < 1 is not proved (no zoom-in contraction)",
    "norm_A_positive": "|A| = 0 (Lemma 1's t0 bound divides by |A|)",
    "norm_K_positive": "K = 0 (M3 = 0, Omega = 0: T is infinite)",
    "mmbar": "M Mbar - 2 Delta_P > 0 is not proved",
})


class Constant(Record):
    name: str  # key in CheckResult.constants and in the certificate
    symbol: str  # as printed in reports
    paper_ref: str  # equation label / place in the paper
    formula: str  # how it is computed (plain text)
    needs: tuple[str, ...] = ()  # keys of HYPOTHESIS_REASONS


_M0 = ("phi_lt_1", "varphi1_lt_1")
_T = (*_M0, "Omega_lt_1", "norm_K_positive")
_G = (*_M0, "Omega_lt_1", "norm_A_positive", "mmbar", "norm_K_positive")

CONSTANTS: tuple[Constant, ...] = (
    Constant("norm_A", "|A|", "|A| (induced 2-norm)", "largest singular value of A"),
    Constant("norm_B", "|B|", "|B|", "Euclidean norm of B"),
    Constant("norm_K", "|K|", "|K|", "Euclidean norm of K"),
    Constant("norm_Acl", "|A+BK|", "|A+BK|", "largest singular value of A + BK"),
    Constant("M1", "M1", "eq. (M1)", "|K| e^{|A|D} max(1, D|B|) + 1"),
    Constant("M2", "M2", "eq. (M2)", "1 / (|K| e^{|A+BK|D} max(1, D|B|) + 1)"),
    Constant("M3", "M3", "eq. (M3)", "|K| e^{|A|D} (1 + |B|D)"),
    Constant("Mbar", "Mbar", "eq. (M)", "M2 / (M1 (1 + M0))", _M0),
    Constant("Mbar1", "Mbar1", "eq. (Mbar)", "1 + D|B|"),
    Constant("M_sigma", "M_sigma", "eq. (expABK)", "the stated (or auto) M_sigma"),
    Constant("small_gain_lhs", "e^D/(1+lambda)(M_sigma|B|/sigma + 1)",
             "eq. (small_gain), left side", "e^D / (1 + lambda) (M_sigma |B| / sigma + 1)"),
    Constant("phi", "phi", "eq. (phi and psy)", "(1 + eps) / (1 + lambda) e^{D (nu + 1)}"),
    Constant("varphi1", "varphi1", "eq. (phi and psy)",
             "(1 + eps) / (1 - phi) phi M_sigma |B| / sigma", ("phi_lt_1",)),
    Constant("small_gain2_lhs", "phi (M_sigma|B|(1+eps)/sigma + 1)",
             "eq. (small_gain2), left side", "phi (M_sigma |B| (1 + eps) / sigma + 1)"),
    Constant("C0", "C0", "proof of Lemma 2",
             "max(e^D, phi M_sigma) / ((1 - phi)(1 - varphi1))", _M0),
    Constant("C1", "C1", "proof of Lemma 2",
             "max(M_sigma / (1 - varphi1), (1 + eps) e^D M_sigma|B|/sigma / ((1-phi)(1-varphi1)))",
             _M0),
    Constant("M0", "M0", "eq. (M0)", "C0 + C1", _M0),
    Constant("Omega", "Omega", "eq. (Omega)",
             "(1 + lambda)(1 + M0)^2 Delta_P M3 / (M2 M)", _M0),
    Constant("delta1", "delta1", "delta rule, eq. (eqXw2) (proofs/delta.md)",
             "sigma eps / (1 + eps)"),
    Constant("delta2", "delta2", "delta rule, eq. (eqWd) (proofs/delta.md)",
             "min(nu, 1) / (1 + eps)"),
    Constant("delta", "delta", "Lemma 2: delta = min(delta1, delta2)", "min(delta1, delta2)"),
    Constant("T", "T", "eq. (T)", "-ln(Omega / (1 + M0)) / delta", _T),
    Constant("rate", "ln(Omega)/T", "ln(Omega)/T (exponent of the bound)", "ln(Omega) / T", _T),
    Constant("p", "p", "2 - ln(Omega)/(T|A|)", "2 - ln(Omega) / (T |A|)",
             (*_M0, "Omega_lt_1", "norm_A_positive", "norm_K_positive")),
    Constant("threshold", "threshold",
             "right side of eq. (conditionMDelta) / (conditionMDeltainput)",
             "Theorem 1: M2 / ((1+M0) max(M3 (1+lambda)(1+M0), 2 M1)); "
             "Theorem 2: M2 / (M3 (1+lambda)(1+M0)^2)", _M0),
    Constant("Mbar2", "Mbar2", "proof of Theorem 1",
             "Mbar1 / M2 max(M2 M / Omega e^{2|A|tau} mu0, M1) (Theorem 2: Omega M3)", _T),
    Constant("Mbar3", "Mbar3", "proof of Theorem 1",
             "Theorem 1: 1 / (mu0 (M Mbar - 2 Delta_P)); Theorem 2: M3 / (mu0 M Mbar)",
             (*_M0, "mmbar")),
    Constant("gamma", "gamma", "Theorem 1 gamma / Theorem 2 gamma-bar",
             "Mbar2 max(Mbar3, 1) Mbar3^(1 - ln(Omega)/(T|A|))", _G),
    Constant("t0_bound", "t0", "Lemma 1 eq. (t0) / Lemma 3",
             "ln(max(1, Mbar3 N0)) / |A|", (*_M0, "norm_A_positive", "mmbar", "norm_K_positive")),
    Constant("Delta_P", "Delta_P", "P1-P3 constant of the pair (X, u) (proofs/quantizer.md)",
             "state: (sqrt(n) + 1) Delta / 2; input: Delta / 2; abstract: Delta"),
    Constant("norm_initial", "N0", "|X0| + ||u0||_inf", "|X0| + sup_{[0, D]} |u0|"),
    Constant("bound_paper_t0", "gamma N0^p", "gamma N0^p (the printed bound at t=0)",
             "gamma N0^p (0 when N0 = 0)", _G),
    Constant("bound_coefficient", "B", "corrected bound coefficient for this N0 "
             "(proofs/errata.md E4)", "Mbar2 max(E, N0) E^(1 - ln(Omega)/(T|A|)), "
             "E = max(1, Mbar3 N0)", _G),
)

BY_NAME = MappingProxyType({c.name: c for c in CONSTANTS})


def _validate() -> None:
    if len(BY_NAME) != len(CONSTANTS):
        raise ImportError("certify.constants.registry: duplicate constant names")
    for c in CONSTANTS:
        unknown = [h for h in c.needs if h not in HYPOTHESIS_REASONS]
        if unknown:
            raise ImportError(f"certify.constants.registry: {c.name} needs unknown {unknown}")


_validate()


def needs_reason(name: str, truths: Mapping[str, Truth]) -> str:
    """Empty when ``name`` is meaningful given the decided hypotheses, else the first reason."""
    for need in BY_NAME[name].needs:
        if truths.get(need, Truth.UNKNOWN) is not Truth.TRUE:
            return HYPOTHESIS_REASONS[need]
    return ""
