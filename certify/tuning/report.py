"""The summary of ``certify tune`` as a JSON-able dict, and its text rendering.

Every certified figure is a decimal rounded in the safe direction from the check's enclosure
(lower ends for what is claimed achieved, upper ends for bounds); estimates say so.
"""

from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING, Any

from certify.numeric.balls import decimal_down, decimal_up
from certify.render.escape import text_safe
from certify.tuning.problem import Objective
from certify.tuning.tune import TuneOutcome, certified_value, number_json

if TYPE_CHECKING:
    from certify.tuning.empirical import EmpiricalThreshold

__all__ = ["tune_summary", "tune_text"]


def _down(q: Fraction | None) -> str | None:
    return None if q is None else decimal_down(q, 6)


def _up(q: Fraction | None) -> str | None:
    return None if q is None else decimal_up(q, 6)


def tune_summary(o: TuneOutcome, empirical: EmpiricalThreshold | None = None) -> dict[str, Any]:
    r = o.result
    value = certified_value(o.objective, r)
    thr = r.constants.get("threshold")
    rate = r.constants.get("rate")
    out: dict[str, Any] = {
        "objective": o.objective.value,
        "verdict": r.verdict.value,
        "reason": r.reason,
        "theorem": r.theorem,
        "parameters": {k: str(number_json(v)) for k, v in sorted(r.params.items())},
        "K": [str(number_json(k)) for k in o.plant.K],
        "certified_objective": _down(value),
        "certified_threshold": _down(thr.lower) if thr is not None else None,
        "certified_rate": _down(-rate.upper) if rate is not None and rate.upper is not None
        else None,
        "Delta_over_M": str(number_json(o.plant.quantizer.Delta / o.plant.quantizer.M)),
        "estimated_objective": o.estimate.value,
        "notes": list(o.notes),
        "plant": o.document,
    }
    if o.bound is not None:
        b = o.bound
        out["upper_bound"] = {
            "value": _up(b.bound), "sigma": str(b.sigma), "M_sigma_lower": _down(b.M_sigma_lower),
            "boxes": b.boxes, "converged": b.converged,
            "argument": "proofs/tuning-bound.md",
        }
        if value is not None and b.bound is not None and b.bound > 0:
            out["upper_bound"]["certified_over_bound"] = _down(value / b.bound)
    if empirical is not None:
        out["empirical"] = empirical.as_dict()
    return out


def tune_text(s: dict[str, Any]) -> str:
    what = ("decay rate |ln Omega|/T" if s["objective"] == Objective.RATE.value
            else "threshold (largest Delta_P/M certified)")
    lines = [f"certify tune: objective {s['objective']} ({what}), Theorem {s['theorem']}",
             f"verdict of certify check on the tuned plant: {s['verdict'].upper()} "
             f"({text_safe(s['reason'])})"]
    if s["estimated_objective"] <= 0:
        lines.append("parameters: the file's own (the search found no certifiable design)")
    for k, v in s["parameters"].items():
        lines.append(f"  {k:8} = {v}")
    lines.append(f"  K        = [{', '.join(s['K'])}]")
    if s["certified_objective"] is None:
        lines.append(f"nothing certified (Delta/M = {s['Delta_over_M']})")
    else:
        lines.append(f"certified {what} >= {s['certified_objective']}")
        lines.append(f"  (threshold >= {s['certified_threshold']}, rate >= "
                     f"{s['certified_rate']}, Delta/M = {s['Delta_over_M']})")
    lines.append(f"search estimate (float, before rounding): {s['estimated_objective']:.6g}")
    ub = s.get("upper_bound")
    if ub is not None:
        ratio = ub.get("certified_over_bound")
        lines.append(f"upper bound for any lambda, epsilon, nu at this K and sigma = {ub['sigma']}"
                     f": {ub['value']} (rigorous; {ub['argument']})"
                     + (f"; certified / bound >= {ratio}" if ratio is not None else ""))
    emp = s.get("empirical")
    if emp is not None:
        lines.append(f"empirical: {text_safe(emp['summary'])}")
    for n in s["notes"]:
        lines.append(f"  note: {text_safe(n)}")
    return "\n".join(lines) + "\n"
