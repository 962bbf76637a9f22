"""Command-line commands of ``plugcal.dem`` (registered by :mod:`plugcal.cli`).

``plugcal dem run SCENE.yaml --out DIR``
    Validate a scene file (``docs/scene-format.md``), simulate it and write
    ``wall_forces.csv``, ``particles.csv``, ``bonds.csv``, ``summary.json`` (and
    ``vtk/*.vtp`` with ``output.vtk: true``) to DIR, atomically.
``plugcal dem verify --out DIR [--case NAME ...]``
    Run the verification suite (``docs/validation.md``) and write
    ``DIR/verification.csv`` and ``DIR/verification.md``; exit status 1 if a case fails.
``plugcal dem bench [--case a|b|scaling] [--pack CSV] [--steps N] [--threads N] [--out FILE]``
    The engine benchmarks of :mod:`plugcal.dem.bench` (``docs/benchmarks.md``).

Heavy imports (numba, pandas) stay inside the handlers so ``plugcal --help`` is fast.
"""

from __future__ import annotations

import sys

from ..errors import PlugcalError


def register(subparsers) -> None:
    """Add this package's commands to the ``plugcal`` parser."""
    from ..cli import add_force_option

    dem = subparsers.add_parser("dem", help="run DEM scene files and the engine's verification suite")
    sub = dem.add_subparsers(dest="dem_command", metavar="DEM_COMMAND", parser_class=type(dem))

    run = sub.add_parser("run", help="simulate a scene file (see docs/scene-format.md)")
    run.add_argument("scene", metavar="SCENE.yaml", help="scene file")
    run.add_argument("--out", required=True, metavar="DIR", help="output directory (written atomically)")
    add_force_option(run)
    run.set_defaults(func=_run)

    ver = sub.add_parser("verify", help="run the verification cases (see docs/validation.md)")
    ver.add_argument("--out", required=True, metavar="DIR", help="output directory (verification.csv, verification.md)")
    ver.add_argument("--case", action="append", dest="cases", metavar="NAME",
                     help="run only this case (repeatable); default all")
    add_force_option(ver)
    ver.set_defaults(func=_verify)
    ben = sub.add_parser("bench", help="particle-steps per second: case a (resting pack), b (bonded, cone), scaling")
    ben.add_argument("--case", choices=["a", "b", "scaling"], default="a")
    ben.add_argument("--pack", help="pack CSV (x,y,z,r in m); default benchmarks/data/pack_4000.csv of the checkout")
    ben.add_argument("--steps", type=int, default=20000, help="timed steps (default 20000)")
    ben.add_argument("--threads", type=int, default=1, help="threads of the bond pass (case b only)")
    ben.add_argument("--out", help="also write the result as JSON to this file")
    add_force_option(ben)
    ben.set_defaults(func=_bench)
    dem.set_defaults(func=lambda args: (dem.print_help(), 2)[1])


def _bench(args) -> int:
    import json
    from pathlib import Path

    import pandas as pd

    from ..errors import PlugcalError
    from ..io import atomic_write_json, check_output_file, refuse_duplicate_columns, to_jsonable
    from . import bench

    pack = Path(args.pack) if args.pack else Path(__file__).resolve().parents[3] / "benchmarks/data/pack_4000.csv"
    if not pack.is_file():
        raise PlugcalError(f"pack file not found: {pack} (give --pack)")
    refuse_duplicate_columns(pack)
    try:
        xr = pd.read_csv(pack)[["x", "y", "z", "r"]].to_numpy(float)
    except (KeyError, ValueError) as exc:
        raise PlugcalError(f"{pack}: needs numeric columns x,y,z,r ({exc})") from None
    if args.steps < 1:
        raise PlugcalError("--steps must be >= 1")
    if args.threads != 1 and args.case != "b":
        raise PlugcalError("--threads applies to case b only (case a has no bonds)")
    if args.out:
        check_output_file(args.out, args.force, is_own=_is_bench_file)
    if args.case == "b":
        result = bench.case_b(xr, args.steps, threads=args.threads)
    else:
        result = {"a": bench.case_a, "scaling": bench.scaling}[args.case](xr, args.steps)
    print(json.dumps(to_jsonable(result), indent=1))
    if args.out:
        atomic_write_json(args.out, result)
    return 0


def _run(args) -> int:
    from ..io import check_output_dir
    from .scene import run_scene

    check_output_dir(args.out, "dem run", args.force)
    summary = run_scene(args.scene, args.out)
    print(f"plugcal dem run: {summary['steps']} steps of {summary['dt_s']:.3g} s, "
          f"{summary['particles']} particles, {summary['bonds_formed']} bonds "
          f"({summary['bonds_broken']} broken) -> {args.out}")
    return 0


def _is_bench_file(path) -> bool:
    """Whether ``path`` is a result of ``plugcal dem bench --out`` (so it may be replaced)."""
    import json
    from pathlib import Path

    try:
        return isinstance(json.loads(Path(path).read_text(encoding="utf-8")), dict)
    except (OSError, ValueError):
        return False


def markdown_table(frame) -> str:
    """The verification rows as a Markdown table."""
    lines = ["| case | quantity | expected | got | rel. error | pass |",
             "|---|---|---|---|---|---|"]
    for r in frame.itertuples(index=False):
        quantity = str(r.quantity).replace("|", "\\|")
        lines.append(f"| {r.case} | {quantity} | {r.expected:.6g} | {r.got:.6g} | "
                     f"{r.relative_error:.2e} | {'yes' if r.passed else '**NO**'} |")
    return "\n".join(lines) + "\n"


def _verify(args) -> int:
    from ..io import atomic_directory, atomic_write_csv, atomic_write_text, check_output_dir
    from .verification import rows_frame, run_cases

    check_output_dir(args.out, "dem verify", args.force)
    rows = run_cases(args.cases)
    frame = rows_frame(rows)
    with atomic_directory(args.out) as tmp:
        atomic_write_csv(tmp / "verification.csv", frame)
        atomic_write_text(tmp / "verification.md", markdown_table(frame))
    failed = frame[~frame["passed"]]
    print(f"plugcal dem verify: {len(frame) - len(failed)}/{len(frame)} quantities pass -> {args.out}")
    for r in failed.itertuples(index=False):
        print(f"  FAIL {r.case}: {r.quantity}: expected {r.expected:.6g}, got {r.got:.6g}",
              file=sys.stderr)
    return 1 if len(failed) else 0
