"""Run a campaign: shard the cases, stream rows to DIR/cases.jsonl, write findings and summary.

Layout of DIR:

- ``campaign.json``: what the campaign is (seed, cases, profile or the plant's SHA-256); a
  ``--resume`` must match it (the case count may change: the set becomes indices 0..cases-1);
- ``cases.jsonl``: one row per case (:mod:`certify.campaign.store`), appended and fsynced as
  each shard finishes (one write and one fsync per shard), rewritten sorted by index when the
  campaign completes;
- ``findings/case-<index>-<claim>.json``: the shrunk plant of every violation (written, each
  atomically, before its row is logged, so a logged finding always has its file);
- ``summary.json``, ``summary.md``, ``plots/*.png``: written when the campaign completes.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass
from typing import Any

from certify.campaign import store
from certify.campaign.cases import GROUP, Profile
from certify.campaign.executors import Executor, run_dask, run_local
from certify.campaign.jobs import Shard, shards_for
from certify.campaign.shrink import DEFAULT_BUDGET
from certify.campaign.summary import plots, summarize, summary_markdown
from certify.errors import CertifyError
from certify.io.output import OutputDir
from certify.spec.digest import sha256_hex
from certify.strategies import docs as dk

__all__ = ["CampaignOptions", "CampaignResult", "CampaignInputError", "run_campaign"]

#: cases per shard: one generation group, so that a group's construction (a check and a
#: parameter search, ~0.3 s) runs in one worker only; with shards of half a group both
#: workers of a 2-worker campaign built most groups (~18 % of a case's CPU time, twice)
SHARD_SIZE = GROUP


class CampaignInputError(CertifyError, ValueError):
    """Options that contradict the directory (an existing campaign without --resume, a resume
    of a different campaign)."""


@dataclass(frozen=True)
class CampaignOptions:
    cases: int
    seed: int
    out: str
    profile: Profile = Profile.DEFAULT
    plant_doc: dk.Doc | None = None
    plant_name: str = ""
    workers: int = 1
    executor: Executor = Executor.LOCAL
    scheduler: str | None = None
    resume: bool = False
    shrink_budget: int = DEFAULT_BUDGET
    progress: bool = False


@dataclass(frozen=True)
class CampaignResult:
    rows: list[store.Row]
    summary: dict[str, Any]
    resumed_from: int  # rows found in DIR before this run
    seconds: float

    @property
    def findings(self) -> int:
        return len(self.summary["findings"])


def _identity(o: CampaignOptions) -> dict[str, Any]:
    ident: dict[str, Any] = {"format": "certify/campaign@1", "seed": o.seed}
    if o.plant_doc is not None:
        text = json.dumps(o.plant_doc, sort_keys=True)
        ident.update(plant_sha256=sha256_hex(text.encode()),
                     plant_name=o.plant_name)
    else:
        ident["profile"] = o.profile.value
    return ident


def _prepare_dir(o: CampaignOptions, ident: dict[str, Any]) -> list[store.Row]:
    os.makedirs(o.out, exist_ok=True)
    log = os.path.join(o.out, store.CASES_FILE)
    meta = os.path.join(o.out, "campaign.json")
    if not o.resume:
        if os.path.exists(log) or os.path.exists(meta):
            raise CampaignInputError(f"{o.out}: a campaign is already there "
                                     "(cases.jsonl or campaign.json): pass --resume to continue "
                                     "it, or another --out")
    elif os.path.exists(meta):
        with open(meta, encoding="utf-8") as f:
            old = json.load(f)
        old.pop("cases", None)
        if old != ident:
            raise CampaignInputError(f"{o.out}/campaign.json: a different campaign ({old}); "
                                     "--resume needs the same --seed and profile or --plant")
    with OutputDir(o.out) as out:
        out.write_json("campaign.json", dict(ident, cases=o.cases))
    return [r for r in store.repair(log) if 0 <= int(r["index"]) < o.cases]


def _bar(o: CampaignOptions, total: int, initial: int) -> Any:
    if not (o.progress and sys.stderr.isatty()):
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="case", file=sys.stderr, smoothing=0.1)


def run_campaign(o: CampaignOptions) -> CampaignResult:
    t_start = time.perf_counter()
    ident = _identity(o)
    rows = _prepare_dir(o, ident)
    done = {int(r["index"]) for r in rows}
    todo = [i for i in range(o.cases) if i not in done]
    plant_json = json.dumps(o.plant_doc, sort_keys=True) if o.plant_doc is not None else None
    shards: list[Shard] = shards_for(todo, o.seed, SHARD_SIZE, profile=o.profile.value,
                                     plant_json=plant_json, shrink_budget=o.shrink_budget)
    if o.executor is Executor.DASK:
        stream = run_dask(shards, o.workers, o.scheduler)
    else:
        stream = run_local(shards, o.workers)
    bar = _bar(o, o.cases, len(rows))
    found = sum(1 for r in rows if r.get("finding"))
    resumed = len(rows)
    try:
        with store.CaseLog(os.path.join(o.out, store.CASES_FILE)) as log:
            for outcomes in stream:
                for oc in outcomes:  # every finding's file before the rows that name it
                    if oc.finding is not None:
                        with OutputDir(o.out) as out:
                            out.write_bytes(oc.finding["name"], dk.doc_json(oc.finding["doc"]))
                        found += 1
                log.extend(oc.row for oc in outcomes)
                rows.extend(oc.row for oc in outcomes)
                if bar is not None:
                    bar.update(len(outcomes))
                    bar.set_postfix(findings=found)
    finally:
        if bar is not None:
            bar.close()
    final = store.sorted_rows(rows)
    summary = summarize(final, dict(ident, cases=o.cases))
    with OutputDir(o.out) as out:
        for name, png in plots(final, o.workers).items():
            out.write_bytes(name, png)
        out.write_json("summary.json", summary)
        out.write_text("summary.md", summary_markdown(summary))
        out.write_bytes(store.CASES_FILE, b"".join(store.row_bytes(r) for r in final))
    return CampaignResult(final, summary, resumed, time.perf_counter() - t_start)
