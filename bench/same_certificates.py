"""Compare ``certify check FILE --format json`` of two checkouts on every examples/*.json.

A change meant to be speed-only (start-up, float steering) must leave every certificate
byte-identical, with the same exit code and stderr.  Usage (OTHER: another checkout, e.g.
``git archive REV | tar -x -C /tmp/old``):

    .venv/bin/python bench/same_certificates.py OTHER

Prints one line per example; exit code 1 when any differs.
"""

from __future__ import annotations

import glob
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(checkout: str, path: str) -> tuple[int, str, str]:
    env = {**os.environ, "PYTHONPATH": checkout}
    proc = subprocess.run([sys.executable, "-c", "from certify.cli.main import entry; entry()",
                           "check", path, "--format", "json"], capture_output=True, text=True,
                          cwd=checkout, env=env, check=False)
    return proc.returncode, proc.stdout, proc.stderr


def main() -> int:
    other = os.path.abspath(sys.argv[1])
    differ = 0
    for path in sorted(glob.glob(os.path.join(ROOT, "examples", "*.json"))):
        here, there = run(ROOT, path), run(other, path)
        same = here == there
        differ += not same
        print(f"{'same' if same else 'DIFFERENT'}  exit {here[0]}  {len(here[1])} bytes  "
              f"{os.path.basename(path)}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
