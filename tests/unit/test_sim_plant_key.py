"""The simulator's memo key of a plant reads its matrices back as float64 whatever their dtype."""

from __future__ import annotations

import numpy as np
import pytest

from certify.laws.registry import Law
from certify.simulate.discretize import (
    FloatPlant,
    cubic_for_key,
    exact_steps,
    plant_key,
    steps_for_key,
)
from certify.simulate.run import Scheme, simulate

A = np.array([[-1, 1], [0, 1]])
B = np.array([0, 1])
K = np.array([0, -3])


def _plant(dtype: type, D: float | int = 1.0) -> FloatPlant:
    return FloatPlant(A=A.astype(dtype), B=B.astype(dtype), K=K.astype(dtype), D=D, M=2.0,
                      step=0.02, paper_floor=False, layer=0.0)


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.float32])
def test_key_of_other_dtypes_equals_float64_key(dtype: type) -> None:
    # small integers are exact in every dtype here, so the keys must be byte-identical
    ref = _plant(np.float64)
    other = _plant(dtype, D=1)
    assert plant_key(other) == plant_key(ref)
    st = steps_for_key(plant_key(other), 10, None)
    want = exact_steps(ref, 10)
    assert np.array_equal(st.Phi, want.Phi) and np.array_equal(st.G, want.G)
    gam, kG = cubic_for_key(plant_key(other), 10)
    assert np.all(np.isfinite(gam)) and np.array_equal(kG, want.G @ ref.K)


def test_key_of_a_non_contiguous_view() -> None:
    big = np.zeros((4, 4))
    big[::2, ::2] = A
    view = FloatPlant(A=big[::2, ::2], B=B.astype(float), K=K.astype(float), D=1.0, M=2.0,
                      step=0.02, paper_floor=False, layer=0.0)
    assert plant_key(view) == plant_key(_plant(np.float64))


@pytest.mark.parametrize("scheme", [Scheme.CHARACTERISTICS, Scheme.CHARACTERISTICS4])
def test_integer_plant_simulates_as_the_float_plant(scheme: Scheme) -> None:
    # before the fix the int64 bytes were read as float64 (denormals): Phi was NaN
    runs = [simulate([fp], Law.UNQUANTIZED, N=10, horizon=2.0, X0=np.array([[1.0, 0.5]]),
                     u0_nodes=np.zeros((1, 11)), samples=5, want_w=False, scheme=scheme).X_end
            for fp in (_plant(np.int64, D=1), _plant(np.float64))]
    assert np.all(np.isfinite(runs[0]))
    assert np.array_equal(runs[0], runs[1])
