"""The constants of Theorems 1 and 2, written once against a numeric *context*.

The same formulas run in Arb balls (rigorous, :class:`ArbContext`) and in numpy floats (fast
estimates for the parameter search, :class:`FloatContext`), in the spirit of mpmath's
contexts.  Only the Arb instantiation is ever used to decide anything.  Each entry cites its
equation label in the paper.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any, Protocol

import numpy as np
from flint import arb

from certify.numeric.balls import ball
from certify.record import Record

__all__ = ["Ctx", "ArbContext", "FloatContext", "Inputs", "theorem_constants"]

#: A number of the context: an Arb ball, or a float / numpy array (operators only).
N = Any


class Ctx(Protocol):
    def q(self, x: Fraction) -> N: ...
    def exp(self, x: N) -> N: ...
    def log(self, x: N) -> N: ...
    def max(self, a: N, b: N) -> N: ...
    def min(self, a: N, b: N) -> N: ...


class ArbContext:
    """Rigorous: Arb balls at the caller's working precision."""

    def q(self, x: Fraction) -> arb:
        return ball(x)

    def exp(self, x: arb) -> arb:
        return x.exp()

    def log(self, x: arb) -> arb:
        return x.log()

    def max(self, a: arb, b: arb) -> arb:
        return a.max(b)

    def min(self, a: arb, b: arb) -> arb:
        return a.min(b)


class FloatContext:
    """Estimates only (numpy float64, broadcasting over arrays of parameters)."""

    def q(self, x: Fraction) -> Any:
        return float(x)

    def exp(self, x: Any) -> Any:
        with np.errstate(all="ignore"):
            return np.exp(x)

    def log(self, x: Any) -> Any:
        with np.errstate(all="ignore"):
            return np.log(x)

    def max(self, a: Any, b: Any) -> Any:
        return np.maximum(a, b)

    def min(self, a: Any, b: Any) -> Any:
        return np.minimum(a, b)


class Inputs(Record):
    """Everything the formulas need, already in the context's number type."""

    theorem: int  # 1: state quantization, 2: input quantization
    norm_A: N
    norm_B: N
    norm_K: N
    norm_Acl: N  # |A + BK|
    D: N
    lam: N
    sigma: N
    M_sigma: N
    epsilon: N
    nu: N
    mu0: N
    tau: N
    M: N
    Delta_P: N
    norm_initial: N  # |X0| + ||u0||_inf


def theorem_constants(c: Ctx, x: Inputs,
                      hook: Callable[[str, N], N] | None = None) -> dict[str, N]:
    """All constants; no guard here (a failed hypothesis may make some values nonsense, which
    the caller marks as meaningless from its own three-valued decisions).

    Each value passes through ``hook(name, value)`` as it is produced, and what the hook returns
    is what later formulas use (the soundness tests inject NaN / infinite balls this way).
    """
    out: dict[str, N] = {}

    def put(name: str, value: N) -> N:
        v = hook(name, value) if hook is not None else value
        out[name] = v
        return v

    one = c.q(Fraction(1))
    two = c.q(Fraction(2))
    D, nB, nK = x.D, x.norm_B, x.norm_K
    eAD = c.exp(x.norm_A * D)
    maxDB = c.max(one, D * nB)
    M1 = put("M1", nK * eAD * maxDB + one)  # eq. (M1)
    M2 = put("M2", one / (nK * c.exp(x.norm_Acl * D) * maxDB + one))  # eq. (M2)
    M3 = put("M3", nK * eAD * (one + nB * D))  # eq. (M3)
    Mbar1 = put("Mbar1", one + D * nB)  # eq. (Mbar)
    eD = c.exp(D)
    ms = x.M_sigma / x.sigma * nB  # M_sigma |B| / sigma
    put("small_gain_lhs", eD / (one + x.lam) * (ms + one))  # eq. (small_gain)
    opeps = one + x.epsilon
    phi = put("phi", opeps / (one + x.lam) * c.exp(D * (x.nu + one)))  # eq. (phi and psy)
    varphi1 = put("varphi1", opeps / (one - phi) * phi * ms)  # eq. (phi and psy)
    put("small_gain2_lhs", phi * (ms * opeps + one))  # eq. (small_gain2)
    inv = one / ((one - phi) * (one - varphi1))
    C0 = put("C0", c.max(inv * eD, inv * phi * x.M_sigma))  # C0 in the proof of Lemma 2
    C1 = put("C1", c.max(x.M_sigma / (one - varphi1), opeps * inv * eD * ms))  # C1, ibid.
    M0 = put("M0", C0 + C1)  # eq. (M0)
    Mbar = put("Mbar", M2 / (M1 * (one + M0)))  # eq. (M)
    Omega = put("Omega", (one + x.lam) * (one + M0) * (one + M0) * x.Delta_P * M3
                / (M2 * x.M))  # eq. (Omega)
    # delta: the project's explicit rule (eqXw1 -> eqXw2 and wmu1d -> eqWd); proofs/delta.md
    d1 = put("delta1", x.sigma * x.epsilon / opeps)
    d2 = put("delta2", c.min(x.nu, one) / opeps)
    delta = put("delta", c.min(d1, d2))
    T = put("T", -c.log(Omega / (one + M0)) / delta)  # eq. (T)
    rate = put("rate", c.log(Omega) / T)  # ln(Omega)/T, the exponent of Theorems 1 and 2
    expo = one - rate / x.norm_A  # 1 - ln(Omega)/(T |A|)
    p = put("p", one + expo)  # 2 - ln(Omega)/(T |A|)
    e2Atau = c.exp(two * x.norm_A * x.tau)
    if x.theorem == 1:
        # eq. (conditionMDelta), and gamma of Theorem 1
        put("threshold", M2 / ((one + M0) * c.max(M3 * (one + x.lam) * (one + M0), two * M1)))
        Mbar2 = put("Mbar2", Mbar1 / M2 * c.max(M2 * x.M / Omega * e2Atau * x.mu0, M1))
        Mbar3 = put("Mbar3", one / (x.mu0 * (x.M * Mbar - two * x.Delta_P)))
    else:
        # eq. (conditionMDeltainput), and gamma-bar of Theorem 2
        put("threshold", M2 / (M3 * (one + x.lam) * (one + M0) * (one + M0)))
        Mbar2 = put("Mbar2", Mbar1 / M2 * c.max(M2 * x.M / (Omega * M3) * e2Atau * x.mu0, M1))
        Mbar3 = put("Mbar3", M3 / (x.mu0 * x.M * Mbar))
    # gamma / gamma-bar = Mbar2 max{Mbar3, 1} Mbar3^(1 - ln(Omega)/(T|A|))
    gamma = put("gamma", Mbar2 * c.max(Mbar3, one) * c.exp(expo * c.log(Mbar3)))
    N0 = x.norm_initial
    # Lemma 1 eq. (t0) / Lemma 3 eq. (t0input); t0 >= 0 always, so the bound is
    # max(0, ln(Mbar3 N0)/|A|) = ln(E)/|A| with E := max(1, Mbar3 N0) (finite also for N0 = 0)
    E = c.max(one, Mbar3 * N0)
    put("t0_bound", c.log(E) / x.norm_A)
    # The theorem's bound at t = 0 as printed, gamma N0^p (a power, so that N0 = 0 gives 0) ...
    put("bound_paper_t0", gamma * N0**p)
    # ... and the corrected coefficient B with |X(t)| + ||u(t)|| <= B e^{rate t}, which uses
    # e^{|A| t0} <= E (the paper's eq. expAt0 omits the max; proofs/errata.md E4)
    put("bound_coefficient", Mbar2 * c.max(E, N0) * c.exp(expo * c.log(E)))
    return out
