"""The float Lyapunov candidate above the Kronecker size: the sign-function iteration agrees
with scipy's Bartels-Stewart solver, and a non-Hurwitz matrix falls back to scipy."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from certify.numeric import float_lyap
from tests.reference.chain import as_float, chain_A


def test_sign_function_matches_bartels_stewart() -> None:
    rng = np.random.default_rng(5)
    for a in (as_float(chain_A(32)), rng.normal(size=(24, 24)) - 8 * np.eye(24)):
        q = -np.eye(len(a))
        x = float_lyap.estimate_lyapunov(a, q)
        y = scipy.linalg.solve_continuous_lyapunov(a, q)
        # both are float solutions of a well-conditioned system (cond(y) < 1e3): 1e-10
        # relative is far above their rounding and far below any difference of method
        assert np.abs(x - y).max() <= 1e-10 * np.abs(y).max()


def test_non_hurwitz_input_falls_back() -> None:
    rng = np.random.default_rng(6)
    a = rng.normal(size=(20, 20)) + 2 * np.eye(20)  # eigenvalues on both sides of the axis
    assert float_lyap._by_sign_function(a, -np.eye(20)) is None
    x = float_lyap.estimate_lyapunov(a, -np.eye(20))
    assert np.linalg.norm(a @ x + x @ a.T + np.eye(20)) <= 1e-8 * np.linalg.norm(x)
