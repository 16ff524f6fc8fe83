"""A rigorous upper bound on what any lambda, epsilon, nu can certify for a given K and sigma.

The argument (proofs/tuning-bound.md): on the set where phi < 1 and varphi1 < 1, M0 of eq. (M0)
is increasing in epsilon, nu and M_sigma and decreasing in lambda (every term of C0 and C1 is);
the threshold of eq. (conditionMDelta) / (conditionMDeltainput) is decreasing in lambda and M0;
Omega of eq. (Omega) is increasing in lambda and M0; and the rate |ln Omega| / T equals
delta L / (L + ln(1 + M0)) with L = -ln Omega, increasing in delta and L and decreasing in M0,
where delta = min(sigma eps/(1+eps), min(nu,1)/(1+eps)) (proofs/delta.md).  So over a box
[lam_a, lam_b] x [eps_a, eps_b] x [nu_a, nu_b] each objective is at most its formula with M0 at
the corner (lam_b, eps_a, nu_a), lambda at lam_a in the threshold and Omega, and delta at its
own upper corner.  Any valid M_sigma is at least the certified lower end of
sup_t |e^{(A+BK+sigma I)t}|, which is used.

A branch-and-bound over boxes covering [0, inf]^3 (boxes with an infinite end are evaluated in
closed form) keeps refining the box with the largest bound until that bound is within
``rel_tol`` of a value the float objective reaches, or a box budget is spent.  Every box bound
is an Arb ball's upper end, so the reported maximum over all boxes is rigorous whatever the
float search did.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

from flint import arb

from certify.constants import exp_bound as eb
from certify.constants.enclose import enclose_norms
from certify.numeric.balls import ball, bmax, bmin, is_finite, lt, upper_q, workprec
from certify.numeric.exact import closed_loop
from certify.numeric.truth import Truth
from certify.quantizers.pair import pair_constants
from certify.spec.plant import Plant
from certify.tuning.problem import Objective, Point, TuneProblem, estimate_objective

__all__ = ["UpperBound", "enclose_objective_bound", "box_data", "box_bound", "BoxData"]

_PREC = 128
#: end points of the initial partition of each axis (None = +inf)
_LAM_EDGES: tuple[Fraction | None, ...] = (
    Fraction(0), Fraction(1, 100), Fraction(1), Fraction(10), Fraction(100), Fraction(10**3),
    Fraction(10**4), Fraction(10**6), None)
_EPS_EDGES: tuple[Fraction | None, ...] = (
    Fraction(0), Fraction(1, 10**5), Fraction(1, 10**3), Fraction(1, 10), Fraction(1),
    Fraction(10), Fraction(10**3), None)
_NU_EDGES: tuple[Fraction | None, ...] = (
    Fraction(0), Fraction(1, 10**5), Fraction(1, 10**3), Fraction(1, 10), Fraction(1, 2),
    Fraction(1), None)

Interval = tuple[Fraction, Fraction | None]


@dataclass(frozen=True)
class UpperBound:
    """``bound``: rigorous upper bound of the objective for every lambda, epsilon, nu > 0 at
    this K and sigma (None when none was found finite); ``reached`` the best float value seen."""

    objective: Objective
    sigma: Fraction
    M_sigma_lower: Fraction
    bound: Fraction | None
    reached: float
    boxes: int
    converged: bool  # bound <= reached (1 + rel_tol)


@dataclass(frozen=True)
class BoxData:
    theorem: int
    D: arb
    eD: arb
    sigma: arb
    m: arb  # lower bound of every valid M_sigma
    ms: arb  # m |B| / sigma
    M1: arb
    M2: arb
    M3: arb
    M: arb
    Delta_P: arb


def box_data(plant: Plant, sigma: Fraction, m: Fraction) -> BoxData:
    nrm = enclose_norms(plant)
    pair = pair_constants(plant.quantizer, plant.n)
    one = arb(1)
    D = ball(plant.D)
    maxDB = bmax(one, D * nrm["norm_B"])
    eAD = (nrm["norm_A"] * D).exp()
    return BoxData(
        theorem=plant.theorem, D=D, eD=D.exp(), sigma=ball(sigma), m=ball(m),
        ms=ball(m) * nrm["norm_B"] / ball(sigma),
        M1=nrm["norm_K"] * eAD * maxDB + one,  # eq. (M1)
        M2=one / (nrm["norm_K"] * (nrm["norm_Acl"] * D).exp() * maxDB + one),  # eq. (M2)
        M3=nrm["norm_K"] * eAD * (one + nrm["norm_B"] * D),  # eq. (M3)
        M=ball(pair.M), Delta_P=pair.enclose_Delta_P(),
    )


def box_bound(d: BoxData, objective: Objective, lam: Interval, eps: Interval,
               nu: Interval) -> Fraction | None:
    """Upper bound over the box; Fraction(0) when no point of it satisfies the hypotheses the
    objective needs (decided, never guessed), None when the bound is not finite."""
    one = arb(1)
    ea = ball(eps[0])
    phi = arb(0) if lam[1] is None else (one + ea) * (d.D * (ball(nu[0]) + one)).exp() / (
        one + ball(lam[1]))
    below = lt(phi, one)  # three-valued: FALSE means phi >= 1 on the whole box
    if below is not Truth.TRUE:
        return Fraction(0) if below is Truth.FALSE else None
    varphi1 = (one + ea) * phi * d.ms / (one - phi)
    below = lt(varphi1, one)
    if below is not Truth.TRUE:
        return Fraction(0) if below is Truth.FALSE else None
    inv = one / ((one - phi) * (one - varphi1))
    C0 = bmax(inv * d.eD, inv * phi * d.m)
    C1 = bmax(d.m / (one - varphi1), (one + ea) * inv * d.eD * d.ms)
    opM0 = one + C0 + C1
    opl = one + ball(lam[0])
    if objective is Objective.COARSEST:
        if d.theorem == 1:
            v = d.M2 / (opM0 * bmax(d.M3 * opl * opM0, 2 * d.M1))
        else:
            v = d.M2 / (d.M3 * opl * opM0 * opM0)
        return upper_q(v) if is_finite(v) else None
    Omega = opl * opM0 * opM0 * d.Delta_P * d.M3 / (d.M2 * d.M)
    contracts = lt(Omega, one)
    if contracts is not Truth.TRUE:
        return Fraction(0) if contracts is Truth.FALSE else None
    if d.theorem == 1 and lt(2 * d.Delta_P, d.M * d.M2 / (d.M1 * opM0)) is Truth.FALSE:
        return Fraction(0)  # M Mbar > 2 Delta_P fails on the whole box
    L = -Omega.log()  # > 0: Omega < 1 was proved
    if not is_finite(L):
        return None  # Omega's ball reaches 0 (K = 0 gives M3 = 0): no finite bound here
    eb_ = eps[1]
    d1 = d.sigma if eb_ is None else d.sigma * ball(eb_) / (one + ball(eb_))
    d2 = one / (one + ea) if nu[1] is None else bmin(ball(nu[1]), one) / (one + ea)
    Lu = ball(upper_q(L))  # x / (x + c) increases with x: use L's upper end
    v = bmin(d1, d2) * Lu / (Lu + opM0.log())
    return upper_q(v) if is_finite(v) else None


def _split(iv: Interval) -> tuple[Interval, Interval] | None:
    a, b = iv
    if b is None:
        c = a * 100 if a > 0 else Fraction(1)
    elif a == 0:
        c = b / 100
    else:
        c = Fraction(f"{math.sqrt(float(a) * float(b)):.3e}")
        if not a < c < b:
            return None
    return (a, c), (c, b)


def _width(iv: Interval, axis: int) -> float:
    a, b = iv
    if b is None:
        return 0.0 if axis == 2 and a >= 1 else 50.0  # nu >= 1 gains nothing (delta2 caps at 1)
    if a == 0:
        return 1.0 if b > Fraction(1, 10**9) else 0.0  # the corner value 0 is the limit
    return math.log(float(b / a))


def _centre(iv: Interval) -> float:
    a, b = iv
    if b is None:
        return float(a) * 10 if a > 0 else 1.0
    if a == 0:
        return float(b) / 10
    return math.sqrt(float(a) * float(b))


Box = tuple[Interval, Interval, Interval]
_HUGE = Fraction(10**30)  # heap key of a box whose bound is not finite (split it first)


def _with(box: Box, axis: int, iv: Interval) -> Box:
    lam, eps, nu = box
    if axis == 0:
        return (iv, eps, nu)
    return (lam, iv, nu) if axis == 1 else (lam, eps, iv)


def _widest_split(box: Box, bound_of: Callable[[Box], Fraction | None]
                  ) -> list[tuple[Box, Fraction | None]] | None:
    """Split the box along its widest axis (log scale)."""
    axis = max(range(3), key=lambda k: _width(box[k], k))
    halves = _split(box[axis]) if _width(box[axis], axis) > 0 else None
    if halves is None:
        return None
    kids = [_with(box, axis, h) for h in halves]
    return [(kid, bound_of(kid)) for kid in kids]


def _best_split(box: Box, bound_of: Callable[[Box], Fraction | None]
                ) -> list[tuple[Box, Fraction | None]] | None:
    """Split the box along the axis whose halves have the smallest larger bound (the threshold's
    supremum sits at the corner epsilon = nu = 0, where log widths of those axes mislead)."""
    best: list[tuple[Box, Fraction | None]] | None = None
    best_key = _HUGE * 2
    for axis in range(3):
        halves = _split(box[axis]) if _width(box[axis], axis) > 0 else None
        if halves is None:
            continue
        out = [(kid, bound_of(kid)) for kid in (_with(box, axis, h) for h in halves)]
        key = max(_HUGE if ub is None else ub for _, ub in out)
        if key < best_key:
            best, best_key = out, key
    return best


def enclose_objective_bound(plant: Plant, problem: TuneProblem, objective: Objective,
                            sigma: Fraction, *, rel_tol: float = 1e-2, known: float = 0.0,
                            max_boxes: int = 20000) -> UpperBound:
    """Rigorous sup of the objective over lambda, epsilon, nu > 0 at this K and sigma.

    ``known``: an objective value the float search reached (only used to stop earlier).
    """
    if all(x == 0 for r in plant.A for x in r) or all(x == 0 for x in plant.K):
        # exact: A = 0 or K = 0 fails norm_A_positive / norm_K_positive for every design
        return UpperBound(objective, sigma, Fraction(1), Fraction(0), 0.0, 0, True)
    Acl = closed_loop(plant.A, plant.B, plant.K)
    m = eb.enclose_exp_sup(Acl, sigma).lower
    with workprec(_PREC):
        d = box_data(plant, sigma, m)
        heap: list[tuple[Fraction, int, Box]] = []
        done: list[Fraction | None] = []  # bounds of boxes that cannot be split further
        reached = known
        count = 0  # boxes evaluated

        def bound_of(box: Box) -> Fraction | None:
            nonlocal count
            count += 1
            return box_bound(d, objective, *box)

        def push(box: Box, ub: Fraction | None) -> None:
            nonlocal reached
            if ub == 0:
                return  # nothing certifiable in this box: bound 0
            p = Point(_centre(box[0]), float(sigma), float(m), _centre(box[1]), _centre(box[2]))
            reached = max(reached, estimate_objective(problem, objective, p))
            key = ub if ub is not None else _HUGE
            heapq.heappush(heap, (-key, count, box))

        for la, lb in zip(_LAM_EDGES[:-1], _LAM_EDGES[1:], strict=True):
            for ea, eb2 in zip(_EPS_EDGES[:-1], _EPS_EDGES[1:], strict=True):
                for na, nb in zip(_NU_EDGES[:-1], _NU_EDGES[1:], strict=True):
                    assert la is not None and ea is not None and na is not None  # left ends
                    box0: Box = ((la, lb), (ea, eb2), (na, nb))
                    push(box0, bound_of(box0))
        converged = False
        while heap and count < max_boxes:
            top = -heap[0][0]
            if top <= Fraction(reached) * Fraction(1 + rel_tol):
                converged = True
                break
            _, _, box = heapq.heappop(heap)
            split = (_best_split(box, bound_of) if objective is Objective.COARSEST
                     else _widest_split(box, bound_of))
            if split is None:
                done.append(top if top < _HUGE else None)
                continue
            for child, ub in split:
                push(child, ub)
    tops = [-k for k, _, _ in heap] + done
    if any(t is None or t >= _HUGE for t in tops):
        bound: Fraction | None = None
    else:
        bound = max((t for t in tops if t is not None), default=Fraction(0))
    return UpperBound(objective, sigma, m, bound, reached, count, converged)
