"""Float inputs of the theorem's formulas for "what if" estimates (levers, tau, gains).

Estimates only: numpy norms of the plant's data, with any of K, D, M, the step or tau replaced,
and the design's search run again (:func:`estimate_design`) to say what a change would give.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np

from certify.constants import exp_bound as eb
from certify.constants.formulas import FloatContext, Inputs, theorem_constants
from certify.design_help.numbers import safe_float
from certify.numeric.float_view import float_matrix, float_vector
from certify.spec.plant import AUTO, Plant

if TYPE_CHECKING:
    from certify.tuning.search import SearchResult

__all__ = ["WhatIf", "SupMemo", "shifted_floats", "estimate_design", "estimate_constants",
           "decay_margin"]


@dataclass(frozen=True)
class WhatIf:
    """The plant's data as floats, with the lever under study changed."""

    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    D: float
    M: float
    Delta_P: float
    mu0: float
    tau: float
    norm_initial: float

    @classmethod
    def of(cls, plant: Plant, Delta_P: float, norm_initial: float, tau: float) -> WhatIf:
        return cls(float_matrix(plant.A), float_vector(plant.B), float_vector(plant.K),
                   safe_float(plant.D),
                   safe_float(plant.quantizer.M), Delta_P, safe_float(plant.design.mu0),
                   tau, norm_initial)

    def but(self, **changes: object) -> WhatIf:
        return replace(self, **changes)  # type: ignore[arg-type]

    def fixed(self) -> dict[str, float]:
        Acl = self.A + np.outer(self.B, self.K)
        return {"norm_A": float(np.linalg.norm(self.A, 2)), "norm_B": float(np.linalg.norm(self.B)),
                "norm_K": float(np.linalg.norm(self.K)), "norm_Acl": float(np.linalg.norm(Acl, 2)),
                "D": self.D, "mu0": self.mu0, "tau": self.tau, "M": self.M,
                "Delta_P": self.Delta_P, "norm_initial": self.norm_initial}


def decay_margin(A: np.ndarray, B: np.ndarray, K: np.ndarray) -> float:
    """-max Re eig(A + BK) (estimate): > 0 when A + BK looks Hurwitz."""
    with np.errstate(all="ignore"):
        ev = np.linalg.eigvals(A + np.outer(B, K))
    return float(-np.max(ev.real))


class SupMemo:
    """One run's float estimates of sup_t |e^{(A+BK+sigma I)t}|, keyed by their exact inputs
    (A + BK as the exact values of its floats, and sigma): the levers that leave A + BK and
    sigma alone (the step, M, D) and a gain studied twice reuse them.  Create one per run; it
    holds floats only and never decides anything.

    A + BK enters as its float matrix: the exact value of a finite float is the float, so its
    bytes (with -0.0 made 0.0, both the rational 0) key the exact input, and the estimate is
    that of the rational matrix, ``estimate_exp_sup`` (the same floats of F, see
    :func:`shifted_floats`)."""

    def __init__(self) -> None:
        self._values: dict[tuple[bytes, Fraction], float] = {}

    def get(self, Acl: np.ndarray, sigma: Fraction) -> float:
        if not np.all(np.isfinite(Acl)):  # no exact value: what the exact path raises
            return float(eb.estimate_exp_sup(_exact(Acl), sigma))
        F = Acl + 0.0  # a copy; -0.0 + 0.0 is 0.0
        key = (F.tobytes(), sigma)
        if key not in self._values:
            self._values[key] = float(eb.estimate_shifted_sup(shifted_floats(F, sigma)))
        return self._values[key]


def shifted_floats(Acl: np.ndarray, sigma: Fraction) -> np.ndarray:
    """``float_shifted(exact Acl, sigma)`` for a finite float Acl without -0.0: off the
    diagonal each entry is its own exact value, on it the correctly rounded Acl_ii + sigma."""
    F = Acl.copy()
    for i in range(F.shape[0]):
        F[i, i] = safe_float(Fraction(float(Acl[i, i])) + sigma)
    return F


def _exact(Acl: np.ndarray) -> tuple[tuple[Fraction, ...], ...]:
    return tuple(tuple(Fraction(float(x)) for x in row) for row in Acl)


def _exact_Acl(w: WhatIf) -> tuple[tuple[Fraction, ...], ...]:
    return _exact(w.A + np.outer(w.B, w.K))


def estimate_design(plant: Plant, w: WhatIf, sigma_ratio: float | None = None,
                    memo: SupMemo | None = None) -> SearchResult | None:
    """The design search of ``check`` for the changed data (user-fixed parameters kept).

    With ``sigma_ratio`` an "auto" sigma is not searched but set to that fraction of the
    decay margin of A + BK (a faster search for comparisons).  None when A + BK is not
    (estimated) Hurwitz or an estimate leaves float range.  ``memo`` shares the estimates of
    sup |e^{Ft}| between the searches of one run.
    """
    from certify.tuning.search import SearchSpace, estimate_best_parameters

    d = plant.design
    margin = decay_margin(w.A, w.B, w.K)
    if not (margin > 0 and math.isfinite(margin)):
        return None
    sigma: Fraction | None = None if d.sigma == AUTO else d.sigma
    if sigma is None and sigma_ratio is not None and 0 < sigma_ratio * margin < math.inf:
        sigma = Fraction(float(f"{sigma_ratio * margin:.4e}"))
    space = SearchSpace(
        lam=None if d.lam == AUTO else d.lam, sigma=sigma,
        epsilon=None if d.epsilon == AUTO else d.epsilon, nu=None if d.nu == AUTO else d.nu,
        sigma_max=0.95 * margin)
    Acl = w.A + np.outer(w.B, w.K)
    ms_fixed = None if d.M_sigma == AUTO else safe_float(d.M_sigma)
    sups = memo if memo is not None else SupMemo()

    def est(sig: float) -> float:
        return sups.get(Acl, Fraction(sig))

    with np.errstate(all="ignore"):
        return estimate_best_parameters(plant.theorem, space, w.fixed(), est, ms_fixed)


def estimate_constants(plant: Plant, w: WhatIf, s: SearchResult,
                       M_sigma: float | None = None) -> dict[str, float]:
    """Float constants of the theorem at the search's choice (``M_sigma`` re-estimated)."""
    if M_sigma is None:
        d = plant.design
        M_sigma = (safe_float(d.M_sigma) if d.M_sigma != AUTO
                   else float(eb.estimate_exp_sup(_exact_Acl(w), s.sigma)))
    x = Inputs(theorem=plant.theorem, lam=safe_float(s.lam), sigma=safe_float(s.sigma),
               M_sigma=M_sigma, epsilon=safe_float(s.epsilon), nu=safe_float(s.nu), **w.fixed())
    with np.errstate(all="ignore"):
        return {k: float(v) for k, v in theorem_constants(FloatContext(), x).items()}
