"""The report's tuning section (``certify report FILE --tune``): what ``certify tune`` finds.

The rate-tuned design and the coarsest design for the plant's K, each certified by
``run_check`` on the tuned plant, with the rigorous upper bound of proofs/tuning-bound.md.
Every value is a decimal rounded in the safe direction from an enclosure.
"""

from __future__ import annotations

from certify.report.escape import Trusted
from certify.report.model import Section
from certify.spec.plant import Plant
from certify.tuning.problem import Objective
from certify.tuning.report import tune_summary
from certify.tuning.tune import TuneOptions, tune_plant

__all__ = ["tuning_section"]


def _row(objective: Objective, s: dict[str, object]) -> tuple[str, ...]:
    ub = s.get("upper_bound")
    bound = ratio = ""
    if isinstance(ub, dict):
        bound = str(ub.get("value") or "")
        ratio = str(ub.get("certified_over_bound") or "")
    p = s["parameters"]
    assert isinstance(p, dict)
    design = ", ".join(f"{k} = {p[k]}" for k in ("lambda", "sigma", "epsilon", "nu"))
    what = "decay rate" if objective is Objective.RATE else "threshold Delta_P/M"
    return (what, str(s["verdict"]), str(s["certified_objective"] or "none"), bound, ratio,
            design + (f", Delta = {p['Delta']}" if objective is Objective.COARSEST else ""))


def tuning_section(plant: Plant) -> Section:
    rows = []
    for obj in Objective:
        rows.append(_row(obj, tune_summary(tune_plant(plant, TuneOptions(objective=obj)))))
    lead = ("certify tune: the design parameters that certify this plant best, for its K "
            "(rate: the guaranteed decay rate for its quantizer; coarsest: the largest "
            "Delta_P/M any design certifies, with Delta set just below it). Each row is "
            "certified by certify check on the tuned plant; the upper bound holds for every "
            "lambda, epsilon, nu at the chosen sigma (proofs/tuning-bound.md).",)
    widths = tuple(Trusted(w) for w in ("2.4cm", "1.9cm", "1.8cm", "1.8cm", "1.6cm", "5.5cm"))
    return Section("Tuning", lead, ("objective", "verdict", "certified", "upper bound",
                                    "certified / bound", "design"), widths, tuple(rows))
