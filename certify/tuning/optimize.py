"""A real optimizer for the design parameters (estimates only; the check is the proof).

Started from the deterministic grid of :mod:`certify.tuning.search`, the search maximizes the
log of the objective (:mod:`certify.tuning.problem`) with scipy's bounded Nelder-Mead over a
smooth reparametrization in which phi < 1 and varphi1 < 1 always hold:

    epsilon = e^{z1},  nu = e^{z2},
    1 + lambda = (1 + epsilon) e^{D(nu+1)} (1 + (1 + epsilon) M_sigma |B| / sigma) (1 + e^{z0}),

(phi (1 + (1 + epsilon) M_sigma |B| / sigma) < 1 is exactly varphi1 < 1 given phi < 1; both are
eq. (phi and psy)).  sigma is searched outside that loop (each M_sigma estimate costs a sweep of
e^{(A+BK+sigma I)t}): the grid's candidate sigmas, then a golden-section refinement of log sigma
around the best.  Objectives are flat (0) where Omega >= 1 or M Mbar <= 2 Delta_P; the simplex
starts inside the feasible set when the grid found one.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from certify.tuning.problem import (
    Objective,
    Point,
    TuneProblem,
    estimate_M_sigma,
    estimate_objective,
)
from certify.tuning.search import SearchSpace, estimate_best_parameters

__all__ = ["SEARCH_TOL", "EPS_NU_FLOOR", "Optimum", "estimate_optimum",
           "estimate_optimum_at_sigma", "point_from_z",
           "z_from_point", "sigma_key"]

#: relative tolerance of the search: the optimizer stops when the simplex's objective values
#: agree to this (log scale), and the property tests allow this much from a +-1 % perturbation
SEARCH_TOL = 1e-3
#: lower bound of epsilon and nu: the threshold only grows as they -> 0 (the supremum is not
#: attained), so the search stops at this floor; the loss is far below SEARCH_TOL
#: (proofs/tuning-bound.md)
EPS_NU_FLOOR = 1e-5
_Z_LO = (-25.0, math.log(EPS_NU_FLOOR), math.log(EPS_NU_FLOOR))
_Z_HI = (25.0, math.log(1e3), math.log(1e3))
_GOLDEN_STEPS = 8


@dataclass(frozen=True)
class Optimum:
    point: Point
    value: float  # estimated objective at point (0: nothing feasible was found)
    evaluations: int


def _ms(problem: TuneProblem, sigma: float, M_sigma: float) -> float:
    return M_sigma * problem.norm_B / sigma


def point_from_z(problem: TuneProblem, sigma: float, M_sigma: float, z: np.ndarray) -> Point:
    eps, nu = math.exp(z[1]), math.exp(z[2])
    base = (1 + eps) * math.exp(problem.D * (nu + 1)) * (1 + (1 + eps) * _ms(problem, sigma,
                                                                               M_sigma))
    lam = base * (1 + math.exp(z[0])) - 1
    return Point(lam, sigma, M_sigma, eps, nu)


def z_from_point(problem: TuneProblem, p: Point) -> np.ndarray:
    eps = min(max(p.epsilon, EPS_NU_FLOOR), 1e3)
    nu = min(max(p.nu, EPS_NU_FLOOR), 1e3)
    base = (1 + eps) * math.exp(problem.D * (nu + 1)) * (1 + (1 + eps) * _ms(problem, p.sigma,
                                                                               p.M_sigma))
    excess = max((1 + p.lam) / base - 1, 1e-9)
    z: np.ndarray = np.clip(np.array([math.log(excess), math.log(eps), math.log(nu)]), _Z_LO,
                            _Z_HI)
    return z


def _inner(problem: TuneProblem, objective: Objective, sigma: float, M_sigma: float,
           starts: list[np.ndarray]) -> tuple[Optimum, int]:
    from scipy.optimize import minimize  # lazily: scipy is slow to import

    def f(z: np.ndarray) -> float:
        v = estimate_objective(problem, objective, point_from_z(problem, sigma, M_sigma, z))
        return -math.log(v) if v > 0 else 1e6

    best: Optimum | None = None
    n_eval = 0
    for z0 in starts:
        r = minimize(f, z0, method="Nelder-Mead", bounds=list(zip(_Z_LO, _Z_HI, strict=True)),
                     options={"xatol": 1e-3, "fatol": SEARCH_TOL / 10, "maxfev": 4000,
                              "initial_simplex": _simplex(z0)})
        n_eval += int(r.nfev)
        p = point_from_z(problem, sigma, M_sigma, r.x)
        v = estimate_objective(problem, objective, p)
        if best is None or v > best.value:
            best = Optimum(p, v, 0)
    assert best is not None
    return best, n_eval


def _simplex(z0: np.ndarray) -> np.ndarray:
    s = [z0.copy()]
    for k in range(3):
        z = z0.copy()
        z[k] += 1.0 if z[k] + 1.0 <= _Z_HI[k] else -1.0
        s.append(z)
    out: np.ndarray = np.clip(np.array(s), _Z_LO, _Z_HI)
    return out


def _starts(problem: TuneProblem, objective: Objective, sigma: float, M_sigma: float,
            grid: Point | None) -> list[np.ndarray]:
    out = [np.array([0.0, 0.0, 0.0]), np.array([2.0, -3.0, -3.0])]
    if objective is Objective.COARSEST:
        out.append(np.array([0.0, _Z_LO[1], _Z_LO[2]]))
    if grid is not None:
        out.insert(0, z_from_point(problem, Point(grid.lam, sigma, M_sigma, grid.epsilon,
                                                  grid.nu)))
    return out


def _grid_start(problem: TuneProblem, objective: Objective) -> Point | None:
    """The deterministic grid of :mod:`certify.tuning.search` (its rate, or its threshold)."""
    fixed = {"norm_A": problem.norm_A, "norm_B": problem.norm_B, "norm_K": problem.norm_K,
             "norm_Acl": problem.norm_Acl, "D": problem.D, "mu0": problem.mu0,
             "tau": problem.tau, "M": problem.M, "Delta_P": problem.Delta_P,
             "norm_initial": problem.norm_initial}
    # tune asks for the optimum itself: no preference for short zoom-in periods
    space = SearchSpace(None, None, None, None, sigma_max=0.95 * problem.sigma_max,
                        practical=False)
    res = estimate_best_parameters(problem.theorem, space, fixed,
                                   lambda s: estimate_M_sigma(problem, s), None)
    if objective is Objective.RATE and not res.feasible:
        return None
    return Point(float(res.lam), float(res.sigma), math.nan, float(res.epsilon), float(res.nu))


def estimate_optimum_at_sigma(problem: TuneProblem, objective: Objective, sigma: float,
                              M_sigma: float | None = None) -> Optimum:
    """The best lambda, epsilon, nu for a fixed sigma (M_sigma estimated unless given)."""
    ms = estimate_M_sigma(problem, sigma) if M_sigma is None else M_sigma
    if not math.isfinite(ms):
        return Optimum(Point(1.0, sigma, ms, 1.0, 1.0), 0.0, 0)
    best, n = _inner(problem, objective, sigma, ms, _starts(problem, objective, sigma, ms, None))
    return Optimum(best.point, best.value, n)


def estimate_optimum(problem: TuneProblem, objective: Objective,
                     progress: Callable[[int], None] | None = None, *,
                     quick: bool = False) -> Optimum:
    """The best design found (floats); ``value`` 0 when nothing feasible was found.

    ``quick``: three sigmas, no grid start and no refinement (to rank candidate gains).
    """
    if not problem.sigma_max > 0:
        return Optimum(Point(1.0, 1.0, math.inf, 1.0, 1.0), 0.0, 0)
    if quick:
        outs = [estimate_optimum_at_sigma(problem, objective, problem.sigma_max * f)
                for f in (0.3, 0.6, 0.9)]
        return max(outs, key=lambda o: o.value)
    grid = _grid_start(problem, objective)
    cache: dict[float, Optimum] = {}
    n_eval = 0

    def at(sigma: float) -> Optimum:
        nonlocal n_eval
        key = float(f"{sigma:.6e}")
        if key not in cache:
            ms = estimate_M_sigma(problem, key)
            if not math.isfinite(ms):
                cache[key] = Optimum(Point(1.0, key, ms, 1.0, 1.0), 0.0, 0)
            else:
                cache[key], k = _inner(problem, objective, key, ms,
                                       _starts(problem, objective, key, ms, grid))
                n_eval += k
            if progress is not None:
                progress(1)
        return cache[key]

    smax = problem.sigma_max
    cands = [smax * f for f in (0.05, 0.15, 0.3, 0.5, 0.7, 0.85, 0.95, 0.995)]
    if grid is not None:
        cands.append(grid.sigma)
    vals = [at(s).value for s in cands]
    i = int(np.argmax(vals))
    ordered = sorted(cands)
    j = ordered.index(cands[i])
    lo = ordered[j - 1] if j > 0 else ordered[0] / 4
    hi = ordered[j + 1] if j + 1 < len(ordered) else smax * (1 - 1e-6)
    best = _golden(at, math.log(lo), math.log(hi))
    top = max([best, *(at(s) for s in cands)], key=lambda o: o.value)
    return Optimum(top.point, top.value, n_eval)


def _golden(at: Callable[[float], Optimum], a: float, b: float) -> Optimum:
    """Golden-section search for the best log sigma in [a, b] (unimodal in practice)."""
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = at(math.exp(c)), at(math.exp(d))
    for _ in range(_GOLDEN_STEPS):
        if fc.value >= fd.value:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = at(math.exp(c))
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = at(math.exp(d))
    return fc if fc.value >= fd.value else fd


def sigma_key(sigma: float) -> Fraction:
    return Fraction(f"{sigma:.6e}")
