"""``certify sweep``: what the theorem certifies as one scalar field of a plant file varies.

For every value of the field (a JSON pointer such as ``/D``, ``/A/0/1`` or an alias ``D``,
``Delta``, ``M``, ``lambda``, ``sigma``, ``tau``, ...): a plant field (D, the quantizer, A, B,
K, ...) is swept with the design re-tuned at each value (``certify tune``'s rate objective, plus
the coarsest threshold over every design); a design field (under ``/design``) is swept with the
file's other design values kept, "auto" ones chosen as ``certify check`` does.  Every figure
comes from ``run_check`` on the plant written for that value (certified lower ends; a value that
is not certified has empty certified columns).  With ``empirical`` the coarsest Delta/M at which
a certified switched law still converges in simulation is measured too
(:mod:`certify.tuning.empirical`): the law ``certify tune`` designs (rate) for a quantizer 10x
finer than the coarsest certifiable one at that value.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.check import run_check
from certify.errors import SpecError
from certify.numeric.balls import decimal_down
from certify.result import CheckResult, Verdict
from certify.spec.plant import Plant
from certify.tuning.plantdoc import get_pointer, plain_document, plant_from_document, set_pointer
from certify.tuning.problem import Objective
from certify.tuning.search import round_sig
from certify.tuning.tune import (
    TuneOptions,
    TuneOutcome,
    certified_value,
    number_json,
    tune_plant,
)

__all__ = ["ALIASES", "SweepOptions", "resolve_pointer", "sweep_values", "sweep_rows",
           "COLUMNS"]

ALIASES = {
    "D": "/D", "Delta": "/quantizer/Delta", "M": "/quantizer/M", "M_hat": "/quantizer/M_hat",
    "lambda": "/design/lambda", "sigma": "/design/sigma", "M_sigma": "/design/M_sigma",
    "epsilon": "/design/epsilon", "nu": "/design/nu", "mu0": "/design/mu0",
    "tau": "/design/tau",
}

#: CSV columns, in order
COLUMNS = ("value", "verdict", "threshold", "rate", "T", "Omega", "lambda", "sigma", "M_sigma",
           "epsilon", "nu", "Delta_over_M", "certified_Delta_over_M", "coarsest_threshold",
           "coarsest_Delta_over_M", "coarsest_lambda", "law_Delta_over_M", "empirical_Delta_over_M",
           "empirical_over_certified", "empirical_over_coarsest", "law_converges_at_certified")


@dataclass(frozen=True)
class SweepOptions:
    pointer: str
    start: Fraction
    stop: Fraction
    steps: int
    log: bool = False
    empirical: bool = False
    coarsest: bool = True  # also the coarsest threshold over every design (plant fields)
    seed: int = 0
    workers: int = 1


def resolve_pointer(doc: Any, name: str) -> str:
    """An alias or a JSON pointer to an existing scalar field (SpecError otherwise)."""
    pointer = ALIASES.get(name, name)
    value = get_pointer(doc, pointer)
    if isinstance(value, (dict, list, bool)) or value is None:
        raise SpecError("--param", "", name, "a pointer to a number of the plant file")
    return pointer


def sweep_values(o: SweepOptions) -> list[Fraction]:
    """``steps`` values from start to stop (geometric with ``log``), 6 significant digits."""
    if o.steps < 1:
        raise SpecError("--steps", "", str(o.steps), "at least 1")
    if o.log and not (o.start > 0 and o.stop > 0):
        raise SpecError("--from", "", f"{o.start}..{o.stop}", "positive bounds with --log")
    if o.steps == 1:
        return [o.start]
    out = []
    for k in range(o.steps):
        t = Fraction(k, o.steps - 1)
        if o.log:
            x = math.exp((1 - float(t)) * math.log(o.start) + float(t) * math.log(o.stop))
            out.append(round_sig(x, 6))
        else:
            q = o.start + (o.stop - o.start) * t
            out.append(round_sig(float(q), 6) if q != 0 and q.denominator > 10**6 else q)
    out[0], out[-1] = o.start, o.stop
    return out


def _down(q: Fraction | None) -> str:
    return "" if q is None else decimal_down(q, 6)


def _mid(result: CheckResult, name: str) -> str:
    c = result.constants.get(name)
    return "" if c is None or c.mid is None else f"{c.mid:.6g}"


def _row_of(value: Fraction, result: CheckResult) -> dict[str, str]:
    from certify.tuning.empirical import certified_step

    ok = result.verdict is Verdict.CERTIFIED
    thr = result.constants.get("threshold")
    p = result.params
    q = result.plant.quantizer
    top = (f"{certified_step(result.plant, thr.lower):.6g}"
           if ok and thr is not None and thr.lower is not None else "")
    return {
        "certified_Delta_over_M": top,
        "value": str(number_json(value)), "verdict": result.verdict.value,
        "threshold": _down(thr.lower) if ok and thr is not None else "",
        "rate": _down(certified_value(Objective.RATE, result)) if ok else "",
        "T": _mid(result, "T") if ok else "", "Omega": _mid(result, "Omega") if ok else "",
        "lambda": str(number_json(p["lambda"])), "sigma": str(number_json(p["sigma"])),
        "M_sigma": str(number_json(p["M_sigma"])), "epsilon": str(number_json(p["epsilon"])),
        "nu": str(number_json(p["nu"])), "Delta_over_M": f"{float(q.Delta / q.M):.6g}",
    }


def sweep_one(doc: Any, source: str, pointer: str, value: Fraction, o: SweepOptions,
              index: int) -> dict[str, str]:
    """The row of one value (run in a worker process)."""
    vdoc = set_pointer(doc, pointer, number_json(value))
    plant = plant_from_document(vdoc, f"{source} ({pointer} = {number_json(value)})")
    row = dict.fromkeys(COLUMNS, "")
    if pointer.startswith("/design/"):
        result = run_check(plant)
        row.update(_row_of(value, result))
        return row
    outcome = tune_plant(plant, TuneOptions(objective=Objective.RATE, bound=False))
    row.update(_row_of(value, outcome.result))
    if not outcome.certified:  # the file's own design was checked: not a tuned one
        for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu"):
            row[k] = ""
    coarse_step: Fraction | None = None
    if o.coarsest:
        coarse = tune_plant(plant, TuneOptions(objective=Objective.COARSEST, bound=False))
        thr = certified_value(Objective.COARSEST, coarse.result)
        if thr is not None:
            from certify.tuning.empirical import certified_step

            row["coarsest_threshold"] = _down(thr)
            row["coarsest_Delta_over_M"] = f"{certified_step(coarse.plant, thr):.6g}"
            row["coarsest_lambda"] = str(number_json(coarse.result.params["lambda"]))
            coarse_step = coarse.plant.quantizer.Delta
    if o.empirical:
        _empirical(row, plant, outcome, coarse_step, o.seed + index)
    return row


def _empirical(row: dict[str, str], plant: Plant, outcome: TuneOutcome,
               coarse_step: Fraction | None, seed: int) -> None:
    """The empirical columns: the law certify tune designs (rate) for a quantizer 10x finer than
    the coarsest certifiable one (the file's quantizer without --coarsest), simulated."""
    from certify.tuning.empirical import EmpiricalOptions, estimate_empirical_threshold

    law = outcome
    if coarse_step is not None:
        step = Fraction(decimal_down(coarse_step / 10, 3))
        doc = plain_document(plant.document)
        doc = dict(doc, quantizer=dict(doc["quantizer"], Delta=number_json(step)))
        law = tune_plant(plant_from_document(doc, plant.source), TuneOptions(bound=False))
    if not law.certified:
        return
    e = estimate_empirical_threshold(law.plant, law.result, EmpiricalOptions(seed=seed))
    row["law_Delta_over_M"] = f"{e.certified:.6g}"
    row["law_converges_at_certified"] = "yes" if e.certified_converges else "no"
    row["empirical_Delta_over_M"] = f"{e.converged:.6g}"
    row["empirical_over_certified"] = f"{e.ratio:.6g}"
    if row["coarsest_Delta_over_M"]:
        row["empirical_over_coarsest"] = f"{e.converged / float(row['coarsest_Delta_over_M']):.6g}"


def sweep_rows(doc: Any, source: str, o: SweepOptions,
               progress: Callable[[int], None] | None = None) -> list[dict[str, str]]:
    """Every row, in the order of the values (deterministic whatever ``workers``)."""
    pointer = resolve_pointer(doc, o.pointer)
    values = sweep_values(o)
    for v in values:  # bad values are input errors before any work: nothing half-done
        plant_from_document(set_pointer(doc, pointer, number_json(v)),
                            f"{source} ({pointer} = {number_json(v)})")
    rows: list[dict[str, str] | None] = [None] * len(values)
    if o.workers <= 1:
        for i, v in enumerate(values):
            rows[i] = sweep_one(doc, source, pointer, v, o, i)
            if progress is not None:
                progress(1)
    else:
        with ProcessPoolExecutor(max_workers=o.workers) as pool:
            futs = {pool.submit(sweep_one, doc, source, pointer, v, o, i): i
                    for i, v in enumerate(values)}
            for f in as_completed(futs):
                rows[futs[f]] = f.result()
                if progress is not None:
                    progress(1)
    return [r for r in rows if r is not None]
