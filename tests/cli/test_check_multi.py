"""certify check with several files: each report, a summary table, the worst exit code,
--jobs, --format json as one list, --out with one subdirectory per file; feedback only on a
terminal."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.check_cmd import SEVERITY, worst_exit_code
from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
OK = str(ROOT / "examples" / "paper_theorem1_holds.json")
BAD = str(ROOT / "examples" / "paper_as_printed.json")


def test_worst_exit_code_order() -> None:
    assert SEVERITY == (0, 3, 1, 2, 4)
    assert worst_exit_code([0, 0]) == 0
    assert worst_exit_code([0, 3]) == 3
    assert worst_exit_code([3, 1, 0]) == 1
    assert worst_exit_code([1, 2]) == 2


def test_two_files_reports_table_and_worst_code(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["check", OK, BAD, "--no-advice"])
    out = capsys.readouterr()
    assert rc == 1
    assert out.out.count("Verdict: ") == 2
    assert f"==> {OK} <==" in out.out and f"==> {BAD} <==" in out.out
    table = out.out.split("Summary (2 files):")[1]
    assert "certified" in table and "not-certified" in table and "fails: exp_bound" in table
    assert out.err == ""  # nothing on stderr: not a terminal


def test_an_unreadable_file_does_not_stop_the_others(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "certify/plant@1", "A": ')
    rc = main(["check", OK, str(broken), "--no-advice"])
    out = capsys.readouterr()
    assert rc == 2
    assert out.out.count("Verdict: ") == 1
    assert "input error" in out.out.split("Summary")[1]
    assert len(out.err.strip().splitlines()) == 1 and "broken.json" in out.err


def test_jobs_gives_the_same_output(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", OK, BAD, "--no-advice", "--format", "json"]) == 1
    serial = capsys.readouterr().out
    assert main(["check", OK, BAD, "--no-advice", "--format", "json", "--jobs", "2"]) == 1
    parallel = capsys.readouterr().out
    assert serial == parallel
    doc = json.loads(serial)
    assert doc["format"] == "certify/check-list@1"
    assert [r["verdict"] for r in doc["results"]] == ["certified", "not-certified"]
    assert doc["results"][0]["certificate"]["verdict"] == "certified"


def test_out_writes_one_directory_per_file(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "results"
    assert main(["check", OK, BAD, "--no-advice", "--out", str(out)]) == 1
    capsys.readouterr()
    names = sorted(p.name for p in out.iterdir())
    assert names == ["01-paper_theorem1_holds", "02-paper_as_printed"]
    for n in names:
        assert {p.name for p in (out / n).iterdir()} == {"certificate.json", "report.md",
                                                          "report.txt"}


def test_bad_jobs_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", OK, "--jobs", "0"]) == 2
    assert "--jobs" in capsys.readouterr().err


def test_single_file_prints_practicality_and_advice(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(ROOT / "examples" / "dc_motor_lqr.json"), "--advice"]) == 0
    out = capsys.readouterr().out
    assert "Practicality (float estimates; they never change the verdict):" in out
    assert "[slow_zoom_in]" in out and "[vacuous_bound]" in out
    assert "estimate: K: the LQR gain K = [" in out and "estimate: tau (auto) = 0.2533" in out
    assert "  tau      = 0.2533 " in out and "(auto)" in out
