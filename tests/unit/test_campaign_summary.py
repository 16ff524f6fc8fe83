"""The campaign summary knows every status of certify validate, within-error included."""

from __future__ import annotations

from typing import Any

from certify.campaign.summary import CLAIMS, STATUSES, summarize, summary_markdown
from certify.validate.claims import CLAIM_IDS, ClaimStatus


def test_statuses_are_validates() -> None:
    assert tuple(s.value for s in ClaimStatus) == STATUSES
    assert CLAIMS == CLAIM_IDS


def _row(index: int, status: str, ratio: float) -> dict[str, Any]:
    claims = [{"id": c, "status": "holds", "max_ratio": 0.5} for c in CLAIMS]
    claims[-1] = {"id": "equivalence", "status": status, "max_ratio": ratio}
    return {"index": index, "verdict": "certified", "claims": claims, "error": ""}


def test_within_error_is_counted_and_no_finding() -> None:
    rows = [_row(0, "holds", 0.7), _row(1, "within-error", 1.0), _row(2, "within-error", 0.99)]
    s = summarize(rows, {"seed": 12, "profile": "default"})
    eq = s["claims"]["equivalence"]
    assert (eq["holds"], eq["within-error"], eq["violated"], eq["not-applicable"]) == (1, 2, 0, 0)
    assert eq["max_ratio_max"] == 1.0 and eq["max_ratio_max_index"] == 1
    assert s["claims"]["bound_i2"]["within-error"] == 0 and s["findings"] == []
    md = summary_markdown(s)
    assert "| claim | holds | violated | within error | not applicable |" in md
    assert "| `equivalence` | 1 | 0 | 2 | 0 | 1 (#1) |" in md


def test_plots_drawn_in_forked_processes_are_the_serial_bytes() -> None:
    from certify.campaign.summary import PLOTS, plots

    rows = [dict(_row(i, "holds", 0.1 * (i + 1)), N0=10.0 ** i, Delta_over_M=1e-6)
            for i in range(3)]
    rows[1]["finding"] = {"claim": "equivalence"}
    serial = plots(rows, 1)
    assert list(serial) == [name for name, _ in PLOTS]
    assert all(png[:4] == b"\x89PNG" for png in serial.values())
    assert plots(rows, 2) == serial
