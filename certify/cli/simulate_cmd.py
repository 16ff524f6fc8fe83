"""``certify simulate FILE``: simulate the closed loop of a plant file (float estimate).

Exit codes: 0 success, 2 usage or input error (one stderr line), 4 an output could not be
written.  stdout: the summary (text or JSON, sorted keys); with ``--out DIR`` also
``summary.json``, ``trajectory.npz`` and (``--plot``) ``figure.png`` written atomically.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import TYPE_CHECKING, Any

from certify.errors import CertifyError, SpecError

if TYPE_CHECKING:  # the simulator (numba) is imported by run(), not by ``certify --help``
    from certify.simulate.constants import SwitchingConstants
    from certify.spec.plant import Plant

__all__ = ["add_parser", "run", "resolve_constants"]

_LAWS = ("switched", "fixed", "nominal", "unquantized")
#: the values of certify.simulate.run.Scheme (pinned by tests/cli/test_simulate_cmd.py)
_SCHEMES = ("characteristics", "characteristics4", "lax-friedrichs")


def add_parser(sub: Any) -> None:
    p = sub.add_parser("simulate", help="simulate the closed loop (float estimate)",
                       description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("file")
    p.add_argument("--law", choices=_LAWS, default="switched",
                   help="switched: Theorem 1 or 2 law by quantizer mode; fixed (alias nominal):"
                        " the quantized law with a fixed --mu (Figs. 3-4); unquantized: "
                        "eq. nominalU")
    p.add_argument("--mu", type=float, default=None, help="the fixed zoom of --law fixed")
    p.add_argument("--as-printed", action="store_true",
                   help="switching constants from simulation.overrides, not the theorem")
    p.add_argument("--tau", type=float, default=None, help="override design.tau")
    p.add_argument("--scheme", choices=_SCHEMES, default=_SCHEMES[0],
                   help="characteristics (2nd order, default), characteristics4 (4th order, "
                        "--law unquantized only), lax-friedrichs (the paper's, 1st order)")
    p.add_argument("--N", type=int, default=None, help="space cells on [0, D]")
    p.add_argument("--horizon", type=float, default=None,
                   help="default: the file's, else t0_bound + 3 T (three zoom-ins), capped")
    p.add_argument("--out", default=None, help="directory for summary, data, figure")
    p.add_argument("--plot", action="store_true", help="write figure.png into --out")
    p.add_argument("--progress", action="store_true", help="progress bar even without a TTY")
    p.add_argument("--format", choices=("text", "json"), default="text")
    p.set_defaults(run=run)


def _fail(msg: str) -> int:
    sys.stderr.write(f"certify simulate: {msg}\n")
    return 2


def resolve_constants(plant: Plant, as_printed: bool) -> SwitchingConstants:
    """Overrides when asked, else the theorem's constants (raises ConstantsUnavailableError)."""
    from certify.simulate.constants import from_overrides, from_theorem
    from certify.simulate.discretize import float_plant


    if as_printed:
        return from_overrides(plant, float_plant(plant))
    return from_theorem(plant)


def _text(d: dict[str, Any]) -> str:
    lines = [f"law        {d['law']}  (scheme {d['scheme']}, N = {d['N']}, dt = {d['dt']:g})"]
    if d.get("constants_source"):
        lines.append(f"constants  from {d['constants_source']}")
    lines.append(f"t0         {d['t0'] if d['t0'] is not None else 'never (event not met)'}")
    sw = d["switch_times"]
    lines.append(f"switches   {len(sw)}" + (f": {', '.join(f'{v:g}' for v in sw[:12])}"
                                             + (" ..." if len(sw) > 12 else "") if sw else ""))
    lines.append(f"mu_final   {d['mu_final']:.6g}")
    lines.append(f"norm_max   {d['norm_max']:.6g}")
    lines.append(f"norm_final {d['norm_final']:.6g}  at t = {d['horizon']:g}")
    lines.append(f"converged  {'yes' if d['converged'] else 'no'} (heuristic, float estimate)")
    lines.append(f"horizon    {d['horizon']:g} ({d.get('horizon_source', 'given')}), tau = "
                 f"{d['tau']:g}")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    from certify.api.simulate import SimOptions, run_simulation
    from certify.cli.feedback import status
    from certify.simulate.output import figure_png, npz_bytes, summary_json
    from certify.spec.reader import read_plant

    if args.N is not None:  # before reading the plant: the option alone is wrong
        from certify.simulate.from_plant import too_few_cells
        from certify.simulate.run import Scheme

        why = too_few_cells(args.N, Scheme(args.scheme))
        if why is not None:
            return _fail(f"--N = {args.N}: {why}")
    if args.horizon is not None and not (args.horizon > 0 and math.isfinite(args.horizon)):
        return _fail(f"--horizon = {args.horizon}: must be a positive number")
    if args.tau is not None and not (args.tau > 0 and math.isfinite(args.tau)):
        return _fail(f"--tau = {args.tau}: must be a positive number")
    if args.plot and args.out is None:
        return _fail("--plot needs --out DIR")
    if args.law in ("fixed", "nominal"):
        if args.mu is None or not (args.mu > 0 and math.isfinite(args.mu)):
            return _fail(f"--law {args.law} needs --mu > 0 (got {args.mu})")
    elif args.mu is not None:
        return _fail("--mu applies only to --law fixed / nominal")
    plant = read_plant(args.file)
    opts = SimOptions(law=args.law, mu=args.mu, horizon=args.horizon, tau=args.tau,
                      scheme=args.scheme, N=args.N, as_printed=args.as_printed)
    try:
        with status("certify simulate: running (the first run compiles the kernel)",
                    force=args.progress):
            sim = run_simulation(plant, opts)
    except SpecError:
        raise  # the plant file's own field (simulation.dt): the input-error line, exit 2
    except (CertifyError, ValueError) as exc:
        return _fail(str(exc))
    d = sim.summary
    if args.out is not None:
        from certify.io.output import OutputDir

        with OutputDir(args.out) as out:
            out.write_text("summary.json", summary_json(d))
            out.write_bytes("trajectory.npz", npz_bytes(sim.trajectories))
            if args.plot:
                c = sim.constants
                line = c.M * c.Mbar if c is not None else None
                title = f"{plant.name}: {d['law']} law" + (f", mu = {args.mu:g}" if args.mu
                                                           else "")
                out.write_bytes("figure.png", figure_png(sim.trajectories, title, 0, line))
    sys.stdout.write(summary_json(d) if args.format == "json" else _text(d))
    for m in sim.messages:  # after the outputs: diagnostics on stderr
        sys.stderr.write(f"certify simulate: {m}\n")
    return 0
