"""Empirical threshold: the coarsest quantizer at which the switched law still converges.

A float experiment, never a proof (``estimate_*``).  The law is the switched law of Theorem 1
(state) or 2 (input) with the switching constants (Mbar, Mbar1, Omega, T, |A|, M3) of a
certified plant, held fixed; only the quantizer's step Delta changes (and with it Delta_P in
the event first_time_t0, which is the quantizer's own error bound).  The theorem certifies that
law for the plant's own step (the constants depend on Delta through Omega and T), so the
reference is the plant's Delta/M: empirical / certified is how much coarser the quantizer can be
for the law the theorem designed and certified.  For each Delta a batch of
initial conditions is simulated (method of characteristics, the plant file's dt, N = D/dt) over
t0_bound + ``periods`` T; Delta "converges" when every trajectory is finite and the maximum of
its norm over the last quarter of the horizon is at most half the maximum over the second
quarter (the zoom-in is shrinking the state; :func:`certify.simulate.run.summarize` also asks
for the end to be below the initial norm, which the theorem's bound, gamma N0^p e^{rate t} with a
large gamma, does not promise within a few periods).

Initial conditions: the plant file's own, random ones of the same size |X0| + |u0| (constant
u0), and worst cases found by search: the ones with the largest final / initial norm at a Delta
inside the bracket, perturbed and re-ranked.  The coarsest converging Delta is bracketed by
decades from the certified one, then bisected in log scale until upper / lower <= 1 +
``resolution``: the result is stated as that bracket, with dt and N.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.numeric.balls import upper_q, workprec
from certify.quantizers.pair import pair_constants
from certify.result import CheckResult
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant, float_plant, sample_u0
from certify.simulate.from_plant import file_cells, switched_law_for
from certify.simulate.run import simulate
from certify.spec.plant import Plant

__all__ = ["EmpiricalOptions", "EmpiricalThreshold", "estimate_empirical_threshold",
           "certified_step"]


_SAMPLES = 400  # recorded times per trajectory


@dataclass(frozen=True)
class EmpiricalOptions:
    seed: int = 0
    n_random: int = 16  # random initial conditions
    n_worst: int = 4  # worst cases kept from the search
    search_rounds: int = 2  # perturb-and-rerank rounds of the worst-case search
    resolution: float = 0.05  # bisection stops when upper / lower <= 1 + resolution
    periods: float = 4.0  # horizon = t0_bound + periods * T
    max_factor: float = 1e9  # give up bracketing beyond certified * max_factor


@dataclass(frozen=True)
class EmpiricalThreshold:
    certified: float  # Delta/M of the certified plant (the law's constants are certified there)
    converged: float  # largest Delta/M found converging (lower end of the bracket)
    failed: float | None  # smallest Delta/M found failing (None: none below the search limit)
    ratio: float  # converged / certified: the theorem's conservatism at this design
    dt: float
    N: int
    horizon: float
    initial_conditions: int
    certified_converges: bool  # the law converged at the certified Delta (expected)

    @property
    def summary(self) -> str:
        up = "no failure found" if self.failed is None else f"fails at {self.failed:.4g}"
        return (f"the switched law converges up to Delta/M = {self.converged:.4g} ({up}; "
                f"resolution {self.resolution_text}, dt = {self.dt:g}, N = {self.N}, "
                f"{self.initial_conditions} initial conditions, horizon {self.horizon:.4g}); "
                f"certified at Delta/M = {self.certified:.4g}; empirical / certified = "
                f"{self.ratio:.4g}")

    @property
    def resolution_text(self) -> str:
        if self.failed is None:
            return "lower bound only"
        return f"{self.failed / self.converged - 1:.2%}"

    def as_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["summary"] = self.summary
        return d


def certified_step(plant: Plant, threshold_lower: Fraction) -> float:
    """Largest Delta with Delta_P / M < threshold, as Delta / M (float, for display)."""
    pair = pair_constants(plant.quantizer, plant.n)
    with workprec(128):
        ratio = upper_q(pair.enclose_Delta_P()) / plant.quantizer.Delta
    return float(threshold_lower / ratio)


def _constants(result: CheckResult, plant: Plant) -> SwitchingConstants:
    c = result.constants

    def mid(name: str) -> float:
        v = c[name].mid
        if v is None:
            raise ValueError(f"{name} is meaningless: the design is not certified")
        return float(v)

    return SwitchingConstants(Mbar=mid("Mbar"), Mbar1=mid("Mbar1"), Omega=mid("Omega"),
                              T=mid("T"), norm_A=mid("norm_A"), M3=mid("M3"),
                              M=float(plant.quantizer.M), Delta=mid("Delta_P"),
                              source="theorem")


@dataclass(frozen=True)
class _Setup:
    plant: Plant
    fp: FloatPlant
    base: SwitchingConstants
    delta_p_per_step: float
    N: int
    horizon: float
    mu0: float
    tau: float


def _run(s: _Setup, step: float, X0: np.ndarray, U0: np.ndarray) -> np.ndarray:
    """final / initial norm per trajectory (inf when it did not converge)."""
    fp = dataclasses.replace(s.fp, step=step)
    sc = dataclasses.replace(s.base, Delta=step * s.delta_p_per_step)
    law = switched_law_for(s.plant)
    tr = simulate([fp], law, N=s.N, horizon=s.horizon, X0=X0, u0_nodes=U0, constants=[sc],
                  mu0=[s.mu0], tau=[s.tau], event_rhs=[sc.event_rhs(s.plant.quantizer.mode)],
                  samples=_SAMPLES, want_w=False)
    out = np.empty(X0.shape[0])
    R = tr.norm.shape[1]
    q = R // 4
    for b in range(X0.shape[0]):
        norm = tr.norm[b]
        ok = bool(np.all(np.isfinite(norm))) and q >= 1 and (
            float(np.max(norm[R - q:])) <= 0.5 * float(np.max(norm[q:2 * q])))
        n0 = float(norm[0])
        out[b] = float(norm[-1]) / n0 if ok and n0 > 0 else math.inf
    return out


def _random_ics(rng: np.random.Generator, n: int, count: int, size: float,
                nodes: int) -> tuple[np.ndarray, np.ndarray]:
    X = rng.normal(size=(count, n))
    u = rng.normal(size=count)
    scale = size / (np.linalg.norm(X, axis=1) + np.abs(u))
    return X * scale[:, None], np.repeat((u * scale)[:, None], nodes, axis=1)


def estimate_empirical_threshold(plant: Plant, result: CheckResult,
                                 options: EmpiricalOptions = EmpiricalOptions()
                                 ) -> EmpiricalThreshold:
    """Bracket and bisect the coarsest converging Delta/M for the certified design."""
    if result.verdict.value != "certified":
        raise ValueError("the plant is not certified: its switching constants prove nothing")
    fp = float_plant(plant)
    M = float(plant.quantizer.M)
    pair = pair_constants(plant.quantizer, plant.n)
    with workprec(64):
        dps = float(pair.enclose_Delta_P().mid()) / float(plant.quantizer.Delta)
    dt = float(plant.simulation.dt)
    N = file_cells(plant)  # round(D / dt); SpecError naming simulation.dt when too coarse
    base = _constants(result, plant)
    t0 = result.constants["t0_bound"].mid or 0.0
    # a whole number of recording blocks: the simulator records every k-th step only when k
    # divides the step count, and falls back to the two end points otherwise (a prime count),
    # which leaves the convergence reading nothing to compare
    h = fp.D / N
    wanted = float(t0) + options.periods * base.T
    horizon = h * _SAMPLES * math.ceil(wanted / (h * _SAMPLES))
    setup = _Setup(plant, fp, base, dps, N, horizon, float(plant.design.mu0),
                   float(plant.design.tau))
    x = np.linspace(0.0, fp.D, N + 1)
    X_own = np.array([[float(v) for v in plant.initial.X0]])
    U_own = sample_u0(plant, x)[None, :]
    size = float(np.linalg.norm(X_own) + np.max(np.abs(U_own))) or 1.0
    rng = np.random.default_rng(options.seed)
    Xr, Ur = _random_ics(rng, plant.n, options.n_random, size, N + 1)
    X, U = np.vstack([X_own, Xr]), np.vstack([U_own, Ur])
    cert = float(plant.quantizer.Delta / plant.quantizer.M)

    def ok(ratio: float, XX: np.ndarray, UU: np.ndarray) -> bool:
        return bool(np.all(np.isfinite(_run(setup, ratio * M, XX, UU))))

    cert_ok = ok(cert, X, U)
    lo, hi = cert, None
    f = 10.0
    while lo * f <= cert * options.max_factor:
        if ok(lo * f, X, U):
            lo *= f
        else:
            hi = lo * f
            break
    if hi is not None:
        X, U = _worst_cases(setup, rng, X, U, math.sqrt(lo * hi) * M, options)
        while hi / lo > 1 + options.resolution:
            mid = math.sqrt(lo * hi)
            if ok(mid, X, U):
                lo = mid
            else:
                hi = mid
    return EmpiricalThreshold(certified=cert, converged=lo, failed=hi, ratio=lo / cert, dt=dt,
                              N=N, horizon=setup.horizon, initial_conditions=X.shape[0],
                              certified_converges=cert_ok)


def _worst_cases(s: _Setup, rng: np.random.Generator, X: np.ndarray, U: np.ndarray,
                 step: float, options: EmpiricalOptions) -> tuple[np.ndarray, np.ndarray]:
    """Add the initial conditions with the largest final / initial norm at ``step``, refined by
    random perturbations (a diverging one scores inf and is kept first)."""
    size = float(np.linalg.norm(X[0]) + np.max(np.abs(U[0])))
    keepX, keepU = X, U
    candX, candU = X, U
    for _ in range(options.search_rounds):
        score = _run(s, step, candX, candU)
        order = np.argsort(-np.where(np.isfinite(score), score, 1e300))[:options.n_worst]
        wX, wU = candX[order], candU[order]
        keepX, keepU = np.vstack([keepX, wX]), np.vstack([keepU, wU])
        noise = rng.normal(scale=0.2 * size, size=wX.shape)
        pX = wX + noise
        pU = wU + rng.normal(scale=0.2 * size, size=(wU.shape[0], 1))
        scale = size / (np.linalg.norm(pX, axis=1) + np.abs(pU[:, 0]))
        candX, candU = pX * scale[:, None], pU * scale[:, None]
    return keepX, keepU
