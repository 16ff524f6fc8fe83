"""certify tune on the paper's plant: certified, at least as good as every example, near the
rigorous upper bound, and a local optimum (+-1 % perturbations do not help)."""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import pytest

from certify.check import run_check
from certify.errors import SpecError
from certify.result import Verdict
from certify.spec.reader import read_plant
from certify.tuning.optimize import SEARCH_TOL
from certify.tuning.plantdoc import (
    get_pointer,
    plain_document,
    plant_from_document,
    set_pointer,
)
from certify.tuning.problem import (
    Objective,
    Point,
    build_problem,
    estimate_M_sigma,
    estimate_objective,
)
from certify.tuning.tune import TuneOptions, TuneOutcome, certified_value, number_json, tune_plant

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"


@pytest.fixture(scope="module", params=[Objective.RATE, Objective.COARSEST],
                ids=lambda o: o.value)
def tuned(request: pytest.FixtureRequest) -> TuneOutcome:
    return tune_plant(read_plant(str(PAPER)), TuneOptions(objective=request.param))


def _examples_same_plant(mode: str) -> list[Path]:
    out = []
    for f in sorted((ROOT / "examples").glob("*.json")):
        p = read_plant(str(f))
        if (p.A, p.B, p.K, p.D) == (read_plant(str(PAPER)).A, read_plant(str(PAPER)).B,
                                    read_plant(str(PAPER)).K, read_plant(str(PAPER)).D) \
                and p.quantizer.mode.value == mode:
            out.append(f)
    return out


def test_the_tuned_plant_file_is_certified_by_check(tuned: TuneOutcome) -> None:
    assert tuned.result.verdict is Verdict.CERTIFIED
    # the check is the proof: re-read the written document and check it from scratch
    again = run_check(plant_from_document(tuned.document, "tuned"))
    assert again.verdict is Verdict.CERTIFIED
    for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu"):
        v = tuned.document["design"][k]
        assert v != "auto" and len(str(v)) <= 14  # short exact rationals


def test_at_least_every_example_for_the_paper_plant(tuned: TuneOutcome) -> None:
    mine = certified_value(tuned.objective, tuned.result)
    assert mine is not None
    examples = _examples_same_plant("state")
    assert len(examples) >= 3  # as printed, Theorem 1 holds, small gain fails
    for f in examples:
        r = run_check(read_plant(str(f)))
        theirs = certified_value(tuned.objective, r)
        if theirs is not None:
            assert mine >= theirs, f.name
    if tuned.objective is Objective.COARSEST:
        # the threshold: at least that of every example's parameters, certified or not, as
        # long as they instantiate the theorem (paper_as_printed's M_sigma = 0.5 violates
        # eq. expABK, so its "threshold" 1.7e-6 is no threshold of the theorem: E-list)
        compared = 0
        for f in examples:
            r = run_check(read_plant(str(f)))
            thr = r.constants["threshold"]
            if thr.upper is not None and r.check("exp_bound").verdict.value == "true":
                assert mine >= thr.upper, f.name
                compared += 1
        assert compared >= 1  # small_gain_fails has no threshold (phi >= 1)


def test_within_ten_percent_of_the_rigorous_upper_bound(tuned: TuneOutcome) -> None:
    mine = certified_value(tuned.objective, tuned.result)
    b = tuned.bound
    assert mine is not None and b is not None and b.bound is not None
    assert mine <= b.bound  # rigorous against rigorous: the bound is an upper bound
    assert mine >= b.bound * Fraction(9, 10)
    assert b.converged


def test_perturbing_a_tuned_parameter_by_one_percent_does_not_help(tuned: TuneOutcome) -> None:
    d = tuned.plant.design
    problem = build_problem(tuned.plant)
    base = Point(float(d.lam), float(d.sigma), float(d.M_sigma), float(d.epsilon), float(d.nu))
    v0 = estimate_objective(problem, tuned.objective, base)
    assert v0 > 0
    for name in ("lam", "sigma", "epsilon", "nu"):
        for f in (0.99, 1.01):
            kw = {"lam": base.lam, "sigma": base.sigma, "M_sigma": base.M_sigma,
                  "epsilon": base.epsilon, "nu": base.nu}
            kw[name] *= f
            if name == "sigma":
                kw["M_sigma"] = estimate_M_sigma(problem, kw["sigma"])
            v = estimate_objective(problem, tuned.objective, Point(**kw))
            assert v <= v0 * (1 + SEARCH_TOL), (name, f, v, v0)


def test_coarsest_sets_the_step_below_the_certified_threshold(tuned: TuneOutcome) -> None:
    q = tuned.plant.quantizer
    if tuned.objective is Objective.RATE:  # the rate objective keeps the file's quantizer
        assert q == read_plant(str(PAPER)).quantizer
        return
    assert q.Delta > read_plant(str(PAPER)).quantizer.Delta * 100  # far coarser than 1e-9
    margin = tuned.result.check("delta_over_M")
    assert margin.verdict.value == "true"
    assert margin.margin_lower is not None and margin.margin_lower > 0


def test_plain_document_keeps_numbers_exact() -> None:
    doc = plain_document(read_plant(str(PAPER)).document)
    assert doc["D"] == 1 and doc["quantizer"]["Delta"] == "1e-9"
    assert get_pointer(doc, "/A/0/1") == 1
    new = set_pointer(doc, "/A/0/1", "3/7")
    assert get_pointer(new, "/A/0/1") == "3/7" and get_pointer(doc, "/A/0/1") == 1
    assert plant_from_document(new, "x").A[0][1] == Fraction(3, 7)
    for bad in ("D", "/nope", "/A/5/0", "/A/x"):
        with pytest.raises(SpecError):
            set_pointer(doc, bad, 1)


@pytest.mark.parametrize("q", ["226.7", "1e-5", "9.91e-7", "1/3", "5", "-2.5", "0.00125",
                               "1.29963874087", "120", "0.310723"])
def test_number_json_is_exact_and_short(q: str) -> None:
    text = number_json(Fraction(q))
    assert Fraction(str(text)) == Fraction(q)
    assert len(str(text)) <= max(len(q), 5)
    assert not math.isnan(float(Fraction(str(text))))
