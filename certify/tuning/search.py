"""Choice of the "auto" design parameters: a documented, deterministic float search.

Estimates only (``estimate_*``): the search proposes exact rational parameters, which
:func:`certify.check.run_check` then certifies (or refutes) rigorously.  The search never
decides anything.

Objective: maximize the guaranteed decay rate |ln Omega| / T subject to every hypothesis
(phi < 1, varphi1 < 1 — equivalently small_gain2 —, Omega < 1 and, for Theorem 1,
M Mbar > 2 Delta_P).  Method: a log-spaced grid over (lambda, epsilon, nu) for each candidate
sigma, then three rounds of zooming (a finer grid around the best point).  When no point is
feasible, it maximizes the threshold of the Delta/M condition instead (which improves as
epsilon, nu -> 0) and reports the best threshold and the factor by which Delta_P / M must shrink.
Chosen values are rounded to 4 significant digits (short exact rationals).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.constants.formulas import FloatContext, Inputs, theorem_constants

__all__ = ["SearchSpace", "SearchResult", "estimate_best_parameters", "round_sig"]

_GRID = 24
_ZOOMS = 3
#: candidate sigmas, as fractions of 0.95 x the decay rate of A + BK
_SIGMA_FRACTIONS = (0.15, 0.3, 0.5, 0.7, 0.85, 1.0)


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


def _score(theorem: int, v: dict[str, Any], Delta_P: float, M: float) -> tuple[Any, Any]:
    """(rate where feasible else -inf, threshold where phi, varphi1 < 1 else -inf)."""
    ok = (v["phi"] < 1) & (v["varphi1"] < 1) & (v["varphi1"] > 0)
    thr = np.where(ok, v["threshold"], -np.inf)
    feas = ok & (v["Omega"] < 1)
    if theorem == 1:
        feas = feas & (M * v["Mbar"] > 2 * Delta_P)
    rate = np.where(feas, -v["rate"], -np.inf)
    rate = np.where(np.isfinite(rate), rate, -np.inf)
    return rate, np.where(np.isfinite(thr), thr, -np.inf)


def estimate_best_parameters(theorem: int, space: SearchSpace, fixed: dict[str, float],
                             estimate_M_sigma: Callable[[float], float],
                             M_sigma_fixed: float | None) -> SearchResult:
    """Search the free parameters; ``fixed`` holds the float inputs of
    :class:`~certify.constants.formulas.Inputs` other than lam, sigma, M_sigma, epsilon, nu."""
    Delta_P, M = fixed["Delta_P"], fixed["M"]
    if space.sigma is not None:
        sigmas = [float(space.sigma)]
    else:
        sigmas = [space.sigma_max * f for f in _SIGMA_FRACTIONS]
    best: tuple[float, float, float, float, float] | None = None  # rate, lam, sig, eps, nu
    best_thr = -np.inf
    best_thr_point: tuple[float, float, float, float] | None = None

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
            rate, thr = _score(theorem, v, Delta_P, M)
            i_thr = np.unravel_index(int(np.argmax(thr)), thr.shape)
            if thr[i_thr] > best_thr:
                best_thr = float(thr[i_thr])
                best_thr_point = (float(lam[i_thr]), sig, float(eps[i_thr]), float(nu[i_thr]))
            i = np.unravel_index(int(np.argmax(rate)), rate.shape)
            if np.isfinite(rate[i]):
                cand = (float(rate[i]), float(lam[i]), sig, float(eps[i]), float(nu[i]))
                if best is None or cand[0] > best[0]:
                    best = cand
                centre = {"lam": float(lam[i]), "eps": float(eps[i]), "nu": float(nu[i])}
            else:
                centre = {"lam": float(lam[i_thr]), "eps": float(eps[i_thr]),
                          "nu": float(nu[i_thr])}
            for k in ranges:
                lo, hi = ranges[k]
                span = (np.log10(hi) - np.log10(lo)) / 4
                c = np.log10(centre[k])
                ranges[k] = (10 ** (c - span), 10 ** (c + span))
    ratio = Delta_P / M
    if best is not None:
        r, lam_v, sig_v, eps_v, nu_v = best
        return SearchResult(
            lam=space.lam if space.lam is not None else round_sig(lam_v),
            sigma=space.sigma if space.sigma is not None else round_sig(sig_v),
            epsilon=space.epsilon if space.epsilon is not None else round_sig(eps_v),
            nu=space.nu if space.nu is not None else round_sig(nu_v),
            feasible=True, rate=r, best_threshold=best_thr,
            shrink_factor=ratio / best_thr if best_thr > 0 else float("inf"),
            note="chosen to maximize the estimated decay rate |ln Omega|/T",
        )
    if best_thr_point is None:
        lam_v, sig_v, eps_v, nu_v = (float(space.lam or 1), sigmas[-1], 1e-3, 1e-3)
        note = "no choice makes phi < 1 and varphi1 < 1 (small-gain conditions)"
        thr_v = 0.0
    else:
        lam_v, sig_v, eps_v, nu_v = best_thr_point
        note = ("no choice satisfies every hypothesis; chosen to maximize the threshold of "
                "the Delta/M condition")
        thr_v = best_thr
    return SearchResult(
        lam=space.lam if space.lam is not None else round_sig(lam_v),
        sigma=space.sigma if space.sigma is not None else round_sig(sig_v),
        epsilon=space.epsilon if space.epsilon is not None else round_sig(eps_v),
        nu=space.nu if space.nu is not None else round_sig(nu_v),
        feasible=False, rate=0.0, best_threshold=thr_v,
        shrink_factor=ratio / thr_v if thr_v > 0 else float("inf"), note=note,
    )
