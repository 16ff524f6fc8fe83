"""The simulation horizon that shows the theorem: t0_bound + k T when none is given.

A certified design converges through its zoom-ins, at t0 + T, t0 + 2T, ...; a horizon shorter
than the first zoom-in shows nothing of it.  Without a horizon (on the command line, in the API
call or in the plant file), certify simulates to t0_bound + (ZOOM_INS_SHOWN + 1/2) T, capped at
MAX_DEFAULT_STEPS time steps (with a message saying so); a horizon that ends before the first
zoom-in gets a warning.  Float estimates only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

from certify.design_help.notes import ZOOM_INS_SHOWN, binary64_spacing
from certify.design_help.numbers import fmt_g
from certify.spec.plant import Plant, QuantType

__all__ = ["HorizonChoice", "choose_horizon", "step_warning", "MAX_DEFAULT_STEPS",
           "FALLBACK_HORIZON"]

#: the default horizon never needs more time steps than this (a few seconds of simulation)
MAX_DEFAULT_STEPS: Final = 2_000_000
#: the horizon when none is given and the theorem gives no T (a failed hypothesis)
FALLBACK_HORIZON: Final = 20.0


@dataclass(frozen=True)
class HorizonChoice:
    horizon: float
    source: str  # "given", "file", "theorem" (t0_bound + k T), "default"
    messages: tuple[str, ...]


def choose_horizon(given: float | None, stated: float | None, t0_bound: float | None,
                   T: float | None, dt: float) -> HorizonChoice:
    """The horizon to simulate and what to say about it (see the module docstring)."""
    zoom = (t0_bound is not None and T is not None and math.isfinite(t0_bound)
            and math.isfinite(T) and T > 0)
    first = (t0_bound + T) if zoom and t0_bound is not None and T is not None else None
    for h, src in ((given, "given"), (stated, "file")):
        if h is not None:
            msgs: tuple[str, ...] = ()
            if first is not None and h < first:
                msgs = (f"the horizon {fmt_g(h)} s ends before the first zoom-in "
                        f"(t0 + T <= {fmt_g(first)} s): it cannot show the theorem's "
                        f"convergence; omit the horizon to simulate to t0_bound + "
                        f"{ZOOM_INS_SHOWN + 0.5:g} T",)
            return HorizonChoice(h, src, msgs)
    if first is None or t0_bound is None or T is None:
        return HorizonChoice(FALLBACK_HORIZON, "default", (
            f"no zoom-in period T (a hypothesis fails): horizon {fmt_g(FALLBACK_HORIZON)} s",))
    want = t0_bound + (ZOOM_INS_SHOWN + 0.5) * T  # half a period more: the last one shows
    cap = MAX_DEFAULT_STEPS * dt
    if want <= cap:
        return HorizonChoice(want, "theorem", (
            f"horizon t0_bound + {ZOOM_INS_SHOWN + 0.5:g} T = {fmt_g(want)} s "
            f"({ZOOM_INS_SHOWN} zoom-ins; pass --horizon to change it)",))
    k = math.floor((cap - t0_bound) / T) if cap > t0_bound else 0
    msg = (f"horizon capped at {fmt_g(cap)} s ({MAX_DEFAULT_STEPS} steps of dt = {fmt_g(dt)}): "
           f"t0_bound + {ZOOM_INS_SHOWN + 0.5:g} T = {fmt_g(want)} s would take "
           f"{fmt_g(want / dt)} steps; ")
    msg += (f"it shows {k} zoom-in(s)" if k >= 1 else
            f"it ends before the first zoom-in (t0 + T <= {fmt_g(first)} s)")
    return HorizonChoice(cap, "theorem", (msg + "; pass --horizon to go further",))


def step_warning(plant: Plant) -> str | None:
    """Say plainly when the quantizer step is below binary64 resolution at the range M."""
    q = plant.quantizer
    if q.type is not QuantType.UNIFORM:
        return None
    spacing = binary64_spacing(q.M)
    step = float(q.Delta) if q.Delta > 1e-300 else 0.0
    if step >= spacing:
        return None
    return (f"the quantizer step Delta = {fmt_g(float(q.Delta))} is below binary64 resolution at "
            f"the range M = {fmt_g(float(q.M))} (spacing {fmt_g(spacing)}): this float "
            "simulation cannot represent it (its rounding is lost in float error), so the "
            "trajectory says nothing about this quantizer")
