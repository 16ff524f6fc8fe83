"""certify campaign: outputs, determinism across executors, kill -9 and --resume, bad input."""

from __future__ import annotations

import json
import os
import signal
import struct
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path

import pytest

from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
CASES = 16  # two generation groups: cheap, and slow enough to kill after the first row
SEED = "1"


def _run(out: Path, *extra: str, cases: int = CASES) -> int:
    return main(["campaign", "--cases", str(cases), "--seed", SEED, "--out", str(out),
                 "--workers", "1", *extra])


def _rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_bytes().splitlines()]


@pytest.fixture(scope="module")
def serial(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("serial")
    assert _run(out) in (0, 1)
    return out


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_writes_rows_summary_and_plots(serial: Path) -> None:
    rows = _rows(serial / "cases.jsonl")
    assert [r["index"] for r in rows] == list(range(CASES))
    for r in rows:
        assert r["verdict"] == "certified"  # the default profile certifies by construction
        assert {c["id"] for c in r["claims"]} >= {"thm_bound_corrected", "lemma2_interval"}
        assert r["plant"]["format"] == "certify/plant@1"
    s = json.loads((serial / "summary.json").read_text())
    assert s["cases"] == CASES and s["verdicts"] == {"certified": CASES}
    assert "| `lemma2_interval` |" in (serial / "summary.md").read_text()
    for name, width_in in (("max_ratio_hist", 14), ("verdicts", 12), ("violations", 7)):
        w, _ = _png_size(serial / "plots" / f"{name}.png")
        assert w >= width_in * 200  # at least 200 dpi


def test_two_local_workers_give_the_same_file(serial: Path, tmp_path: Path) -> None:
    assert main(["campaign", "--cases", str(CASES), "--seed", SEED, "--out", str(tmp_path),
                 "--workers", "2"]) in (0, 1)
    assert (tmp_path / "cases.jsonl").read_bytes() == (serial / "cases.jsonl").read_bytes()
    assert (tmp_path / "summary.json").read_bytes() == (serial / "summary.json").read_bytes()


def test_dask_local_cluster_gives_the_same_file(serial: Path, tmp_path: Path) -> None:
    # a real LocalCluster of 2 worker processes (processes=True): a few seconds of start-up
    assert main(["campaign", "--cases", str(CASES), "--seed", SEED, "--out", str(tmp_path),
                 "--workers", "2", "--executor", "dask"]) in (0, 1)
    assert (tmp_path / "cases.jsonl").read_bytes() == (serial / "cases.jsonl").read_bytes()


def test_kill9_then_resume_gives_the_uninterrupted_rows(serial: Path, tmp_path: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    log = tmp_path / "cases.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-c", "from certify.cli.main import entry; entry()", "campaign",
         "--cases", str(CASES), "--seed", SEED, "--out", str(tmp_path), "--workers", "1"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and log.read_bytes().count(b"\n") >= 1:
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the campaign finished before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = log.read_bytes()
    assert 1 <= before.count(b"\n") < CASES  # killed mid-run
    with open(log, "ab") as f:  # what a kill in the middle of a write would leave
        f.write(b'{"index": 7, "seed": 1, "pla')
    assert _run(tmp_path, "--resume") in (0, 1)
    rows = _rows(log)
    assert [r["index"] for r in rows] == list(range(CASES))  # no duplicate, none missing
    assert log.read_bytes() == (serial / "cases.jsonl").read_bytes()


def test_resume_of_a_complete_campaign_changes_nothing(serial: Path, tmp_path: Path) -> None:
    import shutil

    d = tmp_path / "c"
    shutil.copytree(serial, d)
    assert _run(d, "--resume") in (0, 1)
    assert (d / "cases.jsonl").read_bytes() == (serial / "cases.jsonl").read_bytes()


def test_existing_campaign_without_resume_is_refused(serial: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    import shutil

    d = tmp_path / "c"
    shutil.copytree(serial, d)
    before = (d / "cases.jsonl").read_bytes()
    assert _run(d) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--resume" in err
    assert (d / "cases.jsonl").read_bytes() == before
    assert main(["campaign", "--cases", str(CASES), "--seed", "2", "--out", str(d),
                 "--resume"]) == 2  # a different campaign
    assert "different campaign" in capsys.readouterr().err


@pytest.mark.parametrize("argv, needle", [
    (["--cases", "0"], "--cases = 0"),
    (["--cases", "3", "--workers", "0"], "--workers = 0"),
    (["--cases", "3", "--scheduler", "tcp://x:1"], "--scheduler needs --executor dask"),
])
def test_bad_options_exit_2_with_one_line(argv: list[str], needle: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["campaign", "--out", str(tmp_path / "o"), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_bad_plant_file_names_the_field(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    bad = json.loads((ROOT / "examples" / "paper_theorem1_holds.json").read_text())
    bad["D"] = -1
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    assert main(["campaign", "--cases", "2", "--out", str(tmp_path / "o"),
                 "--plant", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "/D" in err
    assert not (tmp_path / "o").exists()


def test_one_plant_campaign_with_a_search_case(tmp_path: Path) -> None:
    plant = str(ROOT / "examples" / "paper_theorem1_holds.json")
    assert main(["campaign", "--cases", "10", "--seed", "3", "--out", str(tmp_path),
                 "--plant", plant, "--workers", "1"]) in (0, 1)
    rows = _rows(tmp_path / "cases.jsonl")
    assert len(rows) == 10 and {r["meta"]["search"] for r in rows} == {"no", "nelder-mead"}
    A = {json.dumps(r["plant"]["A"]) for r in rows}
    assert len(A) == 1  # one plant ...
    assert len({json.dumps(r["plant"]["initial"]) for r in rows}) == 10  # ... many initial data
    # every case is validated on the campaign's own grid, dt = D / 40, the dt a finding file
    # of a --plant campaign is written with (it was the plant-file default D / 100 before)
    D = Fraction(json.loads(Path(plant).read_text())["D"])
    assert {Fraction(r["plant"]["simulation"]["dt"]) for r in rows} == {D / 40}
