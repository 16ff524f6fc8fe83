"""The content of a report, in order, as plain data; user text is kept raw (escaped on output).

Built from a :class:`~certify.result.CheckResult` (public fields only) and, when asked, the
figures and claims of a simulation and a campaign summary.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from certify.constants.registry import BY_NAME
from certify.design_help.numbers import fmt_g
from certify.numeric.truth import Truth
from certify.report.errata import Erratum, applicable_errata
from certify.report.escape import Trusted
from certify.report.fixes import fix_for
from certify.report.numbers import Decimal, Interval, Rational, directed, interval, rational
from certify.report.plant_view import PlantView, plant_view
from certify.report.provenance import Provenance
from certify.report.symbols import CHECKS, PARAMETERS, constant_symbol
from certify.result import CheckResult, Enclosure, Verdict

__all__ = ["Report", "Hypothesis", "Constant", "Parameter", "Stated", "Bound", "Figure",
           "Section", "Cell", "Practical", "build_report", "MARKS"]

#: A table cell: text (escaped on output) or a number (formatted per output format).
Cell = str | Interval | Rational | Decimal

MARKS = {Truth.TRUE: "✓", Truth.FALSE: "✗", Truth.UNKNOWN: "?"}


@dataclass(frozen=True)
class Parameter:
    name: str
    symbol: Trusted
    value: Rational
    source: str  # user | auto | derived


@dataclass(frozen=True)
class Hypothesis:
    id: str
    mark: str
    paper_ref: str
    statement: Trusted  # LaTeX math
    basis: str
    margin: Interval | None
    detail: str
    fix: str


@dataclass(frozen=True)
class Constant:
    name: str
    symbol: Trusted
    ref: str
    value: Interval | None
    reason: str  # why it is meaningless (value None)


@dataclass(frozen=True)
class Stated:
    """A constant the plant file restates (simulation.overrides) against certify's enclosure."""

    name: str
    symbol: Trusted
    stated: Rational
    computed: Interval | None
    verdict: str  # "agrees" | "disagrees" | "not computable: ..."
    agrees: bool


@dataclass(frozen=True)
class Bound:
    """The theorem's bound with numbers (upper ends of the enclosures: a valid bound)."""

    gamma: Interval
    p: Interval
    rate: Interval
    norm_initial: Interval
    coefficient: Interval | None  # corrected coefficient for this initial condition
    statement: Trusted  # the theorem's bound, LaTeX math
    instance: Trusted | None  # the bound for this initial condition with upper ends, LaTeX math


@dataclass(frozen=True)
class Figure:
    stem: Trusted  # file name without extension (.png for Markdown, .pdf for LaTeX)
    caption: str  # plain text (escaped on output), or Trusted text with $...$ math
    ext: Trusted | None = None  # file extension when fixed (else png for Markdown, pdf for LaTeX)


@dataclass(frozen=True)
class Practical:
    """A practicality note (float estimates; it never changes the verdict): what it finds, its
    numbers (name, value as text) and what to change."""

    id: str
    finding: str
    numbers: tuple[tuple[str, str], ...]
    change: str


def _practical(r: CheckResult) -> tuple[Practical, ...]:
    out = []
    for n in r.practical:
        finding, _, change = n.message.partition("; change: ")
        nums = tuple((k, fmt_g(v, 4)) for k, v in sorted(n.numbers.items()))
        out.append(Practical(n.id, finding, nums, change))
    return tuple(out)


@dataclass(frozen=True)
class Section:
    """An optional section (simulation, campaign): a lead paragraph, a table, figures."""

    title: str
    lead: tuple[str, ...]
    header: tuple[str, ...] = ()
    widths: tuple[Trusted, ...] = ()  # LaTeX column widths, one per header cell
    rows: tuple[tuple[Cell, ...], ...] = ()
    figures: tuple[Figure, ...] = ()


@dataclass(frozen=True)
class Report:
    title: str
    source: str
    theorem: int
    theorem_text: str
    verdict: str
    verdict_sentence: str
    plant: PlantView
    parameters: tuple[Parameter, ...]
    hypotheses: tuple[Hypothesis, ...]
    constants: tuple[Constant, ...]
    bound: Bound | None
    bound_reason: str
    auto: tuple[Parameter, ...]
    stated: tuple[Stated, ...]
    notes: tuple[str, ...]
    suggestions: tuple[str, ...]
    practical: tuple[Practical, ...]
    advice: tuple[str, ...]  # each lever's estimated effect, ranked (empty: not computed)
    errata: tuple[Erratum, ...]
    provenance: Provenance
    sections: tuple[Section, ...] = field(default=())


_THEOREM_TEXT = {
    1: "Theorem 1 (state quantization: the switched predictor feedback of eqs. "
       "(control_quantizer)-(switching_parameter) with quantized measurements of X and u)",
    2: "Theorem 2 (input quantization: the switched predictor feedback of eqs. "
       "(control_quantizerinput), (switching_parameterinput) with a quantized input U)",
}


def _verdict_sentence(r: CheckResult) -> str:
    failed = [c.id for c in r.checks if c.verdict is Truth.FALSE]
    open_ = [c.id for c in r.checks if c.verdict is Truth.UNKNOWN]
    if r.verdict is Verdict.CERTIFIED:
        return (f"every hypothesis of Theorem {r.theorem} is proved for this plant "
                "in rigorous arithmetic, so its exponential bound holds.")
    if r.verdict is Verdict.NOT_CERTIFIED:
        return (f"Theorem {r.theorem} does not cover this plant, since "
                f"{', '.join(failed)} {'is' if len(failed) == 1 else 'are'} refuted.")
    return (f"{', '.join(open_) or 'a hypothesis'} could not be decided at the "
            f"precision cap ({r.precision_bits} bits); {r.reason}.")


def _interval(e: Enclosure | None) -> Interval | None:
    if e is None or e.lower is None or e.upper is None:
        return None
    return interval(e.lower, e.upper)


def _constant(e: Enclosure) -> Constant:
    """The paper's symbol (LaTeX, :mod:`certify.report.symbols`); where it is defined and how
    it is computed from the constants registry."""
    sym = constant_symbol(e.name)
    reg = BY_NAME.get(e.name)
    ref = f"{reg.paper_ref}: {reg.formula}" if reg is not None else sym.ref
    return Constant(e.name, Trusted(sym.tex), ref, _interval(e), e.reason)


def _hypothesis(r: CheckResult, i: int) -> Hypothesis:
    c = r.checks[i]
    ref, stmt = CHECKS.get(c.id, (c.paper_ref, r"\text{" + c.id.replace("_", r"\_") + "}"))
    margin = (interval(c.margin_lower, c.margin_upper, 6)
              if c.margin_lower is not None and c.margin_upper is not None else None)
    if r.theorem == 2 and c.id == "delta_over_M":
        ref = "eq. (conditionMDeltainput)"
    elif r.theorem == 2 and c.id.startswith("quantizer_P"):
        ref = "P-bar " + ref[1:]
    return Hypothesis(c.id, MARKS[c.verdict], ref, Trusted(stmt),
                      c.basis.value, margin, c.detail, fix_for(c, r))


def _bound(r: CheckResult) -> tuple[Bound | None, str]:
    names = ("gamma", "p", "rate", "norm_initial")
    encl = [r.constants.get(n) for n in names]
    if any(e is None or e.lower is None or e.upper is None for e in encl):
        why = next((e.reason for e in encl if e is not None and e.reason), "not computed")
        return None, why
    g, p, rate, n0 = (interval(e.lower, e.upper) for e in encl
                      if e is not None and e.lower is not None and e.upper is not None)
    bc = r.constants.get("bound_coefficient")
    bci = _interval(bc)
    rate_e = r.constants["rate"]
    instance = None
    if bc is not None and bc.upper is not None and rate_e.upper is not None:
        instance = Trusted(_LHS + r" \le " + directed(bc.upper, True, 6).tex + r"\, e^{"
                           + directed(rate_e.upper, True, 6).tex + r"\, t},\quad t \ge 0")
    return Bound(g, p, rate, n0, bci, _STATEMENT, instance), ""


_LHS = r"|X(t)|+\|u(t)\|_\infty"
_STATEMENT = Trusted(_LHS + r" \le \gamma\,(|X_0|+\|u_0\|_\infty)^{p}\,"
                     r" e^{\frac{\ln\Omega}{T}t}")


def _stated(r: CheckResult) -> tuple[Stated, ...]:
    out = []
    for name, value in r.plant.simulation.overrides:
        e = r.constants.get(name)
        sym = Trusted(constant_symbol(name).tex)
        if e is None or e.lower is None or e.upper is None:
            why = e.reason if e is not None else "not computed"
            out.append(Stated(name, sym, rational(value), None, f"not computable: {why}", False))
            continue
        inside = e.lower <= value <= e.upper  # exact rationals: a rigorous comparison
        verdict = "agrees" if inside else "disagrees"
        out.append(Stated(name, sym, rational(value), _interval(e), verdict, inside))
    return tuple(out)


def build_report(r: CheckResult, provenance: Provenance,
                 sections: tuple[Section, ...] = ()) -> Report:
    params = tuple(Parameter(k, Trusted(PARAMETERS.get(k, r"\text{" + k + "}")), rational(v),
                             r.param_sources.get(k, "")) for k, v in r.params.items())
    bound, why = _bound(r)
    return Report(
        title=r.plant.name or r.plant.source, source=r.plant.source, theorem=r.theorem,
        theorem_text=_THEOREM_TEXT[r.theorem], verdict=r.verdict.value,
        verdict_sentence=_verdict_sentence(r), plant=plant_view(r.plant), parameters=params,
        hypotheses=tuple(_hypothesis(r, i) for i in range(len(r.checks))),
        constants=tuple(_constant(e) for e in r.constants.values()),
        bound=bound, bound_reason=why,
        auto=tuple(p for p in params if p.source == "auto"), stated=_stated(r),
        notes=r.notes, suggestions=r.suggestions, practical=_practical(r),
        advice=tuple(a.removeprefix("estimate: ") for a in r.advice),
        errata=applicable_errata(r),
        provenance=provenance, sections=sections)
