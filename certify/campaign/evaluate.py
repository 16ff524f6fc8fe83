"""Evaluate one case: ``certify check`` then ``certify validate``'s claims; one row of results.

A row holds everything needed to reproduce and to summarize the case: the plant document,
the exact parameters the check used, its verdict, every claim's status, ratio and worst time,
N0 = |X0| + ||u0||_inf and Delta/M.  Rows contain no timings or host names, so two runs of
the same (seed, index) give identical rows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from certify.errors import CertifyError
from certify.result import CheckResult
from certify.spec.plant import Plant
from certify.strategies import docs as dk

__all__ = ["Evaluation", "evaluate_doc", "row_for", "violated_claims", "claim_ratio"]


@dataclass(frozen=True)
class Evaluation:
    """The check and the validation report of one plant document (or the input error)."""

    doc: dk.Doc
    plant: Plant | None
    result: CheckResult | None
    report: Any  # certify.validate.ValidationReport (imported lazily)
    error: str = ""


def evaluate_doc(doc: dk.Doc, result: CheckResult | None = None,
                 options: Any = None, text: bytes | None = None) -> Evaluation:
    """Read, check (unless ``result`` is given) and validate ``doc``; errors become values.
    ``text``: ``dk.doc_json(doc)`` when the caller has it already (read instead of ``doc``)."""
    from certify.check import run_check
    from certify.validate import ValidationOptions, validate_plant

    try:
        plant = dk.plant_from_doc(doc) if text is None else dk.plant_from_text(text)
        res = run_check(plant) if result is None else result
        rep = validate_plant(plant, res, options if options is not None else ValidationOptions())
    except CertifyError as exc:
        return Evaluation(doc, None, None, None, f"{type(exc).__name__}: {exc}")
    return Evaluation(doc, plant, res, rep)


def _finite(x: Any) -> float | None:
    if x is None:
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def violated_claims(ev: Evaluation) -> list[str]:
    if ev.report is None:
        return []
    return [c.id for c in ev.report.claims if c.status.value == "violated"]


def claim_ratio(ev: Evaluation, claim_id: str) -> float | None:
    if ev.report is None:
        return None
    for c in ev.report.claims:
        if c.id == claim_id:
            return _finite(c.max_ratio)
    return None


def _const_mid(res: CheckResult, name: str) -> float | None:
    e = res.constants.get(name)
    return _finite(e.mid) if e is not None and e.mid is not None else None


def row_for(index: int, seed: int, meta: dict[str, str], ev: Evaluation | None,
            error: str = "") -> dict[str, Any]:
    """The JSON row of a case (deterministic content)."""
    row: dict[str, Any] = {"index": index, "seed": seed, "meta": dict(meta),
                           "plant": ev.doc if ev is not None else None,
                           "error": error or (ev.error if ev is not None else "")}
    if ev is None or ev.result is None or ev.report is None:
        row.update(verdict=None, claims=[], exit_code=None)
        return row
    res, rep = ev.result, ev.report
    q = res.plant.quantizer
    row.update(
        n=res.plant.n, theorem=res.theorem, verdict=res.verdict.value,
        params={k: str(v) for k, v in sorted(res.params.items())},
        N0=_const_mid(res, "norm_initial"), Delta_over_M=float(q.Delta / q.M),
        threshold=_const_mid(res, "threshold"),
        horizon=float(f"{rep.horizon:.12g}"), dt=float(f"{rep.dt:.12g}"),
        exit_code=rep.exit_code,
        claims=[{k: c.to_json()[k] for k in ("id", "status", "max_ratio", "worst_t", "lhs",
                                             "rhs", "error_estimate", "reason")}
                for c in rep.claims],
    )
    return row
