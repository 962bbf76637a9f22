"""The workflow's design stages on synthetic analyses: the ascent path's default anchor,
unphysical points refused with their run number, and the specimen seed of every run."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from plugcal import pipeline
from plugcal.errors import PlugcalError

CONFIG = yaml.safe_load(open(pipeline.Path(__file__).resolve().parents[2] / "config" / "config.yaml"))


def _screening_json(tmp_path, effects, constant):
    """A screening result whose coded coefficients are ``effects`` (factor -> coef)."""
    ranking = sorted(effects, key=lambda f: -abs(effects[f]))
    data = {"factors": list(effects), "ranking": ranking, "significant": ranking[:2],
            "coefficients": [{"Term": "Constant", "Coef": constant}]
            + [{"Term": f, "Coef": c} for f, c in effects.items()]}
    path = tmp_path / "anova.json"
    path.write_text(json.dumps(data))
    return path


def _ascent(tmp_path, cfg, effects, constant):
    out = tmp_path / "ascent.csv"
    pipeline.ascent_design(cfg, _screening_json(tmp_path, effects, constant), out,
                           tmp_path / "points", tmp_path / "path.json")
    return pd.read_csv(out)


EFFECTS = {"X1": 5.0, "X2": 1.0, "X3": 0.2, "X4": 0.1, "X5": 0.3, "X6": 3.0}


def test_default_path_is_centred_on_the_screening_centre_and_descends(tmp_path):
    # centre response 10 N above the 4.633 N target, positive effects: the path descends
    path = _ascent(tmp_path, CONFIG, EFFECTS, constant=10.0)
    assert len(path) == CONFIG["ascent"]["steps"]
    centre = {f["name"]: 0.5 * (f["low"] + f["high"]) for f in CONFIG["factors"]}
    incr = CONFIG["ascent"]["increments"]
    for f in ("X1", "X6", "X2"):                       # the three largest effects move
        assert path[f].mean() == pytest.approx(centre[f])
        np.testing.assert_allclose(np.diff(path[f]), -incr[f])
    for f in ("X3", "X4", "X5"):
        assert (path[f] == centre[f]).all()
    # the paper's own X6 path, 1.1 -> 2.1 mm, is the ascending case of this rule
    up = _ascent(tmp_path, CONFIG, EFFECTS, constant=2.0)
    np.testing.assert_allclose(up["X6"], [1.1e-3, 1.3e-3, 1.5e-3, 1.7e-3, 1.9e-3, 2.1e-3])


def test_explicit_start_and_an_unphysical_path(tmp_path):
    cfg = json.loads(json.dumps(CONFIG))
    cfg["ascent"]["start"] = {"X1": 1.6e-3, "X2": 4.5e6, "X6": 1.6e-3}
    with pytest.raises(PlugcalError, match=r"ascent\.csv run 4\.normal_stiffness = -300000 is outside"):
        _ascent(tmp_path, cfg, EFFECTS, constant=10.0)   # from the centre, X2 turns negative
    assert not (tmp_path / "ascent.csv").exists()      # nothing half-written
    cfg["ascent"]["steps"] = 3
    path = _ascent(tmp_path, cfg, EFFECTS, constant=10.0)
    assert path.loc[0, "X2"] == 4.5e6 and path.loc[2, "X2"] == pytest.approx(1.3e6)


def test_specimen_seed_of_every_run():
    cfg = json.loads(json.dumps(CONFIG))
    base = cfg["seed"]
    assert pipeline.bbd_center_runs(cfg) == [13, 14, 15, 16, 17]
    assert [pipeline.block_seed(cfg, "bbd", r) for r in (1, 12, 13, 14, 17)] == [base, base, base, base + 101, base + 104]
    assert [pipeline.block_seed(cfg, "verify", r) for r in range(1, 6)] == [base + k for k in range(1, 6)]
    assert pipeline.block_seed(cfg, "screening", 5) == base == pipeline.block_seed(cfg, "ascent", 6)
    assert pipeline.specimen_seeds(cfg) == sorted({base + k for k in range(6)} | {base + 100 + k for k in range(1, 5)})
    cfg["bbd"]["replicate_specimens"] = False
    assert pipeline.block_seed(cfg, "bbd", 17) == base


def test_job_priorities_start_the_base_specimen_then_the_heavy_runs():
    """The base specimen before the other specimens, every DEM job before a specimen it
    does not need, the screening runs ordered by contact radius (then bond radius), which
    ordered the measured run times of the paper-scale screening (docs/benchmarks.md), and
    the ascent from the ends of its path inwards."""
    cfg = json.loads(json.dumps(CONFIG))
    base = cfg["seed"]
    assert pipeline.block_job_priority(cfg, base) > pipeline.block_job_priority(cfg, base + 1) == 0
    design = pipeline.screening_table(cfg)
    prio = {r: pipeline.dem_job_priority(cfg, "screening", r, pipeline.point_of(design, cfg, r))
            for r in design["run"]}
    assert min(prio.values()) > 1.0 == pipeline.dem_job_priority(cfg, "bbd", 3) > 0
    n = pipeline.n_runs(cfg, "ascent")
    ascent = [pipeline.dem_job_priority(cfg, "ascent", r) for r in range(1, n + 1)]
    assert n == 6 and ascent[0] == ascent[5] > ascent[1] == ascent[4] > ascent[2] == ascent[3] > 1.0
    heavy_first = sorted(prio, key=prio.get, reverse=True)
    x1 = design.set_index("run").loc[heavy_first, "X1"].to_numpy()
    x6 = design.set_index("run").loc[heavy_first, "X6"].to_numpy()
    assert (np.diff(x1) <= 0).all()                       # all X1 = 2.0 mm runs first
    assert (np.diff(x6[:8]) <= 0).all() and x6[0] > x6[7]  # among them, R_B = 2.0 mm first


def test_the_paper_optimum_point_is_the_papers_set_whatever_the_ranges():
    # the paper's Design-Expert optimum X2, X3, X6, the others at the mid-level of its
    # Table 2 (1.2-2.0 mm, 2200-3000 Pa), also when the config's ranges differ
    cfg = json.loads(json.dumps(CONFIG))
    cfg["factors"][0] = {**cfg["factors"][0], "low": 1.0e-3, "high": 1.4e-3}
    point = pipeline.paper_optimum_point(cfg)
    assert point == pytest.approx({"contact_radius": 1.6e-3, "normal_stiffness": 7.3e6,
                                   "tangential_stiffness": 6.775e6, "critical_normal_stress": 2600.0,
                                   "critical_tangential_stress": 2600.0, "bond_radius": 1.813e-3})
    assert pipeline.n_runs(cfg, pipeline.PAPER_OPTIMUM_STAGE) == 1
    assert pipeline.block_seed(cfg, pipeline.PAPER_OPTIMUM_STAGE, 1) == cfg["seed"]
    # between the DEM jobs of the calibration (>= 1) and the idle specimens (0)
    assert 0 < pipeline.dem_job_priority(cfg, pipeline.PAPER_OPTIMUM_STAGE, 1) < 1
    cfg["factors"][0] = {**cfg["factors"][0], "name": "R"}
    with pytest.raises(PlugcalError, match="not one of the paper's"):
        pipeline.paper_optimum_point(cfg)
