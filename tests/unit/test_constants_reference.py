"""Every constant's ball contains the independent 200-digit mpmath value, and is narrow.

Acceptance: relative width below 1e-30 at 128 bits, for the examples and for
hypothesis-generated plants with n = 1..6.
"""

from __future__ import annotations

import glob
from fractions import Fraction

import pytest
from flint import ctx
from hypothesis import given, settings
from hypothesis import strategies as st
from mpmath import mp

from certify.constants.enclose import ExactDesign, enclose_all
from certify.numeric.balls import lower_q, upper_q
from certify.quantizers.pair import pair_constants
from certify.spec.plant import QuantMode
from certify.spec.reader import read_plant
from tests.reference.mp_constants import DPS, mpq, reference
from tests.reference.profile import examples

#: 128-bit balls have relative radius ~2^-120 after a few dozen operations; the acceptance
#: criterion is 1e-30 (about 2^-100), which leaves 20 bits for error growth.
REL_WIDTH = mp.mpf("1e-30")


def _check(plant, design: ExactDesign) -> int:
    pair = pair_constants(plant.quantizer, plant.n)
    with ctx.workprec(128):
        balls = enclose_all(plant, design, pair, 128)
    with mp.workdps(DPS):
        n = plant.n
        if plant.quantizer.mode is QuantMode.STATE:
            dp = mpq(plant.quantizer.Delta / 2) * (mp.sqrt(n) + 1)
        else:
            dp = mpq(plant.quantizer.Delta / 2)
        x0 = mp.sqrt(sum(mpq(x) ** 2 for x in plant.initial.X0))
        u0 = plant.initial.u0
        sup_u = abs(mpq(u0.value)) if hasattr(u0, "value") else max(abs(mpq(v)) for v in u0.u)
        ref = reference(plant.A, plant.B, plant.K, plant.D, plant.theorem, design.lam,
                        design.sigma, design.M_sigma, design.epsilon, design.nu, design.mu0,
                        design.tau, plant.quantizer.M, dp, x0 + sup_u)
        compared = 0
        for name, value in ref.items():
            b = balls[name]
            if not b.is_finite() or not mp.isfinite(value):
                continue
            lo, hi = mpq(lower_q(b)), mpq(upper_q(b))
            # exact dyadic endpoints rounded to DPS digits: 1e-200 relative, far below the width
            assert lo - abs(lo) * mp.mpf("1e-190") <= value <= hi + abs(hi) * mp.mpf("1e-190"), (
                name, value, b)
            if value != 0:
                assert (hi - lo) / abs(value) < REL_WIDTH, (name, b)
            compared += 1
    return compared


EXAMPLES = sorted(glob.glob("examples/*.json"))


@pytest.mark.parametrize("path", EXAMPLES)
def test_examples_contain_reference(path: str) -> None:
    plant = read_plant(path)
    d = plant.design
    def pick(v, default):
        return default if v == "auto" else v
    design = ExactDesign(pick(d.lam, Fraction(12)), pick(d.sigma, Fraction(1, 2)),
                         pick(d.M_sigma, Fraction(3, 2)), pick(d.epsilon, Fraction(1, 10)),
                         pick(d.nu, Fraction(1, 10)), d.mu0, pick(d.tau, Fraction(1)))
    assert _check(plant, design) >= 20


small = st.fractions(min_value=-3, max_value=3, max_denominator=7)
pos = st.fractions(min_value=Fraction(1, 9), max_value=5, max_denominator=9)


@st.composite
def plants(draw):
    import json

    from certify.spec.reader import parse_plant_bytes

    n = draw(st.integers(1, 6))
    A = [[str(draw(small)) for _ in range(n)] for _ in range(n)]
    A[0][0] = str(draw(st.fractions(min_value=Fraction(1, 5), max_value=2, max_denominator=5)))
    B = [str(draw(small)) for _ in range(n)]
    B[-1] = "1"
    K = [str(draw(small)) for _ in range(n)]
    K[-1] = str(draw(st.sampled_from([Fraction(-3), Fraction(-1, 2), Fraction(2)])))  # K != 0
    mode = draw(st.sampled_from(["state", "input"]))
    doc = {
        "format": "certify/plant@1", "A": A, "B": B, "K": K, "D": str(draw(pos)),
        "quantizer": {"mode": mode, "type": "uniform", "M": "2", "Delta": "1/1000"},
        "design": {"lambda": str(draw(pos) * 20), "sigma": str(draw(pos)),
                   "M_sigma": str(1 + draw(pos)), "epsilon": str(draw(pos) / 10),
                   "nu": str(draw(pos) / 10), "mu0": str(draw(pos)), "tau": str(draw(pos))},
        "initial": {"X0": [str(draw(small)) for _ in range(n)], "u0": str(draw(small))},
    }
    plant = parse_plant_bytes(json.dumps(doc).encode(), "generated.json")
    d = plant.design
    return plant, ExactDesign(d.lam, d.sigma, d.M_sigma, d.epsilon, d.nu, d.mu0, d.tau)


@settings(max_examples=examples(15))
@given(plants())
def test_generated_plants_contain_reference(case) -> None:
    plant, design = case
    assert _check(plant, design) >= 10
