"""``"tau": "auto"``: the largest tau for which the zoom-out term of gamma does not exceed its
M1 term (a documented choice; docs/api.md, "tau auto").

gamma = Mbar2 max{Mbar3, 1} Mbar3^(...) with (proof of Theorem 1)
Mbar2 = Mbar1/M2 max{M2 M e^(2|A| tau) mu0 / Omega, M1}  (Theorem 2: Omega M3 in the
denominator).  The first term grows with tau, the second does not, so gamma is smallest, and
constant, for every tau <= tau* with M2 M e^(2|A| tau*) mu0 / Omega = M1; certify takes tau*
(the fewest zoom-out switches among the tau that minimize gamma), rounded down to 4 significant
digits.  When even tau -> 0 gives a zoom-out term above M1, it takes tau = ln 2 / (2|A|) (each
zoom-out interval at most doubles mu).  The choice is a float estimate; the exact rational it
returns is then used by every rigorous enclosure, like any other "auto" parameter.
"""

from __future__ import annotations

import math
from fractions import Fraction

from certify.design_help.numbers import const_mid, safe_float
from certify.result import CheckResult

__all__ = ["tau_rule", "round_down", "estimate_auto_tau", "FALLBACK_GROWTH"]

#: mu grows at most by this factor per zoom-out interval under the fallback rule
FALLBACK_GROWTH = 2.0


def round_down(x: float, digits: int = 4) -> Fraction:
    """x > 0 rounded down to ``digits`` significant digits, as an exact Fraction (> 0)."""
    e = math.floor(math.log10(x)) - digits + 1
    m = math.floor(x / 10.0**e)
    q = Fraction(m) * (Fraction(10) ** e)
    while q > Fraction(x):  # float division may round up
        m -= 1
        q = Fraction(m) * (Fraction(10) ** e)
    return q if q > 0 else Fraction(x)


def tau_rule(theorem: int, c: dict[str, float], M: float, mu0: float) -> float | None:
    """tau* from float constants ``c`` (M1, M2, M3, Omega, norm_A); None when undefined."""
    nA, M1, M2, Om = c.get("norm_A"), c.get("M1"), c.get("M2"), c.get("Omega")
    if nA is None or M1 is None or M2 is None or Om is None:
        return None
    if not (nA > 0 and M2 > 0 and Om > 0 and M > 0 and mu0 > 0):
        return None
    denom = M2 * M * mu0 / Om
    if theorem == 2:
        M3 = c.get("M3")
        if M3 is None or not M3 > 0:
            return None
        denom /= M3
    with_ratio = M1 / denom
    if math.isfinite(with_ratio) and with_ratio > 1:
        t = math.log(with_ratio) / (2 * nA)
    else:
        t = math.log(FALLBACK_GROWTH) / (2 * nA)
    return t if math.isfinite(t) and t > 0 else None


def estimate_auto_tau(r: CheckResult) -> float | None:
    """What ``"tau": "auto"`` would choose for the result's design (estimate)."""
    c = {k: v for k in ("norm_A", "M1", "M2", "M3", "Omega")
         if (v := const_mid(r, k)) is not None}
    t = tau_rule(r.theorem, c, safe_float(r.params["M"]), safe_float(r.params["mu0"]))
    return safe_float(round_down(t)) if t is not None else None


def choose_auto_tau(theorem: int, inputs: dict[str, float], design: dict[str, float]) -> Fraction:
    """The exact tau for ``"tau": "auto"`` from the float inputs of the chosen design.

    ``inputs``: the fixed float inputs of the formulas (norms, D, M, Delta_P, mu0, ...);
    ``design``: lam, sigma, M_sigma, epsilon, nu as floats.  Falls back to tau = 1 when the
    constants leave float range (the check then reports what that tau gives).
    """
    import numpy as np

    from certify.constants.formulas import FloatContext, Inputs, theorem_constants

    args = dict(inputs, tau=1.0)
    x = Inputs(theorem=theorem, lam=design["lam"], sigma=design["sigma"],
               M_sigma=design["M_sigma"], epsilon=design["epsilon"], nu=design["nu"], **args)
    with np.errstate(all="ignore"):
        c = {k: float(v) for k, v in theorem_constants(FloatContext(), x).items()}
    c["norm_A"] = inputs["norm_A"]
    t = tau_rule(theorem, c, inputs["M"], inputs["mu0"])
    return round_down(t) if t is not None else Fraction(1)
