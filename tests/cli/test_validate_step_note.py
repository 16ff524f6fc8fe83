"""``certify validate`` says plainly when the quantizer step is below binary64 resolution (its
float simulation cannot represent that quantizer), like ``certify simulate``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"


@pytest.mark.parametrize(("step", "warned"), [("1e-16", True), ("1e-9", False)])
def test_validate_notes_a_step_below_binary64(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              step: str, warned: bool) -> None:
    doc = json.loads(PAPER.read_text())
    doc["quantizer"]["Delta"] = step  # ulp(M = 2) = 4.4e-16
    f = tmp_path / "p.json"
    f.write_text(json.dumps(doc))
    assert main(["validate", str(f), "--format", "json", "--horizon", "4"]) == 0
    notes = json.loads(capsys.readouterr().out)["notes"]
    hit = [n for n in notes if "below binary64 resolution" in n]
    assert bool(hit) is warned
    if warned:
        assert "Delta = 1e-16" in hit[0] and "cannot represent it" in hit[0]
