"""certify reproduce paper: writes figures, data and the comparison page."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.main import main
from certify.simulate.paper import PAPER_PLANT_JSON

ROOT = Path(__file__).resolve().parents[2]


def test_embedded_plant_matches_example() -> None:
    assert json.loads(PAPER_PLANT_JSON) == json.loads(
        (ROOT / "examples" / "paper_as_printed.json").read_text())


def test_reproduce_writes_outputs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "paper"
    assert main(["reproduce", "paper", "--out", str(out), "--tau", "1"]) == 0
    names = {p.name for p in out.iterdir()}
    for stem in ("fig2_as_printed_tau1", "fig3_fixed_mu0.1", "fig4_fixed_mu100",
                 "fig2_as_printed_lax_friedrichs"):
        assert f"{stem}.png" in names and f"{stem}.csv" in names
    assert {"README.md", "summary.json"} <= names
    readme = (out / "README.md").read_text()
    assert "t0 = 0" in readme and "| tau | t0 |" in readme
    s = json.loads((out / "summary.json").read_text())
    assert s["figures"]["fig2_as_printed_tau1"]["t0"] == 0.0
    assert s["figures"]["fig3_fixed_mu0.1"]["converged"] is False
