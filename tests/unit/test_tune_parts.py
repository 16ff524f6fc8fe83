"""The parts of certify tune / sweep: the box bound's decisions, pole placement, the empirical
bisection, sweep values and outputs."""

from __future__ import annotations

import csv
import io
import struct
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from certify.errors import SpecError
from certify.numeric.balls import workprec
from certify.spec.reader import read_plant
from certify.tuning import upper_bound as ub
from certify.tuning.empirical import EmpiricalOptions, estimate_empirical_threshold
from certify.tuning.gains import candidate_gains
from certify.tuning.plantdoc import plain_document, plant_from_document
from certify.tuning.problem import Objective
from certify.tuning.sweep import COLUMNS, SweepOptions, resolve_pointer, sweep_rows, sweep_values
from certify.tuning.sweep_output import csv_text, figure_png
from certify.tuning.tune import TuneOptions, tune_plant

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "examples" / "paper_theorem1_holds.json")
F = Fraction


def test_box_bound_is_zero_where_phi_ge_1_and_positive_near_the_optimum() -> None:
    plant = read_plant(PAPER)
    with workprec(128):
        d = ub.box_data(plant, F(1), F(14142, 10000))
        # lambda <= 1: phi >= e^D / 2 > 1 on the whole box, nothing certifiable
        assert ub.box_bound(d, Objective.RATE, (F(0), F(1)), (F(0), F(1)), (F(0), F(1))) == 0
        assert ub.box_bound(d, Objective.COARSEST, (F(0), F(1)), (F(0), F(1)),
                            (F(0), F(1))) == 0
        near = ub.box_bound(d, Objective.RATE, (F(200), F(260)), (F(1), F(11, 10)),
                            (F(9, 10), F(1)))
        assert near is not None and F(1, 5) < near < F(1, 2)
        # eps = 0 exactly: delta1 = 0, so no rate (the limit point adds nothing)
        zero = ub.box_bound(d, Objective.RATE, (F(200), F(260)), (F(0), F(0)), (F(1), F(1)))
        assert zero == 0


def test_the_bound_is_zero_when_K_is_zero() -> None:
    doc = plain_document(read_plant(PAPER).document)
    plant = plant_from_document(dict(doc, K=[0, 0]), "k0")
    from certify.tuning.problem import build_problem

    b = ub.enclose_objective_bound(plant, build_problem(plant), Objective.RATE, F(1))
    assert b.bound == 0


def test_pole_placement_candidates_place_the_spectra() -> None:
    plant = read_plant(PAPER)
    Ks = candidate_gains(plant)
    assert len(Ks) >= 20
    A = np.array([[float(x) for x in r] for r in plant.A])
    B = np.array([float(x) for x in plant.B])
    for K in Ks:
        eig = np.linalg.eigvals(A + np.outer(B, [float(k) for k in K]))
        assert np.max(eig.real) < 0  # Hurwitz after rounding K to 4 digits
    not_ctrb = read_plant(str(ROOT / "examples" / "not_stabilizable.json"))
    assert candidate_gains(not_ctrb) == []


def test_empirical_threshold_brackets_a_coarser_step_than_certified() -> None:
    out = tune_plant(read_plant(PAPER), TuneOptions(bound=False))
    e = estimate_empirical_threshold(out.plant, out.result, EmpiricalOptions(n_random=6))
    assert e.certified_converges  # the theorem's claim, seen in simulation
    assert e.failed is not None and e.converged < e.failed <= e.converged * 1.05
    assert e.ratio > 1  # the sufficient conditions are conservative
    assert e.ratio == pytest.approx(e.converged / e.certified)
    assert "resolution" in e.summary and "dt = 0.01" in e.summary


def test_sweep_values_are_exact_and_hit_the_ends() -> None:
    o = SweepOptions("/D", F(1, 10), F(3), 30, log=True)
    v = sweep_values(o)
    assert len(v) == 30 and v[0] == F(1, 10) and v[-1] == 3
    assert all(a < b for a, b in zip(v, v[1:], strict=False))
    assert sweep_values(SweepOptions("/D", F(1), F(2), 3)) == [F(1), F(3, 2), F(2)]
    with pytest.raises(SpecError):
        sweep_values(SweepOptions("/D", F(-1), F(2), 3, log=True))
    doc = plain_document(read_plant(PAPER).document)
    assert resolve_pointer(doc, "Delta") == "/quantizer/Delta"
    assert resolve_pointer(doc, "/A/0/1") == "/A/0/1"
    for bad in ("/A", "/quantizer", "/nope", "x"):
        with pytest.raises(SpecError):
            resolve_pointer(doc, bad)


def test_sweep_over_D_shows_the_threshold_shrinking() -> None:
    doc = plain_document(read_plant(PAPER).document)
    rows = sweep_rows(doc, "paper", SweepOptions("D", F(1, 2), F(1), 2))
    assert [r["value"] for r in rows] == ["0.5", "1"]
    assert all(r["verdict"] == "certified" for r in rows)
    thr = [F(r["coarsest_threshold"]) for r in rows]
    lam = [F(r["lambda"]) for r in rows]
    assert thr[1] < thr[0] and lam[1] > lam[0]  # longer delay: larger lambda, finer quantizer
    text = csv_text(rows)
    back = list(csv.DictReader(io.StringIO(text)))
    assert list(back[0]) == list(COLUMNS) and back == rows
    png = figure_png("/D", rows, True, "test")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    i = png.index(b"pHYs")  # pixels per metre: 200 dpi = 7874 px/m
    ppm = struct.unpack(">I", png[i + 4:i + 8])[0]
    assert ppm >= 7870
