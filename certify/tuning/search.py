"""Choice of the "auto" design parameters: a documented, deterministic float search.

Estimates only (``estimate_*``): the search proposes exact rational parameters, which
:func:`certify.check.run_check` then certifies (or refutes) rigorously.  The search never
decides anything.

Objective: maximize the guaranteed decay rate |ln Omega| / T subject to every hypothesis
(phi < 1, varphi1 < 1 — equivalently small_gain2 —, Omega < 1, Delta_P/M below the threshold
and, for Theorem 1, M Mbar > 2 Delta_P), with a practicality penalty on long zoom-in periods:
beyond T_prac = PRACTICAL_T_FACTOR / sigma_max (sigma_max = 0.95 x the decay rate of A + BK;
T > 1/sigma always, so this is the time scale T is measured against) the score is
rate x T_prac / T.  A design whose first zoom-in comes after thousands of closed-loop time
constants shows nothing in any simulation, and the rate it gains over a shorter T is marginal.
Method: a log-spaced grid over (lambda, epsilon, nu) for each candidate sigma, then three rounds
of zooming (a finer grid around the best point).  When no point is feasible, it maximizes the
threshold of the Delta/M condition instead (which improves as epsilon, nu -> 0, while T grows
like 1/min(epsilon, nu)): from the best point it enlarges epsilon and nu by the largest common
factor that keeps the threshold within THRESHOLD_SLACK of the best, which gives the shortest
zoom-in period T_est = (ln(1 + M0) - min(ln Omega, 0)) / delta (the T a design with that
delta and M0 would have once Omega < 1) along that ray, and reports the best threshold and the
factor by which Delta_P / M must shrink.  ``SearchSpace.practical = False``
(used by ``certify tune``, which asks for the optimum itself) drops both preferences.
Chosen values are rounded to 4 significant digits (short exact rationals).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Final

import numpy as np

from certify.constants.formulas import FloatContext, Inputs, theorem_constants

__all__ = ["SearchSpace", "SearchResult", "estimate_best_parameters", "round_sig",
           "PRACTICAL_T_FACTOR", "THRESHOLD_SLACK", "practical_T", "penalized_rate"]

_GRID = 24
_ZOOMS = 3
#: candidate sigmas, as fractions of 0.95 x the decay rate of A + BK
_SIGMA_FRACTIONS = (0.15, 0.3, 0.5, 0.7, 0.85, 1.0)
#: zoom-in periods beyond PRACTICAL_T_FACTOR / sigma_max are penalized (see the docstring)
PRACTICAL_T_FACTOR: Final = 100.0
#: an infeasible design may give up this share of the best threshold for a shorter T
THRESHOLD_SLACK: Final = 0.01


def practical_T(sigma_max: float) -> float:
    """T_prac = PRACTICAL_T_FACTOR / sigma_max: the zoom-in period beyond which the auto search
    trades rate for a shorter T (inf when sigma_max is not positive)."""
    return PRACTICAL_T_FACTOR / sigma_max if sigma_max > 0 else float("inf")


def round_sig(x: float, digits: int = 4) -> Fraction:
    """x rounded to ``digits`` significant decimal digits, as an exact Fraction (> 0)."""
    return Fraction(f"{x:.{digits - 1}e}")  # Fraction reads the decimal text exactly


@dataclass(frozen=True)
class SearchSpace:
    """Fixed values (Fractions) or None for the parameters to search."""

    lam: Fraction | None
    sigma: Fraction | None
    epsilon: Fraction | None
    nu: Fraction | None
    sigma_max: float  # decay rate of A+BK (estimate): sigma is searched in (0, sigma_max]
    practical: bool = True  # prefer short zoom-in periods (module docstring); tune: False


@dataclass(frozen=True)
class SearchResult:
    lam: Fraction
    sigma: Fraction
    epsilon: Fraction
    nu: Fraction
    feasible: bool
    rate: float  # estimated |ln Omega| / T at the choice (0 when infeasible)
    best_threshold: float  # largest threshold found (for the Delta/M condition)
    shrink_factor: float  # (Delta_P/M) / best_threshold; > 1 means Delta/M must shrink
    note: str


def _evaluate(theorem: int, fixed: dict[str, float], lam: Any, sigma: float, M_sigma: float,
              eps: Any, nu: Any) -> dict[str, Any]:
    c = FloatContext()
    x = Inputs(theorem=theorem, lam=lam, sigma=sigma, M_sigma=M_sigma, epsilon=eps, nu=nu,
               **fixed)
    with np.errstate(all="ignore"):  # overflow to inf is expected far from the optimum
        return theorem_constants(c, x)


def _zoom_period(v: dict[str, Any]) -> Any:
    """T_est = (ln(1 + M0) - min(ln Omega, 0)) / delta: T where Omega < 1, else the T a design
    with this delta and M0 would have once Omega < 1 (inf where undefined)."""
    with np.errstate(all="ignore"):
        t = (np.log1p(v["M0"]) - np.minimum(np.log(v["Omega"]), 0.0)) / v["delta"]
    return np.where(np.isfinite(t) & (t > 0), t, np.inf)


def _score(theorem: int, v: dict[str, Any], Delta_P: float, M: float,
           t_prac: float) -> tuple[Any, Any, Any]:
    """(rate where feasible else -inf, the rate penalized beyond t_prac, threshold where
    phi, varphi1 < 1 else -inf)."""
    ok = (v["phi"] < 1) & (v["varphi1"] < 1) & (v["varphi1"] > 0)
    thr = np.where(ok, v["threshold"], -np.inf)
    feas = ok & (v["Omega"] < 1)
    if theorem == 1:
        feas = feas & (M * v["Mbar"] > 2 * Delta_P)
    rate = np.where(feas, -v["rate"], -np.inf)
    rate = np.where(np.isfinite(rate), rate, -np.inf)
    score = penalized_rate(rate, _zoom_period(v), t_prac)
    return rate, score, np.where(np.isfinite(thr), thr, -np.inf)


def penalized_rate(rate: Any, period: Any, t_prac: float) -> Any:
    """The search's score: ``rate`` x min(1, t_prac / T) where ``rate`` is finite, -inf
    elsewhere.  ``t_prac`` = inf (no practicality preference, ``certify tune``): the rate
    itself, whatever T (the zoom period is not looked at).  ``period`` T > 0, inf where
    undefined: with a finite t_prac such a point scores 0 (an infinitely long period), below
    every feasible point with a finite T."""
    if math.isinf(t_prac):
        return np.where(np.isfinite(rate), rate, -np.inf)
    with np.errstate(all="ignore"):
        pen = np.minimum(1.0, t_prac / period)
        return np.where(np.isfinite(rate), rate * pen, -np.inf)


_Point = tuple[float, float, float, float]  # lam, sigma, eps, nu

#: the factors by which the fallback tries to enlarge epsilon and nu (see :func:`_relax`)
_RELAX = np.logspace(0.0, 14.0, 113)


def _relax(theorem: int, space: SearchSpace, fixed: dict[str, float], point: _Point,
           M_sigma: float, best: float) -> tuple[_Point, float]:
    """The best-threshold point with epsilon and nu (where free) multiplied by the common
    factor (of _RELAX) with the shortest zoom-in period among those keeping the threshold
    within THRESHOLD_SLACK of ``best`` (T shrinks like 1/min(epsilon, nu), the threshold with
    it); the point itself when no factor does."""
    lam, sig, eps, nu = point
    f = _RELAX
    e = f * eps if space.epsilon is None else np.full(f.shape, eps)
    n = f * nu if space.nu is None else np.full(f.shape, nu)
    v = _evaluate(theorem, fixed, np.full(f.shape, lam), sig, M_sigma, e, n)
    ok = (v["phi"] < 1) & (v["varphi1"] < 1) & (v["varphi1"] > 0)
    thr = np.where(ok & np.isfinite(v["threshold"]), v["threshold"], -np.inf)
    near = np.flatnonzero(thr >= (1 - THRESHOLD_SLACK) * best)
    if near.size == 0:
        return point, best
    j = int(near[np.argmin(_zoom_period(v)[near])])
    return (lam, sig, float(e[j]), float(n[j])), float(thr[j])


def _refine(theorem: int, space: SearchSpace, fixed: dict[str, float], found: tuple[float, float,
            _Point], M_sigma: float, t_prac: float) -> tuple[float, float, _Point]:
    """A local scan around a feasible point whose T exceeds t_prac: lambda x [1/3, 3] and
    epsilon, nu (where free) x [1/10, 1000] together; the best penalized score wins."""
    lam, sig, eps, nu = found[2]
    g, f = np.meshgrid(np.logspace(-0.5, 0.5, 21) if space.lam is None else np.ones(1),
                       np.logspace(-1.0, 3.0, 81), indexing="ij")
    L = g * lam
    E = f * eps if space.epsilon is None else np.full(f.shape, eps)
    V = f * nu if space.nu is None else np.full(f.shape, nu)
    v = _evaluate(theorem, fixed, L, sig, M_sigma, E, V)
    rate, score, _ = _score(theorem, v, fixed["Delta_P"], fixed["M"], t_prac)
    i = np.unravel_index(int(np.argmax(score)), score.shape)
    if not float(score[i]) > found[0]:
        return found
    return float(score[i]), float(rate[i]), (float(L[i]), sig, float(E[i]), float(V[i]))


class _Fallback:
    """The threshold search behind an infeasible design: the best threshold and its point."""

    def __init__(self) -> None:
        self.best = -np.inf
        self.best_point: _Point | None = None
        self.M_sigma = np.nan  # at the best point's sigma

    def add(self, thr: Any, lam: Any, sig: float, M_sigma: float, eps: Any, nu: Any) -> Any:
        """Record one grid; returns the index of its best threshold."""
        i = np.unravel_index(int(np.argmax(thr)), thr.shape)
        if thr[i] > self.best:
            self.best = float(thr[i])
            self.best_point = (float(lam[i]), sig, float(eps[i]), float(nu[i]))
            self.M_sigma = M_sigma
        return i


def _result(space: SearchSpace, point: _Point, feasible: bool, rate: float, best_thr: float,
            ratio: float, note: str) -> SearchResult:
    lam_v, sig_v, eps_v, nu_v = point
    return SearchResult(
        lam=space.lam if space.lam is not None else round_sig(lam_v),
        sigma=space.sigma if space.sigma is not None else round_sig(sig_v),
        epsilon=space.epsilon if space.epsilon is not None else round_sig(eps_v),
        nu=space.nu if space.nu is not None else round_sig(nu_v),
        feasible=feasible, rate=rate, best_threshold=best_thr,
        shrink_factor=ratio / best_thr if best_thr > 0 else float("inf"), note=note)


def estimate_best_parameters(theorem: int, space: SearchSpace, fixed: dict[str, float],
                             estimate_M_sigma: Callable[[float], float],
                             M_sigma_fixed: float | None) -> SearchResult:
    """Search the free parameters; ``fixed`` holds the float inputs of
    :class:`~certify.constants.formulas.Inputs` other than lam, sigma, M_sigma, epsilon, nu."""
    Delta_P, M = fixed["Delta_P"], fixed["M"]
    t_prac = practical_T(space.sigma_max) if space.practical else np.inf
    if space.sigma is not None:
        sigmas = [float(space.sigma)]
    else:
        sigmas = [space.sigma_max * f for f in _SIGMA_FRACTIONS]
    best: tuple[float, float, _Point] | None = None  # score, rate, point
    best_Ms = np.nan  # M_sigma at the best point's sigma
    fallback = _Fallback()

    def axis(fixed_value: Fraction | None, lo: float, hi: float) -> Any:
        if fixed_value is not None:
            return np.array([float(fixed_value)])
        return np.logspace(np.log10(lo), np.log10(hi), _GRID)

    for sig in sigmas:
        Ms = M_sigma_fixed if M_sigma_fixed is not None else estimate_M_sigma(sig)
        if not np.isfinite(Ms):
            continue
        ranges = {"lam": (1e-2, 1e9), "eps": (1e-6, 1e2), "nu": (1e-6, 1e2)}
        for _ in range(_ZOOMS + 1):
            L = axis(space.lam, *ranges["lam"])
            E = axis(space.epsilon, *ranges["eps"])
            V = axis(space.nu, *ranges["nu"])
            lam, eps, nu = np.meshgrid(L, E, V, indexing="ij")
            v = _evaluate(theorem, fixed, lam, sig, Ms, eps, nu)
            rate, score, thr = _score(theorem, v, Delta_P, M, t_prac)
            i_thr = fallback.add(thr, lam, sig, Ms, eps, nu)
            i = np.unravel_index(int(np.argmax(score)), score.shape)
            at = i if np.isfinite(score[i]) else i_thr
            if np.isfinite(score[i]) and (best is None or float(score[i]) > best[0]):
                best = (float(score[i]), float(rate[i]),
                        (float(lam[i]), sig, float(eps[i]), float(nu[i])))
                best_Ms = Ms
            centre = {"lam": float(lam[at]), "eps": float(eps[at]), "nu": float(nu[at])}
            for k in ranges:
                lo, hi = ranges[k]
                span = (np.log10(hi) - np.log10(lo)) / 4
                c = np.log10(centre[k])
                ranges[k] = (10 ** (c - span), 10 ** (c + span))
    ratio = Delta_P / M
    if best is not None and best[0] < best[1]:  # T beyond t_prac: look around for a shorter T
        best = _refine(theorem, space, fixed, best, best_Ms, t_prac)
    if best is not None:
        note = "chosen to maximize the estimated decay rate |ln Omega|/T"
        if best[0] < best[1]:  # the penalty decided: say so
            note += (f", traded for a shorter zoom-in period T beyond {t_prac:.3g} s "
                     f"({PRACTICAL_T_FACTOR:g}/sigma_max)")
        return _result(space, best[2], True, best[1], fallback.best, ratio, note)
    if fallback.best_point is None:
        point = (float(space.lam or 1), sigmas[-1], 1e-3, 1e-3)
        return _result(space, point, False, 0.0, 0.0, ratio,
                       "no choice makes phi < 1 and varphi1 < 1 (small-gain conditions)")
    note = ("no choice satisfies every hypothesis; chosen to maximize the threshold of the "
            "Delta/M condition")
    chosen = fallback.best_point
    if space.practical:
        chosen, _ = _relax(theorem, space, fixed, chosen, fallback.M_sigma, fallback.best)
        if chosen != fallback.best_point:
            note += (f" (epsilon, nu enlarged while it stays within {THRESHOLD_SLACK:.0%} of "
                     "the best: a shorter zoom-in period)")
    return _result(space, chosen, False, 0.0, fallback.best, ratio, note)
