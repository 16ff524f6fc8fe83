"""Worst initial conditions for one plant: a few Nelder-Mead steps maximizing a claim ratio.

Parameters: s = log10 |X0| in [-12, 6], a direction d in R^n (X0 = 10^s d/|d|) and
c = log10 |u0| in [-12, 6] (u0 the constant sign(d_0) 10^c).  The objective is the largest
``max_ratio`` over the claims except ``thm_bound_printed`` (which fails for every small N0:
errata E4, so maximizing it only rediscovers E4) among those that are not ``not-applicable``.
The check is run once for the plant; each evaluation is a validation with the initial data
overridden (``ValidationOptions(X0=..., u0=...)``, which re-derives the N0-dependent
constants).  Deterministic: the start point comes from the case's rng, Nelder-Mead from scipy
has no randomness.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np

from certify.result import CheckResult
from certify.spec.plant import Plant
from certify.strategies import docs as dk
from certify.strategies.source import RngSource

__all__ = ["worst_initial", "SEARCH_EVALUATIONS", "EXCLUDED"]

SEARCH_EVALUATIONS = 12
EXCLUDED = frozenset({"thm_bound_printed"})


def _short(x: float) -> Fraction:
    """x as a rational with 3 significant digits (exact text in the plant file)."""
    if x == 0 or not math.isfinite(x):
        return Fraction(0)
    e = math.floor(math.log10(abs(x))) - 2
    return Fraction(round(x / 10.0**e)) * Fraction(10) ** e


def _initial(z: np.ndarray, n: int) -> tuple[list[Fraction], Fraction]:
    s = float(np.clip(z[0], dk.MAG_MIN_EXP, dk.MAG_MAX_EXP))
    d = np.asarray(z[1:1 + n], dtype=float)
    nd = float(np.linalg.norm(d))
    d = d / nd if nd > 0 else np.eye(n)[0]
    c = float(np.clip(z[1 + n], dk.MAG_MIN_EXP, dk.MAG_MAX_EXP))
    X0 = [_short(10.0**s * float(v)) for v in d]
    return X0, _short(math.copysign(10.0**c, float(d[0]) or 1.0))


def _score(plant: Plant, result: CheckResult, X0: list[Fraction], u0: Fraction,
           options: dict[str, Any]) -> float:
    from certify.validate import ValidationOptions, validate_plant

    rep = validate_plant(plant, result, ValidationOptions(X0=tuple(X0), u0=u0, **options))
    best = 0.0
    for c in rep.claims:
        if c.id in EXCLUDED or c.status.value == "not-applicable" or c.max_ratio is None:
            continue
        if math.isfinite(c.max_ratio):
            best = max(best, float(c.max_ratio))
    return best


def worst_initial(plant: Plant, result: CheckResult, src: RngSource,
                  options: dict[str, Any]) -> tuple[list[str], str]:
    """(X0, u0) as exact strings: the best point of a short Nelder-Mead search."""
    from scipy.optimize import minimize

    n = plant.n
    z0 = np.array([src.real(dk.MAG_MIN_EXP, dk.MAG_MAX_EXP)]
                  + [src.real(-1.0, 1.0) for _ in range(n)]
                  + [src.real(dk.MAG_MIN_EXP, dk.MAG_MAX_EXP)])
    seen: dict[tuple[float, ...], float] = {}

    def f(z: np.ndarray) -> float:
        key = tuple(float(v) for v in z)
        if key not in seen:
            X0, u0 = _initial(z, n)
            seen[key] = -_score(plant, result, X0, u0, options)
        return seen[key]

    res = minimize(f, z0, method="Nelder-Mead",
                   options={"maxfev": SEARCH_EVALUATIONS, "initial_simplex": None,
                            "xatol": 1e-3, "fatol": 1e-6})
    z = res.x if res.fun <= f(z0) else z0
    X0, u0 = _initial(np.asarray(z), n)
    return [dk.q(x) for x in X0], dk.q(u0)
