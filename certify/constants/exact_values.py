"""Constants that are exact rationals of the exact inputs, computed exactly (no rounding).

A ball around a short decimal (0.01 = Delta/2) cannot be written so that a one-unit nudge of
its lower end is false; the exact value can.  The check records these next to the balls, and
the certificate writes the exact value (proofs/certificate-format.md).
"""

from __future__ import annotations

import math
from fractions import Fraction

from certify.constants.enclose import ExactDesign
from certify.spec.plant import Plant, QuantMode, QuantType, U0Constant, U0Samples

__all__ = ["exact_values"]


def _sqrt_exact(q: Fraction) -> Fraction | None:
    a, b = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(a, b) if a * a == q.numerator and b * b == q.denominator else None


def exact_values(plant: Plant, design: ExactDesign) -> dict[str, Fraction]:
    """name -> exact value, for the constants that have one for this plant."""
    q = plant.quantizer
    out = {"M_sigma": design.M_sigma}
    eps, sig, nu = design.epsilon, design.sigma, design.nu
    out["delta1"] = sig * eps / (1 + eps)
    out["delta2"] = min(nu, Fraction(1)) / (1 + eps)
    out["delta"] = min(out["delta1"], out["delta2"])
    root = _sqrt_exact(Fraction(plant.n))
    if q.type is QuantType.ABSTRACT:
        out["Delta_P"] = q.Delta
    elif q.mode is QuantMode.INPUT:
        out["Delta_P"] = q.Delta / 2
    elif root is not None:
        out["Delta_P"] = (root + 1) * q.Delta / 2
    nB = _sqrt_exact(sum((b * b for b in plant.B), Fraction(0)))
    nK = _sqrt_exact(sum((k * k for k in plant.K), Fraction(0)))
    if nB is not None:
        out["norm_B"] = nB
        out["Mbar1"] = 1 + plant.D * nB
    if nK is not None:
        out["norm_K"] = nK
    nX = _sqrt_exact(sum((x * x for x in plant.initial.X0), Fraction(0)))
    u0 = plant.initial.u0
    sup = (abs(u0.value) if isinstance(u0, U0Constant) else
           max(abs(x) for x in u0.u) if isinstance(u0, U0Samples) else None)
    if nX is not None and sup is not None:
        out["norm_initial"] = nX + sup
    return out
