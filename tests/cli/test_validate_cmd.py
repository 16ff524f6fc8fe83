"""``certify validate``: table, JSON, exit codes, atomic outputs, the figure."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.main import main
from certify.validate import CLAIM_IDS

T1 = "examples/paper_theorem1_holds.json"
T2 = "examples/input_theorem2_holds.json"


@pytest.mark.parametrize("path", [T1, T2])
def test_certified_examples_every_claim_holds(path: str,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", path]) == 0
    out = capsys.readouterr().out
    rows = [ln for ln in out.splitlines() if ln[2:].split(" ", 1)[0] in CLAIM_IDS]
    assert len(rows) == 8 and all(r.startswith("\u2713") for r in rows), out
    assert "max lhs/rhs" in out and "worst t" in out


def test_json_output_and_out_dir_with_plot(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    out_dir = tmp_path / "v"
    rc = main(["validate", T1, "--format", "json", "--out", str(out_dir), "--plot",
               "--horizon", "20"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["verdict"] == "certified" and d["horizon"] == 20
    assert {c["status"] for c in d["claims"]} == {"holds"}
    written = json.loads((out_dir / "validation.json").read_text())
    assert written == d
    assert (out_dir / "norm_bounds.png").read_bytes()[:4] == b"\x89PNG"
    assert (out_dir / "norm_bounds.pdf").read_bytes()[:4] == b"%PDF"
    assert sorted(p.name for p in out_dir.iterdir()) == [
        "norm_bounds.pdf", "norm_bounds.png", "validation.json"]


def test_violated_claim_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """errata E4 through the CLI: the printed bound fails at t = 0 for a tiny N0."""
    doc = json.loads(Path(T1).read_text())
    doc["initial"] = {"X0": ["1e-12", 0], "u0": 0}
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(doc))
    assert main(["validate", str(f), "--horizon", "10"]) == 1
    out = capsys.readouterr().out
    assert "\u2717 thm_bound_printed" in out and "\u2713 thm_bound_corrected" in out


def test_not_covered_exits_3(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "examples/small_gain_fails.json", "--format", "json"]) == 3
    d = json.loads(capsys.readouterr().out)
    assert {c["status"] for c in d["claims"]} == {"not-applicable"}


@pytest.mark.parametrize("argv, needle", [
    (["--horizon", "-1"], "--horizon = -1.0"),
    (["--horizon", "nan"], "--horizon = nan"),
    (["--dt", "0"], "--dt = 0.0"),
    (["--plot"], "--plot needs --out"),
    (["--horizon", "1e12"], "time steps"),
])
def test_bad_options_exit_2_with_one_line(argv: list[str], needle: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", T1, *argv]) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    assert needle in cap.err and cap.err.count("\n") == 1 and "Traceback" not in cap.err


def test_bad_plant_file_exit_2_nothing_written(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bad.json"
    f.write_text('{"format": "certify/plant@1", "D": -1}')
    out_dir = tmp_path / "o"
    assert main(["validate", str(f), "--out", str(out_dir)]) == 2
    cap = capsys.readouterr()
    assert cap.err.count("\n") == 1 and cap.out == ""
    assert not out_dir.exists()


def test_no_error_estimate_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", T1, "--no-error-estimate", "--horizon", "6", "--format",
                 "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["error_estimate"] == "none (no rerun)"
    assert all(c["error_source"].startswith("none") for c in d["claims"]
               if c["status"] != "not-applicable")
