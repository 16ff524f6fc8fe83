"""Rigorous evaluation of the theorem's constants for one plant and one exact design.

Norms are enclosed two-sided (:func:`certify.numeric.norms.enclose_norm2`); every input is an
exact rational turned into a ball; the formulas are :mod:`certify.constants.formulas` in the Arb
context.  Every computed value passes through the optional ``perturb`` hook (used by the
soundness tests to inject NaN / infinite balls).
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

from flint import arb

from certify.constants.formulas import ArbContext, Inputs, theorem_constants
from certify.numeric.balls import ball, bmax
from certify.numeric.exact import closed_loop
from certify.numeric.norms import arb_mat_q, enclose_norm2
from certify.quantizers.pair import PairConstants
from certify.record import Record
from certify.spec.plant import U0, Plant, U0Constant, U0Samples, Vector

__all__ = ["ExactDesign", "Perturb", "enclose_all", "enclose_norms", "enclose_norm_initial",
           "enclose_u0_sup"]

Perturb = Callable[[str, arb], arb]


class ExactDesign(Record):
    """Every design parameter, exact, after the "auto" choices."""

    lam: Fraction
    sigma: Fraction
    M_sigma: Fraction
    epsilon: Fraction
    nu: Fraction
    mu0: Fraction
    tau: Fraction


def _vec_norm(v: Vector) -> arb:
    s = arb(0)
    for x in v:
        s += ball(x) * ball(x)
    return s.sqrt()


def enclose_norms(plant: Plant) -> dict[str, arb]:
    """|A|, |B|, |K|, |A+BK| (induced 2-norms; Euclidean for the vectors B and K)."""
    Acl = closed_loop(plant.A, plant.B, plant.K)
    return {
        "norm_A": enclose_norm2(arb_mat_q(plant.A)),
        "norm_B": _vec_norm(plant.B),
        "norm_K": _vec_norm(plant.K),
        "norm_Acl": enclose_norm2(arb_mat_q(Acl)),
    }


def enclose_u0_sup(u0: U0, D: Fraction, prec: int) -> arb:
    """A rigorous enclosure of ||u0||_inf = sup_{[0, D]} |u0|."""
    if isinstance(u0, U0Constant):
        return abs(ball(u0.value))
    if isinstance(u0, U0Samples):
        # piecewise linear: |u0| is maximal at a sample point
        return bmax(*[abs(ball(v)) for v in u0.u])
    from certify.spec import expr  # expressions: rigorous interval subdivision

    return expr.enclose_u0_sup(u0, D, prec)


def enclose_norm_initial(plant: Plant, prec: int) -> arb:
    """|X0| + ||u0||_inf, both rigorous."""
    return _vec_norm(plant.initial.X0) + enclose_u0_sup(plant.initial.u0, plant.D, prec)


def enclose_all(plant: Plant, design: ExactDesign, pair: PairConstants, prec: int,
                perturb: Perturb | None = None) -> dict[str, arb]:
    """All constants as balls at the current working precision (caller sets it to ``prec``)."""
    def hook(name: str, value: arb) -> arb:
        return perturb(name, value) if perturb is not None else value

    norms = {k: hook(k, v) for k, v in enclose_norms(plant).items()}
    delta_p = hook("Delta_P", pair.enclose_Delta_P())
    n0 = hook("norm_initial", enclose_norm_initial(plant, prec))
    x = Inputs(
        theorem=plant.theorem,
        norm_A=norms["norm_A"], norm_B=norms["norm_B"], norm_K=norms["norm_K"],
        norm_Acl=norms["norm_Acl"], D=ball(plant.D), lam=ball(design.lam),
        sigma=ball(design.sigma), M_sigma=ball(design.M_sigma), epsilon=ball(design.epsilon),
        nu=ball(design.nu), mu0=ball(design.mu0), tau=ball(design.tau), M=ball(pair.M),
        Delta_P=delta_p, norm_initial=n0,
    )
    out: dict[str, arb] = dict(norms)
    out["Delta_P"] = delta_p
    out["norm_initial"] = n0
    out["M_sigma"] = ball(design.M_sigma)

    out.update(theorem_constants(ArbContext(), x, hook if perturb is not None else None))
    return out
