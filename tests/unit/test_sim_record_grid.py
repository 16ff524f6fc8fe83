"""The recorded samples: at most ``samples`` + 1 of them, the first and the last grid time
included, whatever the divisors of the step count (a prime step count used to record its two
end points only, and ``summarize`` then said "not converged")."""

from __future__ import annotations

import numpy as np
import pytest

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import Scheme, prepare, simulate, summarize

A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
FP = FloatPlant(A=A, B=B, K=K, D=1.0, M=2.0, step=0.02, paper_floor=False, layer=0.0)
CONST = SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0,
                           norm_A=float(np.linalg.norm(A, 2)), M3=30.0, M=2.0, Delta=0.02,
                           source="overrides")
N = 100  # dt = 0.01


def _run(horizon: float, samples: int, scheme: Scheme = Scheme.CHARACTERISTICS,
         law: Law = Law.SWITCHED_STATE):
    return simulate([FP], law, N=N, horizon=horizon, X0=np.array([[10.0, 0.0]]),
                    u0_nodes=np.full((1, N + 1), 10.0), constants=[CONST], mu0=[1.0],
                    tau=[1.0], event_rhs=[CONST.M * CONST.Mbar - CONST.Delta],
                    samples=samples, want_w=False, scheme=scheme,
                    dt=0.01 if scheme is Scheme.LAX_FRIEDRICHS else None)


@pytest.mark.parametrize("samples", [100, 2000])
def test_prime_step_count_converges_like_its_neighbour(samples: int) -> None:
    prime = _run(20.11, samples)  # 2011 steps: a prime
    assert prime.steps == 2011
    near = _run(20.10, samples)  # 2010 steps
    assert prime.t.shape[0] > samples // 2  # not just the two end points
    assert summarize(prime).converged and summarize(near).converged
    assert prime.t[-1] == pytest.approx(prime.horizon, abs=1e-12)
    assert prime.norm[0, -1] == pytest.approx(
        float(np.linalg.norm(prime.X_end[0]) + np.max(np.abs(prime.u_end[0]))), rel=1e-12)


def test_grid_is_the_steps_r_steps_over_n_rec_and_agrees_with_a_full_recording() -> None:
    full = _run(20.11, 5000)  # every step
    assert full.t.shape[0] == 2012
    for samples in (7, 100, 1000):
        tr = _run(20.11, samples)
        R = tr.t.shape[0]
        assert samples >= R - 1
        idx = (np.arange(R) * 2011) // (R - 1)
        assert np.all(np.diff(idx) >= 1) and idx[-1] == 2011
        gaps = np.diff(idx)
        assert gaps.max() - gaps.min() <= 1
        # every recorded sample is the full recording's at that step (bit for bit)
        np.testing.assert_array_equal(tr.t, full.t[idx])
        np.testing.assert_array_equal(tr.X, full.X[:, idx])
        np.testing.assert_array_equal(tr.norm, full.norm[:, idx])
        np.testing.assert_array_equal(tr.mu, full.mu[:, idx])


@pytest.mark.parametrize("scheme,law", [(Scheme.CHARACTERISTICS4, Law.UNQUANTIZED),
                                        (Scheme.LAX_FRIEDRICHS, Law.SWITCHED_STATE)])
def test_other_schemes_record_the_same_grid(scheme: Scheme, law: Law) -> None:
    full = _run(20.11, 5000, scheme, law)
    tr = _run(20.11, 100, scheme, law)
    R = tr.t.shape[0]
    idx = (np.arange(R) * full.steps) // (R - 1)
    assert R > 50 and idx[-1] == full.steps
    np.testing.assert_array_equal(tr.X, full.X[:, idx])
    np.testing.assert_array_equal(tr.U, full.U[:, idx])


def test_divisible_step_count_keeps_the_uniform_grid() -> None:
    pr = prepare([FP], Law.UNQUANTIZED, N=N, horizon=20.0, samples=100, want_w=False)
    assert pr.steps == 2000 and pr.rec_every == 20 and pr.samples_recorded == 101
    np.testing.assert_array_equal(pr.t, np.arange(101) * (20 * 0.01))
    # 1200 steps, 31 samples: spacing 39 does not divide, 40 does: the uniform grid of 40
    odd = prepare([FP], Law.UNQUANTIZED, N=N, horizon=12.0, samples=31, want_w=False)
    assert odd.steps == 1200 and odd.rec_every == 40 and odd.samples_recorded == 31
    np.testing.assert_array_equal(odd.t, np.arange(31) * (40 * 0.01))
    zero = prepare([FP], Law.UNQUANTIZED, N=N, horizon=0.0, samples=100, want_w=False)
    assert zero.steps == 0 and zero.samples_recorded == 1
