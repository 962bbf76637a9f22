"""The workflow's start-up check (issue 20, item 4): through ``snakemake -n`` itself, so the
wiring in ``workflow/rules/common.smk`` is tested, not only :mod:`plugcal.config`.

The corpus (``cases.yaml``) runs the same check on many more configs directly.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from plugcal.config import check_workflow_config, validate_config
from plugcal.io import read_yaml

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = shutil.which("snakemake", path=str(Path(sys.executable).parent))


def _user_config(tmp_path, edit) -> Path:
    cfg = yaml.safe_load((REPO / "config" / "quick.yaml").read_text())
    edit(cfg)
    path = tmp_path / "user.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def _dry_run(configfile):
    return subprocess.run([SNAKEMAKE, "-n", "--cores", "1", "--configfile", str(configfile)],
                          cwd=REPO, capture_output=True, text=True)


def _factors(cfg, **changes):
    cfg["factors"] = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["factors"]
    for k, (bound, value) in changes.items():
        cfg["factors"][int(k[1:]) - 1][bound] = value


@pytest.mark.skipif(SNAKEMAKE is None, reason="snakemake not installed")
def test_negative_range_with_standard_order_stops_the_dry_run(tmp_path):
    # the defect: run_order standard passed 'snakemake -n' and failed inside the first DEM job
    def edit(cfg):
        cfg["screening"] = {"run_order": "standard"}
        _factors(cfg, X2=("low", -1.0e6))

    done = _dry_run(_user_config(tmp_path, edit))
    last = done.stderr.strip().splitlines()[-1]
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert last.startswith("plugcal: error: ") and "user.yaml, line" in last
    assert "factors[1] (X2, normal_stiffness): low = -1e+06 is outside the physical range" in last


@pytest.mark.skipif(SNAKEMAKE is None, reason="snakemake not installed")
def test_unknown_top_level_key_is_one_line_not_the_schema(tmp_path):
    done = _dry_run(_user_config(tmp_path, lambda cfg: cfg.update(bogus=1)))
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert lines[-1].startswith("plugcal: error: ") and "unknown key 'bogus'" in lines[-1]
    assert "exclusiveMinimum" not in done.stderr and len(done.stderr) < 2000


def test_low_above_high_names_factor_and_bounds(tmp_path):
    # the defect: 'run 1 (...) is not a unique run of the design'
    path = _user_config(tmp_path, lambda cfg: _factors(cfg, X6=("low", 2.5e-3)))
    cfg = read_yaml(REPO / "config" / "config.yaml")
    cfg.update(read_yaml(path))
    with pytest.raises(Exception, match=r"factors\[5\] \(X6, bond_radius\): low = 0.0025 must be below high = 0.002"):
        check_workflow_config(cfg, files=[str(REPO / "config/config.yaml"), str(path)], user_files=[str(path)])


def test_inherited_target_force_is_stated(tmp_path):
    # the defect: a config without target_force silently took config.yaml's value
    path = _user_config(tmp_path, lambda cfg: cfg.pop("target_force"))
    cfg = read_yaml(REPO / "config" / "config.yaml")
    cfg.update(read_yaml(path))
    notes = []
    check_workflow_config(cfg, files=[str(REPO / "config/config.yaml"), str(path)],
                          user_files=[str(path)], log=notes.append)
    assert any("target_force = 4.633 is inherited from" in n and "config.yaml" in n for n in notes)
    notes.clear()
    check_workflow_config(read_yaml(REPO / "config" / "quick.yaml") | {"factors": cfg["factors"]},
                          files=[str(REPO / "config/quick.yaml")],
                          user_files=[str(REPO / "config/quick.yaml")], log=notes.append)
    assert not any("target_force" in n for n in notes)


def test_cli_and_workflow_configs_share_the_schema():
    # a CLI config may leave out the top-level keys; booleans are not numbers
    validate_config({"block": {"height": 0.01}}, partial=True)
    with pytest.raises(Exception, match="missing required key"):
        validate_config({"block": {"height": 0.01}})
    with pytest.raises(Exception, match="block.height: expected number, got True"):
        validate_config({"block": {"height": True}}, partial=True)
