"""The tuning problem in floats: a plant's fixed data and the two objectives (estimates only).

``rate``: the guaranteed decay rate |ln Omega| / T of Theorems 1/2 (eq. Omega, eq. T), defined
where every hypothesis that depends on the design holds (phi < 1, varphi1 < 1, Omega < 1 and, for
Theorem 1, M Mbar > 2 Delta_P); ``coarsest``: the threshold of eq. (conditionMDelta) /
(conditionMDeltainput), i.e. the largest Delta_P / M the design can certify, defined where
phi < 1 and varphi1 < 1.  Both are 0 where undefined, so "no certificate" scores 0.

Nothing here decides anything: :func:`certify.check.run_check` certifies what the search finds.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from certify.constants import exp_bound as eb
from certify.constants.enclose import enclose_norm_initial
from certify.constants.formulas import Inputs, theorem_constants
from certify.numeric.balls import is_finite, workprec
from certify.numeric.exact import closed_loop
from certify.quantizers.pair import pair_constants
from certify.spec.plant import Plant

__all__ = ["Objective", "Point", "TuneProblem", "build_problem", "estimate_objective",
           "estimate_constants", "estimate_M_sigma", "ScalarContext"]

Matrix = tuple[tuple[Fraction, ...], ...]


class Objective(enum.Enum):
    RATE = "rate"  # |ln Omega| / T
    COARSEST = "coarsest"  # threshold: the largest Delta_P / M certifiable


@dataclass(frozen=True)
class Point:
    """One design (floats): lambda, sigma, M_sigma, epsilon, nu."""

    lam: float
    sigma: float
    M_sigma: float
    epsilon: float
    nu: float


@dataclass(frozen=True)
class TuneProblem:
    """The float data of one plant that the objectives need (estimates)."""

    theorem: int
    norm_A: float
    norm_B: float
    norm_K: float
    norm_Acl: float
    D: float
    mu0: float
    tau: float
    M: float
    Delta_P: float
    norm_initial: float
    Acl: Matrix  # exact A + BK, for M_sigma
    sigma_max: float  # decay rate of A + BK (estimate); sigma is searched in (0, sigma_max)
    step_per_Delta_P: float  # Delta / Delta_P of the plant's quantizer (1 / (pair scale))


def build_problem(plant: Plant) -> TuneProblem:
    A = np.array([[float(x) for x in r] for r in plant.A])
    B = np.array([float(x) for x in plant.B])
    K = np.array([float(x) for x in plant.K])
    Acl_f = A + np.outer(B, K)
    pair = pair_constants(plant.quantizer, plant.n)
    with workprec(64):
        b = enclose_norm_initial(plant, 64)
        n0 = float(b.mid()) if is_finite(b) else 1.0
        delta_p = float(pair.enclose_Delta_P().mid())
    decay = float(-np.max(np.linalg.eigvals(Acl_f).real))
    return TuneProblem(
        theorem=plant.theorem, norm_A=float(np.linalg.norm(A, 2)),
        norm_B=float(np.linalg.norm(B)), norm_K=float(np.linalg.norm(K)),
        norm_Acl=float(np.linalg.norm(Acl_f, 2)), D=float(plant.D),
        mu0=float(plant.design.mu0), tau=float(plant.design.tau), M=float(pair.M),
        Delta_P=delta_p, norm_initial=n0, Acl=closed_loop(plant.A, plant.B, plant.K),
        sigma_max=decay, step_per_Delta_P=float(plant.quantizer.Delta) / delta_p,
    )


def estimate_M_sigma(problem: TuneProblem, sigma: float) -> float:
    """Float estimate of the smallest valid M_sigma (inf when sigma >= the decay rate)."""
    if not (0 < sigma < problem.sigma_max):
        return math.inf
    return float(eb.estimate_exp_sup(problem.Acl, Fraction(sigma)))


class ScalarContext:
    """Estimates only: Python floats and :mod:`math` (a numpy scalar costs ~10x more here, and
    the optimizer evaluates the formulas tens of thousands of times).  Overflow gives inf and a
    log of a non-positive number nan, like numpy under ``errstate(all="ignore")``."""

    def q(self, x: Fraction) -> float:
        return float(x)

    def exp(self, x: float) -> float:
        try:
            return math.exp(x)
        except OverflowError:
            return math.inf

    def log(self, x: float) -> float:
        if x > 0:
            return math.log(x)
        return -math.inf if x == 0 else math.nan

    def max(self, a: float, b: float) -> float:
        return a if a >= b or math.isnan(a) else b

    def min(self, a: float, b: float) -> float:
        return a if a <= b or math.isnan(a) else b


_SCALAR = ScalarContext()


def estimate_constants(problem: TuneProblem, p: Point) -> dict[str, float]:
    x = Inputs(theorem=problem.theorem, norm_A=problem.norm_A, norm_B=problem.norm_B,
               norm_K=problem.norm_K, norm_Acl=problem.norm_Acl, D=problem.D, lam=p.lam,
               sigma=p.sigma, M_sigma=p.M_sigma, epsilon=p.epsilon, nu=p.nu, mu0=problem.mu0,
               tau=problem.tau, M=problem.M, Delta_P=problem.Delta_P,
               norm_initial=problem.norm_initial)
    try:
        return theorem_constants(_SCALAR, x)
    except (ZeroDivisionError, OverflowError):  # far outside the domain: no value
        return {"phi": math.inf, "varphi1": math.inf, "threshold": 0.0, "Omega": math.inf,
                "Mbar": 0.0, "rate": 0.0}


def estimate_objective(problem: TuneProblem, objective: Objective, p: Point) -> float:
    """The objective at ``p`` (0 where a hypothesis it needs fails; see the module doc)."""
    if min(p.lam, p.sigma, p.epsilon, p.nu) <= 0 or not math.isfinite(p.M_sigma):
        return 0.0
    if not (problem.norm_A > 0 and problem.norm_K > 0):
        return 0.0  # norm_A_positive / norm_K_positive fail: nothing is certifiable
    v = estimate_constants(problem, p)
    if not (v["phi"] < 1 and 0 < v["varphi1"] < 1):
        return 0.0
    if objective is Objective.COARSEST:
        t = v["threshold"]
        return t if math.isfinite(t) and t > 0 else 0.0
    if not v["Omega"] < 1:
        return 0.0
    if problem.theorem == 1 and not problem.M * v["Mbar"] > 2 * problem.Delta_P:
        return 0.0
    r = -v["rate"]
    return r if math.isfinite(r) and r > 0 else 0.0
