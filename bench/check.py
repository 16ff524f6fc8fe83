"""Benchmark of ``certify check`` (not a test: prints times and ratios measured in one run).

For the paper example, random stabilized plants with n = 2, 8, 32 and a certified chain of
2x2 blocks with n = 32 (``chain_plant``):
- the whole process (``certify check FILE --format text`` in a fresh interpreter),
- the rigorous constants (``run_check`` in-process, including the certified M_sigma),
- a float-only computation of the same constants (numpy/scipy, same formulas in the float
  context, float estimate of M_sigma), and the ratio rigorous / float.
Targets: paper example under 1 s whole process; n = 32 under 10 s (under 2 s on an idle
machine since the evidence is produced by the check); in-process ``run_check`` + certificate on
examples/paper_theorem1_holds.json under 50 ms; whole processes as ratios against
``python -c "import numpy, flint"`` timed in the same run (``certify --help`` <= 0.5x,
``certify check ... --format json`` <= 1.5x; first table, best of max(R, 5) interleaved runs,
wall and CPU time, the text output beside them; "met" / "MISSED" against each target).  Every
process runs this checkout's code (PYTHONPATH = the repository root) with bytecode caches, as
an installed copy does (PYTHONDONTWRITEBYTECODE is dropped for the children; the first run
writes the caches and is not counted).

The all-"auto" chain n = 32 (``chain_plant``) is also timed as a whole process against 2 s
(``scale32``; "met" / "MISSED", and MISSED whenever its exit code is not 0, certified).

Usage: .venv/bin/python bench/check.py [--repeat R] [--startup-only] [--scale32-only]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from fractions import Fraction

import numpy as np
import scipy.linalg as sla

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from certify.check import run_check  # noqa: E402
from certify.constants.exp_bound import forget_enclosures  # noqa: E402
from certify.constants.formulas import FloatContext, Inputs, theorem_constants  # noqa: E402
from certify.spec.reader import read_plant  # noqa: E402


def random_plant(n: int, seed: int) -> dict:
    """A random A (entries in [-1, 1], 3 decimals), B, and an LQR gain rounded to 6 digits;
    retried until A + BK is Hurwitz (checked later, exactly, by certify itself)."""
    rng = np.random.default_rng(seed)
    while True:
        A = np.round(rng.uniform(-1, 1, (n, n)), 3)
        B = np.round(rng.uniform(-1, 1, (n, 1)), 3)
        P = sla.solve_continuous_are(A, B, np.eye(n), np.eye(1))
        K = -np.round((B.T @ P).ravel(), 6)
        if np.max(np.linalg.eigvals(A + B @ K[None, :]).real) < -1e-3:
            break
        seed += 1000
    q = lambda x: str(Fraction(str(x)))  # noqa: E731 - exact decimal text
    return {
        "format": "certify/plant@1", "name": f"random n={n}",
        "A": [[q(x) for x in r] for r in A], "B": [q(x) for x in B.ravel()],
        "K": [q(x) for x in K], "D": "1/2",
        "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-12"},
        "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                   "nu": "auto", "mu0": 1, "tau": 1},
        "initial": {"X0": ["1"] * n, "u0": "1"},
    }


def chain_plant(n: int) -> dict:
    """A certified all-"auto" plant of any even size: 2x2 non-normal blocks [[-1 - b/16, 3],
    [0, -2 - b/16]] coupled by 1/4 into one chain driven at its last state (S ~ 2, F + F^T
    indefinite, so exp_bound needs the partition proof, not the exact dissipative test)."""
    A = [["0"] * n for _ in range(n)]
    for b in range(n // 2):
        i = 2 * b
        A[i][i], A[i][i + 1] = str(-1 - Fraction(b, 16)), "3"
        A[i + 1][i + 1] = str(-2 - Fraction(b, 16))
        if i + 2 < n:
            A[i + 1][i + 2] = "1/4"
    return {
        "format": "certify/plant@1", "name": f"chain n={n}", "A": A,
        "B": ["0"] * (n - 1) + ["1"], "K": ["0"] * (n - 1) + ["-1/2"], "D": "1/2",
        "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-12"},
        "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                   "nu": "auto", "mu0": 1, "tau": "auto"},
        "initial": {"X0": ["1/1000"] * n, "u0": "0"},
    }


def float_constants(plant) -> float:
    """Float-only: same formulas in the float context, float estimate of M_sigma."""
    from certify.constants import exp_bound as eb

    t = time.perf_counter()
    A = np.array([[float(x) for x in r] for r in plant.A])
    B = np.array([float(x) for x in plant.B])
    K = np.array([float(x) for x in plant.K])
    Acl = A + np.outer(B, K)
    sigma = 0.5 * float(-np.max(np.linalg.eigvals(Acl).real))
    Acl_q = tuple(tuple(r) for r in plant.A)  # shape only; estimate uses the closed loop
    del Acl_q
    from certify.numeric.exact import closed_loop

    Ms = eb.estimate_exp_sup(closed_loop(plant.A, plant.B, plant.K), Fraction(sigma))
    x = Inputs(theorem=plant.theorem, norm_A=np.linalg.norm(A, 2), norm_B=np.linalg.norm(B),
               norm_K=np.linalg.norm(K), norm_Acl=np.linalg.norm(Acl, 2), D=float(plant.D),
               lam=100.0, sigma=sigma, M_sigma=Ms, epsilon=0.1, nu=0.1, mu0=1.0, tau=1.0,
               M=float(plant.quantizer.M), Delta_P=float(plant.quantizer.Delta), norm_initial=1.0)
    with np.errstate(all="ignore"):  # as certify's own float callers: nonsense constants of a
        theorem_constants(FloatContext(), x)  # failed hypothesis are inf/nan, not warnings
    return time.perf_counter() - t


#: what the ``certify`` console script runs, with this checkout first on the path
CERTIFY = [sys.executable, "-c", "from certify.cli.main import entry; entry()"]

#: children run as an installed copy does: with bytecode caches (``pip install`` compiles
#: them; PYTHONDONTWRITEBYTECODE=1 would recompile every module of certify in every process)
ENV = {**{k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"},
       "PYTHONPATH": ROOT}


def timed(cmd: list[str]) -> tuple[float, float]:
    """Wall and CPU (user + system) seconds of one whole process (its output discarded)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   check=False)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def best_of(cmd: list[str], repeat: int) -> tuple[float, float]:
    """Best wall and best CPU time over ``repeat`` runs (the minimum is the least disturbed by
    other load on the machine)."""
    runs = [timed(cmd) for _ in range(repeat)]
    return min(w for w, _ in runs), min(c for _, c in runs)


def whole_process(path: str) -> float:
    return timed(CERTIFY + ["check", path])[0]


def _goal(value: float, target: float | None, unit: str = "x") -> str:
    if target is None:
        return ""
    return f"<= {target}{unit}  " + ("met" if value <= target else "MISSED")


def startup(repeat: int) -> None:
    """Start-up ratios against importing numpy and flint in a bare interpreter, interleaved
    (each round times every command once) so that a change of load hits all of them."""
    paper = os.path.join(ROOT, "examples", "paper_theorem1_holds.json")
    cases = [
        ("import numpy, flint", [sys.executable, "-c", "import numpy, flint"], None),
        ("certify --help", CERTIFY + ["--help"], 0.5),
        ("certify check (text)", CERTIFY + ["check", paper], None),
        ("certify check --format json", CERTIFY + ["check", paper, "--format", "json"], 1.5),
    ]
    for _, cmd, _ in cases:  # warm-up: bytecode caches written, files in the page cache
        timed(cmd)
    walls: list[list[float]] = [[] for _ in cases]
    cpus: list[list[float]] = [[] for _ in cases]
    for _ in range(repeat):
        for i, (_, cmd, _) in enumerate(cases):
            w, c = timed(cmd)
            walls[i].append(w)
            cpus[i].append(c)
    base_w, base_c = min(walls[0]), min(cpus[0])
    print(f"start-up (best of {repeat})         wall s  ratio    cpu s  ratio  target (wall)")
    for i, (name, _, target) in enumerate(cases):
        w, c = min(walls[i]), min(cpus[i])
        goal = "(baseline)" if i == 0 else _goal(w / base_w, target)
        print(f"{name:<30} {w:>8.3f} {w / base_w:>6.2f} {c:>8.3f} {c / base_c:>6.2f}  {goal}")
    print()


def in_process(repeat: int) -> None:
    """run_check + the certificate, in process (the check produces every piece of evidence);
    best wall and best CPU (``time.process_time``) time: on a shared machine the CPU time is
    the one that other load does not inflate."""
    from certify.certificate.writer import to_json

    plant = read_plant(os.path.join(ROOT, "examples", "paper_theorem1_holds.json"))
    run_check(plant)  # warm caches (library versions, imports)
    best = {"check": float("inf"), "cert": float("inf"), "check_cpu": float("inf"),
            "cert_cpu": float("inf")}
    for _ in range(repeat):
        forget_enclosures()  # a cold memo: a first check in a process, not a repeated one
        t, c = time.perf_counter(), time.process_time()
        r = run_check(plant)
        t1, c1 = time.perf_counter(), time.process_time()
        to_json(r)
        t2, c2 = time.perf_counter(), time.process_time()
        for key, value in (("check", t1 - t), ("cert", t2 - t1), ("check_cpu", c1 - c),
                           ("cert_cpu", c2 - c1)):
            best[key] = min(best[key], value)
    total = (best["check"] + best["cert"]) * 1e3
    cpu = (best["check_cpu"] + best["cert_cpu"]) * 1e3
    print(f"paper_theorem1_holds in process (best of {repeat}): run_check "
          f"{best['check'] * 1e3:.1f} ms + certificate {best['cert'] * 1e3:.1f} ms = {total:.1f} "
          f"ms (CPU {cpu:.1f} ms)  {_goal(total, 50, ' ms')}")


#: the all-"auto" target at n = 32: the whole ``certify check`` process on an idle machine
SCALE32_TARGET_S = 2.0


def _timed_rc(cmd: list[str]) -> tuple[float, float, int]:
    """Wall and CPU (user + system) seconds of one whole process, and its exit code."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    rc = subprocess.run(cmd, cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL,
                        stderr=subprocess.DEVNULL, check=False).returncode
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), rc


def scale32(repeat: int) -> None:
    """``certify check`` on the all-"auto" chain n = 32 (``chain_plant``: lambda, sigma,
    M_sigma, epsilon, nu and tau all "auto"; the plant format has no "auto" for mu0), whole
    process, best of ``repeat`` (at least 3) after one warm-up run, against 2 s; the exit code
    must say certified (0), or the time does not count."""
    tmp = tempfile.mkdtemp(prefix="certify-bench-")
    path = os.path.join(tmp, "chain_32.json")
    with open(path, "w") as fh:
        json.dump(chain_plant(32), fh)
    cmd = CERTIFY + ["check", path]
    _timed_rc(cmd)  # warm-up: bytecode caches, page cache
    runs = [_timed_rc(cmd) for _ in range(max(repeat, 3))]
    wall, cpu = min(w for w, _, _ in runs), min(c for _, c, _ in runs)
    codes = sorted({rc for _, _, rc in runs})
    ok = codes == [0]
    goal = _goal(wall, SCALE32_TARGET_S, " s") if ok else f"MISSED (exit codes {codes})"
    print(f"chain n=32 all-auto, whole process (best of {len(runs)}): wall {wall:.3f} s, "
          f"cpu {cpu:.3f} s, exit {codes}  {goal}")
    print()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs per measurement, best taken (start-up and in-process: at least 5)")
    ap.add_argument("--startup-only", action="store_true")
    ap.add_argument("--scale32-only", action="store_true",
                    help="only the all-auto n = 32 whole-process target")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores "
          "(ratios are taken within this run)")
    if args.scale32_only:
        scale32(args.repeat)
        return
    startup(max(args.repeat, 5))
    in_process(max(args.repeat, 15))  # 40 ms each: more runs, a steadier best
    if args.startup_only:
        return
    scale32(args.repeat)
    cases = [("paper example", os.path.join(ROOT, "examples", "paper_as_printed.json"))]
    tmp = tempfile.mkdtemp(prefix="certify-bench-")
    for n in (2, 8, 32):
        path = os.path.join(tmp, f"random_{n}.json")
        with open(path, "w") as fh:
            json.dump(random_plant(n, seed=n), fh)
        cases.append((f"random n={n}", path))
    path = os.path.join(tmp, "chain_32.json")
    with open(path, "w") as fh:
        json.dump(chain_plant(32), fh)
    cases.append(("chain n=32", path))
    print(f"{'case':<16} {'process s':>10} {'rigorous s':>11} {'float s':>9} {'ratio':>8}  verdict")
    for name, path in cases:
        plant = read_plant(path)
        proc = min(whole_process(path) for _ in range(args.repeat))
        best = float("inf")
        verdict = ""
        for _ in range(args.repeat):
            t = time.perf_counter()
            r = run_check(plant)
            best = min(best, time.perf_counter() - t)
            verdict = r.verdict.value
        fl = min(float_constants(plant) for _ in range(args.repeat))
        print(f"{name:<16} {proc:>10.3f} {best:>11.3f} {fl:>9.4f} {best / fl:>8.1f}  {verdict}")


if __name__ == "__main__":
    main()
