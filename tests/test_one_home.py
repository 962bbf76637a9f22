"""One home per fact (issue 21, item 4): where a value lives in two places, they agree.

* Paper values: ``config/paper/`` is their home. The code reads them from there
  (:mod:`plugcal.paper_data`); the config and the schema, which state some of them again
  for the reader, must agree with it.
* Defaults: the schema ``workflow/schemas/config.schema.yaml`` fills in what a config
  omits; the dataclasses that the CLI builds without the schema carry the same defaults.
  (The ``puncture`` section and :class:`PunctureSpec` are checked elsewhere.)
"""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import pytest
import yaml

from plugcal.dem.model import Interaction
from plugcal.paper_data import block_model_counts, read_table1, table1_materials
from plugcal.specimen.block import PAPER_BONDS, PAPER_PARTICLES, BlockSpec

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())["properties"]


def schema_defaults(section: dict) -> dict:
    return {k: v["default"] for k, v in section["properties"].items() if "default" in v}


def test_block_spec_defaults_are_the_schema_defaults():
    fields = {f.name: f.default for f in dataclasses.fields(BlockSpec)}
    assert fields == schema_defaults(SCHEMA["block"])
    # the schema has no block key without a default that the dataclass would miss
    assert set(SCHEMA["block"]["properties"]) == set(fields)


def test_interaction_rolling_friction_default_is_the_schemas():
    rolling = SCHEMA["interactions"]["items"]["properties"]["rolling_friction"]["default"]
    assert Interaction("a", "b", 0.5, 0.5).rolling_friction == rolling


def test_the_paper_counts_come_from_config_paper():
    table1 = read_table1()
    assert (PAPER_PARTICLES, PAPER_BONDS) == (table1["particle"]["count"], table1["particle"]["bonds"]) == (3882, 11151)
    assert BlockSpec().target_particles == block_model_counts()["particles"]


def test_the_schema_and_the_config_state_the_papers_values_as_config_paper_does():
    published = yaml.safe_load((ROOT / "config" / "paper" / "published.yaml").read_text())
    assert SCHEMA["target_force"]["default"] == published["physical_reference"]["max_force_n"] == 4.633
    materials, interactions = table1_materials()
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert cfg["materials"] == materials
    assert cfg["interactions"] == interactions
    assert cfg["target_force"] == published["physical_reference"]["max_force_n"]


def test_table1_is_read_with_its_interpretation():
    """Table 1's printed "dynamic friction" becomes EDEM's rolling friction; SI units."""
    materials, interactions = table1_materials()
    assert materials["substrate"] == {"density": 395.0, "youngs": 1.25e6, "poisson": 0.43}
    assert materials["steel"] == {"density": 7850.0, "youngs": 7.0e10, "poisson": 0.35}
    assert interactions == [
        {"pair": ["substrate", "substrate"], "restitution": 0.20, "static_friction": 0.65, "rolling_friction": 0.43},
        {"pair": ["substrate", "steel"], "restitution": 0.21, "static_friction": 0.44, "rolling_friction": 0.13},
    ]


#: numbers that only the paper gives: its block model's particle and bond counts
PAPER_ONLY = {3882, 11151}


@pytest.mark.parametrize("path", sorted((ROOT / "src" / "plugcal").rglob("*.py")), ids=lambda p: p.name)
def test_no_paper_count_as_a_literal_in_the_code(path):
    found = [node.lineno for node in ast.walk(ast.parse(path.read_text()))
             if isinstance(node, ast.Constant) and type(node.value) is int and node.value in PAPER_ONLY]
    assert found == [], f"{path}: lines {found} (read them with plugcal.paper_data)"
