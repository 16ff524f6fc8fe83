"""Case generation: every case is a pure function of (seed, index) (and the profile or plant).

- Generated plants (:class:`Profile`): cases come in *groups* of :data:`GROUP` consecutive
  indices.  A group shares the part of the construction that costs a ``certify check`` (the
  system, delay, quantizer and design of :func:`certify.strategies.certified.draw_base`, drawn
  from ``default_rng([seed, group, GROUP_TAG])``); each case then draws its own tightness and
  initial data from ``default_rng([seed, index])``.  The shared part is memoized per process,
  which changes cost, never content: case i is the same whichever worker runs it and whatever
  ran before.
- One plant over many initial conditions (:func:`plant_case`): case i draws X0 and u0 from
  ``default_rng([seed, index])``; every :data:`SEARCH_EVERY`-th case instead starts a short
  Nelder-Mead search (deterministic from the same rng) for the initial data that maximize the
  largest claim ratio (:mod:`certify.campaign.search`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import numpy as np

from certify.strategies import docs as dk
from certify.strategies.certified import Base, ConstructionError, draw_base_retrying, finish
from certify.strategies.source import RngSource, rng_source
from certify.strategies.systems import draw_system

__all__ = ["Profile", "GROUP", "GROUP_TAG", "SEARCH_EVERY", "CaseInput", "generated_case",
           "plant_case_initial", "SIM_POINTS", "MAX_STEPS", "with_sim"]

GROUP = 8
GROUP_TAG = 7_777  # keeps the group streams apart from the per-case streams [seed, index]
SEARCH_EVERY = 10
#: nodes per delay in the campaign's simulations (dt = D / SIM_POINTS)
SIM_POINTS = 40
#: at most this many time steps per validation run (the auto horizon t0_bound + 4 T is cut)
MAX_STEPS = 4000


class Profile(enum.Enum):
    DEFAULT = "default"  # certified by construction, n = 1..4, D <= 1, N0 in [1e-12, 1e6]
    SMALL_N0 = "small-n0"  # as DEFAULT with N0 in [1e-12, 1e-4] (rediscovers E4)
    WIDE = "wide"  # certified by construction, n = 1..6, D <= 5
    ANY = "any"  # any valid plant (the check decides; most are not certified)


@dataclass(frozen=True)
class CaseInput:
    """What a worker needs to evaluate case ``index``: its plant document, or why none."""

    seed: int
    index: int
    doc: dk.Doc | None
    meta: dict[str, str]
    error: str = ""


@lru_cache(maxsize=16)
def _base(seed: int, group: int, profile: Profile) -> Base | str:
    src = RngSource(np.random.default_rng([seed, group, GROUP_TAG]))
    wide = profile is Profile.WIDE
    try:
        # n <= 4 by default: run_check's certified M_sigma (the exp_bound partition proof)
        # costs ~0.1 s CPU at n = 2 and ~0.2 s (at most ~1 s) at n = 4 (bench/exp_bound.py)
        return draw_base_retrying(src, n=src.integer(1, 6 if wide else 4),
                                  D_max=Fraction(5 if wide else 1))
    except ConstructionError as exc:
        return str(exc)


def _initial_small(src: RngSource, n: int, D: Fraction) -> dk.Doc:
    size = dk.magnitude(src, dk.MAG_MIN_EXP, -4)
    return {"X0": dk.draw_X0(src, n, size), "u0": dk.draw_u0(src, D, size)}


def with_sim(doc: dk.Doc) -> dk.Doc:
    """The campaign's time step dt = D / SIM_POINTS in the document (horizon left to validate)."""
    out = dict(doc)
    out["simulation"] = {"dt": dk.q(Fraction(doc["D"]) / SIM_POINTS)}
    return out


def generated_case(seed: int, index: int, profile: Profile) -> CaseInput:
    """Case ``index`` of a generated campaign (see the module docstring)."""
    src = rng_source(seed, index)
    meta = {"profile": profile.value, "group": str(index // GROUP)}
    if profile is Profile.ANY:
        s = draw_system(src)
        D = Fraction(src.integer(1, 100), 20)
        doc = dk.make_doc(s, D, dk.draw_quantizer(src), dk.draw_design(src),
                          dk.draw_initial(src, s.n, D))
        return CaseInput(seed, index, with_sim(doc), meta)
    base = _base(seed, index // GROUP, profile)
    if isinstance(base, str):
        return CaseInput(seed, index, None, meta, base)
    ini = _initial_small(src, base.system.n, base.D) if profile is Profile.SMALL_N0 else None
    c = finish(base, src, initial=ini)
    meta["tightness"] = dk.q(c.tightness)
    return CaseInput(seed, index, with_sim(c.doc), meta)


def plant_case_initial(doc: dk.Doc, seed: int, index: int) -> dk.Doc:
    """Random initial data for case ``index`` of a one-plant campaign."""
    src = rng_source(seed, index)
    n = len(doc["A"])
    return dk.with_initial(doc, dk.draw_X0(src, n), dk.draw_u0(src, Fraction(str(doc["D"]))))
