"""The simulation horizon that shows the theorem, and plain warnings."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.main import main
from certify.design_help.horizon import (
    FALLBACK_HORIZON,
    MAX_DEFAULT_STEPS,
    choose_horizon,
    step_warning,
)
from certify.design_help.notes import ZOOM_INS_SHOWN
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"


def test_default_is_t0_bound_plus_several_zoom_ins() -> None:
    h = choose_horizon(None, None, t0_bound=1.0, T=10.0, dt=0.01)
    assert h.source == "theorem"
    assert h.horizon == pytest.approx(1.0 + (ZOOM_INS_SHOWN + 0.5) * 10.0)
    assert ZOOM_INS_SHOWN >= 3 and "3 zoom-ins" in h.messages[0]


def test_default_is_capped_with_a_message() -> None:
    h = choose_horizon(None, None, t0_bound=1.0, T=6000.0, dt=0.003)
    assert h.horizon == pytest.approx(MAX_DEFAULT_STEPS * 0.003)
    assert "capped" in h.messages[0] and "it shows 0 zoom-in" not in h.messages[0]
    assert "ends before the first zoom-in" in h.messages[0]


def test_given_or_stated_horizon_before_the_first_zoom_in_warns() -> None:
    h = choose_horizon(30.0, None, t0_bound=1.0, T=600.0, dt=0.01)
    assert h.horizon == 30.0 and h.source == "given"
    assert "ends before the first zoom-in" in h.messages[0]
    s = choose_horizon(None, 60.0, t0_bound=1.0, T=10.0, dt=0.01)
    assert s.horizon == 60.0 and s.source == "file" and s.messages == ()


def test_no_zoom_in_period_falls_back() -> None:
    h = choose_horizon(None, None, t0_bound=None, T=None, dt=0.01)
    assert h.horizon == FALLBACK_HORIZON and h.source == "default"


def test_step_below_binary64_is_said_plainly() -> None:
    doc = json.loads(PAPER.read_text())
    doc["quantizer"]["Delta"] = "1e-16"
    w = step_warning(read_plant(doc))
    assert w is not None and "cannot represent" in w
    assert step_warning(read_plant(str(PAPER))) is None


def test_cli_without_horizon_runs_through_the_zoom_ins(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(PAPER.read_text())
    del doc["simulation"]  # no horizon anywhere
    f = tmp_path / "p.json"
    f.write_text(json.dumps(doc))
    assert main(["simulate", str(f), "--format", "json", "--N", "20"]) == 0
    out = capsys.readouterr()
    d = json.loads(out.out)
    T = d["constants"]["T"]
    assert d["horizon_source"] == "theorem" and d["horizon"] > ZOOM_INS_SHOWN * T
    zoom_ins = [t for t in d["switch_times"] if t > (d["t0"] or 0)]
    assert len(zoom_ins) >= ZOOM_INS_SHOWN
    assert d["converged"] is True
    assert "zoom-ins" in out.err


def test_cli_warns_when_the_horizon_ends_before_the_first_zoom_in(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(PAPER), "--horizon", "0.5", "--N", "20", "--format",
                 "json"]) == 0
    out = capsys.readouterr()
    assert "ends before the first zoom-in" in out.err
    assert json.loads(out.out)["notes"]


@pytest.mark.slow
def test_motor_example_converges_through_zoom_ins_without_a_horizon(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(ROOT / "examples" / "dc_motor_lqr.json"), "--format",
                 "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["horizon_source"] == "theorem" and d["tau"] == 0.2533
    zoom_ins = [t for t in d["switch_times"] if t > 1.0]
    assert len(zoom_ins) >= ZOOM_INS_SHOWN and d["converged"] is True
    assert d["norm_final"] < 1e-3 * d["norm_max"]
