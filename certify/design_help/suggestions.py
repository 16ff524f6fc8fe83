"""What would make a failing check pass, read from its failed hypotheses (cheap; part of
every check).

A sign-flipped K, an "auto" that could not help, the lambda small_gain needs, the factor the
quantizer step must shrink by.  It never advises setting a value that is already "auto".  The
estimate of each lever's effect (a design search per lever, LQR gains) is the
separate, slower :mod:`certify.design_help.levers`, loaded only when advice is asked for.
"""

from __future__ import annotations

import math

from certify.design_help.floats import WhatIf
from certify.design_help.gains import format_gain, sign_flip_gain
from certify.design_help.numbers import const_mid, fmt_g, log10_q, safe_float, sci
from certify.numeric.truth import Truth
from certify.render.text import fmt_q
from certify.result import CheckResult
from certify.tuning.search import SearchResult

__all__ = ["suggestions_for", "sign_flip_hint", "user_set"]


def user_set(r: CheckResult, name: str) -> bool:
    return r.param_sources.get(name) == "user"


def sign_flip_hint(r: CheckResult) -> str | None:
    """The hint for scipy's u = -K X convention, when -K would make the loop Hurwitz."""
    w = WhatIf.of(r.plant, 0.0, 1.0, 1.0)
    flip = sign_flip_gain(w.A, w.B, w.K)
    if flip is None:
        return None
    return (f"did you mean K = {format_gain(flip)}? (certify uses u = K X, the paper's A + BK; "
            "A - BK is Hurwitz for the K given)")


def _small_gain_hint(r: CheckResult) -> str:
    """lambda > e^D (M_sigma|B|/sigma + 1) - 1 (eq. small_gain), in logs: any magnitude."""
    p = r.params
    nb = const_mid(r, "norm_B")
    try:
        if nb is None or not nb > 0:
            raise ValueError("no |B|")
        log10_ratio = log10_q(p["M_sigma"]) + math.log10(nb) - log10_q(p["sigma"])
        ln_ratio1 = (math.log1p(10.0**log10_ratio) if log10_ratio < 300
                     else log10_ratio * math.log(10))  # ln(1 + x) = ln x to float precision
        log10_need = (log10_q(p["D"]) if p["D"] > 10**300 else
                      (safe_float(p["D"]) + ln_ratio1) / math.log(10))
        need = sci(log10_need) if log10_need > 300 else fmt_g(math.expm1(log10_need
                                                                          * math.log(10)), 6)
        what = f"small_gain needs lambda > {need} (estimate)"
    except (ArithmeticError, ValueError):
        what = "small_gain needs lambda > e^D (M_sigma|B|/sigma + 1) - 1"
    if user_set(r, "lambda"):
        return f"{what}; now {fmt_q(p['lambda'], exact=True)}"
    return (f"{what}; the auto search found none: shorten D, or lower M_sigma|B|/sigma "
            "(a K with more margin)")


def _search_hints(r: CheckResult, search: SearchResult | None) -> list[str]:
    out: list[str] = []
    thr, dp = const_mid(r, "threshold"), const_mid(r, "Delta_P")
    M = safe_float(r.params["M"])
    if (r.check("delta_over_M").verdict is Truth.FALSE and thr is not None and dp is not None
            and math.isfinite(thr) and math.isfinite(dp) and thr > 0 and M > 0):
        ratio = dp / M
        out.append(f"Delta_P/M = {fmt_g(ratio, 6)} must be below the threshold {fmt_g(thr, 6)}: "
                   f"shrink the quantizer step by a factor of at least {fmt_g(ratio / thr, 6)} "
                   "(estimate)")
    if (search is not None and not search.feasible and math.isfinite(search.shrink_factor)
            and search.best_threshold > 0):
        out.append(f"with the auto search, the best threshold found is "
                   f"{fmt_g(search.best_threshold, 6)}; Delta_P/M must shrink by a factor of "
                   f"{fmt_g(search.shrink_factor, 6)} (estimate)")
    return out


def _structural(r: CheckResult) -> list[str]:
    out: list[str] = []
    if r.check("hurwitz").verdict is Truth.FALSE:
        out.append(sign_flip_hint(r) or "choose K so that A + BK is Hurwitz (the advice below "
                   "computes an LQR gain)")
    if r.check("stabilizable").verdict is Truth.FALSE:
        out.append("(A, B) is not stabilizable: no K can work; the theorems do not apply")
    if r.check("norm_A_positive").verdict is Truth.FALSE:
        out.append("A = 0: the zoom-out of eq. (switching_parameter) never grows; the paper's "
                   "Lemma 1 does not cover this plant")
    if r.check("norm_K_positive").verdict is Truth.FALSE:
        out.append("K = 0: no feedback (A must then be Hurwitz and the open loop is stable), but "
                   "the theorems' constants degenerate (Omega = 0, T infinite); nothing to certify")
    return out


def suggestions_for(r: CheckResult, search: SearchResult | None) -> list[str]:
    """What would make a failing check pass, from its failed hypotheses (cheap; no search)."""
    out = _structural(r)
    if Truth.FALSE in (r.check("hurwitz").verdict, r.check("stabilizable").verdict):
        return out  # the rest depends on a Hurwitz A + BK: fix that first
    if r.check("exp_bound").verdict is Truth.FALSE:
        if user_set(r, "M_sigma"):
            out.append('set "M_sigma": "auto" (certify computes the smallest certified M_sigma '
                       "for this sigma), or a value at least the supremum stated in the "
                       "exp_bound line")
        elif user_set(r, "sigma"):
            out.append("no certified M_sigma for this sigma: choose a smaller sigma (below the "
                       'decay rate of A + BK) or set "sigma": "auto"')
        else:
            out.append("no certified M_sigma was found for the auto sigma (see the exp_bound line)")
    if r.check("small_gain").verdict is Truth.FALSE:
        out.append(_small_gain_hint(r))
    if (r.check("phi_lt_1").verdict is Truth.FALSE
            or r.check("small_gain2").verdict is Truth.FALSE):
        dec = [k for k in ("epsilon", "nu") if user_set(r, k)]
        inc = ["lambda"] if user_set(r, "lambda") else []
        if dec or inc:
            parts = ([f"decrease {' and '.join(dec)}"] if dec else []) + (
                ["increase lambda"] if inc else [])
            free = [k for k in ("lambda", "epsilon", "nu") if user_set(r, k)]
            out.append(f"{', or '.join(parts)} (or set {', '.join(free)} to \"auto\")")
        else:
            out.append("phi < 1 / small_gain2 fail for every choice of the auto parameters: "
                       "the delay D is too long for this e^D M_sigma|B|/sigma (shorten D or "
                       "use a K with more margin)")
    try:
        out += _search_hints(r, search)
    except (ArithmeticError, ValueError):
        out.append("shrink the quantizer step (its factor is beyond float range here)")
    return out
