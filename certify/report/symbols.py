"""The paper's notation for certify's names: one table for constants, parameters and checks.

Every report takes its symbols and paper references from here (LaTeX math source, used by both
the Markdown ``$...$`` and the LaTeX renderers), so a constants registry with symbols can
replace this module in one place.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

__all__ = ["Symbol", "CONSTANTS", "PARAMETERS", "CHECKS", "constant_symbol"]


@dataclass(frozen=True)
class Symbol:
    tex: str  # LaTeX math source (no $)
    ref: str  # where the paper defines it (plain text)


CONSTANTS: Final[dict[str, Symbol]] = {
    "norm_A": Symbol(r"|A|", "induced 2-norm"),
    "norm_B": Symbol(r"|B|", "Euclidean norm"),
    "norm_K": Symbol(r"|K|", "Euclidean norm"),
    "norm_Acl": Symbol(r"|A+BK|", "induced 2-norm"),
    "M1": Symbol(r"M_1", "eq. (M1)"),
    "M2": Symbol(r"M_2", "eq. (M2)"),
    "M3": Symbol(r"M_3", "eq. (M3)"),
    "Mbar": Symbol(r"\overline{M}", "eq. (M)"),
    "Mbar1": Symbol(r"\overline{M}_1", "eq. (Mbar)"),
    "M_sigma": Symbol(r"M_\sigma", "eq. (expABK)"),
    "small_gain_lhs": Symbol(r"\frac{e^{D}}{1+\lambda}\bigl(\frac{M_\sigma |B|}{\sigma}+1\bigr)",
                             "eq. (small_gain), left side"),
    "phi": Symbol(r"\phi", "eq. (phi and psy)"),
    "varphi1": Symbol(r"\varphi_1", "eq. (phi and psy)"),
    "small_gain2_lhs": Symbol(r"\text{lhs of (small\_gain2)}", "eq. (small_gain2), left side"),
    "C0": Symbol(r"C_0", "proof of Lemma 2"),
    "C1": Symbol(r"C_1", "proof of Lemma 2"),
    "M0": Symbol(r"M_0", "eq. (M0)"),
    "Omega": Symbol(r"\Omega", "eq. (Omega)"),
    "delta1": Symbol(r"\delta_1", "delta rule from eq. (eqXw2), proofs/delta.md"),
    "delta2": Symbol(r"\delta_2", "delta rule from eq. (eqWd), proofs/delta.md"),
    "delta": Symbol(r"\delta", "Lemma 2: min(delta1, delta2)"),
    "T": Symbol(r"T", "eq. (T)"),
    "rate": Symbol(r"\ln\Omega / T", "exponent of the bound"),
    "p": Symbol(r"p = 2-\frac{\ln\Omega}{T|A|}", "exponent of the initial norm"),
    "threshold": Symbol(r"\text{threshold}",
                        "right side of eq. (conditionMDelta) / (conditionMDeltainput)"),
    "Mbar2": Symbol(r"\overline{M}_2", "proof of Theorem 1"),
    "Mbar3": Symbol(r"\overline{M}_3", "proof of Theorem 1, eq. (expAt0)"),
    "gamma": Symbol(r"\gamma", "Theorem 1 (gamma-bar in Theorem 2)"),
    "t0_bound": Symbol(r"t_0 \le", "Lemma 1 eq. (t0) / Lemma 3"),
    "Delta_P": Symbol(r"\Delta_P", "P1-P3 constant of the pair (X, u), proofs/quantizer.md"),
    "norm_initial": Symbol(r"N_0 = |X_0|+\|u_0\|_\infty", "initial condition"),
    "bound_paper_t0": Symbol(r"\gamma N_0^{p}", "the printed bound at t = 0"),
    "bound_coefficient": Symbol(r"C_{N_0}", "corrected coefficient, proofs/errata.md E4"),
}

PARAMETERS: Final[dict[str, str]] = {
    "lambda": r"\lambda", "sigma": r"\sigma", "M_sigma": r"M_\sigma", "epsilon": r"\varepsilon",
    "nu": r"\nu", "mu0": r"\mu_0", "tau": r"\tau", "M": r"M", "Delta": r"\Delta",
    "M_hat": r"\hat{M}", "D": r"D",
}

#: check id -> (paper reference, the hypothesis in the paper's notation)
CHECKS: Final[dict[str, tuple[str, str]]] = {
    "stabilizable": ("Theorems 1, 2", r"(A, B)\ \text{stabilizable}"),
    "hurwitz": ("Lemma 2", r"A+BK\ \text{Hurwitz}"),
    "norm_A_positive": ("Lemma 1, eq. (t0)", r"|A| > 0"),
    "norm_K_positive": ("eqs. (M3), (T)", r"|K| > 0"),
    "exp_bound": ("eq. (expABK)", r"|e^{(A+BK)t}| \le M_\sigma e^{-\sigma t},\ t \ge 0"),
    "small_gain": ("eq. (small_gain)",
                   r"\frac{e^{D}}{1+\lambda}\bigl(\frac{M_\sigma|B|}{\sigma}+1\bigr) < 1"),
    "phi_lt_1": ("eq. (phi and psy)", r"\phi < 1"),
    "varphi1_lt_1": ("eq. (phi and psy)", r"\varphi_1 < 1"),
    "small_gain2": ("eq. (small_gain2)",
                    r"\frac{1+\varepsilon}{1+\lambda}e^{D(\nu+1)}\bigl(\frac{M_\sigma|B|"
                    r"(1+\varepsilon)}{\sigma}+1\bigr) < 1"),
    "quantizer_P1": ("P1", r"\text{P1 with } \Delta_P"),
    "quantizer_P2": ("P2", r"\text{P2 with } \Delta_P"),
    "quantizer_P3": ("P3", r"\text{P3 with } \hat{M}"),
    "M_gt_Delta": ("Section 2.2", r"\Delta_P < M"),
    "delta_over_M": ("eq. (conditionMDelta)", r"\Delta_P / M < \text{threshold}"),
    "Omega_lt_1": ("eq. (Omega)", r"\Omega < 1"),
}


def constant_symbol(name: str) -> Symbol:
    """The symbol of a constant; an unknown name is shown as itself (in \\text)."""
    sym = CONSTANTS.get(name)
    if sym is not None:
        return sym
    return Symbol(r"\text{" + name.replace("_", r"\_") + "}", "")
