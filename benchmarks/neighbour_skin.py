"""The neighbour-list skin against the cost of a paper-scale puncture run, side by side.

    .venv/bin/python benchmarks/neighbour_skin.py --block results/blocks/seed20230617.npz \\
        [--skins 1e-4 1.5e-4 3e-4 4e-4] [--params P.yaml] [--out docs/data/neighbour_skin.json]

The skin (``options.skin``, default 0.2 × the mean radius = 0.2 mm for the paper's
block) trades list length against rebuilds: a larger one lists more pairs that are not
touching, a smaller one rebuilds more often. It does not change the trajectory (a pair
left out of the list is at least a skin apart; ``tests/dem/test_dem_neighbours.py``), so
the peak forces printed must all be equal. Each candidate skin runs at the same time as
one at the default skin, one per core (two workflow jobs share the machine that way), so
the machine's drift hits both alike; the ratio of the two kernel times is what counts.
The point is the paper's optimum unless ``--params`` names another (a ``plugcal
puncture`` parameter file); protocol and materials from ``--config``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))


def _one(skin, block, params, config, out):
    """One puncture run with ``options.skin = skin`` [m]; its figures to ``out`` (JSON)."""
    import plugcal.specimen.puncture as puncture_module
    from paper_block import puncture

    build = puncture_module.block_scene

    def with_skin(*args, **kwargs):
        scene = build(*args, **kwargs)
        scene.options.skin = skin
        return scene

    puncture_module.block_scene = with_skin
    run = puncture(config, block, params)
    r = run["result"]
    Path(out).write_text(json.dumps({
        "skin_m": skin, "kernel_s": r["kernel_seconds"], "wall_s": r["wall_seconds"],
        "max_force_n": r["max_force_n"], "steps": r["steps"],
        "rebuilds": run["simulation"].rebuilds}))


def _start(skin, block, params, config, out, cpu):
    return subprocess.Popen([sys.executable, __file__, "--run", repr(skin), "--block", str(block),
                             "--params", str(params), "--config", str(config), "--result", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            preexec_fn=lambda: os.sched_setaffinity(0, {cpu}))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--block", required=True, help="specimen .npz (plugcal block)")
    ap.add_argument("--skins", type=float, nargs="+", default=[1e-4, 1.5e-4, 3e-4, 4e-4],
                    help="candidate skins [m]")
    ap.add_argument("--default-skin", type=float, default=2e-4, help="the reference skin [m]")
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--params", help="bond parameters (YAML); default the paper's optimum")
    ap.add_argument("--out", help="JSON file for the runs")
    ap.add_argument("--run", type=float, help=argparse.SUPPRESS)      # one run, internal
    ap.add_argument("--result", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    import yaml

    from ab_puncture import _paper_optimum, _warm_up, _env

    if args.run is not None:
        _one(args.run, args.block, args.params, args.config, args.result)
        return
    cpus = sorted(os.sched_getaffinity(0))[:2]
    if len(cpus) < 2:
        raise SystemExit("neighbour_skin: needs two cores")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        params = tmp / "params.yaml"
        point = yaml.safe_load(Path(args.params).read_text()) if args.params else _paper_optimum()
        params.write_text(yaml.safe_dump(point))
        _warm_up(_env())
        for k, skin in enumerate(args.skins):
            pair = (args.default_skin, skin)
            outs = [tmp / f"{k}_{c}.json" for c in range(2)]
            procs = [_start(s, args.block, params, args.config, o, cpus[(c + k) % 2])
                     for c, (s, o) in enumerate(zip(pair, outs))]
            if any(p.wait() for p in procs):
                raise SystemExit(f"neighbour_skin: a run of the pair {pair} failed")
            ref, cand = (json.loads(o.read_text()) for o in outs)
            rows.append({"reference": ref, "candidate": cand,
                         "kernel_ratio": cand["kernel_s"] / ref["kernel_s"]})
            print(f"skin {skin * 1e3:.2f} mm: {cand['kernel_s']:.1f} s, {cand['rebuilds']} rebuilds, "
                  f"peak {cand['max_force_n']:.9f} N | beside it {args.default_skin * 1e3:.2f} mm: "
                  f"{ref['kernel_s']:.1f} s, {ref['rebuilds']} rebuilds, peak {ref['max_force_n']:.9f} N"
                  f" | ratio {rows[-1]['kernel_ratio']:.3f}", flush=True)
    if args.out:
        Path(args.out).write_text(json.dumps({"params": point, "pairs": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
