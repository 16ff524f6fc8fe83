"""Properties of the tuner: the float optimum never exceeds the rigorous upper bound, the
optimum is local (+-1 % perturbations gain at most the search tolerance), every box bound of the
branch-and-bound dominates the objective at the box's points, and exact texts round-trip."""

from __future__ import annotations

import math
from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

from certify.constants import exp_bound as eb
from certify.numeric.balls import workprec
from certify.numeric.exact import closed_loop
from certify.spec.plant import Plant
from certify.tuning import upper_bound as ub
from certify.tuning.optimize import SEARCH_TOL, estimate_optimum_at_sigma
from certify.tuning.plantdoc import plant_from_document
from certify.tuning.problem import Objective, Point, build_problem, estimate_objective
from certify.tuning.tune import number_json

small = st.fractions(min_value=-2, max_value=2, max_denominator=4)
#: float formulas against the rigorous bound: relative rounding of ~40 float operations plus
#: M_sigma rounded to the nearest double is far below 1e-9
FLOAT_SLACK = 1e-9


@st.composite
def plants(draw: st.DrawFn) -> Plant:
    """Controllable companion-form (A, B) with K placing chosen real poles (built, not
    filtered), a delay, a fine quantizer in either mode."""
    n = draw(st.integers(1, 2))
    poles = sorted({-draw(st.fractions(min_value=Fraction(1, 2), max_value=3,
                                       max_denominator=2)) for _ in range(n)})
    n = len(poles)
    coeffs = [Fraction(1)]
    for p in poles:
        coeffs = [a - p * b for a, b in zip([*coeffs, Fraction(0)], [Fraction(0), *coeffs],
                                            strict=True)]
    row = [draw(small) for _ in range(n)]
    if all(x == 0 for x in row) and n == 1:
        row = [Fraction(1)]
    A = [[Fraction(1) if j == i + 1 else Fraction(0) for j in range(n)] for i in range(n - 1)]
    A.append(row)
    K = [-coeffs[n - j] - row[j] for j in range(n)]
    doc = {
        "format": "certify/plant@1", "name": "generated",
        "A": [[str(x) for x in r] for r in A], "B": ["0"] * (n - 1) + ["1"],
        "K": [str(x) for x in K],
        "D": str(draw(st.fractions(min_value=Fraction(1, 10), max_value=1, max_denominator=10))),
        "quantizer": {"mode": draw(st.sampled_from(["state", "input"])), "type": "uniform",
                      "M": "2", "Delta": f"1e-{draw(st.integers(8, 14))}"},
        "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                   "nu": "auto", "mu0": 1, "tau": 1},
        "initial": {"X0": ["1"] * n, "u0": "0"},
    }
    return plant_from_document(doc, "generated.json")


def _sigma_and_m(plant: Plant, frac: float) -> tuple[Fraction, Fraction]:
    Acl = closed_loop(plant.A, plant.B, plant.K)
    decay = build_problem(plant).sigma_max
    sigma = Fraction(f"{decay * frac:.4g}")
    return sigma, eb.enclose_exp_sup(Acl, sigma).lower


@given(plants(), st.sampled_from(list(Objective)), st.sampled_from([0.3, 0.6, 0.9]))
def test_the_optimum_is_below_the_rigorous_bound_and_locally_optimal(
        plant: Plant, obj: Objective, frac: float) -> None:
    sigma, m = _sigma_and_m(plant, frac)
    problem = build_problem(plant)
    # the optimizer with the smallest M_sigma any valid design could use: the largest value
    opt = estimate_optimum_at_sigma(problem, obj, float(sigma), float(m))
    bound = ub.enclose_objective_bound(plant, problem, obj, sigma, rel_tol=0.05,
                                       known=opt.value, max_boxes=1000)
    assert bound.bound is not None
    assert opt.value <= float(bound.bound) * (1 + FLOAT_SLACK)
    # +-1 % on any tuned parameter gains at most the search tolerance
    p = opt.point
    for name in ("lam", "epsilon", "nu"):
        for f in (0.99, 1.01):
            kw = {"lam": p.lam, "sigma": p.sigma, "M_sigma": p.M_sigma, "epsilon": p.epsilon,
                  "nu": p.nu}
            kw[name] *= f
            v = estimate_objective(problem, obj, Point(**kw))
            assert v <= opt.value * (1 + SEARCH_TOL), (name, f, v, opt.value)


positive = st.floats(min_value=-5, max_value=7).map(lambda e: Fraction(f"{10 ** e:.3g}"))


@given(plants(), st.sampled_from(list(Objective)), st.lists(positive, min_size=6, max_size=6),
       st.floats(0, 1), st.floats(0, 1), st.floats(0, 1), st.floats(1, 1.5))
def test_a_box_bound_dominates_the_objective_inside_the_box(
        plant: Plant, obj: Objective, ends: list[Fraction], t1: float, t2: float, t3: float,
        m_factor: float) -> None:
    sigma, m = _sigma_and_m(plant, 0.6)
    la, lb = sorted(ends[0:2])
    ea, eb2 = sorted(ends[2:4])
    na, nb = sorted(ends[4:6])

    def inside(a: Fraction, b: Fraction, t: float) -> float:
        return math.exp(math.log(a) + t * (math.log(b) - math.log(a)))

    point = Point(inside(la, lb, t1), float(sigma), float(m) * m_factor, inside(ea, eb2, t2),
                  inside(na, nb, t3))
    v = estimate_objective(build_problem(plant), obj, point)
    with workprec(128):
        d = ub.box_data(plant, sigma, m)
        bound = ub.box_bound(d, obj, (la, lb), (ea, eb2), (na, nb))
    if bound is None:
        return  # an undecided box is split by the search, never trusted
    assert v <= float(bound) * (1 + FLOAT_SLACK) + 1e-300


@given(st.fractions(max_denominator=10**6).filter(lambda q: q != 0))
def test_number_json_round_trips(q: Fraction) -> None:
    assert Fraction(str(number_json(q))) == q
