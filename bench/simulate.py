"""Benchmark of the closed-loop simulator (not a test; prints rates and ratios).

Paper's plant (Section simulation), quantized switched law (Theorem 1, constants as printed,
tau = 1), horizon 20: trajectory-steps per second for 1 trajectory and a batch of 1000, for
N = 100 and N = 1000, next to a plain numpy reference implementation timed in the same run.

Unquantized law (the only one jitcdde can express: the quantized law re-quantizes the whole delay
window when mu switches, which no discrete-delay DDE state captures): both characteristics
schemes over a range of N, and jitcdde (installed in its own venv, bench/.venv-jitcdde, never the
project venv) over a range of tolerances, each with its accuracy at t = 20 against the exact
solution; for each jitcdde run, the cheapest of ours at equal or better accuracy.

Run: .venv/bin/python bench/simulate.py [--quick] [--no-jitcdde] [--only quantized|unquantized]
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import scipy.linalg
from numba import njit, prange

from certify.laws.quantizer import estimate_q
from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant, exact_steps
from certify.simulate.kernel import run_characteristics_serial
from certify.simulate.packed import NO_PLANTS
from certify.simulate.run import Scheme, prepare, simulate

HERE = Path(__file__).resolve().parent
A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
D = 1.0
H = 20.0
FP = FloatPlant(A=A, B=B, K=K, D=D, M=2.0, step=0.02, paper_floor=False, layer=0.0)
NA = float(np.linalg.norm(A, 2))
C = SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0, norm_A=NA, M3=30.26, M=2.0,
                       Delta=0.02, source="overrides")
RHS = C.M * C.Mbar - C.Delta


@functools.lru_cache(maxsize=16)
def _inputs(N: int, nb: int, u0: float) -> tuple[np.ndarray, np.ndarray]:
    """X0 and u0 of a batch, built once (outside the timed calls: a random generator costs
    about as much as a short run)."""
    return batch_X0(nb), np.full((nb, N + 1), u0)


def batch_X0(nb: int) -> np.ndarray:
    rng = np.random.default_rng(1)
    X = np.tile([10.0, 0.0], (nb, 1))
    X[1:] += rng.uniform(-1, 1, size=(nb - 1, 2))
    return X


@functools.lru_cache(maxsize=8)
def prepared(N: int, law: Law = Law.SWITCHED_STATE, horizon: float = H):
    """The prepared simulation run_ours' simulate() call makes (built once per N, law and
    horizon), for the measurements that call the prepared run or its kernel directly."""
    return prepare([FP], law, N=N, horizon=horizon, constants=[C], mu0=[1.0], tau=[1.0],
                   event_rhs=[RHS], samples=100, want_w=False)


def run_ours(N: int, nb: int, law: Law = Law.SWITCHED_STATE, horizon: float = H,
             u0: float = 10.0, X0: np.ndarray | None = None, cpu_time: bool = False):
    """The whole simulate() call (its set-up is memoised after the first call)."""
    Xd, ud = _inputs(N, nb, u0)
    X = Xd if X0 is None else X0
    if cpu_time:
        return prepared(N, law, horizon).run(X, ud, cpu_time=True)
    return simulate([FP], law, N=N, horizon=horizon, X0=X, u0_nodes=ud, constants=[C],
                    mu0=[1.0], tau=[1.0], event_rhs=[RHS], samples=100, want_w=False)


def timed(fn, repeat: int = 3, budget: float = 0.0) -> float:
    """Best wall seconds of ``repeat`` calls, or of as many more as fit in ``budget`` seconds
    (short calls on a shared machine: the best of many is what the call costs, the rest is
    other processes' time; jitcdde's runs get the same budget, JIT_BUDGET)."""
    best = math.inf
    spent = 0.0
    done = 0
    while done < repeat or (spent < budget and done < 100_000):
        t = time.perf_counter()
        fn()
        dt = time.perf_counter() - t
        best = min(best, dt)
        spent += dt
        done += 1
    return best


def timed_kernel(fn, repeat: int = 3) -> tuple[float, float]:
    """(best total seconds of the call, best seconds of the compiled loop alone)."""
    tot = ker = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        tr = fn()
        tot = min(tot, time.perf_counter() - t)
        ker = min(ker, tr.kernel_seconds)
    return tot, ker


def cpu_per_call(fn, budget: float) -> float:
    """CPU seconds (all threads) per call, over as many calls as fit in ``budget`` wall seconds
    (at least 3).  Not the best of single calls: Linux adds another thread's CPU time to the
    process clock at scheduler ticks (4 ms here), so one short parallel call's reading misses
    most of its workers' time (a batch of 0.8 ms read 0.3 ms of CPU on 2 threads)."""
    done = 0
    w0, c0 = time.perf_counter(), time.process_time()
    while done < 3 or time.perf_counter() - w0 < budget:
        fn()
        done += 1
    return (time.process_time() - c0) / done


def cpu_kernel(fn, repeat: int = 2) -> float:
    """Best CPU seconds (all threads) of the compiled loop: independent of other jobs' load."""
    return min(fn().kernel_cpu_seconds for _ in range(repeat))


def numpy_reference(N: int, nb: int, steps: int, X0: np.ndarray, u0: float) -> np.ndarray:
    """Plain numpy, vectorised over the batch: same scheme, direct O(N) trapezoid per step,
    the whole buffer re-quantized every step (switched law, constants as printed, tau = 1)."""
    st = exact_steps(FP, N)
    dx = D / N
    w = np.full(N + 1, dx)
    w[0] = w[-1] = dx / 2
    c = (st.G @ K) * w  # K e^{A(D - x_i)} B times trapezoid weight
    q = np.vectorize(lambda h: estimate_q(h, 2.0, 0.02, False, 0.0))
    qv = lambda v: np.clip(0.02 * np.floor(v / 0.02 + 0.5), -2.0, 2.0)  # noqa: E731
    del q
    R = np.full((nb, N + 1), u0)
    X = X0.copy()
    mu = 2.0 * math.exp(2 * NA * 1.0)
    closed = np.zeros(nb, dtype=bool)
    mu_b = np.full(nb, mu)
    t0 = np.full(nb, -1.0)
    # event at t = 0
    ev = (np.linalg.norm(qv(X / mu_b[:, None]), axis=1)
          + np.max(np.abs(qv(R / mu_b[:, None])), axis=1)) <= RHS
    closed |= ev
    t0[ev] = 0.0
    for k in range(1, steps + 1):
        t = k * dx
        X = X @ st.Phi.T + np.outer(R[:, 0], st.Gam0) + np.outer(R[:, 1], st.Gam1)
        R[:, :-1] = R[:, 1:]  # shift (plain numpy: a copy)
        i = np.maximum(1, np.ceil((t - np.maximum(t0, 0)) / C.T - 1e-9))
        mu_now = np.where(closed, 2.0 * math.exp(2 * NA) * C.Omega ** (i - 1), mu_b)
        Qb = mu_now[:, None] * qv(R / mu_now[:, None])
        Qb[:, -1] = Qb[:, -2]  # y = D: the last stored input U(t - dt)
        U = (mu_now[:, None] * qv(X / mu_now[:, None])) @ st.KeAD + Qb @ c
        R[:, -1] = np.where(closed, U, 0.0)
    return X


JITCDDE_SCRIPT = textwrap.dedent(r'''
    import json, sys, time, math, warnings
    warnings.simplefilter('ignore')
    import numpy as np, scipy.linalg, symengine
    from jitcdde import jitcdde, y, t
    from jitcdde._jitcdde import UnsuccessfulIntegration
    A = np.array(json.loads(sys.argv[3])); B = np.array([0.0, 1.0]); K = np.array([0.0, -3.0])
    D = 1.0; X0 = np.array([10.0, 5.0]); c = float(sys.argv[1]); rtols = json.loads(sys.argv[2])
    samples = int(sys.argv[4]); budget = float(sys.argv[5])
    eAD = scipy.linalg.expm(A * D); KeAD = K @ eAD; eADB = eAD @ B
    Mg = np.zeros((3, 3)); Mg[:2, :2] = A * D; Mg[:2, 2] = B * D
    Z0 = scipy.linalg.expm(Mg)[:2, 2] * c
    def U(d):
        return (sum(KeAD[i] * y(i, t - d) for i in range(2))
                + sum(K[i] * y(2 + i, t - d) for i in range(2)))
    Unow = sum(KeAD[i] * y(i) for i in range(2)) + sum(K[i] * y(2 + i) for i in range(2))
    f = [sum(A[a, b] * y(b) for b in range(2)) + B[a] * U(D) for a in range(2)]
    f += [sum(A[a, b] * y(2 + b) for b in range(2)) + B[a] * Unow - eADB[a] * U(D)
          for a in range(2)]
    dde = jitcdde(f, max_delay=D, verbose=False)
    dde.compile_C(verbose=False)  # built once, outside the timed region (as our prepare())
    times = np.linspace(0.0, 20.0, samples + 1)[1:]
    out = []
    for rtol in rtols:
        best = cpu = math.inf
        spent, done = 0.0, 0
        try:
            while done < 3 or (spent < budget and done < 10_000):
                done += 1
                dde.purge_past(); dde.constant_past([X0[0], X0[1], Z0[0], Z0[1]], time=0.0)
                dde.set_integration_parameters(rtol=rtol, atol=rtol * 1e-3)
                t1 = time.perf_counter()
                c1 = time.process_time()
                # jitcdde's accurate start: integrate onto the derivative jumps of the
                # constant past (t = 0, D, 2D, ...); adjust_diff() would smooth the past
                # instead and cap the accuracy near 4e-5 here
                dde.step_on_discontinuities()
                for tt in times:
                    s = dde.integrate(tt)
                spent += time.perf_counter() - t1
                best = min(best, time.perf_counter() - t1)
                cpu = min(cpu, time.process_time() - c1)
        except UnsuccessfulIntegration:
            continue  # rtol below what its minimal step can reach
        out.append({"rtol": rtol, "seconds": best, "cpu": cpu,
                    "X20": [float(s[0]), float(s[1])]})
    print(json.dumps(out))
''')


def jitcdde_python() -> Path | None:
    """This interpreter when it has jitcdde (installed into the shared venv for the bench:
    it is not a project dependency), else None."""
    probe = subprocess.run([sys.executable, "-c", "import jitcdde, symengine, scipy"],
                           capture_output=True)
    return Path(sys.executable) if probe.returncode == 0 else None


def jitcdde_run(c: float, rtols: list[float], Amat: np.ndarray = A,
                samples: int = 100) -> list[dict] | str:
    venv = HERE / ".venv-jitcdde"
    here_py = jitcdde_python()
    py = here_py if here_py is not None else venv / "bin" / "python"
    try:
        if not py.exists():
            subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True,
                           capture_output=True, timeout=300)
            (venv / ".gitignore").write_text("*\n")  # keep the venv out of git
        probe = "import jitcdde, symengine, scipy"
        chk = subprocess.run([str(py), "-c", probe], capture_output=True)
        if chk.returncode != 0 and here_py is None:
            subprocess.run([str(py), "-m", "pip", "install", "-q", "jitcdde", "numpy", "scipy",
                            "sympy"], check=True, capture_output=True, timeout=900)
        # a neutral cwd: jitcdde compiles through setuptools, which would read our
        # pyproject.toml
        with tempfile.TemporaryDirectory() as cwd:
            r = subprocess.run([str(py), "-c", JITCDDE_SCRIPT, repr(c), json.dumps(rtols),
                                json.dumps(Amat.tolist()), str(samples), str(JIT_BUDGET)],
                               capture_output=True, text=True, timeout=1800, cwd=cwd)
        if r.returncode != 0:
            last = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "?"
            return f"jitcdde unavailable (run failed: {last})"
        res: list[dict] = json.loads(r.stdout.strip().splitlines()[-1])
        return res
    except (subprocess.SubprocessError, OSError) as exc:
        return f"jitcdde unavailable ({type(exc).__name__})"


def _int_expA_B(t: float, Am: np.ndarray = A) -> np.ndarray:
    Mg = np.zeros((3, 3))
    Mg[:2, :2] = Am * t
    Mg[:2, 2] = B * t
    return np.asarray(scipy.linalg.expm(Mg)[:2, 2])


# from the coarsest grids each scheme accepts (order 4: N >= 3 and D/N |K B| <= 1), so that
# "the cheapest of ours at equal or better accuracy" is not capped by the list
NS = {Scheme.CHARACTERISTICS4: (3, 4, 5, 7, 10, 14, 20, 28, 40, 56, 80, 113, 160, 226, 320),
      Scheme.CHARACTERISTICS: (2, 3, 4, 5, 7, 10, 20, 40, 80, 160, 320, 640, 1280, 2560)}
JIT_RTOLS = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
SAMPLES = 100  # recorded times, ours and jitcdde's alike
#: seconds of repeated runs behind each "best of" (at least 3 runs), ours and jitcdde's alike
JIT_BUDGET = 0.1
NB = 1000


def _our_rows(fp: FloatPlant, X0u: np.ndarray, c: float, exact: np.ndarray,
              quick: bool) -> list[tuple]:
    """(error, run s, whole-call s, per-trajectory s, scheme, N, per-trajectory CPU s) for
    every scheme and N of NS."""
    rows = []
    for scheme, Ns in NS.items():
        for N in Ns:
            u0 = np.full((1, N + 1), c)
            pr = prepare([fp], Law.UNQUANTIZED, N=N, horizon=H, samples=SAMPLES,
                         want_w=False, scheme=scheme)
            tr = pr.run(X0u[None, :], u0)
            err = float(np.linalg.norm(tr.X_end[0] - exact) / np.linalg.norm(exact))
            reps = 5 if quick else 30
            t_run = timed(lambda pr=pr, u0=u0: pr.run(X0u[None, :], u0), reps, JIT_BUDGET)
            t_sim = timed(lambda N=N, u0=u0, scheme=scheme: simulate(
                [fp], Law.UNQUANTIZED, N=N, horizon=H, X0=X0u[None, :], u0_nodes=u0,
                samples=SAMPLES, want_w=False, scheme=scheme), reps, JIT_BUDGET)
            nb = 100 if quick else NB
            Xb = np.tile(X0u, (nb, 1))
            ub = np.full((nb, N + 1), c)
            t_b = timed(lambda pr=pr, Xb=Xb, ub=ub: pr.run(Xb, ub), 2, JIT_BUDGET) / nb
            # CPU seconds per trajectory (all threads): what a loaded machine cannot distort
            c_b = cpu_per_call(lambda pr=pr, Xb=Xb, ub=ub: pr.run(Xb, ub), JIT_BUDGET) / nb
            rows.append((err, t_run, t_sim, t_b, scheme, N, c_b))
    return rows


def _best_rows(old: list[tuple], new: list[tuple]) -> list[tuple]:
    """Entrywise best time of two rounds (the errors are the same floats in every round)."""
    if not old:
        return new
    return [(a[0], min(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3]), a[4], a[5], min(a[6], b[6]))
            for a, b in zip(old, new, strict=True)]


def _best_runs(old: list[dict] | str, new: list[dict] | str) -> list[dict] | str:
    """jitcdde's best seconds and CPU per tolerance over two rounds (the same X(20))."""
    if isinstance(new, str) or not old:
        return new if not old or isinstance(old, str) else old
    by = {d["rtol"]: d for d in new}
    return [{**d, "seconds": min(d["seconds"], by[d["rtol"]]["seconds"]),
             "cpu": min(d["cpu"], by[d["rtol"]]["cpu"])} if d["rtol"] in by else d for d in old]


def unquantized_vs_jitcdde(Am: np.ndarray, label: str, use_jitcdde: bool,
                           quick: bool, rounds: int = 1) -> None:
    """Unquantized law, X0 = (10, 5), compatible u0 = U_nom(0): exact solution known.

    (With the paper's X0 = (10, 0) the compatible u0 is 0 and X2 stays 0: too easy.)
    Like for like: jitcdde's DDE is built and compiled once outside its timing, so ours is
    timed as ``prepare()`` once, then ``run()`` (also reported: the whole ``simulate()`` call,
    set-up included, and the cost per trajectory in a batch of 1000 identical ones)."""
    fp = FloatPlant(A=Am, B=B, K=K, D=D, M=2.0, step=0.02, paper_floor=False, layer=0.0)
    X0u = np.array([10.0, 5.0])
    c = float(K @ scipy.linalg.expm(Am * D) @ X0u / (1.0 - K @ _int_expA_B(D, Am)))
    XD = scipy.linalg.expm(Am * D) @ X0u + _int_expA_B(D, Am) * c
    exact = scipy.linalg.expm((Am + np.outer(B, K)) * (H - D)) @ XD
    print(f"\n== unquantized law (eq. nominalU), {label}: exact solution known ==")
    print("relative error |X(20) - exact| / |exact| (the state has decayed to"
          f" {np.linalg.norm(exact):.1e}); times are best of several runs, over {rounds}"
          " interleaved round(s) of ours and jitcdde's")
    rows: list[tuple] = []
    jr: list[dict] | str = []
    for _ in range(rounds):  # this VM's speed drifts for seconds at a time: each side's best
        rows = _best_rows(rows, _our_rows(fp, X0u, c, exact, quick))  # over the same rounds
        if use_jitcdde:
            jr = _best_runs(jr, jitcdde_run(c, JIT_RTOLS, Am, SAMPLES))
    print(f"{'scheme':>17} {'N':>5} {'rel. error':>10} {'run()':>9} {'simulate()':>11}"
          f" {'per traj. in batch':>19}")
    for err, t_run, t_sim, t_b, scheme, N, c_b in rows:
        print(f"{scheme.value:>17} {N:>5} {err:>10.2e} {t_run * 1e6:>7.1f}us"
              f" {t_sim * 1e6:>9.1f}us {t_b * 1e6:>17.2f}us {c_b * 1e6:>9.2f}us CPU")
    if not use_jitcdde:
        print("jitcdde skipped (--no-jitcdde)")
        return
    if isinstance(jr, str):
        print(jr)
        return
    print(f"\njitcdde (step_on_discontinuities, atol = rtol/1000, {SAMPLES} output times) vs"
          " the cheapest of ours at equal or better accuracy:")
    print(f"{'rtol':>7} {'jitcdde':>9} {'rel. error':>10}   {'ours':>22} {'run()':>7}"
          f" {'simulate()':>10} {'batch':>7} {'batch CPU':>10}")
    worst_single = worst_batch = worst_cpu = math.inf
    for d in jr:
        err = float(np.linalg.norm(np.array(d["X20"]) - exact) / np.linalg.norm(exact))
        ok = [r for r in rows if r[0] <= err]
        head = f"{d['rtol']:>7.0e} {d['seconds'] * 1e3:>7.2f}ms {err:>10.2e}"
        if not err < 1.0:
            print(f"{head}   jitcdde diverged (the realization's hidden modes, eig(A))")
            continue
        if not ok:
            print(f"{head}   ours less accurate at every N tried")
            continue
        best = min(ok, key=lambda r: r[1])
        worst_single = min(worst_single, d["seconds"] / min(r[2] for r in ok))
        worst_batch = min(worst_batch, d["seconds"] / min(r[3] for r in ok))
        r_cpu = d["cpu"] / min(r[6] for r in ok)
        worst_cpu = min(worst_cpu, r_cpu)
        print(f"{head}   {best[4].value + ' N=' + str(best[5]):>22}"
              f" {d['seconds'] / best[1]:>6.0f}x {d['seconds'] / min(r[2] for r in ok):>9.0f}x"
              f" {d['seconds'] / min(r[3] for r in ok):>6.0f}x {r_cpu:>9.0f}x")
    if worst_batch < math.inf:
        print(f"smallest ratio over the tolerances: {worst_single:.0f}x for a single simulate()"
              f" call (target >= 100x), {worst_batch:.0f}x per trajectory in a batch, wall"
              f" (target >= 300x), {worst_cpu:.0f}x in CPU seconds per trajectory (jitcdde's"
              " CPU time against ours summed over both threads)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="batch of 100, fewer repeats")
    ap.add_argument("--no-jitcdde", action="store_true")
    ap.add_argument("--only", choices=("quantized", "unquantized"), default=None,
                    help="run one of the two sections")
    ap.add_argument("--rounds", type=int, default=None,
                    help="interleaved rounds of ours and jitcdde on the Hurwitz variant, each"
                         " side's best kept (default 3; 1 with --quick)")
    a = ap.parse_args()
    nb_batch = 100 if a.quick else 1000
    load = ", ".join(f"{v:.1f}" for v in os.getloadavg())
    print(f"cores: {os.cpu_count()}; load average before the run: {load} (other processes"
          " share these cores: rates scale down accordingly); plant: paper Section 5;"
          f" horizon {H:g}")
    # JIT warm-up (cached compile) outside the timed region: the threaded kernel (a batch of at
    # least PARALLEL_MIN_STEPS trajectory-steps), then the serial one
    run_ours(20, 100)
    run_ours(20, 1)
    if a.only != "unquantized":
        targets_section(a.quick)
        quantized_section(a.quick, nb_batch)
    if a.only != "quantized":
        print("\njitcdde needs a discrete-delay DDE: the predictor integral becomes Z' = AZ + BU"
              " - e^{AD} B U(t-D),\nwhose hidden modes are the eigenvalues of A (Mondie &"
              " Michiels 2003): unstable for the paper's A.")
        unquantized_vs_jitcdde(A, "paper's A (unstable)", not a.no_jitcdde, a.quick)
        rounds = a.rounds if a.rounds is not None else (1 if a.quick else 3)
        unquantized_vs_jitcdde(np.array([[-1.0, 1.0], [0.0, -0.5]]),
                               "Hurwitz variant A = [[-1, 1], [0, -0.5]]", not a.no_jitcdde,
                               a.quick, rounds)


def quantized_section(quick: bool, nb_batch: int) -> None:
    # reference for the quantized law's accuracy at t = 20: the same scheme at N = 20000
    ref = run_ours(20000, 1).X_end[0]
    print("\n== quantized switched law (Theorem 1, as printed, tau = 1) ==")
    print("ours steps/s: wall clock of the compiled loop; per CPU-s: the same work per second of"
          " CPU time\n(summed over threads; what one idle core does, x2 for the batch on 2 idle"
          " cores)")
    print(f"{'N':>6} {'batch':>6} {'ours steps/s':>14} {'per CPU-s':>11} {'(whole call)':>13}"
          f" {'numpy steps/s':>14} {'ratio':>8} {'|X(20)-ref| ours':>18} {'numpy':>10}")
    for N in (100, 1000):
        steps = int(H * N / D)
        for nb in (1, nb_batch):
            if N == 1000 and nb == 1:  # the targets' measurement
                one = single_n1000(quick)
                tot, sec, csec = one["total"], one["best"], one["cpu"]
            else:
                tot, sec = timed_kernel(lambda N=N, nb=nb: run_ours(N, nb), 2 if quick else 3)
                csec = cpu_kernel(lambda N=N, nb=nb: run_ours(N, nb, cpu_time=True))
            rate = steps * nb / sec
            cpu = steps * nb / csec
            ours_err = float(np.linalg.norm(run_ours(N, 1).X_end[0] - ref))
            nsteps = steps if nb == 1 else max(20, int(2e6 / (N * nb)))
            X0 = batch_X0(nb)
            nsec = timed(lambda N=N, nb=nb, ns=nsteps, Xi=X0:
                         numpy_reference(N, nb, ns, Xi, 10.0), 1)
            nrate = nsteps * nb / nsec
            nerr = "-"
            if nb == 1:
                Xn = numpy_reference(N, 1, steps, X0, 10.0)[0]
                nerr = f"{float(np.linalg.norm(Xn - ref)):.2e}"
            print(f"{N:>6} {nb:>6} {rate:>14.3e} {cpu:>11.3e} {steps * nb / tot:>13.3e}"
                  f" {nrate:>14.3e} {rate / nrate:>8.1f}"
                  f" {ours_err:>18.2e} {nerr:>10}")


@functools.lru_cache(maxsize=2)
def single_n1000(quick: bool) -> dict[str, float]:
    """One trajectory at N = 1000, measured once for the targets and the table alike (they
    used to time it separately, best of a few runs each, and a neighbour's burst of load in
    one of the two windows made them disagree by up to 2x): best and median wall clock of the
    compiled loop over many runs, best CPU seconds, best whole call."""
    reps = 15 if quick else 40
    walls, tots = [], []
    for _ in range(reps):
        t = time.perf_counter()
        tr = run_ours(1000, 1)
        tots.append(time.perf_counter() - t)
        walls.append(tr.kernel_seconds)
    cpu = cpu_kernel(lambda: run_ours(1000, 1, cpu_time=True), 5)
    return {"best": min(walls), "median": float(np.median(walls)), "cpu": cpu,
            "total": min(tots), "reps": reps}


@njit(parallel=True)
def parallel_loop(n: int, m: int) -> np.ndarray:
    """The machine's baseline for the batch's thread scaling: n independent tasks of m steps
    of eight independent multiply-adds (no memory traffic, no shared data)."""
    out = np.empty(n)
    for i in prange(n):
        a, b, c, d = 1.0 + i * 1e-9, 0.5, 0.25, 0.125
        e, f, g, h = 1.5, 2.5, 3.5, 4.5
        for _ in range(m):
            a, b, c, d = (a * 0.9999999 + 1e-7, b * 0.9999998 + 1e-7, c * 0.9999997 + 1e-7,
                          d * 0.9999996 + 1e-7)
            e, f, g, h = (e * 0.9999999 + 2e-7, f * 0.9999998 + 2e-7, g * 0.9999997 + 2e-7,
                          h * 0.9999996 + 2e-7)
        out[i] = a + b + c + d + e + f + g + h
    return out


@njit(nogil=True)
def _serial_rows(cst: np.ndarray, X0: np.ndarray, U0: np.ndarray, out: np.ndarray,
                 rows: tuple[int, int, int, int]) -> int:
    """The serial kernel over trajectories rows[0]..rows[1]-1, without the GIL (one worker)."""
    return run_characteristics_serial(cst, X0, U0, NO_PLANTS, 1, out, rows)


def plain_threads(N: int, nb: int, parts: int) -> float:
    """Wall seconds of the batch run_ours(N, nb) as ``parts`` static shares on as many plain
    Python threads, each the serial kernel into its own output array: the same compiled
    trajectories with nothing shared but the read-only inputs (no thread pool, no claims).
    The machine's own scaling for this code, the baseline of the batch's."""
    pr = prepared(N)
    X0, U0 = _inputs(N, nb, 10.0)
    outs = [np.empty(pr.out_size(nb, 1)) for _ in range(parts)]

    def share(i: int) -> None:
        rows = (nb * i // parts, nb * (i + 1) // parts, pr.samples_recorded, pr.maxsw)
        _serial_rows(pr.cst, X0, U0, outs[i], rows)

    threads = [threading.Thread(target=share, args=(i,)) for i in range(parts)]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    return time.perf_counter() - t


def scaling_rounds(nb: int, rounds: int) -> dict[str, dict[int, float]]:
    """Best wall seconds on 1 and on all of numba's threads, over interleaved rounds (a burst
    of load hits every column alike): the batch at N = 1000, the same trajectories as static
    shares on plain threads (:func:`plain_threads`), and a register-only loop."""
    import numba

    nthreads = numba.get_num_threads()
    best: dict[str, dict[int, float]] = {k: {1: math.inf, nthreads: math.inf}
                                         for k in ("batch", "plain", "loop")}
    parallel_loop(1, 10)  # compiled outside the rounds
    plain_threads(1000, 2, 1)
    for _ in range(rounds):
        for th in (1, nthreads):
            numba.set_num_threads(th)
            best["batch"][th] = min(best["batch"][th], run_ours(1000, nb).kernel_seconds)
            best["plain"][th] = min(best["plain"][th], plain_threads(1000, nb, th))
            t = time.perf_counter()
            parallel_loop(nb, 60_000)
            best["loop"][th] = min(best["loop"][th], time.perf_counter() - t)
    numba.set_num_threads(nthreads)
    return best


def targets_section(quick: bool) -> None:
    """The speed targets, each a ratio or rate measured in this run (best of repeats)."""
    import numba

    print("\n== targets (quantized switched law, paper's plant, horizon 20) ==")
    reps = 10 if quick else 40
    # per-call overhead: the whole simulate() call against its own compiled loop, N = 100
    run_ours(100, 1)
    tot, ker = timed_kernel(lambda: run_ours(100, 1), reps)
    print(f"N = 100, one trajectory: whole simulate() call {tot * 1e6:.1f} us, compiled loop"
          f" {ker * 1e6:.1f} us: ratio {tot / ker:.2f} (target <= 1.5)")
    steps = int(H * 1000 / D)
    one = single_n1000(quick)
    print(f"N = 1000, one trajectory: {steps / one['best']:.3e} trajectory-steps/s wall (best"
          f" of {one['reps']}; median {steps / one['median']:.3e}), {steps / one['cpu']:.3e} per"
          " CPU-second (target >= 3e7 on an idle core; the table below prints this same"
          " measurement)")
    nb = 100 if quick else 1000
    th = numba.get_num_threads()
    best = scaling_rounds(nb, 2 if quick else 6)
    x = {k: v[1] / v[th] for k, v in best.items()}
    b = best["batch"]
    print(f"N = 1000, batch of {nb}: {steps * nb / b[1]:.3e} steps/s on 1 thread,"
          f" {steps * nb / b[th]:.3e} on {th}: x{x['batch']:.2f} (target >= 1.8 on 2 cores;"
          " other jobs on the machine take their share); in the same rounds, what this machine"
          f" gave then: the same trajectories as static shares on plain threads x{x['plain']:.2f},"
          f" a register-only loop x{x['loop']:.2f}")
    load = ", ".join(f"{v:.1f}" for v in os.getloadavg())
    print(f"load average after: {load}")


if __name__ == "__main__":
    main()
