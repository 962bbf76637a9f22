"""One paper-scale puncture run, this checkout against an older commit, alternating.

    .venv/bin/python benchmarks/ab_puncture.py --base 7048b05 [--rounds 3] [--params P.yaml] [--out ab.json]

The two versions run alternately (base, this checkout, base, ...) in the same
environment, so that the machine's drift hits both alike; the older one from its own
sources, exported with ``git archive`` and put first on ``PYTHONPATH`` (each version keeps
its own numba cache, warmed before anything is timed). The specimen is the
config's first seed, made once by this checkout; the point is the paper's optimum
(contact radius 1.6 mm, S_n 7.3·10⁶, S_t 6.775·10⁶ N/m³, σ_c = τ_c = 2600 Pa,
R_B 1.813 mm) unless ``--params`` names another (a ``plugcal puncture`` parameter
file). Prints and writes each run's wall time and peak force, the medians and their
ratio; the peak forces are expected to agree (an engine change that changes only the
speed leaves them identical).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER_OPTIMUM = {"contact_radius": 1.6e-3, "normal_stiffness": 7.3e6,
                 "tangential_stiffness": 6.775e6, "critical_normal_stress": 2600.0,
                 "critical_tangential_stress": 2600.0, "bond_radius": 1.813e-3}


def _export(rev, into):
    """The ``src`` tree of commit ``rev`` under ``into``; returns its path."""
    Path(into).mkdir(parents=True)
    archive = Path(into) / "src.tar"
    with open(archive, "wb") as fh:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], stdout=fh, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return Path(into) / "src"


def _env(src):
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    return env


def _warm_up(src):
    """Compile a version's kernels into its numba cache (untimed): numba keys the cache
    by the source path, so the exported tree starts cold."""
    subprocess.run([sys.executable, "-c", "from plugcal.specimen.warmup import warm_up; warm_up()"],
                   env=_env(src), check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _run(src, block, params, config, out):
    env = _env(src)
    subprocess.run([sys.executable, "-m", "plugcal", "puncture", "--block", str(block),
                    "--params", str(params), "--config", str(config), "--out", str(out)],
                   env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    r = json.loads((Path(out) / "result.json").read_text())
    return {"wall_s": r["wall_seconds"], "max_force_n": r["max_force_n"],
            "bonds_broken": r["bonds_broken"], "steps": r["steps"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, help="git revision to compare against")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--params", help="bond parameters (YAML); default the paper's optimum")
    ap.add_argument("--out", help="JSON file for the runs")
    args = ap.parse_args(argv)
    import yaml

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        base_src = _export(args.base, tmp / "base")
        seed = yaml.safe_load(Path(args.config).read_text())["seed"]
        block = tmp / "block.npz"
        subprocess.run([sys.executable, "-m", "plugcal", "block", "--config", args.config,
                        "--seed", str(seed), "--out", str(block)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        params = tmp / "params.yaml"
        point = (yaml.safe_load(Path(args.params).read_text()) if args.params else PAPER_OPTIMUM)
        params.write_text(yaml.safe_dump(point))
        _warm_up(base_src)
        _warm_up(None)
        runs = {"base": [], "head": []}
        for k in range(args.rounds):
            for name, src in (("base", base_src), ("head", None)):
                r = _run(src, block, params, args.config, tmp / f"{name}{k}")
                runs[name].append(r)
                print(f"{name} {args.base if name == 'base' else 'this checkout'}: "
                      f"{r['wall_s']:.1f} s, peak {r['max_force_n']:.6f} N", flush=True)
    med = {k: statistics.median(r["wall_s"] for r in v) for k, v in runs.items()}
    print(f"median wall: base {med['base']:.1f} s, this checkout {med['head']:.1f} s, "
          f"ratio {med['base'] / med['head']:.2f}")
    if args.out:
        Path(args.out).write_text(json.dumps({"base": args.base, "params": point, "runs": runs,
                                              "median_wall_s": med},
                                             indent=1) + "\n")


if __name__ == "__main__":
    main()
