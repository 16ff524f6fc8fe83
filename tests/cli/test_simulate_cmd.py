"""certify simulate: JSON summary fields, exit codes, atomic outputs (in-process)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "examples" / "paper_as_printed.json")
FIELDS = {"law", "t0", "switch_times", "mu_final", "norm_max", "norm_final", "horizon", "dt",
          "converged"}


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_json_summary_switched_as_printed(capsys: pytest.CaptureFixture[str]) -> None:
    d = _json(capsys, ["simulate", PAPER, "--as-printed", "--horizon", "5", "--N", "50",
                       "--format", "json"])
    assert d.keys() >= FIELDS
    assert d["law"] == "switched-state"
    assert d["t0"] == 0.0  # tau = 1 in the example: mu(0) = 2 e^{2|A|} catches (X0, u0)
    assert d["switch_times"] == [2.0, 4.0]
    assert d["constants_source"] == "overrides"
    assert d["horizon"] == 5.0 and d["dt"] == pytest.approx(0.02)
    assert isinstance(d["converged"], bool)


def test_json_is_deterministic(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["simulate", PAPER, "--law", "fixed", "--mu", "100", "--horizon", "2", "--N", "20",
            "--format", "json"]
    assert main(argv) == 0
    a = capsys.readouterr().out
    assert main(argv) == 0
    assert capsys.readouterr().out == a
    assert list(json.loads(a)) == sorted(json.loads(a))


def test_fixed_needs_mu(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", PAPER, "--law", "fixed"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--mu" in err


def test_as_printed_without_overrides(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(Path(PAPER).read_text())
    del doc["simulation"]["overrides"]
    f = tmp_path / "p.json"
    f.write_text(json.dumps(doc))
    assert main(["simulate", str(f), "--as-printed"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "overrides" in err and "Traceback" not in err


def test_out_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["simulate", PAPER, "--law", "unquantized", "--horizon", "3", "--N", "20",
                 "--out", str(out), "--plot", "--format", "json"]) == 0
    capsys.readouterr()
    names = sorted(p.name for p in out.iterdir())
    assert names == ["figure.png", "summary.json", "trajectory.npz"]
    assert (out / "figure.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    import numpy as np

    with np.load(out / "trajectory.npz") as z:
        assert z["X"].shape[1] == 2 and z["t"][-1] == pytest.approx(3.0)


def test_lax_friedrichs_option(capsys: pytest.CaptureFixture[str]) -> None:
    d = _json(capsys, ["simulate", PAPER, "--as-printed", "--scheme", "lax-friedrichs",
                       "--horizon", "1", "--format", "json"])
    assert d["scheme"] == "lax-friedrichs" and d["N"] == 50 and d["dt"] == pytest.approx(0.01)
    assert main(["simulate", PAPER, "--scheme", "lax-friedrichs", "--N", "1000",
                 "--as-printed"]) == 2  # dt = 0.01 > dx = 0.001 violates CFL


def test_fourth_order_option(capsys: pytest.CaptureFixture[str]) -> None:
    base = ["simulate", PAPER, "--law", "unquantized", "--horizon", "3", "--format", "json"]
    d4 = _json(capsys, base + ["--N", "160", "--scheme", "characteristics4"])
    d2 = _json(capsys, base + ["--N", "160"])
    ref = _json(capsys, base + ["--N", "1280", "--scheme", "characteristics4"])
    assert d4["scheme"] == "characteristics4" and d4["dt"] == pytest.approx(1 / 160)
    # the example's u0 = 10 jumps against U(0+): both schemes are first order there (measured
    # errors 0.2% and 0.8% at N = 160, relative to N = 1280) and the fourth-order one is closer
    e4 = abs(d4["norm_final"] - ref["norm_final"])
    e2 = abs(d2["norm_final"] - ref["norm_final"])
    assert e4 < e2 < 0.02 * ref["norm_final"]
    assert main(["simulate", PAPER, "--law", "fixed", "--mu", "1", "--scheme",
                 "characteristics4"]) == 2
    err = capsys.readouterr().err
    assert "unquantized law only" in err and len(err.strip().splitlines()) == 1


def test_theorem_constants_or_clear_refusal(capsys: pytest.CaptureFixture[str]) -> None:
    # without --as-printed the constants come from certify check; for the paper's example
    # some are meaningless (Omega < 1 is not proved), which must be one clear stderr line
    rc = main(["simulate", PAPER, "--horizon", "1", "--N", "20", "--format", "json"])
    cap = capsys.readouterr()
    if rc == 0:
        assert json.loads(cap.out)["constants_source"] == "theorem"
    else:
        assert rc == 2
        assert cap.err.count("\n") == 1 and "--as-printed" in cap.err
        assert "Traceback" not in cap.err


def test_too_many_steps_is_an_input_error(capsys) -> None:
    from certify.cli.main import main
    from certify.spec.limits import MAX_SIMULATION_STEPS

    # horizon 1e9 at dt = 0.01 is 1e11 steps, far past the limit: refused before any work
    rc = main(["simulate", "examples/paper_theorem1_holds.json", "--law", "switched",
               "--horizon", "1e9", "--format", "json"])
    err = capsys.readouterr().err
    assert rc == 2
    assert str(MAX_SIMULATION_STEPS) in err and "Traceback" not in err
