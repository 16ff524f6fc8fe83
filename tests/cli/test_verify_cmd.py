"""`certify verify CERT` in process: exit codes 0 accepted, 1 rejected, 2 malformed."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from certify.cli.main import main

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "unit"))
from test_certificate_roundtrip import ROOT, certificate  # noqa: E402

PAPER = str(ROOT / "examples" / "paper_as_printed.json")


def test_accepted(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "c.json"
    f.write_text(certificate(PAPER))
    assert main(["verify", str(f)]) == 0
    assert capsys.readouterr().out.startswith("accepted:")


def test_rejected_names_the_item(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cert = json.loads(certificate(PAPER))
    cert["verdict"] = "certified"
    f = tmp_path / "c.json"
    f.write_text(json.dumps(cert))
    assert main(["verify", str(f)]) == 1
    out = capsys.readouterr()
    assert out.out == "rejected: verdict\n" and "verdict" in out.err


def test_malformed_and_missing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "c.json"
    f.write_text(certificate(PAPER)[:100])
    assert main(["verify", str(f)]) == 2
    assert main(["verify", str(tmp_path / "absent.json")]) == 2
    assert main(["verify", str(tmp_path)]) == 2  # a directory
    err = capsys.readouterr().err
    assert err.count("malformed certificate") == 3
