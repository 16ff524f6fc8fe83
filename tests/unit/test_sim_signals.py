"""The optional recorded signals (``signals=``): |X|, ||u||_inf, sliding ||w||_inf, saturation."""

from __future__ import annotations

import numpy as np
import pytest

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import SAT_COLUMNS, Scheme, Signal, prepare, simulate
from certify.spec.plant import QuantMode

A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
FP = FloatPlant(A=A, B=B, K=K, D=1.0, M=2.0, step=0.02, paper_floor=False, layer=0.0)
C = SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0, norm_A=float(np.linalg.norm(A, 2)),
                       M3=30.26, M=2.0, Delta=0.02, source="overrides")
ALL = Signal.X_NORM | Signal.U_SUP | Signal.W_SUP | Signal.SATURATION
X0 = np.array([[10.0, 0.0]])


def _switched(N: int, signals: Signal, law: Law = Law.SWITCHED_STATE, want_w: bool = False,
              horizon: float = 6.0):
    mode = QuantMode.STATE if law is Law.SWITCHED_STATE else QuantMode.INPUT
    return simulate([FP], law, N=N, horizon=horizon, X0=X0, u0_nodes=np.full((1, N + 1), 10.0),
                    constants=[C], mu0=[1.0], tau=[1.0], event_rhs=[C.event_rhs(mode)],
                    samples=200, want_w=want_w, signals=signals)


def test_not_asked_for_is_none() -> None:
    tr = _switched(20, Signal(0))
    assert tr.x_norm is None and tr.u_sup is None and tr.w_inf is None
    assert tr.saturated is None


@pytest.mark.parametrize("law", [Law.SWITCHED_STATE, Law.SWITCHED_INPUT])
def test_signals_do_not_change_the_trajectory(law: Law) -> None:
    plain = _switched(40, Signal(0), law)
    full = _switched(40, ALL, law, want_w=True)
    # recording is read-only: bit-identical states, inputs, mu, event and switches
    for name in ("X", "U", "mu", "norm", "t0", "norm_max", "X_end", "u_end"):
        np.testing.assert_array_equal(getattr(plain, name), getattr(full, name), err_msg=name)
    assert plain.switch_times == full.switch_times


def test_norm_is_x_norm_plus_u_sup() -> None:
    tr = _switched(40, ALL)
    assert tr.x_norm is not None and tr.u_sup is not None
    np.testing.assert_allclose(tr.x_norm[0], np.linalg.norm(tr.X[0], axis=1), rtol=1e-15)
    np.testing.assert_array_equal(tr.x_norm[0] + tr.u_sup[0], tr.norm[0])  # the same sum
    # ||u(t)||_inf >= |u(D, t)| = |U(t)| (the window contains the newest input)
    assert np.all(tr.u_sup[0] >= np.abs(tr.U[0]))


@pytest.mark.parametrize(("scheme", "rate", "tol"), [
    (Scheme.CHARACTERISTICS, 3.0, 1e-3),  # second order: the gap falls ~4x per doubling
    (Scheme.CHARACTERISTICS4, 1.8, 3e-2),  # first order here: see the docstring
])
def test_sliding_w_matches_the_direct_one(scheme: Scheme, rate: float, tol: float) -> None:
    """w is transported (eq. backstepping_direct_transformation maps the plant to w_t = w_x):
    the sliding update enters w(D, t) once and lets it travel; the direct one recomputes it
    from the buffer.  Both are trapezoid rules over a trajectory of the scheme: with the
    second-order scheme they differ by O(dx^2) (measured 6.6e-4 of ||w|| at N = 40, 1.6e-4 at
    N = 80); the fourth-order scheme's state follows its cubic input, not the trapezoid's, and
    these data are incompatible (u0(D) != U(0+): a jump in the window), so there the two agree
    to first order only (measured 1.6e-2, 8.3e-3).  Tolerances: about 1.5x the measured gap."""
    X0u = np.array([[1.0, 0.5]])
    gaps = []
    for N in (40, 80):
        tr = simulate([FP], Law.UNQUANTIZED, N=N, horizon=3.0, X0=X0u,
                      u0_nodes=np.full((1, N + 1), 0.3), samples=60, want_w=True,
                      signals=Signal.W_SUP, scheme=scheme)
        assert tr.w_inf is not None
        gaps.append(float(np.max(np.abs(tr.w_inf[0] - tr.w_sup[0]))) / float(np.max(tr.w_sup)))
    assert gaps[0] < tol
    assert gaps[1] < gaps[0] / rate


def test_sliding_w_quantized_law_close_to_direct() -> None:
    tr = _switched(100, Signal.W_SUP, want_w=True)
    assert tr.w_inf is not None
    # measured 6.2e-5 of ||w|| at N = 100 (1.6e-5 at N = 200); a quantized input jumps, where
    # the trapezoid is only first order, so the bound leaves a factor ~15 for such cells
    rel = np.max(np.abs(tr.w_inf[0] - tr.w_sup[0])) / np.max(tr.w_sup[0])
    assert rel < 1e-3


def test_saturation_flags_fixed_mu() -> None:
    N = 40
    small = simulate([FP], Law.FIXED, N=N, horizon=2.0, X0=X0, u0_nodes=np.full((1, N + 1), 10.0),
                     mu=0.1, samples=50, want_w=False, signals=Signal.SATURATION)
    large = simulate([FP], Law.FIXED, N=N, horizon=2.0, X0=X0, u0_nodes=np.full((1, N + 1), 10.0),
                     mu=100.0, samples=50, want_w=False, signals=Signal.SATURATION)
    assert small.saturated is not None and large.saturated is not None
    assert small.saturated.shape == (1, small.t.shape[0], len(SAT_COLUMNS))
    assert small.saturated.dtype == np.bool_
    # mu = 0.1: range M mu = 0.2 < |X0| = 10 = u0: q1 and q2 saturate at t = 0 (Fig. 3)
    assert small.saturated[0, 0, 0] and small.saturated[0, 0, 1]
    # mu = 100: range 200, never reached (Fig. 4); qbar is not this law's
    assert not large.saturated[0, :, :2].any()
    assert not small.saturated[0, :, 2].any() and not large.saturated[0, :, 2].any()
    # the flag is |h| > M on the sample's own values (checked where X alone decides)
    x_out = np.any(np.abs(large.X[0] / 100.0) > 2.0, axis=1)
    assert not x_out.any()


def test_saturation_input_quantizer() -> None:
    tr = _switched(40, Signal.SATURATION, Law.SWITCHED_INPUT)
    assert tr.saturated is not None
    assert not tr.saturated[0, :, :2].any()  # Theorem 2 does not quantize the measurements
    t0 = float(tr.t0[0])
    assert not tr.saturated[0, tr.t <= t0, 2].any()  # qbar is not applied before t0


def test_unquantized_never_saturates_and_prepared_reuse() -> None:
    N = 20
    pr = prepare([FP], Law.UNQUANTIZED, N=N, horizon=1.0, samples=10, want_w=False,
                 signals=ALL)
    assert prepare([FP], Law.UNQUANTIZED, N=N, horizon=1.0, samples=10, want_w=False,
                   signals=ALL) is pr  # memoised: the set-up is paid once
    a = pr.run(X0, np.full((1, N + 1), 1.0))
    b = pr.run(X0, np.full((1, N + 1), 1.0))
    assert a.saturated is not None and not a.saturated.any()
    np.testing.assert_array_equal(a.X, b.X)
    assert a.X is not b.X  # fresh outputs per run


def test_lax_friedrichs_w_inf_from_the_buffer() -> None:
    N = 20
    tr = simulate([FP], Law.UNQUANTIZED, N=N, horizon=2.0, X0=np.array([[1.0, 0.5]]),
                  u0_nodes=np.full((1, N + 1), 0.3), scheme=Scheme.LAX_FRIEDRICHS, dt=0.025,
                  samples=20, want_w=True, signals=Signal.W_SUP)
    assert tr.w_inf is not None and np.all(np.isfinite(tr.w_inf))
    assert np.all(np.isnan(tr.w_sup))  # want_w has never applied to this scheme
    # w vanishes (to the scheme's first-order error) once the nominal law has acted for D
    assert np.max(tr.w_inf[0, tr.t >= 1.5]) < 0.2 * np.max(tr.w_inf[0, tr.t < 0.5])


def test_fast_trajectories_equal_the_dataclass_ones() -> None:
    import dataclasses

    tr = _switched(20, ALL)
    again = dataclasses.replace(tr)  # through the dataclass's own __init__
    for f in dataclasses.fields(tr):
        assert getattr(again, f.name) is getattr(tr, f.name), f.name
    with pytest.raises(dataclasses.FrozenInstanceError):
        tr.dt = 1.0  # type: ignore[misc]
