"""``certify tune``: search (floats), round to short exact rationals, certify (``run_check``).

The search is untrusted, the check is the proof: the outcome's plant document is what
``certify check`` reads, and :attr:`TuneOutcome.result` is ``run_check`` on exactly that plant.
Objectives (:class:`~certify.tuning.problem.Objective`): ``rate`` maximizes |ln Omega| / T for the
plant's quantizer; ``coarsest`` maximizes the threshold of eq. (conditionMDelta) /
(conditionMDeltainput) and then sets the quantizer's Delta just below the largest value that
threshold certifies.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.check import run_check
from certify.constants import exp_bound as eb
from certify.numeric.balls import decimal_down, upper_q, workprec
from certify.numeric.exact import closed_loop
from certify.quantizers.pair import pair_constants
from certify.result import CheckResult, Verdict
from certify.spec.plant import Plant
from certify.tuning.optimize import SEARCH_TOL, Optimum, estimate_optimum
from certify.tuning.plantdoc import exact_json, plain_document, plant_from_document
from certify.tuning.problem import Objective, Point, build_problem, estimate_objective
from certify.tuning.search import round_sig
from certify.tuning.upper_bound import UpperBound, enclose_objective_bound

__all__ = ["TuneOptions", "TuneOutcome", "tune_plant", "certified_value", "number_json",
           "largest_step"]

_DIGITS = (4, 6, 9)  # significant digits tried when rounding the float optimum


@dataclass(frozen=True)
class TuneOptions:
    objective: Objective = Objective.RATE
    tune_gain: bool = False
    bound: bool = True  # also compute the rigorous upper bound
    progress: Callable[[int], None] | None = None


@dataclass(frozen=True)
class TuneOutcome:
    objective: Objective
    document: Any  # the tuned plant file (plain JSON)
    plant: Plant
    result: CheckResult  # run_check on ``plant``: the proof
    estimate: Optimum  # the float search's optimum (before rounding)
    bound: UpperBound | None
    notes: tuple[str, ...]

    @property
    def certified(self) -> bool:
        return self.result.verdict is Verdict.CERTIFIED


def number_json(q: Fraction) -> int | str:
    """A short exact text: the decimal when q is a short decimal, else ``"p/q"``."""
    den = q.denominator
    twos = fives = 0
    while den % 2 == 0:
        den //= 2
        twos += 1
    while den % 5 == 0:
        den //= 5
        fives += 1
    if den == 1 and q.denominator != 1:
        digits = max(twos, fives)
        if digits <= 15:
            n = int(abs(q) * 10**digits)  # exact: q terminates after ``digits`` places
            e = -digits
            while n % 10 == 0:
                n, e = n // 10, e + 1
            sign = "-" if q < 0 else ""
            s = str(n)
            if len(s) + e > 0:  # plain decimal, e.g. 226.7
                text = f"{sign}{s[:len(s) + e]}.{s[len(s) + e:]}"
            elif -e - len(s) <= 3:  # at most three leading zeros: 0.00125
                text = f"{sign}0.{'0' * (-e - len(s))}{s}"
            else:  # scientific: 9.91e-7
                text = f"{sign}{s[0]}{'.' + s[1:] if len(s) > 1 else ''}e{e + len(s) - 1}"
            if Fraction(text) == q:
                return text
    return exact_json(q)


def certified_value(objective: Objective, result: CheckResult) -> Fraction | None:
    """The objective's certified lower end (|rate| or threshold), None when not certified."""
    if result.verdict is not Verdict.CERTIFIED:
        return None
    if objective is Objective.RATE:
        r = result.constants["rate"]
        return None if r.upper is None else -r.upper
    return result.constants["threshold"].lower


def largest_step(plant: Plant, threshold_lower: Fraction) -> Fraction:
    """A 3-digit Delta with Delta_P / M below ``threshold_lower`` (Delta_P / Delta enclosed
    from above, so the rounding is safe; the check re-decides it anyway)."""
    pair = pair_constants(plant.quantizer, plant.n)
    with workprec(128):
        ratio = upper_q(pair.enclose_Delta_P()) / plant.quantizer.Delta  # Delta_P / Delta
    limit = plant.quantizer.M * threshold_lower / ratio * Fraction(9999, 10000)
    return Fraction(decimal_down(limit, 3))


def _design(doc: Any, p: Point, digits: int, Acl: Any) -> tuple[Any, str] | None:
    sigma = round_sig(p.sigma, digits)
    auto = eb.auto_M_sigma(Acl, sigma)
    if auto is None:
        return None
    M_sigma = auto[0]
    out = dict(doc)
    design = dict(out["design"])
    design.update({"lambda": number_json(round_sig(p.lam, digits)), "sigma": number_json(sigma),
                   "M_sigma": number_json(M_sigma),
                   "epsilon": number_json(round_sig(p.epsilon, digits)),
                   "nu": number_json(round_sig(p.nu, digits))})
    out["design"] = design
    return out, (f"M_sigma = {number_json(M_sigma)}: the certified sup |e^((A+BK+sigma I)t)| "
                 "plus headroom")


def _coarsest_step(doc: Any, plant: Plant, result: CheckResult
                   ) -> tuple[Any, Plant, CheckResult, str] | None:
    """Delta set just below the largest step the design's threshold certifies; checked."""
    thr = result.constants["threshold"].lower
    if thr is None:
        return None  # phi < 1 or varphi1 < 1 not proved: no threshold
    step = largest_step(plant, thr)
    doc = dict(doc, quantizer=dict(doc["quantizer"], Delta=number_json(step)))
    plant = plant_from_document(doc, plant.source)
    return (doc, plant, run_check(plant),
            f"Delta set to {number_json(step)}, just below the largest step the threshold "
            "certifies")


def _round_and_check(plant: Plant, doc: Any, objective: Objective,
                     opt: Optimum) -> tuple[Any, Plant, CheckResult, list[str]]:
    """The shortest rounding whose float objective stays within the search tolerance and that
    the check certifies (the last one tried otherwise)."""
    Acl = closed_loop(plant.A, plant.B, plant.K)
    problem = build_problem(plant)
    last: tuple[Any, Plant, CheckResult, list[str]] | None = None
    for digits in _DIGITS:
        made = _design(doc, opt.point, digits, Acl)
        if made is None:
            continue
        new_doc, note = made
        new_plant = plant_from_document(new_doc, plant.source)
        d = new_plant.design
        pt = Point(float(d.lam), float(d.sigma), float(d.M_sigma), float(d.epsilon),
                   float(d.nu))
        value = estimate_objective(problem, objective, pt)
        if digits != _DIGITS[-1] and value < opt.value * (1 - SEARCH_TOL / 2):
            continue
        result = run_check(new_plant)
        notes = [note, f"rounded to {digits} significant digits"]
        if objective is Objective.COARSEST:
            stepped = _coarsest_step(new_doc, new_plant, result)
            if stepped is not None:
                new_doc, new_plant, result, more = stepped
                notes.append(more)
        last = (new_doc, new_plant, result, notes)
        if result.verdict is Verdict.CERTIFIED:
            return last
    if last is None:
        raise ValueError("no certified M_sigma for the chosen sigma")  # pragma: no cover
    return last


def tune_plant(plant: Plant, options: TuneOptions = TuneOptions()) -> TuneOutcome:
    """Tune lambda, sigma, M_sigma, epsilon, nu (and K with ``tune_gain``), then certify."""
    notes: list[str] = []
    doc = plain_document(plant.document)
    if options.tune_gain:
        from certify.tuning.gains import estimate_best_gain

        gain = estimate_best_gain(plant, options.objective, options.progress)
        doc = dict(doc, K=[number_json(k) for k in gain.K])
        plant = plant_from_document(doc, plant.source)
        notes.append(gain.note)
    problem = build_problem(plant)
    opt = estimate_optimum(problem, options.objective, options.progress)
    if opt.value <= 0:
        result = run_check(plant)
        notes.append("the search found no design for which every hypothesis holds")
        if options.objective is Objective.RATE:
            coarse = estimate_optimum(problem, Objective.COARSEST)
            if coarse.value > 0:
                q = plant.quantizer
                notes.append(
                    f"the quantizer is too coarse: Delta/M = {float(q.Delta / q.M):.4g}, but the "
                    f"largest threshold found is Delta_P/M = {coarse.value:.4g} (estimate), i.e. "
                    f"Delta/M below about {coarse.value * problem.step_per_Delta_P:.4g}; "
                    "--objective coarsest certifies the coarsest step")
        return TuneOutcome(options.objective, doc, plant, result, opt, None, tuple(notes))
    doc, plant, result, more = _round_and_check(plant, doc, options.objective, opt)
    notes += more
    bound = None
    if options.bound:
        bound = enclose_objective_bound(plant, build_problem(plant), options.objective,
                                        plant.design.sigma, known=opt.value)  # type: ignore[arg-type]
    return TuneOutcome(options.objective, doc, plant, result, opt, bound, tuple(notes))
