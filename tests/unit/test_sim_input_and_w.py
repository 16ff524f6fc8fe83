"""Theorem 2's switched law (input quantization) and the backstepping variable w."""

from __future__ import annotations

import math

import numpy as np

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import simulate
from certify.spec.plant import QuantMode

A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
FP = FloatPlant(A=A, B=B, K=K, D=1.0, M=2.0, step=0.02, paper_floor=False, layer=0.0)
NORM_A = float(np.linalg.norm(A, 2))
N = 20


def test_input_event_is_first_grid_time_of_bound() -> None:
    c = SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0, norm_A=NORM_A, M3=30.0,
                           M=2.0, Delta=0.02, source="overrides")
    coeff = c.event_rhs(QuantMode.INPUT)
    assert math.isclose(coeff, 2.0 * 0.6 / 30.0)
    tr = simulate([FP], Law.SWITCHED_INPUT, N=N, horizon=4.0, X0=np.array([[1.0, 0.0]]),
                  u0_nodes=np.full((1, N + 1), 1.0), constants=[c], mu0=[1.0], tau=[0.2],
                  event_rhs=[coeff], samples=100000, want_w=False)
    t0 = float(tr.t0[0])
    assert 0 < t0 < 4.0
    # eq. bound_in_time_t0input on the unquantized norm, first grid time where it holds
    hold = tr.norm[0] <= coeff * tr.mu[0]
    first = int(np.argmax(hold))
    assert hold[first] and math.isclose(tr.t[first], t0, abs_tol=1e-12)
    after = tr.t > t0 + 1e-12
    # eq. control_quantizerinput: U = mu qbar(U_nom / mu) is a multiple of the step mu Delta
    U = tr.U[0, after]
    mu = tr.mu[0, after]
    assert np.allclose(U / (mu * 0.02), np.round(U / (mu * 0.02)), atol=1e-6)
    assert np.all(tr.U[0, (tr.t > 0) & ~after] == 0.0)


def test_w_vanishes_after_D_for_unquantized_law() -> None:
    # w(x, t) = U(t + x - D) - U_nom(t + x - D) = 0 once t >= D (eq.
    # backstepping_direct_transformation with U = U_nom); the scheme leaves O(dx^2)
    tr = simulate([FP], Law.UNQUANTIZED, N=40, horizon=3.0, X0=np.array([[1.0, 0.5]]),
                  u0_nodes=np.full((1, 41), 0.3), samples=30, want_w=True)
    late = tr.t >= 1.0 + 1e-9
    early = tr.t < 0.5
    assert np.max(tr.w_sup[0, late]) < 1e-2 * np.max(tr.w_sup[0, early])


def test_u0_expression_matches_samples() -> None:
    import json

    from certify.simulate.discretize import sample_u0
    from certify.spec.reader import parse_plant_bytes

    base = {"format": "certify/plant@1", "name": "t", "A": [[-1, 1], [0, 1]], "B": [0, 1],
            "K": [0, -3], "D": 1,
            "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1/50",
                          "floor": "standard"},
            "design": {"lambda": 12, "sigma": 1, "M_sigma": 2, "epsilon": "auto", "nu": "auto",
                       "mu0": 1, "tau": 1},
            "initial": {"X0": [1, 0], "u0": "10*cos(x) + x^2"},
            "simulation": {"horizon": 1, "dt": "0.01"}}
    plant = parse_plant_bytes(json.dumps(base).encode(), "t.json")
    x = np.linspace(0.0, 1.0, 11)
    assert np.allclose(sample_u0(plant, x), 10 * np.cos(x) + x**2, rtol=0, atol=1e-12)
