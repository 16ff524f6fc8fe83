"""The decision of eq. (expABK) that ``certify check`` records: the sweep's decision
(:func:`certify.constants.exp_bound.prove_exp_bound`) together with the evidence the
independent checker re-checks, produced here once (:mod:`certify.constants.expb_checkable`).

A "true" or "false" stands only when its evidence passes the checker's own test; otherwise the
hypothesis is undecided ("?") with the reason in its detail.  A non-semisimple eigenvalue of
A + BK + sigma I on the imaginary axis refutes the bound for every M_sigma by exact algebra (a
Jordan chain), before any sweep or witness search.
"""

from __future__ import annotations

from fractions import Fraction

from flint import arb_mat, ctx, fmpq_mat

from certify.checker.exact import Mat
from certify.constants.exp_bound import (
    EVIDENCE_FORMAT,
    ExpBoundCheck,
    ExpSup,
    enclose_exp_sup,
    prove_exp_bound,
    witness_above,
)
from certify.constants.expb_checkable import (
    MAX_PIECES,
    jordan_chain,
    lyapunov_proof,
    partition_proof,
    rational_matrix,
    witness,
)
from certify.constants.expb_numbers import short_up
from certify.constants.expb_spectrum import classify, shifted
from certify.constants.expb_sweep import lower_at
from certify.evidence import DissipativeProof, ExpBoundEvidence, ExpUpper, Witness
from certify.numeric.balls import ball, decimal_up, round_decimal
from certify.numeric.truth import Truth
from certify.record import replace
from certify.spec.plant import Matrix

__all__ = ["decide_exp_bound"]

#: pieces spent on the margin of a refuted bound (only says by how much it fails)
_FALSE_BUDGET = 4000


def _e1(n: int) -> tuple[Fraction, ...]:
    return (Fraction(1),) + (Fraction(0),) * (n - 1)


def _undecided(chk: ExpBoundCheck, why: str) -> ExpBoundCheck:
    return replace(chk, truth=Truth.UNKNOWN, margin_lower=None, margin_upper=None,
                               detail=f"{chk.detail}; {why}", proof=ExpBoundEvidence())


def _near_sup(F: fmpq_mat, G: Mat, sup: ExpSup, prec: int) -> Witness:
    """A checked witness close to S (its value bounds the margin's upper end); once per
    enclosure (``sup.memo``: it depends on nothing else)."""
    key = ("near_sup", tuple(tuple(r) for r in G), prec)
    found = sup.memo.get(key)
    if not isinstance(found, Witness):
        found = sup.memo[key] = _search_near_sup(F, G, sup, prec)
    return found


def _search_near_sup(F: fmpq_mat, G: Mat, sup: ExpSup, prec: int) -> Witness:
    n = F.nrows()
    best = sup.best
    if best is not None and best.t is not None:
        w = witness(G, best.t, best.vector, best.value)
        if w is not None:
            return w
    if best is not None and sup.horizon is not None:  # the limit Pi: a large finite t
        with ctx.workprec(prec):
            Fa = arb_mat(F)
            t = max(Fraction(1), Fraction(2) ** int(sup.horizon).bit_length())
            for _ in range(12):
                low = lower_at(Fa, t)
                if low.value >= best.value * (1 - Fraction(1, 10**9)):
                    w = witness(G, t, low.vector, low.value)
                    if w is not None:
                        return w
                    break
                t *= 2
    return Witness(Fraction(0), _e1(n), Fraction(1))  # |e^{G 0} e1| = 1: exact


def _upper(F: fmpq_mat, sup: ExpSup, targets: list[Fraction],
           budget: int = MAX_PIECES) -> tuple[ExpUpper, Fraction] | None:
    """A checked proof of S <= the first target it reaches (the sweep's own certificates)."""
    if sup.evidence.get("dissipative"):
        return DissipativeProof(), Fraction(1)
    osc = sup.evidence.get("oscillatory")
    if isinstance(osc, dict):
        return lyapunov_proof(F, osc)
    if sup.tail is None or sup.horizon is None:
        return None
    for target in targets:
        proof = partition_proof(F, sup.tail, target, budget, memo=sup.memo)
        if proof is not None:
            return proof, target
    return None


def _digit_bounds(M: Fraction, U: Fraction) -> list[Fraction]:
    """Bounds b >= U to prove, tightest first, so that the certificate's margin [M - b, M - w]
    (w ~ S) is written with its lower end exactly M - b: b = M - x with x the value of M - U
    rounded down at its leading digit.  Then M - b and M - w agree at that digit, and raising
    the written lower end by one unit claims S below the witness w, which no evidence can prove
    (the corruption tests rely on this)."""
    if M == U:
        return [M]
    neg, n, e = round_decimal(M - U, 1, False)
    unit = Fraction(10) ** e
    x = (-n if neg else n) * unit
    out = []
    if (M - U) - x >= abs(M - U) / 1000:  # else b - U is too small to prove cheaply
        out.append(M - x)
    out.append(M - x + unit)  # one digit looser (its written margin may be a digit looser too)
    return out


def _true(chk: ExpBoundCheck, F: fmpq_mat, M: Fraction, prec: int) -> ExpBoundCheck:
    sup = chk.sup
    if sup is None:
        return _undecided(chk, "no enclosure of the supremum to build evidence from")
    targets = [b for b in _digit_bounds(M, sup.upper if sup.upper is not None else M) if b < M]
    up = _upper(F, sup, [*targets, M])
    if up is None:
        room = short_up(ball(sup.upper if sup.upper is not None else M) * (1 + ball(
            Fraction(1, 10**4))))
        return _undecided(chk, "proved by the sweep, but no evidence the independent checker "
                               "accepts reaches M_sigma (too close to the supremum); "
                               f"M_sigma = {decimal_up(room, 8)} gives a verifiable proof")
    G = rational_matrix(F)
    low = (Witness(Fraction(0), _e1(F.nrows()), Fraction(1)) if isinstance(up[0], DissipativeProof)
           else _near_sup(F, G, sup, prec))
    ev = ExpBoundEvidence(up[0], up[1], low)
    margin = ev.margin(M)
    assert margin is not None
    return replace(chk, margin_lower=margin[0], margin_upper=margin[1], proof=ev)


def _false(chk: ExpBoundCheck, Acl: Matrix, sigma: Fraction, M: Fraction,
           prec: int) -> ExpBoundCheck:
    F = shifted(Acl, sigma)
    G = rational_matrix(F)
    n = F.nrows()
    found: Witness | None = None
    if M < 1:
        found = witness(G, Fraction(0), _e1(n), Fraction(1))
    sup = chk.sup
    if found is None and sup is not None and sup.best is not None and sup.best.t is not None \
            and sup.best.value > M:
        found = witness(G, sup.best.t, sup.best.vector, sup.best.value)
    if found is None or found.value <= M:
        with ctx.workprec(prec):
            low = witness_above(arb_mat(F), M)
        if low is not None and low.t is not None:
            found = witness(G, low.t, low.vector, low.value)
    if found is None or found.value <= M:
        return _undecided(chk, "refuted by the sweep, but no witness the independent checker "
                               "accepts was found")
    # by how much: a proof of S <= b slightly above the sweep's bound U, when it is cheap
    if sup is None:
        sup = enclose_exp_sup(Acl, sigma, prec=prec)
    up = None
    if sup.upper is not None:
        up = _upper(F, sup, _digit_bounds(M, sup.upper), budget=_FALSE_BUDGET)
    ev = ExpBoundEvidence(lower=found) if up is None else ExpBoundEvidence(up[0], up[1], found)
    margin = ev.margin(M) or (None, None)
    return replace(chk, margin_lower=margin[0], margin_upper=margin[1],
                               witness_t=found.t, proof=ev, sup=sup)


def decide_exp_bound(Acl: Matrix, sigma: Fraction, M: Fraction, *, prec: int = 128,
                     known: ExpSup | None = None) -> ExpBoundCheck:
    """Decide eq. (expABK) with evidence the independent checker accepts (``proof``)."""
    F = shifted(Acl, sigma)
    spec = classify(F)
    if not spec.bounded:
        chain = jordan_chain(F)
        if chain is not None:
            root = "0" if chain.c is None else f"+-i sqrt({chain.c})"
            ev: dict[str, object] = {"format": EVIDENCE_FORMAT, "kind": "unbounded",
                                     "sigma": str(sigma), "reason": spec.reason}
            return ExpBoundCheck(
                Truth.FALSE, None, None, None,
                f"{spec.reason}: a Jordan chain at the eigenvalue {root} of A+BK+sigma I "
                "(exact), so sup_t |e^{Ft}| = inf and eq. expABK fails for every M_sigma",
                ev, proof=ExpBoundEvidence(lower=chain))
    chk = prove_exp_bound(Acl, sigma, M, prec=prec, known=known)
    if chk.truth is Truth.TRUE:
        return _true(chk, F, M, prec)
    if chk.truth is Truth.FALSE:
        return _false(chk, Acl, sigma, M, prec)
    # undecided: no evidence, hence no margin the certificate could carry (the detail keeps the
    # sweep's enclosure of S)
    return replace(chk, margin_lower=None, margin_upper=None,
                               proof=ExpBoundEvidence())
