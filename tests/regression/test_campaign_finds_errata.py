"""A campaign rediscovers errata E4 on its own: over small N0 the printed bound of Theorem 1/2
fails at t = 0 (gamma N0^p < N0), the corrected bound holds, and the shrunk finding file
reproduces the violation under validate."""

from __future__ import annotations

import json
from pathlib import Path

from certify.check import run_check
from certify.cli.main import main
from certify.strategies import plant_from_doc
from certify.validate import ClaimStatus, ValidationOptions, validate_plant


def test_small_n0_campaign_rediscovers_E4(tmp_path: Path) -> None:
    out = tmp_path / "c"
    rc = main(["campaign", "--cases", "3", "--seed", "2", "--profile", "small-n0", "--out",
               str(out), "--workers", "1", "--shrink-budget", "6"])
    assert rc == 1  # completed with violations
    summary = json.loads((out / "summary.json").read_text())
    e4 = [f for f in summary["findings"] if f["claim"] == "thm_bound_printed"]
    assert e4, summary["findings"]
    assert summary["claims"]["thm_bound_corrected"]["violated"] == 0
    f = e4[0]
    doc = json.loads((out / f["file"]).read_text())
    plant = plant_from_doc(doc)
    result = run_check(plant)
    assert result.verdict.value == "certified"
    m3, n0 = result.constants["Mbar3"], result.constants["norm_initial"]
    assert m3.upper * n0.upper < 1  # the regime of E4 (the proof's e^{|A| t0} <= Mbar3 N0)
    rep = validate_plant(plant, result, ValidationOptions(horizon=f["horizon"]))
    printed = rep.claim("thm_bound_printed")
    assert printed.status is ClaimStatus.VIOLATED
    assert printed.worst_t == 0.0  # at t = 0, exactly as E4 says
    assert rep.claim("thm_bound_corrected").status is ClaimStatus.HOLDS
