"""Plants that satisfy the hypotheses of Theorem 1 or 2 *by construction*, not by filtering.

Recipe (:func:`draw_certified`):

1. draw a system with an exactly placed, Hurwitz closed loop (:mod:`certify.strategies.systems`;
   a rounded LQR gain is kept only when the exact Routh-Hurwitz test accepts it), a delay
   D in [1/20, 5], a uniform quantizer of either mode, mu0 and tau;
2. run ``certify check`` once on that plant with every design parameter "auto" and a placeholder
   step: the design it chooses (lambda, sigma, M_sigma, epsilon, nu, all exact) and the
   rigorous lower end of the threshold of eq. conditionMDelta / conditionMDeltainput (which does
   not depend on Delta) are read off;
3. fix that design explicitly and set the step to Delta = f * threshold_lower * M / r, with r a
   rational upper bound of Delta_P / Delta ((sqrt(n) + 1)/2 in state mode, 1/2 in input mode)
   and f in (0, 1) the *tightness* (f near 1: Delta just below what the theorem allows; the
   property tests steer f with ``target()``), rounded down to three significant digits.

Then Delta_P / M < threshold holds by a rigorous inequality, hence Omega < 1 as well, and every
other hypothesis was already proved in step 2 for the same design; the final ``certify check``
(which callers run anyway) confirms it. If step 2 finds a hypothesis false that Delta cannot
repair (rare: the auto design search found nothing), a new system is drawn (at most a few
times); :class:`ConstructionError` says so if all fail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from certify.errors import CertifyError
from certify.hypotheses.structural import decide_hurwitz
from certify.numeric.exact import closed_loop
from certify.numeric.truth import Truth
from certify.result import CheckResult, Verdict
from certify.strategies import docs as dk
from certify.strategies.source import Source
from certify.strategies.systems import Gain, System, draw_system

__all__ = ["Constructed", "ConstructionError", "draw_certified", "delta_ratio_upper",
           "certified_delta", "draw_tightness", "is_certified", "REPAIRABLE",
           "ATTEMPTS", "Base", "draw_base", "draw_base_retrying", "finish"]

#: hypotheses that depend on Delta (or on Omega, which is proportional to it)
REPAIRABLE = frozenset({"delta_over_M", "Omega_lt_1", "M_gt_Delta"})
ATTEMPTS = 4


class ConstructionError(CertifyError, RuntimeError):
    """No certified plant could be built from the drawn data."""


@dataclass(frozen=True)
class Constructed:
    doc: dk.Doc
    system: System
    tightness: Fraction  # f: Delta_P / M is f times (a lower bound of) the threshold
    threshold_lower: Fraction
    placeholder: CheckResult  # the check of step 2


def delta_ratio_upper(mode: str, n: int) -> Fraction:
    """A rational r >= Delta_P / Delta: (sqrt(n) + 1)/2 rounded up (state), 1/2 (input)."""
    if mode == "input":
        return Fraction(1, 2)
    root_up = Fraction(math.isqrt(n * 10**12) + 1, 10**6)  # >= sqrt(n)
    return (root_up + 1) / 2


def _round_down(x: Fraction, digits: int = 3) -> Fraction:
    """The largest m 10^e <= x with m < 10^digits (x > 0)."""
    e = math.floor(math.log10(x.numerator) - math.log10(x.denominator)) - digits + 1
    scale = Fraction(10) ** e
    m = math.floor(x / scale)
    while m >= 10**digits:  # log10 may be off by one near powers of ten
        scale *= 10
        m = math.floor(x / scale)
    while m < 10 ** (digits - 1):
        scale /= 10
        m = math.floor(x / scale)
    return m * scale


def certified_delta(threshold_lower: Fraction, M: Fraction, mode: str, n: int,
                    tightness: Fraction) -> Fraction:
    """A short step Delta with Delta_P / M <= tightness * threshold_lower (0 < tightness < 1)."""
    return _round_down(tightness * threshold_lower * M / delta_ratio_upper(mode, n))


def _system(src: Source, n: int | None) -> System:
    s = draw_system(src, n)
    if s.gain is Gain.LQR and decide_hurwitz(closed_loop(s.A, s.B, s.K)).truth is not Truth.TRUE:
        # the rounded LQR gain lost stability: draw an exactly placed system instead
        s = draw_system(src, s.n, allow_lqr=False)
    return s


def draw_tightness(src: Source) -> Fraction:
    """f in (0, 1): mostly far below 1, sometimes within 1e-3 of it."""
    kind = src.integer(0, 2)
    if kind == 0:
        return Fraction(src.integer(900, 999), 1000)
    return Fraction(src.integer(1, 99), 100) ** (1 + kind)


@dataclass(frozen=True)
class Base:
    """Steps 1-2 of the recipe: everything but the step Delta and the initial data."""

    system: System
    D: Fraction
    quantizer: dk.Doc
    design: dk.Doc  # the explicit design chosen by the placeholder check (exact strings)
    threshold_lower: Fraction
    placeholder: CheckResult


def draw_base(src: Source, mode: str | None = None, n: int | None = None,
              D_max: Fraction = Fraction(5)) -> Base | str:
    """Steps 1-2 (n states, drawn in 1..6 if None; D in [1/20, D_max] in steps of 1/20), or the
    reason this draw cannot be repaired by the choice of Delta."""
    from certify.check import run_check

    system = _system(src, n)
    D = Fraction(src.integer(1, max(1, int(D_max * 20))), 20)
    quant = dk.draw_quantizer(src, mode, uniform_only=True)
    design = dk.draw_design(src, auto_share=4)
    doc = dk.make_doc(system, D, quant, design, {"X0": ["1"] * system.n, "u0": "0"})
    first = run_check(dk.plant_from_doc(doc))
    failed = {c.id for c in first.checks if c.verdict is Truth.FALSE}
    unknown = {c.id for c in first.checks if c.verdict is Truth.UNKNOWN}
    thr = first.constants.get("threshold")
    if failed - REPAIRABLE or unknown - REPAIRABLE or thr is None or thr.lower is None \
            or thr.lower <= 0:
        return f"placeholder check: {first.verdict.value} ({first.reason})"
    fixed = {k: dk.q(first.params[k]) for k in dk.DESIGN_KEYS}
    fixed.update(mu0=design["mu0"], tau=design["tau"])
    return Base(system, D, quant, fixed, thr.lower, first)


def finish(base: Base, src: Source, tightness: Fraction | None = None,
           initial: dk.Doc | None = None) -> Constructed:
    """Step 3: the step Delta for tightness f (drawn if None) and the initial data (drawn if
    None, magnitudes 1e-12 .. 1e6)."""
    f = draw_tightness(src) if tightness is None else tightness
    quant = dict(base.quantizer)
    Delta = certified_delta(base.threshold_lower, Fraction(quant["M"]), quant["mode"],
                            base.system.n, f)
    quant["Delta"] = dk.q(Delta)
    if "layer" in quant:
        quant["layer"] = dk.q(Delta * Fraction(src.integer(1, 9), 10))
    ini = dk.draw_initial(src, base.system.n, base.D) if initial is None else initial
    out = dk.make_doc(base.system, base.D, quant, base.design, ini,
                      name="certified by construction")
    return Constructed(out, base.system, f, base.threshold_lower, base.placeholder)


def draw_base_retrying(src: Source, mode: str | None = None, n: int | None = None,
                       D_max: Fraction = Fraction(5)) -> Base:
    """:func:`draw_base`, drawing again (at most ATTEMPTS times) while it fails."""
    why = ""
    for _ in range(ATTEMPTS):
        r = draw_base(src, mode, n, D_max)
        if isinstance(r, Base):
            return r
        why = r
    raise ConstructionError(f"no certified plant in {ATTEMPTS} attempts; last: {why}")


def draw_certified(src: Source, *, mode: str | None = None, n: int | None = None,
                   tightness: Fraction | None = None) -> Constructed:
    """A plant document that ``certify check`` certifies (see the module docstring)."""
    return finish(draw_base_retrying(src, mode, n), src, tightness)


def is_certified(result: CheckResult) -> bool:
    return result.verdict is Verdict.CERTIFIED
