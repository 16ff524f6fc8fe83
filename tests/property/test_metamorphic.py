"""Metamorphic properties of check and validate.

1. An orthogonal change of state coordinates x' = Q x (A -> Q A Q^T, B -> Q B, K -> K Q^T,
   X0 -> Q X0; exact rational Q: Cayley transform of a rational skew matrix times a signed
   permutation) leaves every constant and every verdict of ``certify check`` unchanged:
   Euclidean and induced norms are invariant, and certify's Delta_P is a worst case over all
   vectors that depends only on n and the step.  Two rigorous enclosures of the same number
   must intersect; the verdicts must be equal.
2. The *simulated* quantizer is componentwise, so only a signed permutation carries a
   trajectory to a trajectory.  In floats the permuted plant's step matrices differ by a few
   ulp (sums in another order); the unquantized law then agrees to rounding, but the
   quantized closed loop is discontinuous: once a state lands on the other side of a rounding
   threshold (observed: relative differences from 1e-15 up to 1e-1 after such a flip) the
   runs are two different, equally legitimate trajectories (the flip is a measurement error
   within Delta_P mu, which P1 and the theorem cover).  So: every claim keeps its status; the
   ratios are compared only when no flip happened (every norm sample within 1e-9).
3. Scaling X0, u0 and mu0 by c > 0 scales the whole switched closed loop by c (the uniform
   quantizer is homogeneous: (c mu) q(c x / (c mu)) = c mu q(x / mu)).  With c = 2^k the float
   simulation is scaled *exactly*: multiplying by a power of two is exact in IEEE arithmetic
   (no overflow or underflow here), so every product, sum and quotient of the kernel, and every
   comparison of the events, sees bit-for-bit scaled operands.  Tolerance 0.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from certify.campaign.cases import MAX_STEPS, with_sim
from certify.check import run_check
from certify.strategies import (
    DrawSource,
    certified_plants,
    orthogonal_matrix,
    plant_from_doc,
    scale_initial,
    signed_permutation_matrix,
    transform_doc,
)
from certify.validate import ValidationOptions, validate_plant

# n <= 4 (the campaign's default profile): run_check with its certified M_sigma costs
# ~0.1-0.8 s CPU per plant there (bench/exp_bound.py)
PLANTS = certified_plants(n_max=4, D_max=Fraction(1))
#: relative tolerance under a signed permutation without a rounding flip.  The permuted plant's
#: step matrices (expm, quadrature) are computed with sums in another order: differences of a
#: few ulp per step, amplified at most by the closed loop's transient over <= 4000 steps
#: (observed <= 2e-13 for the unquantized law, 8 seeds; 1e-9 leaves a 5000x margin).
RTOL_PERMUTED = 1e-9
W_CLAIMS = frozenset({"lemma2_interval", "bound_i2", "equivalence"})


def _intersect(a, b) -> bool:
    return a.lower <= b.upper and b.lower <= a.upper


@given(PLANTS, st.data())
def test_orthogonal_coordinates_leave_constants_and_verdicts_unchanged(c, data) -> None:
    n = len(c.doc["A"])
    Q = orthogonal_matrix(DrawSource(data.draw), n)
    r1 = run_check(plant_from_doc(c.doc))
    r2 = run_check(plant_from_doc(transform_doc(c.doc, Q)))
    assert r1.verdict is r2.verdict
    assert [(k.id, k.verdict) for k in r1.checks] == [(k.id, k.verdict) for k in r2.checks]
    assert r1.constants.keys() == r2.constants.keys()
    for name, e1 in r1.constants.items():
        e2 = r2.constants[name]
        assert e1.meaningful == e2.meaningful, name
        if e1.meaningful:
            assert _intersect(e1, e2), (name, e1, e2)


@given(PLANTS, st.data())
def test_signed_permutation_carries_trajectories_and_claims(c, data) -> None:
    from certify.laws.registry import Law
    from certify.simulate.from_plant import simulate_plant

    n = len(c.doc["A"])
    P = signed_permutation_matrix(DrawSource(data.draw), n)
    reports, unquantized = [], []
    for d in (with_sim(c.doc), with_sim(transform_doc(c.doc, P))):
        plant = plant_from_doc(d)
        reports.append(validate_plant(plant, run_check(plant),
                                      ValidationOptions(max_steps=MAX_STEPS)))
        unquantized.append(simulate_plant(plant, Law.UNQUANTIZED, horizon=5.0).norm[0])
    ua, ub = unquantized
    assert np.allclose(ub, ua, rtol=RTOL_PERMUTED, atol=RTOL_PERMUTED * float(np.max(ua)))
    a, b = reports
    for ca, cb in zip(a.claims, b.claims, strict=True):
        assert ca.id == cb.id and ca.status is cb.status, (ca, cb)
    ta, tb = a.trajectory, b.trajectory
    assert (ta is None) == (tb is None)
    if ta is None:
        return
    if np.allclose(tb.norm[0], ta.norm[0], rtol=RTOL_PERMUTED, atol=0.0):  # pointwise
        # no rounding flip: the same trajectory, so the same tightness of every claim that
        # reads (X, u).  Not of those that read w (lemma2_interval, bound_i2, equivalence):
        # w(D, t) = U(t) - K P(t) is the quantization error itself, discontinuous in X, so one
        # ulp can move it by a whole cell without moving the trajectory (observed: 1e-2).
        # 1e-6: the rounding differences above, relative, with a 1000x margin.
        for ca, cb in zip(a.claims, b.claims, strict=True):
            if ca.id in W_CLAIMS or ca.max_ratio is None or cb.max_ratio is None:
                continue
            assert abs(cb.max_ratio - ca.max_ratio) <= 1e-6 * abs(ca.max_ratio), (ca, cb)


@given(PLANTS, st.integers(-30, 30))
def test_scaling_initial_data_and_mu0_by_a_power_of_two_scales_exactly(c, k) -> None:
    cfac = Fraction(2) ** k
    out = []
    for d in (with_sim(c.doc), with_sim(scale_initial(c.doc, cfac))):
        plant = plant_from_doc(d)
        out.append(validate_plant(plant, run_check(plant),
                                  ValidationOptions(max_steps=MAX_STEPS, error_estimate=False)))
    a, b = out
    ta, tb = a.trajectory, b.trajectory
    assert (ta is None) == (tb is None)
    if ta is None:
        return
    f = float(cfac)
    assert np.array_equal(tb.norm * 1.0, ta.norm * f)  # tolerance 0: see the module docstring
    assert np.array_equal(tb.X, ta.X * f)
    assert np.array_equal(tb.mu, ta.mu * f)
    assert np.array_equal(np.nan_to_num(tb.t0, nan=-1), np.nan_to_num(ta.t0, nan=-1))
    assert tb.switch_times == ta.switch_times
