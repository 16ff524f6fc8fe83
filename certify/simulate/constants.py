"""The switching constants the simulator uses, and where they came from.

Two sources (the output always says which):

- ``"overrides"``: the plant file's ``simulation.overrides`` (Mbar, Mbar1, Omega, T) as printed in
  a paper; |A| and M3 (eq. M3) are then float estimates from the plant, and the Delta of the
  events is the quantizer's step as printed (the paper's Delta = M/100).
- ``"theorem"``: the constants of ``certify check`` (their ``mid`` values).  The event
  first_time_t0 uses the theorem's P1 constant Delta_P of the pair (X, u), not the step: the
  quantizer itself still rounds with the step (eq. quantizer_simus).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from certify.errors import CertifyError
from certify.simulate.discretize import FloatPlant, estimate_norm2
from certify.spec.plant import Plant, QuantMode

if TYPE_CHECKING:
    from certify.result import CheckResult

__all__ = ["SwitchingConstants", "from_overrides", "from_theorem", "ConstantsUnavailableError"]


class ConstantsUnavailableError(CertifyError, ValueError):
    """The switching constants cannot be formed (missing overrides, meaningless constant)."""


@dataclass(frozen=True)
class SwitchingConstants:
    """Floats for eqs. switching_parameter / first_time_t0 (and their input versions)."""

    Mbar: float
    Mbar1: float
    Omega: float
    T: float
    norm_A: float  # noqa: N815 - the paper's |A|
    M3: float
    M: float
    Delta: float  # the Delta of the events (Delta_P from the theorem, the printed step otherwise)
    source: Literal["theorem", "overrides"]

    def event_rhs(self, mode: QuantMode) -> float:
        """Right side of the event divided by mu: M Mbar - Delta (first_time_t0) or
        M Mbar / M3 (bound_in_time_t0input)."""
        if mode is QuantMode.STATE:
            return self.M * self.Mbar - self.Delta
        return self.M * self.Mbar / self.M3

    def as_dict(self) -> dict[str, float | str]:
        # the theorem's event uses Delta_P (the pair's P1 constant); as printed, the step Delta
        key = "Delta_P" if self.source == "theorem" else "Delta"
        return {"Mbar": self.Mbar, "Mbar1": self.Mbar1, "Omega": self.Omega, "T": self.T,
                "norm_A": self.norm_A, "M3": self.M3, "M": self.M, key: self.Delta,
                "source": self.source}


def estimate_M3(fp: FloatPlant) -> float:
    """Eq. M3: |K| e^{|A| D} (1 + |B| D) (float estimate)."""
    nK = float((fp.K @ fp.K) ** 0.5)
    nB = float((fp.B @ fp.B) ** 0.5)
    return nK * math.exp(estimate_norm2(fp.A) * fp.D) * (1.0 + nB * fp.D)


def from_overrides(plant: Plant, fp: FloatPlant) -> SwitchingConstants:
    """The switching constants as printed (``simulation.overrides``)."""
    vals: dict[str, float] = {}
    missing = []
    for name in ("Mbar", "Mbar1", "Omega", "T"):
        v = plant.simulation.override(name)
        if v is None:
            missing.append(name)
        else:
            vals[name] = float(v)
    if missing:
        raise ConstantsUnavailableError(
            f"{plant.source}: /simulation/overrides lacks {', '.join(missing)}: "
            "--as-printed needs Mbar, Mbar1, Omega and T")
    return SwitchingConstants(Mbar=vals["Mbar"], Mbar1=vals["Mbar1"], Omega=vals["Omega"],
                              T=vals["T"], norm_A=estimate_norm2(fp.A), M3=estimate_M3(fp),
                              M=fp.M, Delta=fp.step, source="overrides")


def from_theorem(plant: Plant, *, allow_no_zoom_in: bool = False,
                 result: CheckResult | None = None) -> SwitchingConstants:
    """The constants ``certify check`` computes (mid values of their enclosures).

    With ``allow_no_zoom_in`` a meaningless Omega or T (Omega < 1 not proved) gives T = inf:
    mu is then held after t0 (no zoom in), which ``certify reproduce`` uses to show what the
    theorem's own Mbar, Mbar1 and Delta_P do; ``certify simulate`` refuses instead (exit 2).
    """
    if result is not None:
        return _from_result(plant, result, allow_no_zoom_in)
    try:
        from certify.check import run_check
    except ImportError as exc:
        raise ConstantsUnavailableError(
            "the theorem's constants are not available in this build (certify.check): "
            "use --as-printed with simulation.overrides") from exc
    try:
        result = run_check(plant)
    except ImportError as exc:  # parts of certify.check still being built
        raise ConstantsUnavailableError(
            f"the theorem's constants are not available in this build ({exc}): "
            "use --as-printed with simulation.overrides") from exc
    return _from_result(plant, result, allow_no_zoom_in)


def _from_result(plant: Plant, result: CheckResult,
                 allow_no_zoom_in: bool) -> SwitchingConstants:
    need = {"Mbar": "Mbar", "Mbar1": "Mbar1", "Omega": "Omega", "T": "T", "norm_A": "norm_A",
            "M3": "M3", "Delta_P": "Delta"}
    vals: dict[str, float] = {}
    for cname, fld in need.items():
        enc = result.constants.get(cname)
        if enc is None or enc.mid is None:
            why = enc.reason if enc is not None else "not computed"
            if allow_no_zoom_in and cname in ("Omega", "T"):
                vals[fld] = math.inf if cname == "T" else 1.0
                continue
            raise ConstantsUnavailableError(
                f"{plant.source}: the theorem's {cname} is meaningless here ({why}); "
                "pass --as-printed to use simulation.overrides")
        vals[fld] = float(enc.mid)
    if allow_no_zoom_in and not vals["Omega"] < 1.0:
        vals["T"] = math.inf  # Omega >= 1: no zoom-in contraction to simulate
    return SwitchingConstants(Mbar=vals["Mbar"], Mbar1=vals["Mbar1"], Omega=vals["Omega"],
                              T=vals["T"], norm_A=vals["norm_A"], M3=vals["M3"],
                              M=float(plant.quantizer.M), Delta=vals["Delta"], source="theorem")
