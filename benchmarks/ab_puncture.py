"""One paper-scale puncture run in two versions of the engine, alternating or side by side.

    .venv/bin/python benchmarks/ab_puncture.py --base 7048b05 [--rounds 3] [--params P.yaml] [--out ab.json]
    .venv/bin/python benchmarks/ab_puncture.py --vector-width --side-by-side [--rounds 2] [--params P.yaml]

The two versions are this checkout and either an older commit (``--base``: its own
sources, exported with ``git archive`` and put first on ``PYTHONPATH``) or this checkout
compiled for 256-bit vectors (``--vector-width``: ``PLUGCAL_VECTOR_WIDTH=256`` against
the default, 512 bits on an AVX-512 CPU). They run alternately (base, this checkout,
base, ...), or with ``--side-by-side`` both at once, one per core, swapping the cores
every round (two workflow jobs share the machine the same way), so that the machine's
drift hits both alike. Each version keeps its own numba cache, warmed before anything
is timed. The specimen is the config's first seed, made once by this checkout; the
point is the paper's optimum (contact radius 1.6 mm, ``paper_block.PAPER_OPTIMUM``)
unless ``--params`` names another (a ``plugcal puncture`` parameter file). Prints and
writes each run's wall time and peak force, the medians and their ratio; the peak
forces are expected to agree (an engine change that changes only the speed leaves them
identical).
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
sys.path.insert(0, str(ROOT / "benchmarks"))


def _paper_optimum():
    """The paper's optimum as a ``plugcal puncture`` parameter dict (contact radius 1.6 mm)."""
    from paper_block import PAPER_OPTIMUM as b

    return {"contact_radius": 1.6e-3, "normal_stiffness": b.normal_stiffness,
            "tangential_stiffness": b.tangential_stiffness,
            "critical_normal_stress": b.critical_normal_stress,
            "critical_tangential_stress": b.critical_tangential_stress, "bond_radius": b.radius}


def _export(rev, into):
    """The ``src`` tree of commit ``rev`` under ``into``; returns its path."""
    Path(into).mkdir(parents=True)
    archive = Path(into) / "src.tar"
    with open(archive, "wb") as fh:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], stdout=fh, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into, filter="data")
    return Path(into) / "src"


def _env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PLUGCAL_VECTOR_WIDTH")}
    env.update(extra)
    return env


def _warm_up(env):
    """Compile a version's kernels into its numba cache (untimed): numba keys the cache
    by the source path and the CPU features, so an exported tree starts cold."""
    subprocess.run([sys.executable, "-c", "from plugcal.specimen.warmup import warm_up; warm_up()"],
                   env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _start(env, block, params, config, out, cpu=None):
    """Start one ``plugcal puncture`` run (on core ``cpu`` if given)."""
    pin = None if cpu is None else (lambda: os.sched_setaffinity(0, {cpu}))
    return subprocess.Popen([sys.executable, "-m", "plugcal", "puncture", "--block", str(block),
                             "--params", str(params), "--config", str(config), "--out", str(out)],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            preexec_fn=pin)


def _result(proc, out):
    if proc.wait() != 0:
        raise SystemExit(f"ab_puncture: the run into {out} failed")
    r = json.loads((Path(out) / "result.json").read_text())
    return {"wall_s": r["wall_seconds"], "max_force_n": r["max_force_n"],
            "bonds_broken": r["bonds_broken"], "steps": r["steps"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    which = ap.add_mutually_exclusive_group(required=True)
    which.add_argument("--base", help="git revision to compare against")
    which.add_argument("--vector-width", action="store_true",
                       help="compare 256-bit vectors (PLUGCAL_VECTOR_WIDTH=256) with the default")
    ap.add_argument("--side-by-side", action="store_true",
                    help="run the two versions at once, one per core, swapping cores each round")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--params", help="bond parameters (YAML); default the paper's optimum")
    ap.add_argument("--out", help="JSON file for the runs")
    args = ap.parse_args(argv)
    import yaml

    base_label = args.base or "256-bit vectors"
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if args.base:
            base_env = _env(PYTHONPATH=str(_export(args.base, tmp / "base")))
        else:
            base_env = _env(PLUGCAL_VECTOR_WIDTH="256")
        versions = (("base", base_env), ("head", _env()))
        seed = yaml.safe_load(Path(args.config).read_text())["seed"]
        block = tmp / "block.npz"
        subprocess.run([sys.executable, "-m", "plugcal", "block", "--config", args.config,
                        "--seed", str(seed), "--out", str(block)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        params = tmp / "params.yaml"
        point = (yaml.safe_load(Path(args.params).read_text()) if args.params else _paper_optimum())
        params.write_text(yaml.safe_dump(point))
        for _, env in versions:
            _warm_up(env)
        runs = {"base": [], "head": []}
        cpus = sorted(os.sched_getaffinity(0))[:2]      # the first two cores we may use
        if args.side_by_side and len(cpus) < 2:
            raise SystemExit("ab_puncture: --side-by-side needs two cores")
        for k in range(args.rounds):
            if args.side_by_side:          # both at once; the cores swap every round
                procs = [(name, _start(env, block, params, args.config, tmp / f"{name}{k}",
                                       cpu=cpus[(c + k) % 2]), tmp / f"{name}{k}")
                         for c, (name, env) in enumerate(versions)]
                done = [(name, _result(p, out)) for name, p, out in procs]
            else:
                done = [(name, _result(_start(env, block, params, args.config, tmp / f"{name}{k}"),
                                       tmp / f"{name}{k}")) for name, env in versions]
            for name, r in done:
                runs[name].append(r)
                print(f"{name} {base_label if name == 'base' else 'this checkout'}: "
                      f"{r['wall_s']:.1f} s, peak {r['max_force_n']:.6f} N", flush=True)
    med = {k: statistics.median(r["wall_s"] for r in v) for k, v in runs.items()}
    print(f"median wall: base {med['base']:.1f} s, this checkout {med['head']:.1f} s, "
          f"ratio {med['base'] / med['head']:.2f}")
    if args.out:
        Path(args.out).write_text(json.dumps({"base": base_label, "side_by_side": args.side_by_side,
                                              "params": point, "runs": runs, "median_wall_s": med},
                                             indent=1) + "\n")


if __name__ == "__main__":
    main()
