"""The kernels are called through their compiled entry point, without numba's per-call typing
(certify.simulate.call), with their arguments packed (certify.simulate.packed): sound only if
every path hands them the types of the first call.
And the parallel kernels share trajectories out dynamically: same outputs as the serial one."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from certify.laws.registry import Law
from certify.simulate.call import KernelCall, as_input
from certify.simulate.discretize import FloatPlant
from certify.simulate.packed import NO_PLANTS
from certify.simulate.run import PARALLEL_MIN_STEPS, Scheme, Signal, _kernel, prepare
from certify.simulate.trajectories import packed_trajectories
from certify.simulate.workers import MAX_CHUNK, chunk_size

A = np.array([[-1.0, 1.0], [0.0, -0.5]])
FP = FloatPlant(A=A, B=np.array([0.0, 1.0]), K=np.array([0.0, -3.0]), D=1.0, M=2.0,
                step=0.02, paper_floor=False, layer=0.0)
FP2 = FloatPlant(A=2 * A, B=FP.B, K=FP.K, D=1.0, M=2.0, step=0.02, paper_floor=True,
                 layer=0.005)
N = 8


def _inputs(kind: str, nb: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    X0 = np.tile([1.0, 0.5], (nb, 1))
    u0 = np.full((nb, N + 1), 0.3)
    po: np.ndarray | None = None
    if kind == "readonly":
        X0.setflags(write=False)
        u0.setflags(write=False)
    elif kind == "fortran":
        X0 = np.asfortranarray(np.tile([1.0, 0.5], (nb, 1)).T).T
        u0 = np.full((N + 1, nb), 0.3).T
    elif kind == "int32":
        X0 = np.ones((nb, 2), dtype=np.int32)
        po = np.zeros(nb, dtype=np.int32)
    elif kind == "plant_of":
        po = np.arange(nb, dtype=np.int64) % 2
        po.setflags(write=False)
    return X0, u0, po


@pytest.mark.parametrize("scheme", list(Scheme))
@pytest.mark.parametrize("kind", ["plain", "readonly", "fortran", "int32", "plant_of"])
def test_every_input_path_gives_the_compiled_types(scheme: Scheme, kind: str) -> None:
    law = Law.UNQUANTIZED if scheme is Scheme.CHARACTERISTICS4 else Law.FIXED
    pr = prepare([FP, FP2], law, N=N, horizon=0.5, mu=1.0, scheme=scheme,
                 dt=0.1 if scheme is Scheme.LAX_FRIEDRICHS else None,
                 signals=Signal.SATURATION if kind == "plain" else Signal(0))
    big = PARALLEL_MIN_STEPS // pr.steps + 1  # a batch on the threads
    for nb in (1, 3, big):
        X0, u0, po = _inputs(kind, nb)
        tr = pr.run(X0, u0, po)  # the first call resolves the entry point
        one = nb == 1 and po is None  # run()'s path of one trajectory: the 5-argument entry
        call = _kernel(scheme, None) if one else pr.kernel_for(nb)
        assert one or call is _kernel(scheme, nb == big)
        assert isinstance(call, KernelCall) and call.key is not None
        workers = 2 if nb > 1 else 1
        out = np.empty(pr.out_size(nb, workers))
        X0c, u0c = as_input(X0, np.float64), as_input(u0, np.float64)
        args: tuple[object, ...] = (
            (pr.cst, X0c, u0c, out, pr.maxsw) if one else
            (pr.cst, X0c, u0c, NO_PLANTS if po is None else pr._plant_of(nb, po), workers, out,
             (0, nb, pr.samples_recorded, pr.maxsw)))
        assert call.arg_types(*args) == call.key
        # and through the entry point the same numbers as through numba's dispatcher
        call.dispatcher(*args)
        again = packed_trajectories(pr.header, out, nb, 0, 0.0)
        np.testing.assert_array_equal(again.X, tr.X)
        np.testing.assert_array_equal(again.u_end, tr.u_end)
        np.testing.assert_array_equal(again.norm_max, tr.norm_max)
        if one:  # and the serial kernel of a batch, run on this one trajectory, the same
            ref = np.empty(pr.out_size(1, 1))
            _kernel(scheme, False).dispatcher(pr.cst, X0c, u0c, NO_PLANTS, 1, ref,
                                              (0, 1, pr.samples_recorded, pr.maxsw))
            serial = packed_trajectories(pr.header, ref, 1, 0, 0.0)
            for name in ("X", "U", "mu", "norm", "w_sup", "t0", "norm_max", "X_end", "u_end"):
                np.testing.assert_array_equal(getattr(serial, name), getattr(tr, name))
            np.testing.assert_array_equal(serial.saturated, tr.saturated)


@pytest.mark.parametrize("scheme", list(Scheme))
def test_dynamic_sharing_equals_the_serial_kernel(scheme: Scheme) -> None:
    law = Law.UNQUANTIZED if scheme is Scheme.CHARACTERISTICS4 else Law.FIXED
    pr = prepare([FP, FP2], law, N=N, horizon=2.0, mu=1.0, scheme=scheme,
                 dt=0.1 if scheme is Scheme.LAX_FRIEDRICHS else None)
    nb = PARALLEL_MIN_STEPS // pr.steps + 7
    assert pr.kernel_for(nb) is _kernel(scheme, True)
    rng = np.random.default_rng(3)
    X0 = rng.uniform(-1, 1, (nb, 2))
    u0 = rng.uniform(-1, 1, (nb, N + 1))
    po = rng.integers(0, 2, nb)
    chunk = chunk_size(nb, 2)
    assert chunk > 1 and nb % chunk != 0  # runs of consecutive trajectories, a short last run
    batch = pr.run(X0, u0, po)
    for b in range(0, nb, 7):
        one = pr.run(X0[b:b + 1], u0[b:b + 1], po[b:b + 1])
        np.testing.assert_array_equal(batch.X[b], one.X[0])
        np.testing.assert_array_equal(batch.norm_max[b], one.norm_max[0])
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)  # one worker takes every trajectory
        np.testing.assert_array_equal(pr.run(X0, u0, po).X, batch.X)
    finally:
        numba.set_num_threads(before)


def test_chunks_are_consecutive_runs_with_enough_claims_per_worker() -> None:
    assert chunk_size(1, 2) == 1 and chunk_size(15, 2) == 1  # too few to split: one at a time
    assert chunk_size(64, 2) == 4  # at least 8 claims per worker
    assert chunk_size(1000, 2) == MAX_CHUNK and chunk_size(10**6, 8) == MAX_CHUNK


@pytest.mark.parametrize("scheme", list(Scheme))
def test_one_trajectory_from_strided_or_foreign_inputs(scheme: Scheme) -> None:
    """run() of one trajectory (its written-out path, Prepared._one) copies a strided, a
    read-only, a big-endian or an int input into the compiled type: the same numbers as from
    plain C-contiguous float64 arrays."""
    law = Law.UNQUANTIZED if scheme is Scheme.CHARACTERISTICS4 else Law.FIXED
    pr = prepare([FP], law, N=N, horizon=0.5, mu=1.0, scheme=scheme,
                 dt=0.1 if scheme is Scheme.LAX_FRIEDRICHS else None)
    X0 = np.array([[1.0, 2.0]])
    u0 = np.linspace(0.0, 0.5, N + 1)[None, :]
    ref = pr.run(X0, u0)
    wide = np.zeros((1, 4))
    wide[0, ::2] = X0[0]
    uwide = np.zeros((1, 2 * (N + 1)))
    uwide[0, ::2] = u0[0]
    ro = u0.copy()
    ro.setflags(write=False)
    for Xa, ua in ((wide[:, ::2], uwide[:, ::2]), (X0.astype(">f8"), ro),
                   (np.array([[1, 2]]), u0)):
        assert Xa.shape == X0.shape and ua.shape == u0.shape
        tr = pr.run(Xa, ua)
        np.testing.assert_array_equal(tr.X, ref.X)
        np.testing.assert_array_equal(tr.u_end, ref.u_end)
