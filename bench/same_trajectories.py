"""Compare the simulator's outputs of two checkouts, field by field, over a fixed matrix of runs.

A change meant to be speed-only (the kernels' call structure, the Python path around them)
must leave every output bit-identical.  This runs the same simulations in this checkout and in
OTHER (a subprocess each, ``PYTHONPATH`` the checkout) and compares a SHA-256 of every output
field of every run: every scheme and law, N from 3 to 60, batches of 1, 3 and 400 (the last on
numba's threads: at least PARALLEL_MIN_STEPS trajectory-steps), no and all signals, two plants
with ``plant_of``, a short switch log (truncated), and each single call again through the
last-call path and through ``run()``.  Usage (OTHER: e.g. ``git worktree add --detach
/tmp/base REV``):

    .venv/bin/python bench/same_trajectories.py OTHER

Prints one line per differing run and a summary; exit code 1 when any differs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

DUMP = r'''
import dataclasses, hashlib, json, numpy as np
from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import Scheme, Signal, prepare, simulate

B = np.array([0.0, 1.0]); K = np.array([0.0, -3.0])
PLANTS = [FloatPlant(A=np.array(a), B=B, K=K, D=1.0, M=2.0, step=0.02, paper_floor=False,
                     layer=0.0) for a in ([[-1.0, 1.0], [0.0, 1.0]], [[-1.0, 1.0], [0.0, -0.5]])]
C = SwitchingConstants(Mbar=0.6, Mbar1=2.0, Omega=0.63, T=2.0, norm_A=2.0, M3=30.26, M=2.0,
                       Delta=0.02, source="overrides")
SKIP = {"kernel_seconds", "kernel_cpu_seconds"}
ALL = Signal.X_NORM | Signal.U_SUP | Signal.W_SUP | Signal.SATURATION

def digest(tr):
    h = {}
    for f in dataclasses.fields(tr):
        if f.name in SKIP:
            continue
        v = getattr(tr, f.name)
        if isinstance(v, np.ndarray):
            raw = np.ascontiguousarray(v).tobytes()
            v = (v.dtype.str, v.shape, hashlib.sha256(raw).hexdigest())
        h[f.name] = repr(v)
    return h

def cases():
    rng = np.random.default_rng(7)
    for scheme in Scheme:
        for law in Law:
            if scheme is Scheme.CHARACTERISTICS4 and law is not Law.UNQUANTIZED:
                continue
            for N in (3, 4, 7, 60):
                if scheme is not Scheme.CHARACTERISTICS4 and N == 3:
                    continue
                dt = 1.0 / N / 2 if scheme is Scheme.LAX_FRIEDRICHS else None
                for nb in (1, 3, 400):
                    for sig in (Signal(0), ALL):
                        for two in (False, True):
                            if nb == 400 and (sig or two) and N != 7:
                                continue
                            X0 = np.tile([10.0, 5.0], (nb, 1)) + rng.uniform(-1, 1, (nb, 2))
                            u0 = np.full((nb, N + 1), -2.7) + rng.uniform(-0.5, 0.5, (nb, N + 1))
                            fps = PLANTS if two else PLANTS[:1]
                            po = np.arange(nb, dtype=np.int64) % 2 if two else None
                            p = len(fps)
                            kw = dict(N=N, horizon=6.0, constants=[C] * p, mu0=[1.0] * p,
                                      tau=[1.0] * p, event_rhs=[C.M * C.Mbar - C.Delta] * p,
                                      scheme=scheme, dt=dt, want_w=N != 60, signals=sig,
                                      samples=50 if N == 60 else 200)
                            name = f"{scheme.value} {law.name} N={N} nb={nb} sig={int(sig)}"
                            yield f"{name} two={two}", fps, law, kw, X0, u0, po

out = {}
for name, fps, law, kw, X0, u0, po in cases():
    tr = simulate(fps, law, X0=X0, u0_nodes=u0, plant_of=po, **kw)
    out[name] = digest(tr)
    if po is None and X0.shape[0] == 1:
        again = simulate(fps, law, X0=X0, u0_nodes=u0, **kw)  # the last-call path
        pr = prepare(fps, law, **kw)
        out[name + " again"] = digest(again)
        out[name + " run()"] = digest(pr.run(X0, u0))
        out[name + " cpu"] = digest(pr.run(X0, u0, cpu_time=True))
# a switch log shorter than the switches: truncated, with its note
pr = prepare(PLANTS[:1], Law.SWITCHED_STATE, N=20, horizon=40.0, constants=[C], mu0=[1.0],
             tau=[0.2], event_rhs=[C.M * C.Mbar - C.Delta], samples=100, want_w=True)
pr = dataclasses.replace(pr, maxsw=2)
out["truncated log"] = digest(pr.run(np.array([[10.0, 0.0]]), np.full((1, 21), 10.0)))
print(json.dumps(out))
'''


def dump(checkout: str) -> dict[str, dict[str, str]]:
    env = {**os.environ, "PYTHONPATH": checkout}
    proc = subprocess.run([sys.executable, "-c", DUMP], capture_output=True, text=True,
                          cwd=checkout, env=env, check=False)
    if proc.returncode != 0:
        sys.exit(f"{checkout}: the dump failed:\n{proc.stderr[-3000:]}")
    result: dict[str, dict[str, str]] = json.loads(proc.stdout)
    return result


def main() -> int:
    other = os.path.abspath(sys.argv[1])
    here, there = dump(ROOT), dump(other)
    differ = 0
    for name in sorted(set(here) | set(there)):
        a, b = here.get(name), there.get(name)
        if a != b:
            differ += 1
            fields = sorted(k for k in set(a or {}) | set(b or {})
                            if (a or {}).get(k) != (b or {}).get(k))
            print(f"DIFFERENT  {name}: {', '.join(fields)}")
    nfields = sum(len(v) for v in here.values())
    verdict = "all the same" if not differ else f"{differ} runs differ"
    print(f"{len(here)} runs, {nfields} fields: {verdict}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
