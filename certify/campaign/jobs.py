"""The unit of work a worker runs: a contiguous range of case indices (a *shard*).

:func:`run_shard` is a plain module-level function of a picklable :class:`Shard`, so local
processes and dask workers run exactly the same code; its outcomes depend only on the shard's
(seed, indices, profile or plant), never on the worker.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from certify.campaign.cases import (
    MAX_STEPS,
    SEARCH_EVERY,
    CaseInput,
    Profile,
    generated_case,
    plant_case_initial,
    with_sim,
)
from certify.campaign.evaluate import evaluate_doc, row_for, violated_claims
from certify.campaign.shrink import DEFAULT_BUDGET, shrink
from certify.strategies import docs as dk
from certify.strategies.source import rng_source

__all__ = ["Shard", "Outcome", "run_shard", "run_case", "shards_for", "validation_options"]


@dataclass(frozen=True)
class Shard:
    seed: int
    indices: tuple[int, ...]
    profile: str = Profile.DEFAULT.value
    plant_json: str | None = None  # one-plant campaign: the plant document (JSON text)
    shrink_budget: int = DEFAULT_BUDGET


@dataclass(frozen=True)
class Outcome:
    row: dict[str, Any]
    finding: dict[str, Any] | None = field(default=None)  # {"name", "doc", "horizon", ...}


def validation_options(horizon: float | None = None) -> Any:
    from certify.validate import ValidationOptions

    return ValidationOptions(horizon=horizon, max_steps=MAX_STEPS)


@lru_cache(maxsize=4)
def _plant_check(plant_json: str) -> Any:
    from certify.check import run_check

    return run_check(dk.plant_from_doc(json.loads(plant_json)))


def _plant_case(shard: Shard, index: int) -> CaseInput:
    assert shard.plant_json is not None
    doc = with_sim(json.loads(shard.plant_json))  # dt = D / SIM_POINTS, as a generated case
    meta = {"profile": "plant", "search": "no"}
    if index % SEARCH_EVERY == SEARCH_EVERY - 1:
        from certify.campaign.search import worst_initial

        plant = dk.plant_from_doc(doc)
        X0, u0 = worst_initial(plant, _plant_check(shard.plant_json), rng_source(shard.seed, index),
                               {"max_steps": MAX_STEPS})
        meta["search"] = "nelder-mead"
        return CaseInput(shard.seed, index, dk.with_initial(doc, X0, u0), meta)
    return CaseInput(shard.seed, index, plant_case_initial(doc, shard.seed, index), meta)


def run_case(shard: Shard, index: int) -> Outcome:
    """Generate, evaluate and (if a claim is violated) shrink case ``index``."""
    if shard.plant_json is not None:
        ci = _plant_case(shard, index)
    else:
        ci = generated_case(shard.seed, index, Profile(shard.profile))
    if ci.doc is None:
        return Outcome(row_for(index, shard.seed, ci.meta, None, ci.error))
    ev = evaluate_doc(ci.doc, options=validation_options())
    row = row_for(index, shard.seed, ci.meta, ev)
    bad = violated_claims(ev)
    if not bad:
        return Outcome(row)
    claim = bad[0]
    s = shrink(ci.doc, claim, budget=shard.shrink_budget, options=validation_options)
    name = f"findings/case-{index:06d}-{claim}.json"
    row["finding"] = {"file": name, "claim": claim, "violated": bad,
                      "horizon": s.horizon, "shrink_steps": list(s.steps)}
    doc = with_sim(s.doc) if "simulation" not in s.doc else s.doc
    return Outcome(row, {"name": name, "doc": doc, "horizon": s.horizon, "claim": claim})


def run_shard(shard: Shard) -> list[Outcome]:
    return [run_case(shard, i) for i in shard.indices]


def shards_for(indices: list[int], seed: int, size: int, **kw: Any) -> list[Shard]:
    """Consecutive runs of ``indices`` cut into shards of at most ``size`` cases; a shard
    never spans two generation groups (so one worker pays for a group's construction)."""
    from certify.campaign.cases import GROUP

    out: list[Shard] = []
    cur: list[int] = []
    for i in sorted(indices):
        if cur and (len(cur) >= size or i != cur[-1] + 1 or i // GROUP != cur[-1] // GROUP):
            out.append(Shard(seed, tuple(cur), **kw))
            cur = []
        cur.append(i)
    if cur:
        out.append(Shard(seed, tuple(cur), **kw))
    return out
