"""``validate_plant``: check (if needed), simulate the switched law, evaluate every claim."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import numpy.typing as npt

from certify.errors import CertifyError
from certify.record import replace
from certify.result import CheckResult, Verdict
from certify.simulate.run import Scheme, Trajectories
from certify.spec.limits import MAX_SIMULATION_STEPS
from certify.spec.plant import U0, Initial, Plant, U0Constant
from certify.validate.bounds import ClaimConstants, claim_constants
from certify.validate.claims import (
    CLAIM_IDS,
    PAPER_REFS,
    ClaimResult,
    ClaimStatus,
    not_applicable,
)
from certify.validate.claims_bound import bound_sides
from certify.validate.claims_invariants import equivalence_sides, saturation_sides
from certify.validate.claims_lemma1 import at_t0_sides, t0_sides
from certify.validate.claims_zoom import i2_sides, lemma2_sides
from certify.validate.decide import ClaimSides, decide
from certify.validate.series import Series
from certify.validate.simulation import auto_horizon, run_switched, switching_constants

__all__ = ["ValidationOptions", "ValidationCurves", "ValidationReport", "validate_plant",
           "ValidationInputError"]

F64 = npt.NDArray[np.float64]


class ValidationInputError(CertifyError, ValueError):
    """Options that cannot be honoured (horizon too long, dt not positive)."""


@dataclass(frozen=True)
class ValidationOptions:
    """``horizon`` None: t0_bound + ``intervals`` T (capped at ``max_steps`` steps, with a
    note); ``dt`` None: the plant file's simulation.dt (the grid is dt = D/N, N = round(D/dt));
    ``error_estimate``: a second run at dt/2; ``X0`` / ``u0`` replace the plant's initial data
    (exact values: a float is taken as the exact binary number it is)."""

    horizon: float | None = None
    dt: float | None = None
    error_estimate: bool = True
    X0: tuple[Fraction | float | int, ...] | None = None
    u0: U0 | Fraction | float | int | None = None
    intervals: int = 4
    max_steps: int = 1_000_000


@dataclass(frozen=True)
class ValidationCurves:
    """What the figure draws (float estimates): the norm |X| + ||u||_inf, the printed and the
    corrected bound (None where meaningless), mu(t) M Mbar, the switch instants (zoom out and
    zoom in) and t0 (NaN: never)."""

    t: F64
    norm: F64
    printed_bound: F64 | None
    corrected_bound: F64 | None
    mu_M_Mbar: F64 | None
    switch_times: tuple[float, ...]
    zoom_in_times: tuple[float, ...]
    t0: float


@dataclass(frozen=True)
class ValidationReport:
    verdict: Verdict
    theorem: int
    claims: tuple[ClaimResult, ...]
    horizon: float
    dt: float
    N: int
    trajectory: Trajectories | None
    curves: ValidationCurves | None
    error_source: str
    notes: tuple[str, ...] = field(default=())
    plant_name: str = ""
    plant_sha256: str = ""
    # the last recorded time both runs cover (None: nothing simulated); claims are judged on
    # recorded times up to it at most (ClaimResult.judged_range says where exactly)
    common_horizon: float | None = None

    def claim(self, claim_id: str) -> ClaimResult:
        for c in self.claims:
            if c.id == claim_id:
                return c
        raise KeyError(claim_id)

    @property
    def exit_code(self) -> int:
        """0 every applicable claim holds (beyond the error estimate), 1 one is violated, 5 none
        is violated but one is only within the error estimate, 3 none applies."""
        if any(c.status is ClaimStatus.VIOLATED for c in self.claims):
            return 1
        if any(c.status is ClaimStatus.WITHIN_ERROR for c in self.claims):
            return 5
        if any(c.status is ClaimStatus.HOLDS for c in self.claims):
            return 0
        return 3

    def to_json(self) -> dict[str, Any]:
        t0 = self.curves.t0 if self.curves is not None else math.nan
        return {
            "format": "certify/validation@1", "plant": self.plant_name,
            "plant_sha256": self.plant_sha256, "verdict": self.verdict.value,
            "theorem": self.theorem, "claims": [c.to_json() for c in self.claims],
            "horizon": float(f"{self.horizon:.12g}"), "dt": float(f"{self.dt:.12g}"),
            "N": self.N, "t0": None if math.isnan(t0) else float(f"{t0:.12g}"),
            "common_horizon": None if self.common_horizon is None else
            float(f"{self.common_horizon:.12g}"),
            "zoom_in_times": [float(f"{v:.12g}") for v in
                              (self.curves.zoom_in_times if self.curves else ())],
            "error_estimate": self.error_source, "notes": list(self.notes),
            "exit_code": self.exit_code,
            "estimate": "float simulation against rigorous constants (not a proof)",
        }


def _with_initial(plant: Plant, o: ValidationOptions) -> Plant:
    if o.X0 is None and o.u0 is None:
        return plant
    X0 = plant.initial.X0
    if o.X0 is not None:
        if len(o.X0) != plant.n:
            raise ValidationInputError(f"X0 override has {len(o.X0)} entries, the plant n = "
                                       f"{plant.n}")
        X0 = tuple(Fraction(v) for v in o.X0)
    u0: U0 = plant.initial.u0
    if isinstance(o.u0, (Fraction, float, int)):
        u0 = U0Constant(Fraction(o.u0))
    elif o.u0 is not None:
        u0 = o.u0
    return replace(plant, initial=Initial(X0=X0, u0=u0))


def _cells(plant: Plant, o: ValidationOptions) -> int:
    """N = round(D / dt) for ``o.dt`` (ValidationInputError when it is too coarse) or the
    file's dt (SpecError naming simulation.dt, :func:`certify.simulate.from_plant.file_cells`)."""
    from certify.simulate.from_plant import coarse_grid, file_cells, grid_cells

    if o.dt is None:
        return file_cells(plant)
    if not (o.dt > 0 and math.isfinite(o.dt)):
        raise ValidationInputError(f"dt = {o.dt}: must be a positive number")
    D = float(plant.D)
    N = grid_cells(D, o.dt)
    why = coarse_grid(D, N, Scheme.CHARACTERISTICS)
    if why is not None:
        raise ValidationInputError(f"dt = {o.dt}: {why}")
    return N


def _grid(plant: Plant, o: ValidationOptions, result: CheckResult, cc: ClaimConstants,
          N: int) -> tuple[float, list[str]]:
    """(horizon, notes) on the grid of N cells."""
    from certify.design_help.horizon import step_warning

    warn = step_warning(plant)  # a step below binary64 resolution: said plainly
    notes: list[str] = [warn] if warn is not None else []
    step = float(plant.D) / N
    if o.horizon is not None:
        if not (o.horizon > 0 and math.isfinite(o.horizon)):
            raise ValidationInputError(f"horizon = {o.horizon}: must be a positive number")
        if o.horizon / step > MAX_SIMULATION_STEPS:
            raise ValidationInputError(f"horizon / dt = {o.horizon / step:.3g}: at most "
                                       f"{MAX_SIMULATION_STEPS} time steps")
        return o.horizon, notes
    H, why = auto_horizon(result, o.intervals, cc.t0_bound_lo, float(plant.simulation.horizon))
    notes.append(why)
    if H / step > o.max_steps:
        notes.append(f"auto horizon {H:.6g} capped at {o.max_steps} steps of dt = {step:.6g} "
                     f"(t = {o.max_steps * step:.6g}): fewer zoom-in intervals are seen")
        H = o.max_steps * step
    return max(H, 2 * step), notes


def _start_errors(full: Series, half: Series | None) -> list[float] | None:
    """Error estimate of |X| + ||w|| at each interval's start (2 |dt - dt/2|; inf unknown)."""
    if half is None:
        return None
    out = []
    for j, iv in enumerate(full.intervals):
        if j >= len(half.intervals):
            out.append(math.inf)
            continue
        a = float(full.norm_Xw[iv.k_start])
        b = float(half.norm_Xw[half.intervals[j].k_start])
        out.append(2.0 * abs(a - b) if math.isfinite(a - b) else math.inf)
    return out


def _common_horizon(full: Series, half: Series | None) -> float:
    """The last recorded time both runs cover: the run at dt's end, since the rerun is run to
    it (round(end / (h/2)) = 2k steps of h/2 = RN(D/N)/2 end at RN(2k h/2) = RN(k h), the same
    float).  Should the rerun ever end earlier, the claims' ``reason`` and ``judged_range``
    say where judging stopped (times without an error estimate are never judged)."""
    end = float(full.t[-1])
    return end if half is None else min(end, float(half.t[-1]))


def _builders(cc: ClaimConstants, horizon: float, se: list[float] | None
              ) -> dict[str, Callable[[Series], ClaimSides]]:
    return {
        "thm_bound_printed": lambda s: bound_sides(s, cc.printed_lo, cc.rate_lo,
                                                   "the printed bound"),
        "thm_bound_corrected": lambda s: bound_sides(s, cc.corrected_lo, cc.rate_lo,
                                                     "the corrected bound"),
        "lemma1_t0": lambda s: t0_sides(s, cc, horizon),
        "lemma1_at_t0": lambda s: at_t0_sides(s, cc),
        "lemma2_interval": lambda s: lemma2_sides(s, cc, se),
        "bound_i2": lambda s: i2_sides(s, cc),
        "no_saturation": lambda s: saturation_sides(s, cc),
        "equivalence": lambda s: equivalence_sides(s, cc),
    }


def _curves(s: Series, tr: Trajectories, cc: ClaimConstants) -> ValidationCurves:
    def bound(coef: float | None) -> F64 | None:
        if coef is None or cc.rate_lo is None:
            return None
        with np.errstate(over="ignore"):
            out: F64 = coef * np.exp(cc.rate_lo * s.t)
        return out

    mbar = tr.constants.Mbar if tr.constants is not None else None
    return ValidationCurves(
        t=s.t, norm=s.norm, printed_bound=bound(cc.printed_lo),
        corrected_bound=bound(cc.corrected_lo),
        mu_M_Mbar=s.mu * (cc.M * mbar) if mbar is not None else None,
        switch_times=tuple(tr.switch_times[0]),
        zoom_in_times=tuple(iv.start for iv in s.intervals), t0=s.t0)


def _covered(result: CheckResult) -> str:
    if result.verdict is Verdict.CERTIFIED:
        return ""
    return (f"Theorem {result.theorem} does not cover this plant (verdict "
            f"{result.verdict.value}: {result.reason}); ratios for information")


def validate_plant(plant: Plant, result: CheckResult | None = None,
                   options: ValidationOptions = ValidationOptions()) -> ValidationReport:
    """Every claim of :data:`CLAIM_IDS` along the switched law's trajectory from ``plant``'s
    initial data (or ``options``' overrides).  ``result``: the check of ``plant`` (run here
    when None); with overrides its N0-dependent constants are re-derived for the new N0."""
    pv = _with_initial(plant, options)
    N = _cells(pv, options)  # before any numerics: a grid too coarse is an input error
    overridden = pv is not plant
    if result is None:
        from certify.check import run_check

        result, overridden = run_check(pv), False
    cc = claim_constants(result, pv, overridden)
    refs = PAPER_REFS[result.theorem]
    H, notes = _grid(pv, options, result, cc, N)
    sc, why = switching_constants(result)
    base = dict(verdict=result.verdict, theorem=result.theorem, horizon=H, dt=float(pv.D) / N,
                N=N, plant_name=pv.name, plant_sha256=pv.sha256)
    if sc is None:
        claims = tuple(not_applicable(i, refs[i], why) for i in CLAIM_IDS)
        return ValidationReport(claims=claims, trajectory=None, curves=None,
                                error_source="not simulated",
                                notes=tuple(notes), **base)  # type: ignore[arg-type]
    tau = float(result.params["tau"])  # "tau": "auto" resolved by the check
    full = run_switched(pv, sc, N, H, tau)
    # the rerun ends where the run at dt does: round(H / (dt/2)) steps of dt/2 may stop half
    # a step short of round(H / dt) steps of dt, leaving the last time without an estimate
    end = float(full.series.t[-1])
    half = run_switched(pv, sc, 2 * N, end, tau) if options.error_estimate else None
    hs = half.series if half is not None else None
    builders = _builders(cc, H, _start_errors(full.series, hs))
    covered = _covered(result)
    claims = tuple(decide(i, refs[i], builders[i](full.series),
                          builders[i](hs) if hs is not None else None, covered)
                   for i in CLAIM_IDS)
    if math.isinf(sc.T):
        notes.append("Omega < 1 not proved: mu is held after t0 (no zoom in)")
    common = _common_horizon(full.series, hs)
    return ValidationReport(
        claims=claims, trajectory=full.trajectory,
        curves=_curves(full.series, full.trajectory, cc),
        error_source="half-step rerun" if half is not None else "none (no rerun)",
        notes=tuple(notes), common_horizon=common, **base)  # type: ignore[arg-type]
