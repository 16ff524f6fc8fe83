"""Advice on every lever: what to change, and by how much (float estimates, labelled so).

:func:`lever_advice` (``CheckResult.advice``) re-runs the design search with one lever changed
at a time -- the quantizer step, the range M, the gain K (LQR and pole placement computed
here), the delay D, and tau -- and ranks the levers by their
estimated effect: the factor on the failing Delta_P/M margin (threshold / (Delta_P/M)) when
the design is not certified, else the factor on the decay rate; tau, which changes neither, by
its factor on gamma, after them.  Anything out of float range degrades to a plain statement,
never an exception.

It is added by ``certify check`` in the text format when the verdict is not "certified" or a
practicality note fires (``--no-advice`` turns it off, ``--advice`` forces it), by the reports,
and by :func:`certify.check`; the certificate never carries it.  This module is imported
only then: the cheap suggestions of every check are in
:mod:`certify.design_help.suggestions`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from certify.design_help.floats import SupMemo, WhatIf, decay_margin, estimate_design
from certify.design_help.gains import estimate_lqr_gain, estimate_place_gain, format_gain
from certify.design_help.numbers import const_mid, fmt_g, safe_float
from certify.design_help.suggestions import user_set
from certify.design_help.tau import estimate_auto_tau
from certify.numeric.truth import Truth
from certify.result import CheckResult
from certify.spec.plant import QuantType

__all__ = ["lever_advice", "NO_EFFECT"]


@dataclass(frozen=True)
class _Effect:
    feasible: bool
    rate: float  # estimated |ln Omega| / T (0 when infeasible)
    margin: float  # best threshold / (Delta_P / M): >= 1 passes

    def text(self) -> str:
        if self.feasible:
            return (f"rate -{fmt_g(self.rate)}/s, threshold margin {fmt_g(self.margin)} x")
        return f"threshold margin {fmt_g(self.margin)} x (needs > 1)"


class _Effects:
    """The estimated effect of each changed design, computed once per run (the best LQR gain
    is scored among the gains and again among the levers), and the run's :class:`SupMemo`."""

    def __init__(self, r: CheckResult, ratio: float | None, sups: SupMemo | None = None) -> None:
        self.r, self.ratio = r, ratio
        self.sups = sups if sups is not None else SupMemo()
        self._done: dict[tuple[object, ...], _Effect | None] = {}

    def of(self, w: WhatIf) -> _Effect | None:
        key = (w.A.tobytes(), w.B.tobytes(), w.K.tobytes(), w.D, w.M, w.Delta_P, w.mu0, w.tau,
               w.norm_initial)
        if key not in self._done:
            self._done[key] = self._compute(w)
        return self._done[key]

    def _compute(self, w: WhatIf) -> _Effect | None:
        s = estimate_design(self.r.plant, w, self.ratio, self.sups)
        if s is None:
            return None
        m = s.best_threshold / (w.Delta_P / w.M) if w.Delta_P > 0 and w.M > 0 else math.inf
        return _Effect(s.feasible, s.rate, m)


def _score(base: _Effect, new: _Effect) -> float:
    """log of the improvement: of the margin when the base is not feasible, else of the rate."""
    if not base.feasible:
        if new.feasible and new.margin >= 1 and not base.margin > 0:
            return math.inf
        return math.log(new.margin / base.margin) if base.margin > 0 < new.margin else -math.inf
    if not new.feasible or not new.rate > 0:
        return -math.inf
    return math.log(new.rate / base.rate) if base.rate > 0 else math.inf


def _gain_levers(effects: _Effects, w: WhatIf,
                 base: _Effect | None) -> list[tuple[str, WhatIf]]:
    """The LQR gain (the best of three R by its effect) and the pole-placement gain."""
    out: list[tuple[str, WhatIf]] = []
    best_lqr: tuple[float, np.ndarray, float] | None = None
    for rr in (0.1, 1.0, 10.0):
        K = estimate_lqr_gain(w.A, w.B, rr)
        if K is not None and not np.array_equal(K, w.K):
            e = effects.of(w.but(K=K))
            sc = _score(base, e) if base is not None and e is not None else -math.inf
            if e is not None and (best_lqr is None or sc > best_lqr[0]):
                best_lqr = (sc, K, rr)
    if best_lqr is not None:
        out.append((f"K: the LQR gain K = {format_gain(best_lqr[1])} (Q = I, R = "
                    f"{best_lqr[2]:g})", w.but(K=best_lqr[1])))
    K = estimate_place_gain(w.A, w.B, w.K)
    if K is not None and not np.array_equal(K, w.K):
        out.append((f"K: the pole-placement gain K = {format_gain(K)} (slow poles of A + BK "
                    "moved to twice their decay rate)", w.but(K=K)))
    return out


def _tau_line(r: CheckResult) -> str | None:
    """tau changes gamma only (through Mbar2's zoom-out term): its factor on gamma."""
    auto = estimate_auto_tau(r)
    m1, m2 = const_mid(r, "M1"), const_mid(r, "M2")
    om, nA = const_mid(r, "Omega"), const_mid(r, "norm_A")
    if auto is None or m1 is None or m2 is None or om is None or nA is None:
        return None
    M, mu0 = safe_float(r.params["M"]), safe_float(r.params["mu0"])
    tau = safe_float(r.params["tau"])
    m3 = const_mid(r, "M3") if r.theorem == 2 else 1.0
    if m3 is None or not m3 > 0:
        return None
    scale = m2 * M * mu0 / om / m3

    def log_mbar2(t: float) -> float:  # ln Mbar2 up to the common factor Mbar1 / M2
        return max(math.log(scale) + 2 * nA * t, math.log(m1))

    if not user_set(r, "tau"):  # never advise setting it: say what the auto choice bought
        gain = (log_mbar2(1.0) - log_mbar2(tau)) / math.log(10)
        return (f"tau (auto) = {fmt_g(tau, 4)}: gamma is 1e{-gain:+.1f} x what tau = 1 gives "
                "(rate and threshold do not depend on tau)")
    factor = (log_mbar2(tau) - log_mbar2(auto)) / math.log(10)
    if abs(factor) < 0.01:
        return None
    return (f'tau: set "tau": "auto" (tau = {fmt_g(auto, 4)}, now {fmt_g(tau, 4)}): gamma '
            f"x 1e{-factor:+.1f} (rate and threshold do not depend on tau)")


#: what the advice says when no lever has a measurable estimated effect
NO_EFFECT = ("no lever (quantizer step, M, K, D, tau) has a measurable estimated effect with "
             "the design as given; the failed hypotheses (above) say what to change first")


def lever_advice(r: CheckResult) -> list[str]:
    """Every lever with its estimated effect, ranked (see the module docstring); never empty."""
    try:
        out = _lever_advice(r)
    except (ArithmeticError, ValueError, np.linalg.LinAlgError):
        return ["the levers' effects could not be estimated (values beyond float range); "
                "the hypotheses above say what fails"]
    if not out and r.check("stabilizable").verdict is Truth.FALSE:
        return ["no lever can help: (A, B) is not stabilizable"]
    return out or [NO_EFFECT]


def _lever_advice(r: CheckResult) -> list[str]:
    if r.check("stabilizable").verdict is not Truth.TRUE:
        return []
    dp, n0 = const_mid(r, "Delta_P"), const_mid(r, "norm_initial")
    if dp is None:
        return []
    w = WhatIf.of(r.plant, dp, n0 if n0 is not None and math.isfinite(n0) else 1.0,
                  safe_float(r.params["tau"]))
    alpha = decay_margin(w.A, w.B, w.K)
    sig = safe_float(r.params["sigma"])
    ratio = sig / alpha if alpha > 0 and not user_set(r, "sigma") else None
    effects = _Effects(r, ratio)
    base = effects.of(w)
    step = "quantizer step" if r.plant.quantizer.type is QuantType.UNIFORM else "Delta"
    cands: list[tuple[str, WhatIf]] = [
        (f"{step}: Delta / 10 = {fmt_g(safe_float(r.params['Delta']) / 10)}",
         w.but(Delta_P=dp / 10)),
        (f"range M: M x 10 = {fmt_g(w.M * 10)} (same step)", w.but(M=w.M * 10)),
        (f"delay D: D / 2 = {fmt_g(w.D / 2)} (if the delay can be shortened)", w.but(D=w.D / 2)),
    ]
    cands += _gain_levers(effects, w, base)
    ranked: list[tuple[float, str]] = []
    for label, changed in cands:
        e = effects.of(changed)
        if e is None or base is None:
            continue
        sc = _score(base, e)
        if sc == 0 or (math.isnan(sc) or (math.isinf(sc) and sc < 0 and not e.margin > 0)):
            continue  # no estimated effect (or nothing measurable): not worth a line
        ranked.append((sc, f"{label} gives {e.text()} (now {base.text()})"))
    ranked.sort(key=lambda x: -x[0] if not math.isnan(x[0]) else math.inf)
    out = [f"estimate: {t}" for _, t in ranked]
    if base is None and r.check("hurwitz").verdict is Truth.FALSE:
        unscored = _Effects(r, None, effects.sups)
        out = [f"estimate: {label}" for label, _ in _gain_levers(unscored, w, None)] + out
    tl = _tau_line(r)
    if tl is not None:
        out.append(f"estimate: {tl}")
    return out


