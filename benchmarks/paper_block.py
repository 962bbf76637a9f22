"""The engine benchmarks' common test object: the config's block, bonded at a contact radius.

Imported by the scripts next to it (``from paper_block import bonded_block``).
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from plugcal.dem import BondModel, Simulation  # noqa: E402
from plugcal.io import read_yaml  # noqa: E402
from plugcal.specimen.block import block_scene, generate_block  # noqa: E402
from plugcal.specimen.setup import block_spec_from_config, materials_from_config  # noqa: E402

#: the paper's optimum bond set (S_n, S_t [N/m³], σ_c, τ_c [Pa], R_B [m])
PAPER_OPTIMUM = BondModel(7.3e6, 6.775e6, 2600.0, 2600.0, 1.813e-3)


def bonded_block(seed=20230617, config=ROOT / "config/config.yaml", contact_radius=1.6e-3, dt=1e-5,
                 bonds=PAPER_OPTIMUM):
    """A :class:`Simulation` of the config's specimen of ``seed`` with its bonds formed
    (mould still in place, nothing run)."""
    cfg = read_yaml(config)
    mats = materials_from_config(cfg)
    blk = generate_block(block_spec_from_config(cfg), seed, *mats, log=lambda m: None)
    sim = Simulation(block_scene(blk.x, blk.r, blk.spec, *mats, duration=0.0, contact_radius=contact_radius,
                                 bonds=bonds, dt=dt))
    sim.form_bonds()
    return sim
