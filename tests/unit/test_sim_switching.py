"""The switched law follows eqs. switching_parameter and first_time_t0 (Theorem 1), and the
fixed-mu law behaves as the paper's Figs. 3 and 4 describe."""

from __future__ import annotations

import math

import numpy as np

from certify.laws.quantizer import estimate_q
from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import simulate, summarize

A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
FP = FloatPlant(A=A, B=B, K=K, D=1.0, M=2.0, step=0.02, paper_floor=False, layer=0.0)
NORM_A = float(np.linalg.norm(A, 2))
CONST = SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0, norm_A=NORM_A, M3=30.0,
                           M=2.0, Delta=0.02, source="overrides")
RHS = CONST.M * CONST.Mbar - CONST.Delta
N = 20
X0 = np.array([[10.0, 0.0]])


def _run(tau: float, horizon: float, u0: float = 10.0):
    return simulate([FP], Law.SWITCHED_STATE, N=N, horizon=horizon, X0=X0,
                    u0_nodes=np.full((1, N + 1), u0), constants=[CONST], mu0=[1.0],
                    tau=[tau], event_rhs=[RHS], samples=100000, want_w=False)


def _q(v: np.ndarray) -> np.ndarray:
    return np.array([estimate_q(float(h), 2.0, 0.02, False, 0.0) for h in np.ravel(v)])


def test_zoom_out_values_and_first_event_time() -> None:
    tau = 0.1
    tr = _run(tau, 3.0)
    t0 = float(tr.t0[0])
    assert 0 < t0 < 3.0
    dt = tr.dt
    # before t0, U = 0: u(x, t) = u0(x + t) for x + t <= D, else 0; X is the exact open loop
    found = None
    for r, t in enumerate(tr.t):
        if t > t0 + 1e-12:
            break
        j = math.floor(t / tau + 1e-9) + 1
        mu = 2.0 * math.exp(2 * NORM_A * j * tau) * 1.0
        assert math.isclose(tr.mu[0, r], mu, rel_tol=1e-12)  # eq. switching_parameter
        x = np.arange(N + 1) * dt
        u = np.where(x + t <= 1.0 + 1e-12, 10.0, 0.0)
        lhs = np.linalg.norm(_q(tr.X[0, r] / mu)) + np.max(np.abs(_q(u / mu)))
        if found is None and lhs <= RHS:  # eq. first_time_t0 from quantized values only
            found = float(t)
    assert found is not None and math.isclose(found, t0, abs_tol=1e-12)
    # zoom-out switches at (j-1) tau
    sw = [s for s in tr.switch_times[0] if s <= t0 + 1e-12]
    assert np.allclose(sw, tau * np.arange(1, len(sw) + 1))


def test_zoom_in_omega_every_T() -> None:
    tr = _run(1.0, 9.0)
    assert float(tr.t0[0]) == 0.0  # tau = 1: mu(0) = 2 e^{2|A|} is large enough (paper: t0 = 0)
    mu_t0 = 2.0 * math.exp(2 * NORM_A)
    assert np.allclose(tr.switch_times[0], [2.0, 4.0, 6.0, 8.0])
    assert np.allclose(tr.switch_mu[0], mu_t0 * 0.63 ** np.arange(1, 5), rtol=1e-12)
    for r, t in enumerate(tr.t):
        i = max(1, math.ceil(t / 2.0 - 1e-9))
        assert math.isclose(tr.mu[0, r], mu_t0 * 0.63 ** (i - 1), rel_tol=1e-12)


def test_no_event_means_open_loop() -> None:
    tr = _run(1e-3, 0.2)  # mu grows too slowly to catch the state within 0.2 time units
    assert math.isnan(float(tr.t0[0]))
    assert np.all(tr.U[0, 1:] == 0.0)


def _fixed(mu: float):
    return simulate([FP], Law.FIXED, N=N, horizon=20.0, X0=X0,
                    u0_nodes=np.full((1, N + 1), 10.0), mu=mu, samples=400, want_w=False)


def test_fixed_small_mu_diverges() -> None:
    tr = _fixed(0.1)  # Fig. fixed_zoom_variable_small: the quantizer saturates
    assert tr.norm[0, -1] > 1e4 * tr.norm[0, 0]
    assert not summarize(tr).converged


def test_fixed_large_mu_bounded_not_converging() -> None:
    tr = _fixed(100.0)  # Fig. fixed_zoom_variable_large: bounded, limit cycle around 0
    s = summarize(tr)
    assert s.norm_max < 200.0
    assert not s.converged
    # quantization error Delta mu = 2 keeps the state away from 0 over the last quarter
    assert np.max(tr.norm[0, 300:]) > 1.0


def test_switched_converges() -> None:
    tr = _run(1.0, 20.0)
    s = summarize(tr)
    assert s.converged
    assert tr.norm[0, -1] < 0.02 * tr.norm[0, 0]
