"""``plugcal block`` and ``plugcal puncture``."""

from __future__ import annotations

import sys


def register(subparsers) -> None:
    """Add the specimen commands to the ``plugcal`` parser."""
    from ..cli import add_force_option

    p = subparsers.add_parser("block", help="generate a settled substrate block (specimen)")
    p.add_argument("--config", help="plugcal config YAML (materials, interactions, block); default: paper values")
    p.add_argument("--seed", type=int, required=True, help="packing seed (>= 0)")
    p.add_argument("--out", required=True, help="output .npz")
    p.add_argument("--stats", help="also write the block statistics to this JSON file")
    add_force_option(p)
    p.set_defaults(func=_block)

    p = subparsers.add_parser("puncture", help="run one virtual cone puncture test")
    p.add_argument("--block", required=True, help="block .npz from 'plugcal block'")
    p.add_argument("--params", required=True, help="YAML with the six bond parameters (SI units)")
    p.add_argument("--config", help="plugcal config YAML (materials, interactions, puncture)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--snapshots", action="store_true", help="write .vtp snapshots of the Fig. 5 stages a-d")
    p.add_argument("--figures", action="store_true", help="write PNG renders (block, mid-plane cut)")
    add_force_option(p)
    p.set_defaults(func=_puncture)


def _log(msg):
    print(msg, file=sys.stderr, flush=True)


def _is_block_file(path) -> bool:
    """Whether ``path`` is a block written by ``plugcal block`` (so it may be replaced)."""
    import numpy as np

    try:
        with np.load(path, allow_pickle=False) as data:
            return {"x", "r", "seed", "spec", "stats"} <= set(data.files)
    except Exception:  # noqa: BLE001 - anything unreadable is not ours
        return False


def _is_stats_file(path) -> bool:
    """Whether ``path`` is block statistics written by ``plugcal block --stats``."""
    import json
    from pathlib import Path

    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(doc, dict) and {"particles", "packing_fraction"} <= set(doc)


def _block(args):
    from ..config import read_cli_config
    from ..errors import PlugcalError
    from ..io import atomic_write_json, check_output_file
    from .block import generate_block
    from .setup import block_spec_from_config, materials_from_config

    if args.seed < 0:
        raise PlugcalError(f"--seed must be >= 0, got {args.seed}")
    # every check before the fill, which takes minutes
    check_output_file(args.out, args.force, is_own=_is_block_file)
    if args.stats:
        check_output_file(args.stats, args.force, is_own=_is_stats_file, option="--stats")
    cfg = read_cli_config(args.config)
    materials, interactions = materials_from_config(cfg)
    block = generate_block(block_spec_from_config(cfg), args.seed, materials, interactions, log=_log)
    block.save(args.out)
    if args.stats:
        atomic_write_json(args.stats, block.stats)
    return 0


def _puncture(args):
    from ..config import read_cli_config
    from ..io import check_output_dir, read_yaml
    from .block import Block
    from .puncture import BondParams
    from .run import puncture_to_directory
    from .setup import materials_from_config, puncture_spec_from_config

    check_output_dir(args.out, "puncture", args.force)
    cfg = read_cli_config(args.config)
    params = BondParams.from_mapping(read_yaml(args.params), where=args.params)
    materials, interactions = materials_from_config(cfg)
    spec = puncture_spec_from_config(cfg)
    block = Block.load(args.block)
    result = puncture_to_directory(block, params, spec, materials, interactions, args.out,
                                   snapshots=args.snapshots, figures=args.figures, log=_log)
    _log(f"max puncture force {result['max_force_n']:.4f} N at {result['displacement_at_max_m'] * 1e3:.2f} mm "
         f"({result['wall_seconds']:.1f} s wall)")
    return 0
