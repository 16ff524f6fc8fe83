"""Benchmark of the closed-loop simulator (not a test; prints rates and ratios).

Paper's plant (Section simulation), quantized switched law (Theorem 1, constants as printed,
tau = 1), horizon 20: trajectory-steps per second for 1 trajectory and a batch of 1000, for
N = 100 and N = 1000, next to a plain numpy reference implementation timed in the same run; and,
on the unquantized law (the only one jitcdde can express: the quantized law re-quantizes the whole
delay window when mu switches, which no discrete-delay DDE state captures), jitcdde installed in
its own venv (bench/.venv-jitcdde, never the project venv), with the accuracy of each at t = 20.

Run: .venv/bin/python bench/simulate.py [--quick] [--no-jitcdde]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import scipy.linalg

from certify.laws.quantizer import estimate_q
from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant, exact_steps
from certify.simulate.run import simulate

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


def batch_X0(nb: int) -> np.ndarray:
    rng = np.random.default_rng(1)
    X = np.tile([10.0, 0.0], (nb, 1))
    X[1:] += rng.uniform(-1, 1, size=(nb - 1, 2))
    return X


def run_ours(N: int, nb: int, law: Law = Law.SWITCHED_STATE, horizon: float = H,
             u0: float = 10.0, X0: np.ndarray | None = None):
    X = batch_X0(nb) if X0 is None else X0
    return simulate([FP], law, N=N, horizon=horizon, X0=X, u0_nodes=np.full((nb, N + 1), u0),
                    constants=[C], mu0=[1.0], tau=[1.0], event_rhs=[RHS], samples=100,
                    want_w=False)


def timed(fn, repeat: int = 3) -> float:
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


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
    import json, sys, time, math
    import numpy as np, scipy.linalg, symengine
    from jitcdde import jitcdde, y, t
    A = np.array([[-1.0, 1.0], [0.0, 1.0]]); B = np.array([0.0, 1.0]); K = np.array([0.0, -3.0])
    D = 1.0; X0 = np.array([10.0, 0.0]); c = float(sys.argv[1]); rtol = float(sys.argv[2])
    eAD = scipy.linalg.expm(A * D); KeAD = K @ eAD; eADB = eAD @ B
    Mg = np.zeros((3, 3)); Mg[:2, :2] = A * D; Mg[:2, 2] = B * D
    Z0 = scipy.linalg.expm(Mg)[:2, 2] * c
    U = lambda d: sum(KeAD[i] * y(i, t - d) for i in range(2)) + sum(K[i] * y(2 + i, t - d) for i in range(2))
    Unow = sum(KeAD[i] * y(i) for i in range(2)) + sum(K[i] * y(2 + i) for i in range(2))
    f = [sum(A[a, b] * y(b) for b in range(2)) + B[a] * U(D) for a in range(2)]
    f += [sum(A[a, b] * y(2 + b) for b in range(2)) + B[a] * Unow - eADB[a] * U(D) for a in range(2)]
    dde = jitcdde(f, max_delay=D, verbose=False)
    dde.compile_C(verbose=False)
    times = np.arange(0.0, 20.0 + 1e-9, 0.01)
    best = math.inf
    for _ in range(3):
        dde.purge_past(); dde.constant_past([X0[0], X0[1], Z0[0], Z0[1]], time=0.0)
        dde.set_integration_parameters(rtol=rtol, atol=rtol * 1e-3)
        t1 = time.perf_counter()
        dde.step_on_discontinuities()
        for tt in times[1:]:
            s = dde.integrate(tt)
        best = min(best, time.perf_counter() - t1)
    print(json.dumps({"seconds": best, "X20": [float(s[0]), float(s[1])]}))
''')


def jitcdde_run(c: float, rtols: list[float]) -> list[dict] | str:
    venv = HERE / ".venv-jitcdde"
    py = venv / "bin" / "python"
    try:
        if not py.exists():
            subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True,
                           capture_output=True, timeout=300)
            (venv / ".gitignore").write_text("*\n")  # keep the venv out of git
        chk = subprocess.run([str(py), "-c", "import jitcdde"], capture_output=True)
        if chk.returncode != 0:
            subprocess.run([str(py), "-m", "pip", "install", "-q", "jitcdde", "numpy", "scipy"],
                           check=True, capture_output=True, timeout=900)
        out = []
        for rt in rtols:
            r = subprocess.run([str(py), "-c", JITCDDE_SCRIPT, repr(c), repr(rt)],
                               capture_output=True, text=True, timeout=900)
            if r.returncode != 0:
                return "jitcdde unavailable (run failed: " + r.stderr.strip().splitlines()[-1] + ")"
            d = json.loads(r.stdout.strip().splitlines()[-1])
            d["rtol"] = rt
            out.append(d)
        return out
    except (subprocess.SubprocessError, OSError) as exc:
        return f"jitcdde unavailable ({type(exc).__name__})"


def _int_expA_B(t: float) -> np.ndarray:
    Mg = np.zeros((3, 3))
    Mg[:2, :2] = A * t
    Mg[:2, 2] = B * t
    return np.asarray(scipy.linalg.expm(Mg)[:2, 2])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="batch of 100, fewer repeats")
    ap.add_argument("--no-jitcdde", action="store_true")
    a = ap.parse_args()
    nb_batch = 100 if a.quick else 1000
    print(f"cores: {os.cpu_count()}; plant: paper Section 5; horizon {H:g}")
    run_ours(20, 2)  # JIT warm-up (cached compile) outside the timed region
    # reference for the quantized law's accuracy at t = 20: the same scheme at N = 20000
    ref = run_ours(20000, 1).X_end[0]
    print("\n== quantized switched law (Theorem 1, as printed, tau = 1) ==")
    print(f"{'N':>6} {'batch':>6} {'ours steps/s':>14} {'numpy steps/s':>14} {'ratio':>8}"
          f" {'|X(20)-ref| ours':>18} {'numpy':>10}")
    for N in (100, 1000):
        steps = int(H * N / D)
        for nb in (1, nb_batch):
            sec = timed(lambda N=N, nb=nb: run_ours(N, nb), 2 if a.quick else 3)
            rate = steps * nb / sec
            ours_err = float(np.linalg.norm(run_ours(N, 1).X_end[0] - ref))
            nsteps = steps if nb == 1 else max(20, int(2e6 / (N * nb)))
            X0 = batch_X0(nb)
            nsec = timed(lambda N=N, nb=nb, ns=nsteps, X0=X0:
                         numpy_reference(N, nb, ns, X0, 10.0), 1)
            nrate = nsteps * nb / nsec
            nerr = "-"
            if nb == 1:
                nerr = f"{float(np.linalg.norm(numpy_reference(N, 1, steps, X0, 10.0)[0] - ref)):.2e}"
            print(f"{N:>6} {nb:>6} {rate:>14.3e} {nrate:>14.3e} {rate / nrate:>8.1f}"
                  f" {ours_err:>18.2e} {nerr:>10}")
    # unquantized law, compatible data (u0 = U_nom(0)): exact closed loop after t = D
    c = float(K @ scipy.linalg.expm(A * D) @ np.array([10.0, 0.0]) / (1.0 - K @ _int_expA_B(D)))
    XD = scipy.linalg.expm(A * D) @ np.array([10.0, 0.0]) + _int_expA_B(D) * c
    exact = scipy.linalg.expm((A + np.outer(B, K)) * (H - D)) @ XD
    print("\n== unquantized law (eq. nominalU), compatible u0, exact solution known ==")
    rows = []
    for N in (100, 1000):
        X0 = np.array([[10.0, 0.0]])
        sec = timed(lambda N=N: run_ours(N, 1, Law.UNQUANTIZED, u0=c, X0=X0))
        err = float(np.linalg.norm(run_ours(N, 1, Law.UNQUANTIZED, u0=c, X0=X0).X_end[0]
                                   - exact))
        rows.append((N, sec, err))
        print(f"ours N = {N:>5}: {sec * 1e3:8.2f} ms per trajectory, |X(20) - exact| = {err:.2e}")
    if a.no_jitcdde:
        print("jitcdde skipped (--no-jitcdde)")
        return
    jr = jitcdde_run(c, [1e-4, 1e-6, 1e-8])
    if isinstance(jr, str):
        print(jr)
        return
    for d in jr:
        err = float(np.linalg.norm(np.array(d["X20"]) - exact))
        better = [(N, s) for N, s, e in rows if e <= err]
        cmp_ = (f"ours at N = {better[0][0]} is {d['seconds'] / better[0][1]:.0f}x faster at equal"
                " or better accuracy") if better else "ours is less accurate at every N tried"
        print(f"jitcdde rtol = {d['rtol']:.0e}: {d['seconds'] * 1e3:8.1f} ms, |X(20) - exact| ="
              f" {err:.2e}; {cmp_}")


if __name__ == "__main__":
    main()
