"""A compiled call's arguments in a few flat arrays (the per-call cost of a short run).

Handing numba the four named tuples of :mod:`certify.simulate.state` costs the unboxing of
their 38 arrays (~1.7 us), and allocating the 16 outputs one by one in Python ~0.35 us each:
together more than a short run's whole time loop.  So a call passes

- ``cst``: the :class:`Plan` scalars and every :class:`Mats` array, flattened once per prepared
  simulation into one read-only float64 array (:func:`pack_constants`);
- the caller's ``X0`` and ``U0``, the plants of the trajectories (``plant_of``; empty: all 0),
  the number of workers and the range of trajectories to run;
- ``out``: ONE fresh float64 array per call holding every output of :class:`Rec` one after the
  other (:func:`rec_offsets`; the saturation bytes and the switch counts are views of it with
  their own dtype),

and the compiled side rebuilds the four tuples as views (:func:`unpack`): the same arrays and
values, so the kernels compute exactly what they computed from the tuples.  The Python side
reads the outputs back as views of ``out`` (:mod:`certify.simulate.trajectories`), built
only when a field is first read.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

from certify.simulate.borrow import carved
from certify.simulate.schedule import is_switched
from certify.simulate.state import SATURATION, U_SUP, W_SUP, X_NORM, Init, Mats, Plan, Rec

__all__ = ["HEAD", "pack_constants", "rec_offsets", "rec_offsets_c", "unpack", "close_batch",
           "NO_PLANTS", "unpack_one", "views", "views_of", "Call", "mats_size", "scratch_size"]

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]

HEAD = 9  # law, steps, n_rec, flags, dx, dt, plants P, n, N + 1
#: ``plant_of`` of a batch whose trajectories all use plant 0 (shared; empty, so nothing can
#: be written into it; writable like every ``plant_of``: one numba type)
NO_PLANTS = np.zeros(0, dtype=np.int64)


def pack_constants(plan: Plan, mats: Mats) -> F64:
    """The plan's scalars and the step matrices as one read-only array (see :func:`unpack`)."""
    P, N1, n = mats.G.shape
    head = [plan.law, plan.steps, plan.n_rec, plan.flags, plan.dx, plan.dt, P, n, N1]
    parts = [np.asarray(head, dtype=np.float64)] + [np.ravel(a) for a in mats]
    cst = np.concatenate(parts)
    if cst.shape != (HEAD + mats_size(P, n, N1),):  # the layout _mats reads
        raise ValueError(f"unexpected step matrix shapes {[a.shape for a in mats]}")
    cst.setflags(write=False)
    return cst


def rec_offsets(nb: int, R: int, n: int, N1: int, maxsw: int, flags: int) -> tuple[int, ...]:
    """Start of each :class:`Rec` field in ``out`` (float64 units), and the total: X, U, mu,
    norm, w_sup, x_norm, u_sup, w_inf, sat (bytes, rounded up to whole float64s), t0,
    norm_max, sw_t, sw_mu, sw_n (int64), X_end, u_end, end.  Plain arithmetic, compiled as
    :func:`rec_offsets_c` for the kernels: one layout for both sides."""
    nr = nb * R
    o0 = 0
    o1 = o0 + nr * n
    o2 = o1 + nr
    o3 = o2 + nr
    o4 = o3 + nr
    o5 = o4 + nr
    o6 = o5 + (nr if flags & X_NORM else 0)
    o7 = o6 + (nr if flags & U_SUP else 0)
    o8 = o7 + (nr if flags & W_SUP else 0)
    o9 = o8 + ((3 * nr + 7) // 8 if flags & SATURATION else 0)
    o10 = o9 + nb
    o11 = o10 + nb
    o12 = o11 + nb * maxsw
    o13 = o12 + nb * maxsw
    o14 = o13 + nb
    o15 = o14 + nb * n
    o16 = o15 + nb * N1
    return (o0, o1, o2, o3, o4, o5, o6, o7, o8, o9, o10, o11, o12, o13, o14, o15, o16)


rec_offsets_c = njit(cache=True, inline="always")(rec_offsets)


def scratch_size(n: int, N1: int) -> int:
    """Floats of one worker's scratch region after the outputs: a trajectory's buffers
    (:func:`certify.simulate.ring.work_in`, 3 N1 + 9 n) and sliding extrema
    (:func:`certify.simulate.window.suffixes_in`, 4 N1), rounded up to whole 64-byte cache
    lines plus one (two workers never write the same line)."""
    return ((7 * N1 + 9 * n + 7) // 8 + 1) * 8


scratch_size_c = njit(cache=True, inline="always")(scratch_size)


def mats_size(P: int, n: int, N1: int) -> int:
    """Length of :class:`Mats` flattened (:func:`pack_constants`, :func:`_mats`)."""
    return P * (2 * n * n + 5 * n + N1 * n + 12 * n + N1 + 11) + 25


@njit(cache=True, inline="always")
def _mats(cst: F64) -> Mats:
    """The step matrices: views (:func:`certify.simulate.borrow.carved`) of ``cst``, a kernel
    argument alive for the whole call."""
    P, n, N1 = int(cst[6]), int(cst[7]), int(cst[8])
    f = np.float64
    o = HEAD
    Phi = carved(cst, o, (P, n, n), f)
    o += P * n * n
    Gam0 = carved(cst, o, (P, n), f)
    Gam1 = carved(cst, o + P * n, (P, n), f)
    o += 2 * P * n
    E = carved(cst, o, (P, n, n), f)
    o += P * n * n
    G = carved(cst, o, (P, N1, n), f)
    o += P * N1 * n
    B = carved(cst, o, (P, n), f)
    K = carved(cst, o + P * n, (P, n), f)
    KeAD = carved(cst, o + 2 * P * n, (P, n), f)
    o += 3 * P * n
    Gam4 = carved(cst, o, (P, 3, 4, n), f)
    o += P * 12 * n
    kG = carved(cst, o, (P, N1), f)
    o += P * N1
    short = carved(cst, o, (5, 5), f)
    qpar = carved(cst, o + 25, (P, 4), f)
    zpar = carved(cst, o + 25 + 4 * P, (P, 7), f)
    return Mats(Phi, Gam0, Gam1, E, G, B, K, KeAD, Gam4, kG, short, qpar, zpar)


@njit(cache=True, inline="always")
def _rec(out: F64, nb: int, R: int, n: int, N1: int, maxsw: int, flags: int) -> Rec:
    """The outputs: views of ``out`` (a kernel argument alive for the whole call)."""
    o = rec_offsets_c(nb, R, n, N1, maxsw, flags)
    f = np.float64
    nx = nb if flags & X_NORM else 0
    nu = nb if flags & U_SUP else 0
    nw = nb if flags & W_SUP else 0
    ns = nb if flags & SATURATION else 0
    return Rec(carved(out, o[0], (nb, R, n), f), carved(out, o[1], (nb, R), f),
               carved(out, o[2], (nb, R), f), carved(out, o[3], (nb, R), f),
               carved(out, o[4], (nb, R), f), carved(out, o[5], (nx, R if nx else 0), f),
               carved(out, o[6], (nu, R if nu else 0), f),
               carved(out, o[7], (nw, R if nw else 0), f),
               carved(out, o[8], (ns, R if ns else 0, 3), np.uint8),
               carved(out, o[9], (nb,), f), carved(out, o[10], (nb,), f),
               carved(out, o[11], (nb, maxsw), f), carved(out, o[12], (nb, maxsw), f),
               carved(out, o[13], (nb,), np.int64), carved(out, o[14], (nb, n), f),
               carved(out, o[15], (nb, N1), f))


#: a kernel call's arguments, as a parallel batch hands them to each of its workers
Call = tuple[F64, F64, F64, I64, int, F64, tuple[int, int, int, int]]


@njit(cache=True, inline="always")
def views(cst: F64, X0: F64, U0: F64, plant_of: I64, workers: int, out: F64,
          rows: tuple[int, int, int, int]) -> tuple[Plan, Mats, Init, Rec, F64]:
    """The four tuples of a call and the workers' scratch regions (workers, size); ``rows`` =
    (first trajectory, end, recorded samples R, switch log length).  Views only: a parallel
    batch's workers each form their own from the call's arrays (:data:`Call`), after
    :func:`unpack` has initialised the outputs once."""
    plan = Plan(int(cst[0]), int(cst[1]), int(cst[2]), cst[4], cst[5], int(cst[3]))
    nb = X0.shape[0]
    init = Init(X0, U0, plant_of, workers)
    n, N1 = X0.shape[1], U0.shape[1]
    rec = _rec(out, nb, rows[2], n, N1, rows[3], plan.flags)
    end = rec_offsets_c(nb, rows[2], n, N1, rows[3], plan.flags)[16]
    scratch = carved(out, end, (workers, scratch_size_c(n, N1)), np.float64)
    return plan, _mats(cst), init, rec, scratch


@njit(cache=True, inline="always")
def views_of(call: Call) -> tuple[Plan, Mats, Init, Rec, F64]:
    """:func:`views` of a parallel batch's :data:`Call`."""
    cst, X0, U0, plant_of, workers, out, rows = call
    return views(cst, X0, U0, plant_of, workers, out, rows)


@njit(cache=True, inline="always")
def unpack(cst: F64, X0: F64, U0: F64, plant_of: I64, workers: int, out: F64,
           rows: tuple[int, int, int, int]) -> tuple[Plan, Mats, Init, Rec, F64]:
    """:func:`views`, with the outputs of trajectories rows[0]..rows[1]-1 initialised as the
    kernels expect (w_sup NaN, the saturation bits, the switch logs and counts 0)."""
    plan, mats, init, rec, scratch = views(cst, X0, U0, plant_of, workers, out, rows)
    lo, hi = rows[0], rows[1]
    rec.w_sup[lo:hi] = math.nan
    rec.sat[lo:hi] = 0
    rec.sw_t[lo:hi] = 0.0
    rec.sw_mu[lo:hi] = 0.0
    rec.sw_n[lo:hi] = 0
    return plan, mats, init, rec, scratch


@njit(cache=True, inline="always")
def unpack_one(cst: F64, X0: F64, U0: F64, out: F64,
               maxsw: int) -> tuple[Plan, Mats, Init, Rec, F64]:
    """:func:`unpack` of trajectory 0 on plant 0 alone (``run()`` of one trajectory): no
    ``plant_of``, one worker, rows (0, 1, R, maxsw) with R = n_rec + 1 read from ``cst``, so
    the one-trajectory entry points unbox one array and a tuple less."""
    return unpack(cst, X0, U0, NO_PLANTS, 1, out, (0, 1, int(cst[2]) + 1, maxsw))


@njit(cache=True, inline="always")
def close_batch(plan: Plan, rec: Rec, lo: int, hi: int) -> int:
    """t0 = NaN where the event never held (every t0 for the laws without one); returns the
    largest switch count of trajectories lo..hi-1 (a log longer than its room is truncated)."""
    switched = is_switched(plan.law)
    most = 0
    for b in range(lo, hi):
        if not switched or rec.t0[b] < 0:
            rec.t0[b] = math.nan
        if rec.sw_n[b] > most:
            most = rec.sw_n[b]
    return most
