"""``run_check``: decide whether Theorem 1 (state) or Theorem 2 (input) covers a plant.

Order of work: exact structural decisions (stabilizable, Hurwitz, A != 0), quantizer constants,
the "auto" design choices (a float search proposes exact rationals), the exponential bound
(M_sigma, proved for all t >= 0), then every constant and hypothesis in ball arithmetic at
adaptive precision (64 bits, doubling up to the cap while a decision is UNKNOWN).  Constants are
finally re-enclosed at no less than 128 bits for the report and certificate.

Each step that decides a claim also produces the evidence the independent checker reads
(:class:`certify.evidence.CheckEvidence`): the norm bounds, the exp_bound proof or refutation,
the pieces behind sup |u0|.  A claim whose evidence the checker's own test rejects stays
undecided, so the certificate (a formatting of the result) never disagrees with the verdict.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np
from flint import arb

from certify.constants import exp_bound as eb
from certify.constants.enclose import ExactDesign, Perturb, enclose_all, enclose_norm_initial
from certify.constants.exact_values import exact_values
from certify.constants.exp_bound_proof import decide_exp_bound
from certify.constants.registry import BY_NAME, CONSTANTS, needs_reason
from certify.design_help.notes import practical_notes
from certify.design_help.suggestions import suggestions_for
from certify.design_help.tau import choose_auto_tau
from certify.evidence import CheckEvidence, ExpBoundEvidence, NormEvidence, U0SupEvidence
from certify.hypotheses.conditions import BallDecisions, decide_ball_conditions
from certify.hypotheses.structural import decide_hurwitz, decide_stabilizable
from certify.numeric.balls import (
    decimal_down,
    decimal_up,
    is_finite,
    lower_q,
    unrecorded_reason,
    upper_q,
    workprec,
)
from certify.numeric.exact import closed_loop
from certify.numeric.float_view import float_matrix, float_vector, safe_float
from certify.numeric.norm_evidence import prove_norm2
from certify.numeric.truth import Truth
from certify.quantizers.pair import PairConstants, pair_constants
from certify.record import Record, replace
from certify.result import Basis, CheckItem, CheckResult, Enclosure, Verdict
from certify.spec.plant import AUTO, Plant, U0Expression
from certify.versions import library_versions

if TYPE_CHECKING:
    from certify.tuning.search import SearchResult

__all__ = ["run_check", "DEFAULT_PREC_CAP", "START_PREC", "REPORT_PREC", "CHECK_ORDER"]

DEFAULT_PREC_CAP = 4096
START_PREC = 64
REPORT_PREC = 128

CHECK_ORDER = (
    "stabilizable", "hurwitz", "norm_A_positive", "norm_K_positive", "exp_bound", "small_gain",
    "phi_lt_1", "varphi1_lt_1", "small_gain2", "quantizer_P1", "quantizer_P2", "quantizer_P3",
    "M_gt_Delta", "delta_over_M", "Omega_lt_1",
)


class _Exact(Record):
    stabilizable: CheckItem
    hurwitz: CheckItem
    norm_A_positive: CheckItem
    norm_K_positive: CheckItem


def _exact_checks(plant: Plant) -> _Exact:
    Acl = closed_loop(plant.A, plant.B, plant.K)
    s = decide_stabilizable(plant.A, plant.B)
    h = decide_hurwitz(Acl)
    nonzero = any(x != 0 for row in plant.A for x in row)
    a = CheckItem("norm_A_positive", "Lemma 1, eq. (t0) divides by |A|; zoom-out grows like "
                  "e^{2|A| j tau}", Truth.from_exact(nonzero), Basis.EXACT,
                  "A != 0, so |A| > 0" if nonzero else
                  "A = 0: the zoom-out mu stays Mbar1 mu0 and Lemma 1 fails (proofs/errata.md)")
    gain = any(x != 0 for x in plant.K)
    k = CheckItem("norm_K_positive", "eq. (M3) M3 = |K| e^{|A|D}(1+|B|D); eq. (T) takes "
                  "ln(Omega), Omega proportional to M3", Truth.from_exact(gain), Basis.EXACT,
                  "K != 0, so M3 > 0 and Omega > 0" if gain else
                  "K = 0: M3 = 0, so Omega = 0 and T = -ln(Omega/(1+M0))/delta is infinite; the "
                  "bound's constants are undefined (proofs/errata.md)")
    return _Exact(
        CheckItem("stabilizable", "Theorem 1/2: (A, B) stabilizable", s.truth, Basis.EXACT,
                  s.detail),
        CheckItem("hurwitz", "Lemma 2: A + BK Hurwitz", h.truth, Basis.EXACT, h.detail),
        a, k,
    )


def _float_inputs(plant: Plant, pair: PairConstants) -> dict[str, float]:
    """Float data for the parameter search (estimates only)."""
    A, B, K = float_matrix(plant.A), float_vector(plant.B), float_vector(plant.K)  # +-inf
    with np.errstate(all="ignore"):
        Acl = A + np.outer(B, K)
    with workprec(64):
        b = enclose_norm_initial(plant, 64)
        n0 = float(b.mid()) if is_finite(b) else 1.0
        delta_p = float(pair.enclose_Delta_P().mid())
    return {
        "norm_A": _norm2(A), "norm_B": _norm2(B), "norm_K": _norm2(K), "norm_Acl": _norm2(Acl),
        "D": safe_float(plant.D), "mu0": safe_float(plant.design.mu0),
        "tau": 1.0 if plant.design.tau == AUTO else safe_float(plant.design.tau),
        "M": safe_float(pair.M), "Delta_P": delta_p, "norm_initial": n0,
    }


def _norm2(m: np.ndarray) -> float:
    """Float 2-norm (estimate): inf, not nan, when an entry is beyond float range."""
    if not np.all(np.isfinite(m)):
        return math.inf
    return float(np.linalg.norm(m, 2) if m.ndim == 2 else np.linalg.norm(m))


def _decay_rate_estimate(Acl: tuple[tuple[Fraction, ...], ...]) -> float:
    """-max Re eig(A + BK) (float estimate; nan when an entry is beyond float range)."""
    m = float_matrix(Acl)
    if not np.all(np.isfinite(m)):
        return math.nan
    return float(-np.max(np.linalg.eigvals(m).real))


class _Resolved(Record):
    """The exact design after the "auto" choices, and what the choice already computed."""

    design: ExactDesign
    sources: dict[str, str]
    search: SearchResult | None
    sup: eb.ExpSup | None  # the enclosure behind an auto M_sigma, reused by the exp_bound check


def _resolve_design(plant: Plant, pair: PairConstants, hurwitz: Truth,
                    notes: list[str]) -> _Resolved:
    r = _resolve_search(plant, pair, hurwitz, notes)
    if plant.design.tau != AUTO:
        return r
    r.sources["tau"] = "auto"
    d = r.design
    try:
        tau = choose_auto_tau(plant.theorem, _float_inputs(plant, pair), {
            k: safe_float(v) for k, v in (("lam", d.lam), ("sigma", d.sigma),
                                          ("M_sigma", d.M_sigma), ("epsilon", d.epsilon),
                                          ("nu", d.nu))})
        notes.append(f"tau = auto: {tau} (the largest tau whose zoom-out term of gamma does "
                     "not exceed its M1 term; estimate, then enclosed like every constant)")
    except (ArithmeticError, ValueError):  # the estimate left float range: a plain choice
        tau = Fraction(1)
        notes.append("tau = auto: 1 (the rule's estimate left float range)")
    return replace(r, design=replace(d, tau=tau))


def _resolve_search(plant: Plant, pair: PairConstants, hurwitz: Truth,
                    notes: list[str]) -> _Resolved:
    d = plant.design
    tau0 = Fraction(1) if d.tau == AUTO else d.tau
    Acl = closed_loop(plant.A, plant.B, plant.K)
    sources = {"mu0": "user", "tau": "user"}
    free = [k for k, v in (("lambda", d.lam), ("sigma", d.sigma), ("epsilon", d.epsilon),
                           ("nu", d.nu), ("M_sigma", d.M_sigma)) if v == AUTO]
    for k in ("lambda", "sigma", "epsilon", "nu", "M_sigma"):
        sources[k] = "auto" if k in free else "user"
    if not free:
        assert not isinstance(d.lam, str) and not isinstance(d.sigma, str)  # all Fractions here
        assert not isinstance(d.epsilon, str) and not isinstance(d.nu, str)
        assert not isinstance(d.M_sigma, str)
        return _Resolved(ExactDesign(d.lam, d.sigma, d.M_sigma, d.epsilon, d.nu, d.mu0, tau0),
                         sources, None, None)
    from certify.tuning.search import SearchSpace, estimate_best_parameters  # "auto" only

    decay = _decay_rate_estimate(Acl) if hurwitz is Truth.TRUE else 1.0
    space = SearchSpace(
        lam=None if d.lam == AUTO else d.lam,
        sigma=None if d.sigma == AUTO else d.sigma,
        epsilon=None if d.epsilon == AUTO else d.epsilon,
        nu=None if d.nu == AUTO else d.nu,
        sigma_max=0.95 * decay if decay > 0 else 1.0,
    )
    fixed = _float_inputs(plant, pair)
    ms_fixed = None if d.M_sigma == AUTO else float(d.M_sigma)

    def est(sig: float) -> float:
        if hurwitz is not Truth.TRUE:
            return float("inf")
        return float(eb.estimate_exp_sup(Acl, Fraction(sig)))

    res = estimate_best_parameters(plant.theorem, space, fixed, est, ms_fixed)
    notes.append(f"auto parameters: {res.note}")
    sigma = res.sigma
    sup: eb.ExpSup | None = None
    if d.M_sigma == AUTO:
        auto = eb.auto_M_sigma(Acl, sigma) if hurwitz is Truth.TRUE else None
        if auto is None:
            M_sigma = Fraction(10**9)
            notes.append("M_sigma = auto: no certified M_sigma within 1e-6 of the supremum for "
                         "this sigma; the placeholder 1e9 is checked instead")
        else:
            M_sigma, sup = auto
    else:
        M_sigma = d.M_sigma
    return _Resolved(ExactDesign(res.lam, sigma, M_sigma, res.epsilon, res.nu, d.mu0, tau0),
                     sources, res, sup)


def _exp_bound_item(plant: Plant, design: ExactDesign, hurwitz: Truth,
                    known: eb.ExpSup | None) -> tuple[CheckItem, ExpBoundEvidence]:
    Acl = closed_loop(plant.A, plant.B, plant.K)
    r = decide_exp_bound(Acl, design.sigma, design.M_sigma, prec=REPORT_PREC, known=known)
    detail = r.detail
    if r.truth is not Truth.TRUE and hurwitz is Truth.TRUE and r.proof.lower is None:
        # say what would pass: the certified supremum, i.e. the smallest valid M_sigma (the
        # decision's own enclosure when it took one; M_sigma < 1 is refuted before any sweep)
        sup = r.sup if r.sup is not None else eb.enclose_exp_sup(Acl, design.sigma)
        detail += _smallest_valid(sup, design.sigma)
    elif r.truth is Truth.FALSE and hurwitz is Truth.TRUE and r.sup is not None:
        detail += _smallest_valid(r.sup, design.sigma)
    item = CheckItem("exp_bound", "eq. (expABK): |e^{(A+BK)t}| <= M_sigma e^{-sigma t}, t >= 0",
                     r.truth, Basis.BALL, detail, r.margin_lower, r.margin_upper)
    return item, r.proof


def _auto_headroom(plant: Plant, resolved: _Resolved, item: CheckItem, proof: ExpBoundEvidence,
                   notes: list[str]) -> tuple[ExactDesign, CheckItem, ExpBoundEvidence]:
    """An auto M_sigma the checker's evidence cannot reach (too close to the supremum for its
    partition): raise the headroom to 1e-4, 1e-3, 1e-2 until the evidence passes."""
    sup = resolved.sup
    design = resolved.design
    if sup is None or sup.upper is None:
        return design, item, proof
    for k in (4, 3, 2):
        M = Fraction(decimal_up(sup.upper * (1 + Fraction(1, 10**k)), 12))
        trial = replace(design, M_sigma=M)
        it, pr = _exp_bound_item(plant, trial, Truth.TRUE, sup)
        if it.verdict is not Truth.UNKNOWN:
            notes.append(f"M_sigma = auto: raised to {M} (1e-{k} above the certified supremum) "
                         "so that the independent checker's evidence reaches it")
            return trial, it, pr
    return design, item, proof


def _smallest_valid(sup: eb.ExpSup, sigma: Fraction) -> str:
    if sup.upper is not None:
        wt = sup.witness_t
        where = "as t -> inf" if wt is None else f"near t = {float(wt):.4g}"
        return (f"; the smallest valid M_sigma for sigma = {sigma} is "
                f"sup_t |e^{{(A+BK+sigma I)t}}| in [{decimal_down(sup.lower, 10)}, "
                f"{decimal_up(sup.upper, 10)}] (reached {where})")
    if sup.kind is eb.ExpSupKind.UNBOUNDED:
        return f"; no finite M_sigma for sigma = {sigma}: {sup.reason}"
    return (f"; sup_t |e^{{(A+BK+sigma I)t}}| >= {decimal_down(sup.lower, 10)}, but no upper "
            f"bound was proved for sigma = {sigma} ({sup.reason})")


def _enclosure(name: str, value: arb, reason: str, exact: Fraction | None,
               hull: tuple[Fraction, Fraction] | None) -> Enclosure:
    """The reported constant; ``hull``: the interval its checker evidence proves (included, so
    that the checker's own enclosure lies inside the recorded one)."""
    ref = BY_NAME[name].paper_ref
    if reason:
        return Enclosure(name, ref, None, None, None, reason)
    if unrecorded_reason(value):  # not finite, or beyond the Fractions a certificate records
        return Enclosure(name, ref, None, None, None, unrecorded_reason(value))
    lo, hi = lower_q(value), upper_q(value)
    if exact is not None and not lo <= exact <= hi:
        raise ArithmeticError(f"{name}: exact value {exact} outside its ball")  # a bug
    if hull is not None:
        lo, hi = min(lo, hull[0]), max(hi, hull[1])
    return Enclosure(name, ref, lo, hi, float(value.mid()), exact=exact)


def _u0_evidence(plant: Plant, prec: int) -> U0SupEvidence | None:
    u0 = plant.initial.u0
    if not isinstance(u0, U0Expression):
        return None
    from certify.spec.exprtree import Expr  # only a plant whose u0 is an expression
    from certify.spec.u0eval import sup_evidence

    if not isinstance(u0.tree, Expr):
        return None
    ev = sup_evidence(u0.tree, plant.D, prec)
    return U0SupEvidence(tuple(ev.breaks), ev.at)


def _evaluate(plant: Plant, design: ExactDesign, pair: PairConstants, prec: int,
              perturb: Perturb | None) -> tuple[dict[str, arb], BallDecisions]:
    with workprec(prec):
        values = enclose_all(plant, design, pair, prec, perturb)
        decisions = decide_ball_conditions(values, pair, plant.theorem)
    return values, decisions


def _verdict(plant: Plant, checks: tuple[CheckItem, ...], constants: dict[str, Enclosure],
             decided_prec: int, prec_cap: int) -> tuple[Verdict, str]:
    if any(c.verdict is Truth.FALSE for c in checks):
        failed = [c.id for c in checks if c.verdict is Truth.FALSE]
        return Verdict.NOT_CERTIFIED, "hypotheses that fail: " + ", ".join(failed)
    if all(c.verdict is Truth.TRUE for c in checks):
        missing = [c.name for c in CONSTANTS
                   if not (c.name in constants and constants[c.name].meaningful)]
        if missing:
            # every hypothesis holds, yet a constant of the conclusion (gamma, T, ...) has no
            # finite enclosure: never certify a theorem whose numbers we cannot state
            return Verdict.INCONCLUSIVE, ("every hypothesis holds but these constants have no "
                                          "recorded enclosure: " + ", ".join(missing))
        return Verdict.CERTIFIED, f"every hypothesis of Theorem {plant.theorem} holds"
    und = [c.id for c in checks if c.verdict is Truth.UNKNOWN]
    why = "; exp_bound: see its detail" if "exp_bound" in und else ""
    return Verdict.INCONCLUSIVE, (f"undecided at {decided_prec} bits (cap {prec_cap}): "
                                  + ", ".join(und) + why)


def _report_constants(values: dict[str, arb], truths: dict[str, Truth],
                      exact: dict[str, Fraction],
                      norms: dict[str, tuple[Fraction, NormEvidence]]) -> dict[str, Enclosure]:
    out: dict[str, Enclosure] = {}
    for c in CONSTANTS:
        if c.name in values:
            ne = norms.get(c.name)
            out[c.name] = _enclosure(c.name, values[c.name], needs_reason(c.name, truths),
                                     exact.get(c.name), None if ne is None else
                                     (ne[0], ne[1].upper))
    return out


def _exact_margins(items: dict[str, CheckItem], exact: dict[str, Fraction],
                   M: Fraction) -> None:
    """M > Delta_P: the exact margin M - Delta_P when Delta_P is an exact rational."""
    m = items["M_gt_Delta"]
    if "Delta_P" in exact and m.margin_lower is not None:
        d = M - exact["Delta_P"]
        items["M_gt_Delta"] = replace(m, margin_lower=d, margin_upper=d)


def run_check(plant: Plant, *, prec_cap: int = DEFAULT_PREC_CAP, start_prec: int = START_PREC,
              perturb: Perturb | None = None) -> CheckResult:
    """Decide the hypotheses of Theorem 1 (state mode) or 2 (input mode) for ``plant``."""
    notes: list[str] = []
    exact = _exact_checks(plant)
    pair = pair_constants(plant.quantizer, plant.n)
    resolved = _resolve_design(plant, pair, exact.hurwitz.verdict, notes)
    design, sources, search = resolved.design, resolved.sources, resolved.search
    exp_item, exp_proof = _exp_bound_item(plant, design, exact.hurwitz.verdict, resolved.sup)
    if exp_item.verdict is Truth.UNKNOWN and sources["M_sigma"] == "auto":
        design, exp_item, exp_proof = _auto_headroom(plant, resolved, exp_item, exp_proof, notes)

    prec = start_prec
    values, decisions = _evaluate(plant, design, pair, prec, perturb)
    while decisions.unknown() and prec * 2 <= prec_cap:
        prec *= 2
        values, decisions = _evaluate(plant, design, pair, prec, perturb)
    decided_prec = prec
    if prec < REPORT_PREC:
        values, _ = _evaluate(plant, design, pair, REPORT_PREC, perturb)
        prec = REPORT_PREC
    norms = {"norm_A": prove_norm2(plant.A),
             "norm_Acl": prove_norm2(closed_loop(plant.A, plant.B, plant.K))}
    exact_q = exact_values(plant, design)

    items = dict(decisions.items)
    items["stabilizable"] = exact.stabilizable
    items["hurwitz"] = exact.hurwitz
    items["norm_A_positive"] = exact.norm_A_positive
    items["norm_K_positive"] = exact.norm_K_positive
    items["exp_bound"] = exp_item
    _exact_margins(items, exact_q, pair.M)
    checks = tuple(items[k] for k in CHECK_ORDER)
    truths = {k: v.verdict for k, v in items.items()}
    truths["mmbar"] = decisions.mmbar_gt_2delta
    constants = _report_constants(values, truths, exact_q, norms)
    verdict, reason = _verdict(plant, checks, constants, decided_prec, prec_cap)
    if exp_item.verdict is Truth.FALSE:
        notes.append("M_sigma does not satisfy eq. (expABK): constants that use it are computed "
                     "from the stated value and do not instantiate the theorem")
    params = {
        "lambda": design.lam, "sigma": design.sigma, "M_sigma": design.M_sigma,
        "epsilon": design.epsilon, "nu": design.nu, "mu0": design.mu0, "tau": design.tau,
        "M": pair.M, "Delta": plant.quantizer.Delta, "M_hat": pair.M_hat, "D": plant.D,
    }
    sources.update({"M": "user", "Delta": "user", "D": "user",
                    "M_hat": "user" if plant.quantizer.M_hat is not None else "derived"})
    evidence = CheckEvidence(norms["norm_A"][1], norms["norm_Acl"][1], exp_proof,
                             _u0_evidence(plant, decided_prec))
    result = CheckResult(
        plant=plant, theorem=plant.theorem, params=params, param_sources=sources,
        constants=constants, checks=checks, verdict=verdict, reason=reason,
        precision_bits=decided_prec, evidence=evidence, notes=tuple(notes),
        libraries=library_versions(),
    )
    return replace(result, suggestions=tuple(suggestions_for(result, search)),
                   practical=practical_notes(result))
