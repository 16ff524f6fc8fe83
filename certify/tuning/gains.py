"""``certify tune --tune-gain``: choose K by pole placement over a family of closed-loop spectra.

Estimates only: each candidate K (exact, 4 significant digits) is ranked by a quick float tune
of lambda, sigma, epsilon, nu (:func:`certify.tuning.optimize.estimate_optimum` with
``quick``); the best is then tuned fully and certified like any other plant.  The family: n
distinct real closed-loop eigenvalues -a (1 + s k/(n-1)), k = 0..n-1 (for n = 1 just -a), with a
on a log grid around the decay rate of the file's A + BK (or 1) and spread s in {0.25, 1, 3};
the file's own K is always a candidate, so the tuned gain is never ranked worse than it.  scipy
is imported lazily (``scipy.signal.place_poles``); a pair (A, B) that is not controllable keeps
the file's K.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from certify.spec.plant import Plant
from certify.tuning.optimize import estimate_optimum
from certify.tuning.plantdoc import plain_document, plant_from_document
from certify.tuning.problem import Objective, build_problem
from certify.tuning.search import round_sig

__all__ = ["GainChoice", "estimate_best_gain", "candidate_gains"]

_SPREADS = (0.25, 1.0, 3.0)
_SCALES = tuple(float(x) for x in np.logspace(-1, 1, 9))  # times the reference decay rate


@dataclass(frozen=True)
class GainChoice:
    K: tuple[Fraction, ...]
    score: float  # quick float objective estimate
    note: str


def candidate_gains(plant: Plant) -> list[tuple[Fraction, ...]]:
    """Exact gains (A + BK convention) placing the family's spectra; [] if not controllable."""
    from scipy.signal import place_poles

    A = np.array([[float(x) for x in r] for r in plant.A])
    B = np.array([[float(x)] for x in plant.B])
    n = plant.n
    ctrb = np.hstack([np.linalg.matrix_power(A, k) @ B for k in range(n)])
    if np.linalg.matrix_rank(ctrb) < n:
        return []
    K0 = np.array([float(x) for x in plant.K])
    eig = np.linalg.eigvals(A + np.outer(B[:, 0], K0)).real
    ref = float(-np.max(eig)) if float(np.max(eig)) < 0 else 1.0
    out: list[tuple[Fraction, ...]] = []
    for a in _SCALES:
        for s in _SPREADS if n > 1 else (0.0,):
            poles = [-a * ref * (1 + s * k / max(n - 1, 1)) for k in range(n)]
            try:
                g = place_poles(A, B, poles).gain_matrix  # A - B g
            except ValueError:
                continue
            K = tuple(round_sig(-float(v), 4) if v != 0 else Fraction(0) for v in g[0])
            if K not in out:
                out.append(K)
    return out


def estimate_best_gain(plant: Plant, objective: Objective,
                       progress: Callable[[int], None] | None = None) -> GainChoice:
    doc = plain_document(plant.document)
    own = tuple(plant.K)
    best = GainChoice(own, _score(plant, objective), "K: the file's gain (no candidate better)")
    for K in candidate_gains(plant):
        from certify.tuning.tune import number_json

        cand = plant_from_document(dict(doc, K=[number_json(k) for k in K]), plant.source)
        v = _score(cand, objective)
        if progress is not None:
            progress(1)
        if v > best.score * (1 + 1e-9):
            best = GainChoice(K, v, "K: pole placement over the family of real spectra "
                                    "(certify/tuning/gains.py), ranked by a quick tune")
    return best


def _score(plant: Plant, objective: Objective) -> float:
    problem = build_problem(plant)
    if not (problem.sigma_max > 0 and math.isfinite(problem.sigma_max)):
        return 0.0
    return estimate_optimum(problem, objective, quick=True).value
