"""Practicality notes: what a verdict means for a real design (float estimates, never a verdict).

A design can be certified and still useless in practice: a quantizer step no float simulation
can represent, a guaranteed decay time of days for a plant that moves in milliseconds, a zoom-in
period T far beyond any simulation horizon, a zoom-out that overflows binary64 before the event
t0, or an overshoot constant gamma so large that the bound says nothing for the stated initial
condition.  :func:`practical_notes` is a pure function of the check's result; each note carries
its numbers and says what to change.  The limits below are documented in docs/api.md.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Final

from certify.design_help.note import PracticalNote
from certify.design_help.numbers import const_log10, const_mid, fmt_g, safe_float, sci
from certify.design_help.tau import estimate_auto_tau
from certify.result import CheckResult
from certify.spec.plant import Plant, QuantType

__all__ = ["practical_notes", "stated_horizon", "stated_horizon_of", "binary64_spacing",
           "PracticalNote", "SLOW_FACTOR", "MU_LIMIT_LOG10", "GAMMA_LIMIT_LOG10", "ZOOM_INS_SHOWN"]

#: a time beyond SLOW_FACTOR x the plant's time scale 1/|A| is called slow
SLOW_FACTOR: Final = 100.0
#: a zoom-out beyond 10**MU_LIMIT_LOG10 before t0 is flagged (float overflow at ~1e308)
MU_LIMIT_LOG10: Final = 12.0
#: a bound coefficient beyond 10**GAMMA_LIMIT_LOG10 x the initial norm is called vacuous
GAMMA_LIMIT_LOG10: Final = 6.0
#: how many zoom-in periods ``certify simulate`` shows by default
ZOOM_INS_SHOWN: Final = 3


def binary64_spacing(M: Fraction) -> float:
    """The spacing of binary64 numbers at the quantizer's range M (``math.ulp(M)``): a step
    below it cannot be told apart from float rounding near the top of the range."""
    m = safe_float(M)
    if not math.isfinite(m) or m <= 0:
        return math.inf if m > 0 else 0.0
    return math.ulp(m)


def stated_horizon_of(plant: Plant) -> float | None:
    """The simulation horizon the plant file states, or None when it states none."""
    doc = plant.document
    sim = doc.get("simulation") if isinstance(doc, dict) else None
    if isinstance(sim, dict) and "horizon" in sim:
        return safe_float(plant.simulation.horizon)
    return None


def stated_horizon(r: CheckResult) -> float | None:
    return stated_horizon_of(r.plant)


def _step_note(r: CheckResult) -> PracticalNote | None:
    q = r.plant.quantizer
    if q.type is not QuantType.UNIFORM:
        return None
    step, spacing = safe_float(q.Delta), binary64_spacing(q.M)
    if not step < spacing:
        return None
    nums = {"Delta": step, "M": safe_float(q.M), "binary64_spacing": spacing}
    msg = (f"the quantizer step Delta = {fmt_g(step)} is below binary64 resolution at the range "
           f"M = {fmt_g(nums['M'])} (spacing {fmt_g(spacing)}): no float simulation can "
           "represent this quantizer")
    thr, dp = const_mid(r, "threshold"), const_mid(r, "Delta_P")
    if thr is not None and dp is not None and dp > 0 and math.isfinite(thr):
        allowed = thr * nums["M"] * step / dp  # Delta_P is proportional to the step
        nums["largest_step_allowed"] = allowed
        msg += (f"; change: a coarser step (the threshold allows a step up to about "
                f"{fmt_g(allowed)}, estimate) or a better gain K (see the advice)")
    else:
        msg += "; change: a coarser step, with a gain K or design that raises the threshold"
    return PracticalNote("step_below_binary64", msg, nums)


def _decay_note(r: CheckResult) -> PracticalNote | None:
    rate, nA = const_mid(r, "rate"), const_mid(r, "norm_A")
    if rate is None or nA is None or not rate < 0 or not nA > 0:
        return None
    decay, scale = 1.0 / abs(rate), 1.0 / nA
    if not decay > SLOW_FACTOR * scale:
        return None
    nums = {"decay_time": decay, "time_scale": scale, "rate": rate}
    msg = (f"the guaranteed decay time 1/|rate| = {fmt_g(decay)} s is {fmt_g(decay / scale)} x "
           f"the plant's time scale 1/|A| = {fmt_g(scale)} s")
    h = stated_horizon(r)
    if h is not None:
        nums["horizon"] = h
        msg += f" ({fmt_g(decay / h)} x the simulation horizon {fmt_g(h)} s)"
    msg += ("; change: a gain K with more stability margin, a shorter delay D or a finer "
            "quantizer step (see the advice for their estimated effect)")
    return PracticalNote("slow_decay", msg, nums)


def _zoom_in_note(r: CheckResult) -> PracticalNote | None:
    T, t0, nA = const_mid(r, "T"), const_mid(r, "t0_bound"), const_mid(r, "norm_A")
    if T is None or t0 is None or nA is None or not nA > 0:
        return None
    first, shown = t0 + T, t0 + (ZOOM_INS_SHOWN + 0.5) * T  # what `simulate` shows
    nums = {"T": T, "t0_bound": t0, "first_zoom_in": first, "time_scale": 1.0 / nA}
    h = stated_horizon(r)
    slow = SLOW_FACTOR / nA < T
    late = h is not None and h < first
    if not (slow or late):
        return None
    parts = [f"the zoom-in period T = {fmt_g(T)} s"]
    if slow:
        parts.append(f"is {fmt_g(T * nA)} x the plant's time scale 1/|A| = {fmt_g(1 / nA)} s")
    if late and h is not None:
        nums["horizon"] = h
        parts.append(f"and the first zoom-in (t0 + T <= {fmt_g(first)} s) comes after the "
                     f"simulation horizon {fmt_g(h)} s, so a simulation that long shows no "
                     "convergence")
    msg = " ".join(parts) + (f"; change: simulate to about t0_bound + {ZOOM_INS_SHOWN + 0.5:g} T = "
                             f"{fmt_g(shown)} s (`certify simulate` without a horizon does), "
                             "and raise the threshold margin (advice) to shorten T")
    return PracticalNote("slow_zoom_in", msg, nums)


def _mu_note(r: CheckResult) -> PracticalNote | None:
    t0, nA, m1 = const_mid(r, "t0_bound"), const_mid(r, "norm_A"), const_mid(r, "Mbar1")
    if t0 is None or nA is None or m1 is None or not math.isfinite(t0) or not m1 > 0:
        return None
    tau, mu0 = safe_float(r.params["tau"]), safe_float(r.params["mu0"])
    if not (tau > 0 and mu0 > 0 and math.isfinite(tau)):
        return None
    j = math.floor(t0 / tau) + 1
    log_mu = math.log10(m1) + 2 * nA * j * tau / math.log(10) + math.log10(mu0)
    if not log_mu > MU_LIMIT_LOG10:
        return None
    nums = {"mu_t0_log10": log_mu, "j": float(j), "tau": tau, "t0_bound": t0}
    msg = (f"before t0 (<= t0_bound = {fmt_g(t0)} s) the zoom-out may reach mu = Mbar1 "
           f"e^(2|A| j tau) mu0 = {sci(log_mu)} (j = {j}, tau = {fmt_g(tau)}): "
           + ("beyond binary64 (a float simulation overflows)" if log_mu > 307 else
              "the quantizer then sees X/mu far below its step"))
    if r.param_sources.get("tau") == "auto":
        msg += "; change: a smaller mu0"
        return PracticalNote("zoom_out_overflow", msg, nums)
    auto = estimate_auto_tau(r)
    if auto is not None and auto < tau:
        j2 = math.floor(t0 / auto) + 1
        log2 = math.log10(m1) + 2 * nA * j2 * auto / math.log(10) + math.log10(mu0)
        nums["tau_auto"], nums["mu_t0_log10_auto"] = auto, log2
        msg += (f'; change: a smaller tau ("tau": "auto" would take tau = {fmt_g(auto)}, '
                f"mu(t0) <= {sci(log2)}, estimate)")
    else:
        msg += "; change: a smaller tau or mu0"
    return PracticalNote("zoom_out_overflow", msg, nums)


def _gamma_note(r: CheckResult) -> PracticalNote | None:
    lb, n0 = const_log10(r, "bound_coefficient"), const_mid(r, "norm_initial")
    rate = const_mid(r, "rate")
    if lb is None or n0 is None or not n0 > 0 or rate is None or not rate < 0:
        return None
    excess = lb - math.log10(n0)
    if not excess > GAMMA_LIMIT_LOG10:
        return None
    t_useful = excess * math.log(10) / abs(rate)
    nums = {"bound_coefficient_log10": lb, "norm_initial": n0, "useful_after": t_useful}
    g = const_log10(r, "gamma")
    gtxt = f"gamma = {sci(g)}; " if g is not None else ""
    msg = (f"{gtxt}the bound |X(t)| + ||u(t)|| <= B e^(rate t) starts at B = {sci(lb)}, "
           f"{sci(excess)} x the initial norm {fmt_g(n0)}: it says nothing until "
           f"t = ln(B/N0)/|rate| = {fmt_g(t_useful)} s (estimate); change: what raises the "
           "threshold margin and rate (advice), a smaller tau, a larger mu0")
    return PracticalNote("vacuous_bound", msg, nums)


def practical_notes(r: CheckResult) -> tuple[PracticalNote, ...]:
    """Every practicality note for ``r`` (a pure function; estimates that never raise)."""
    out: list[PracticalNote] = []
    for make in (_step_note, _decay_note, _zoom_in_note, _mu_note, _gamma_note):
        try:
            note = make(r)
        except (ArithmeticError, ValueError):  # an estimate out of float range: no note
            note = None
        if note is not None:
            out.append(note)
    return tuple(out)
