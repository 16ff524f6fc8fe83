"""A plant file whose simulation.dt gives fewer than 4 cells (N = round(D / dt)) is refused.

The second-order characteristics scheme is unstable at N = 2, 3 (docs/simulation.md), so every
command that simulates a plant file refuses such a grid with the input-error convention
(docs/input-errors.md): exit 2, one stderr line naming /simulation/dt, nothing written.  The
low-level ``certify.simulate.run.prepare`` keeps accepting N >= 2 (the benches).
"""

from __future__ import annotations

import json
import pickle
from fractions import Fraction
from pathlib import Path

import pytest

import certify
from certify.cli.main import main
from certify.errors import SpecError
from certify.laws.registry import Law
from certify.simulate.discretize import float_plant
from certify.simulate.from_plant import MIN_CELLS, file_cells, grid_cells
from certify.simulate.run import Scheme, prepare
from certify.spec.reader import read_plant
from certify.validate import ValidationOptions
from certify.validate.run import ValidationInputError, validate_plant

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"  # D = 1


def _doc(dt: str) -> dict:
    doc = json.loads(PAPER.read_text())
    doc["simulation"]["dt"] = dt
    return doc


def _file(tmp_path: Path, dt: str) -> str:
    p = tmp_path / "plant.json"
    p.write_text(json.dumps(_doc(dt)))
    return str(p)


def _refused(capsys: pytest.CaptureFixture[str], argv: list[str], out: Path | None) -> str:
    assert main(argv) == 2
    cap = capsys.readouterr()
    lines = cap.err.splitlines()
    assert len(lines) == 1, cap.err
    if out is not None:
        assert not out.exists()  # nothing written, not even the directory
    return lines[0]


@pytest.mark.parametrize("dt, N", [("1/3", 3), ("0.3", 3), ("0.5", 2), ("2", 2)])
def test_file_cells_refuses_fewer_than_four(dt: str, N: int) -> None:
    plant = read_plant(_doc(dt))
    with pytest.raises(SpecError) as info:
        file_cells(plant)
    e = info.value
    assert e.pointer == "/simulation/dt"
    assert e.value == json.dumps(dt)  # the value as written in the file
    assert f"N = round(D/dt) = {N} cells" in e.expected
    assert "at most D/3.5 = 0.285714" in e.expected


@pytest.mark.parametrize("dt, N", [("2/7", 4), ("0.25", 4), ("0.01", 100)])
def test_file_cells_accepts_four_and_more(dt: str, N: int) -> None:
    # 2/7 is the largest dt accepted: D / dt = 3.5 rounds (half to even) to 4
    assert file_cells(read_plant(_doc(dt))) == N == grid_cells(1.0, float(Fraction(dt)))
    assert N >= MIN_CELLS


def test_lax_friedrichs_keeps_its_coarse_grids() -> None:
    # N = round(D / (2 dt)) = 2 with dt = 1/4: first order and stable under its CFL condition
    assert file_cells(read_plant(_doc("0.25")), Scheme.LAX_FRIEDRICHS) == 2


@pytest.mark.parametrize("command", [
    ["simulate"], ["simulate", "--law", "unquantized"], ["validate"], ["report", "--simulate"],
    ["tune", "--empirical"],
    ["sweep", "--param", "Delta", "--from", "1e-9", "--to", "2e-9", "--steps", "2",
     "--empirical"]])
def test_cli_refuses_a_coarse_file_grid(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                        command: list[str]) -> None:
    f = _file(tmp_path, "1/3")
    out = tmp_path / "out"
    opt = ["--out", str(out / "tuned.json")] if command[0] == "tune" else ["--out", str(out)]
    line = _refused(capsys, [command[0], f, *command[1:], *opt], out)
    assert line.startswith(f'certify: {f}: /simulation/dt = "1/3": a time step of at most '
                           "D/3.5 = 0.285714 (N = round(D/dt) = 3 cells;"), line


def test_cli_refuses_an_explicit_coarse_n(capsys: pytest.CaptureFixture[str],
                                          tmp_path: Path) -> None:
    out = tmp_path / "out"
    line = _refused(capsys, ["simulate", str(PAPER), "--N", "3", "--out", str(out)], out)
    assert line.startswith("certify simulate: --N = 3: at least 4 cells"), line


def test_validate_refuses_a_coarse_dt_option(capsys: pytest.CaptureFixture[str],
                                             tmp_path: Path) -> None:
    out = tmp_path / "out"
    line = _refused(capsys, ["validate", str(PAPER), "--dt", "0.4", "--out", str(out)], out)
    assert line.startswith("certify validate: dt = 0.4: a time step of at most D/3.5"), line


def test_api_refuses_coarse_grids() -> None:
    with pytest.raises(SpecError) as info:
        certify.simulate(_doc("0.5"), law="unquantized", horizon=1.0)
    assert info.value.pointer == "/simulation/dt"
    with pytest.raises(ValueError, match="N = 3: at least 4 cells"):
        certify.simulate(str(PAPER), law="unquantized", horizon=1.0, N=3)
    with pytest.raises(SpecError):
        validate_plant(read_plant(_doc("1/3")))
    with pytest.raises(ValidationInputError, match="dt = 0.4: a time step of at most"):
        validate_plant(read_plant(str(PAPER)), options=ValidationOptions(dt=0.4))


def test_prepare_keeps_accepting_coarse_grids() -> None:
    # the benches measure N = 2, 3 of the second-order scheme through prepare / simulate
    fp = float_plant(read_plant(str(PAPER)))
    for N in (2, 3):
        pr = prepare([fp], Law.UNQUANTIZED, N=N, horizon=1.0)
        assert pr.N == N


def test_spec_error_survives_a_process_boundary() -> None:
    # certify sweep --workers runs the empirical search in worker processes
    e = SpecError("plant.json", "/simulation/dt", '"1/3"', "a time step of at most ...")
    back = pickle.loads(pickle.dumps(e))
    assert (back.source, back.pointer, back.value, back.expected, str(back)) == (
        e.source, e.pointer, e.value, e.expected, str(e))
