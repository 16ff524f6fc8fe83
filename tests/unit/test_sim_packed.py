"""The packed call (certify.simulate.packed): one layout on both sides, lazy results that are
Trajectories in every respect, and the identity-keyed memo of simulate() never stale."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest
from numba import njit

from certify.laws.registry import Law
from certify.simulate.discretize import FloatPlant
from certify.simulate.packed import NO_PLANTS, unpack
from certify.simulate.run import Scheme, Signal, Trajectories, prepare, simulate
from certify.simulate.trajectories import PackedTrajectories, packed_trajectories

A = np.array([[-1.0, 1.0], [0.0, -0.5]])
FP = FloatPlant(A=A, B=np.array([0.0, 1.0]), K=np.array([0.0, -3.0]), D=1.0, M=2.0,
                step=0.02, paper_floor=False, layer=0.0)
FP2 = FloatPlant(A=2 * A, B=FP.B, K=FP.K, D=1.0, M=2.0, step=0.02, paper_floor=True,
                 layer=0.005)
ALL = Signal.X_NORM | Signal.U_SUP | Signal.W_SUP | Signal.SATURATION


@njit(cache=False)
def _mats_copies(cst, X0, U0, out, rows):  # type: ignore[no-untyped-def]
    _, m, _, _, _ = unpack(cst, X0, U0, NO_PLANTS, 1, out, rows)
    return (m.Phi.copy(), m.Gam0.copy(), m.Gam1.copy(), m.E.copy(), m.G.copy(), m.B.copy(),
            m.K.copy(), m.KeAD.copy(), m.Gam4.copy(), m.kG.copy(), m.short.copy(),
            m.qpar.copy(), m.zpar.copy())


@njit(cache=False)
def _mark_outputs(cst, X0, U0, out, rows):  # type: ignore[no-untyped-def]
    """Field j of the outputs (as the kernels see them) set to j + 1."""
    _, _, _, r, _ = unpack(cst, X0, U0, NO_PLANTS, 1, out, rows)
    r.X[:] = 1.0
    r.U[:] = 2.0
    r.mu[:] = 3.0
    r.norm[:] = 4.0
    r.w_sup[:] = 5.0
    r.x_norm[:] = 6.0
    r.u_sup[:] = 7.0
    r.w_inf[:] = 8.0
    r.sat[:] = 1
    r.t0[:] = 10.0
    r.norm_max[:] = 11.0
    r.sw_t[:] = 12.0
    r.sw_mu[:] = 13.0
    r.sw_n[:] = 2
    r.X_end[:] = 15.0
    r.u_end[:] = 16.0


@pytest.mark.parametrize("scheme", list(Scheme))
def test_the_kernels_see_the_prepared_matrices(scheme: Scheme) -> None:
    law = Law.UNQUANTIZED if scheme is Scheme.CHARACTERISTICS4 else Law.FIXED
    pr = prepare([FP, FP2], law, N=7, horizon=1.0, mu=1.0, scheme=scheme,
                 dt=0.1 if scheme is Scheme.LAX_FRIEDRICHS else None)
    X0, U0 = np.ones((2, 2)), np.ones((2, 8))
    got = _mats_copies(pr.cst, X0, U0, np.empty(pr.out_size(2)),
                       (0, 2, pr.samples_recorded, pr.maxsw))
    for name, a, b in zip(pr.mats._fields, got, pr.mats, strict=True):
        assert a.shape == b.shape, name
        np.testing.assert_array_equal(a, b, err_msg=name)


@pytest.mark.parametrize("signals", [Signal(0), ALL])
@pytest.mark.parametrize("nb", [1, 3])
def test_one_layout_on_both_sides(signals: Signal, nb: int) -> None:
    pr = prepare([FP], Law.SWITCHED_STATE, N=5, horizon=3.0, samples=7, signals=signals,
                 constants=[_consts()], mu0=[1.0], tau=[1.0], event_rhs=[1.0])
    out = np.empty(pr.out_size(nb))
    _mark_outputs(pr.cst, np.ones((nb, 2)), np.ones((nb, 6)), out,
                  (0, nb, pr.samples_recorded, pr.maxsw))
    tr = packed_trajectories(pr.header, out, nb, 2, 0.0)
    R = pr.samples_recorded
    expect = {"X": (1.0, (nb, R, 2)), "U": (2.0, (nb, R)), "mu": (3.0, (nb, R)),
              "norm": (4.0, (nb, R)), "w_sup": (5.0, (nb, R)), "t0": (10.0, (nb,)),
              "norm_max": (11.0, (nb,)), "X_end": (15.0, (nb, 2)), "u_end": (16.0, (nb, 6))}
    if signals:
        expect.update(x_norm=(6.0, (nb, R)), u_sup=(7.0, (nb, R)), w_inf=(8.0, (nb, R)))
        assert tr.saturated is not None and tr.saturated.shape == (nb, R, 3)
        assert tr.saturated.all()
    else:
        assert tr.x_norm is None and tr.u_sup is None and tr.w_inf is None
        assert tr.saturated is None
    for name, (value, shape) in expect.items():
        arr = getattr(tr, name)
        assert arr.shape == shape, name
        assert np.all(arr == value), name
    assert tr.switch_times == [[12.0, 12.0]] * nb
    assert tr.switch_mu == [[13.0, 13.0]] * nb


def _consts():  # type: ignore[no-untyped-def]
    from certify.simulate.constants import SwitchingConstants

    return SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0, norm_A=1.5, M3=30.0,
                              M=2.0, Delta=0.02, source="overrides")


def _run(fp: FloatPlant, signals: Signal = ALL) -> Trajectories:
    return simulate([fp], Law.SWITCHED_STATE, N=6, horizon=4.0, X0=np.array([[1.0, 0.5]]),
                    u0_nodes=np.full((1, 7), 0.2), constants=[_consts()], mu0=[1.0],
                    tau=[1.0], event_rhs=[1.0], samples=9, signals=signals)


def test_a_packed_result_is_a_trajectories_in_every_respect() -> None:
    tr = _run(FP)
    assert isinstance(tr, PackedTrajectories) and isinstance(tr, Trajectories)
    plain = Trajectories(**{f.name: getattr(tr, f.name) for f in dataclasses.fields(tr)})
    again = dataclasses.replace(tr, mu_fixed=3.0)
    assert again.mu_fixed == 3.0 and again.law is tr.law
    np.testing.assert_array_equal(again.X, plain.X)
    back = pickle.loads(pickle.dumps(tr))
    assert type(back) is Trajectories
    for f in dataclasses.fields(tr):
        a, b = getattr(back, f.name), getattr(plain, f.name)
        if isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        else:
            assert a == b, f.name
    with pytest.raises(dataclasses.FrozenInstanceError):
        tr.N = 3  # type: ignore[misc]


def test_the_identity_memo_sees_an_in_place_change() -> None:
    A1 = A.copy()
    fp = dataclasses.replace(FP, A=A1)
    first = _run(fp)
    assert _run(fp).X.tobytes() == first.X.tobytes()  # the memo's hit: the same numbers
    A1[1, 1] = -2.0  # the same plant object, other numbers
    changed = _run(fp)
    fresh = _run(dataclasses.replace(FP, A=A1.copy()))
    np.testing.assert_array_equal(changed.X, fresh.X)
    assert not np.array_equal(changed.X, first.X)


def test_the_last_call_path_compares_every_setting() -> None:
    """simulate()'s last-call record (certify.simulate.recent.LastCall) hits only for the same
    plant object with the same numbers, the same law member and equal settings: a caller's
    list changed in place, another plant object or a law given as a bare int is a miss."""
    mu0 = [1.0]
    tau = [1.0]

    def run(fp: FloatPlant, law: object = Law.SWITCHED_STATE) -> Trajectories:
        return simulate([fp], law, N=6, horizon=4.0,  # type: ignore[arg-type]
                        X0=np.array([[1.0, 0.5]]), u0_nodes=np.full((1, 7), 0.2),
                        constants=[_consts()], mu0=mu0, tau=tau, event_rhs=[1.0], samples=9)

    first = run(FP)
    assert run(FP).X.tobytes() == first.X.tobytes()  # the record's hit: the same numbers
    tau[0] = 0.5  # the caller's list, changed in place
    changed = run(FP)
    tau_after = list(tau)
    tau[:] = [1.0]
    assert run(FP).X.tobytes() == first.X.tobytes()
    tau[:] = tau_after
    fresh = run(dataclasses.replace(FP))  # another plant object, the same numbers
    np.testing.assert_array_equal(changed.X, fresh.X)
    assert not np.array_equal(changed.X, first.X)  # tau changes the zoom-out schedule
    with pytest.raises(TypeError, match="law must be"):  # an IntEnum's value is not a Law
        run(FP, int(Law.SWITCHED_STATE))
