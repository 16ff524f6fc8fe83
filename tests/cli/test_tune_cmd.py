"""`certify tune` and `certify sweep` in process: outputs, exit codes, one-line input errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "examples" / "paper_theorem1_holds.json")


def test_tune_writes_a_plant_that_check_certifies(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "tuned.json"
    assert main(["tune", PAPER, "--out", str(out), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["verdict"] == "certified" and summary["objective"] == "rate"
    assert float(summary["certified_objective"]) > 0.28  # the example's own rate is 0.278
    ub = summary["upper_bound"]
    assert float(summary["certified_objective"]) <= float(ub["value"])
    assert float(ub["certified_over_bound"]) >= 0.9
    assert json.loads(out.read_text()) == summary["plant"]
    assert main(["check", str(out)]) == 0
    assert "Verdict: CERTIFIED" in capsys.readouterr().out


def test_tune_text_names_the_bound_and_its_argument(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tune", PAPER, "--objective", "coarsest", "--no-bound"]) == 0
    text = capsys.readouterr().out
    assert "CERTIFIED" in text and "threshold" in text and "upper bound" not in text


def test_tune_input_errors_are_one_line(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tune", str(tmp_path / "absent.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "absent.json" in err
    assert main(["tune", PAPER, "--objective", "fastest"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "fastest" in err


@pytest.mark.parametrize(("argv", "word"), [
    (["--param", "/nope", "--from", "1", "--to", "2"], "/nope"),
    (["--param", "/A", "--from", "1", "--to", "2"], "/A"),
    (["--param", "D", "--from", "x1", "--to", "2"], "x1"),
    (["--param", "D", "--from", "-1", "--to", "2"], "/D"),
    (["--param", "D", "--from", "1", "--to", "2", "--workers", "0"], "--workers"),
])
def test_sweep_input_errors_are_one_line_and_write_nothing(
        argv: list[str], word: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["sweep", PAPER, *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and word in err and "Traceback" not in err
    assert not out.exists()


def test_sweep_writes_csv_json_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sw"
    assert main(["sweep", PAPER, "--param", "/design/lambda", "--from", "10", "--to", "300",
                 "--steps", "2", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["sweep.csv", "sweep.json", "sweep.png"]
    doc = json.loads((out / "sweep.json").read_text())
    assert doc["param"] == "/design/lambda" and [r["lambda"] for r in doc["rows"]] == ["10",
                                                                                      "300"]
    # the file's other design values are kept: lambda = 300 certifies, 10 does not (phi > 1)
    assert [r["verdict"] for r in doc["rows"]] == ["not-certified", "certified"]
    assert "/design/lambda" in capsys.readouterr().out


def test_tune_writes_nothing_when_nothing_certifies(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(Path(PAPER).read_text())
    doc["quantizer"]["Delta"] = "1/10"  # far coarser than any design certifies (~1e-6)
    f = tmp_path / "coarse.json"
    f.write_text(json.dumps(doc))
    out = tmp_path / "tuned.json"
    assert main(["tune", str(f), "--out", str(out), "--no-bound"]) == 1
    captured = capsys.readouterr()
    assert "NOT-CERTIFIED" in captured.out and "not written" in captured.err
    assert not out.exists()


def test_report_tune_adds_a_tuning_section(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", PAPER, "--tune"]) == 0
    md = capsys.readouterr().out
    section = md[md.index("## Tuning"):]
    section = section[:section.index("\n## ", 5)]
    rows = [r for r in section.splitlines() if r.startswith("| decay") or r.startswith("| thr")]
    assert len(rows) == 2
    for r in rows:
        cells = [c.strip() for c in r.strip("| ").split("|")]
        assert cells[1] == "certified" and float(cells[2]) <= float(cells[3])
        assert float(cells[4]) >= 0.9
