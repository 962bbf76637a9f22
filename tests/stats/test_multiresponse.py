"""Design-Expert's multi-response desirability (stats.desirability, stats.multiresponse) and
the optimise stage with ``targets:`` (issue 23, item 3): hand-computed desirabilities, the
reduction to today's single-response optimisation, a point known in closed form, and the
peak-only stage identical to today's, bit for bit."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from plugcal.doe.boxbehnken import box_behnken
from plugcal.doe.coding import FactorLevels
from plugcal.errors import PlugcalError
from plugcal.stats.desirability import Goal, composite_desirability, target_desirability
from plugcal.stats.multiresponse import goal_with_limits, optimize_multi
from plugcal.stats.optimize import optimize_to_target
from plugcal.stats.quadratic import fit_quadratic

F = ["X2", "X3", "X6"]
LEVELS = FactorLevels(names=F, low=[1e6, 1e6, 1.2e-3], high=[8e6, 8e6, 2.0e-3], units=["N/m^3", "N/m^3", "m"])


def synthetic(responses, center=3):
    """A 3-factor Box-Behnken (coded) with ``{name: f(x1, x2, x3)}`` responses plus a fixed,
    small pseudo-noise (so the fits have a residual variance)."""
    design = box_behnken(3, center=center, names=F)
    x = design[F].to_numpy(float)
    rng = np.random.default_rng(7)
    out = design[F].copy()
    for name, f in responses.items():
        out[name] = f(*x.T) + 1e-3 * rng.standard_normal(len(x))
    return out


def fit(data, response):
    return fit_quadratic(data, F, response, levels=LEVELS, data_units="coded")


# ---------------------------------------------------------------- desirability
def test_composite_desirability_by_hand():
    # (0.5^1 * 0.8^3)^(1/4): the importance-weighted geometric mean
    D = composite_desirability([[0.5, 0.8], [0.0, 1.0], [1.0, 1.0]], [1, 3])
    assert D[0] == pytest.approx(math.exp((math.log(0.5) + 3 * math.log(0.8)) / 4), rel=1e-14)
    assert D[0] == pytest.approx(0.840896 * 0.845897, abs=1e-6)   # 0.5^0.25 * 0.8^0.75
    assert D[1] == 0.0 and D[2] == 1.0
    # one response: D is d itself, bit for bit, whatever its importance
    d = target_desirability(np.linspace(3, 5, 17), 3.0, 4.2, 5.0, 2.0, 0.5)
    assert np.array_equal(composite_desirability(d[:, None], [5]), d)
    with pytest.raises(PlugcalError, match="importances"):
        composite_desirability([[0.5, 0.5]], [1])


def test_target_desirability_shape_exponents_by_hand():
    g = Goal(target=4.0, low=3.0, high=6.0, weight_low=2.0, weight_high=0.5, importance=3)
    # below: ((3.5 - 3)/1)^2; above: ((6 - 5)/2)^0.5
    assert g.desirability([3.5, 4.0, 5.0, 6.5]).tolist() == pytest.approx([0.25, 1.0, math.sqrt(0.5), 0.0])


# ---------------------------------------------------------------- the optimiser
@pytest.fixture(scope="module")
def paper_model(paper):
    return fit_quadratic(paper.bbd_runs(), F, "F", levels=paper.bbd_levels(), data_units="coded")


def test_one_response_reduces_to_todays_optimisation(paper_model):
    today = optimize_to_target(paper_model, 4.633, seed=3, n_starts=30)
    goal = goal_with_limits(paper_model, 4.633, 1.0, 1.0, importance=3)
    multi = optimize_multi({"peak_force_n": paper_model}, {"peak_force_n": goal}, seed=3, n_starts=30)
    assert (goal.low, goal.high) == (today.low, today.high)
    ch = multi["chosen"]
    assert ch["desirability"] == pytest.approx(1.0, abs=1e-12)
    assert ch["predicted_features"]["peak_force_n"] == pytest.approx(4.633, abs=1e-9)
    np.testing.assert_allclose([ch["coded"][f] for f in F], [today.chosen["coded"][f] for f in F], atol=1e-6)
    assert ch["distance_to_center"] == pytest.approx(today.chosen["distance_to_center"], abs=1e-7)


def test_two_targets_met_together_nearest_the_centre():
    """y1 = 4 + x1 + 0.5 x2, y2 = 2 + x2 - 0.5 x3: the D = 1 set is a line; on it the point
    nearest the centre is the minimum-norm solution A^+ (T - c) of the linear system."""
    data = synthetic({"a": lambda x1, x2, x3: 4 + x1 + 0.5 * x2, "b": lambda x1, x2, x3: 2 + x2 - 0.5 * x3})
    models = {"a": fit(data, "a"), "b": fit(data, "b")}
    goals = {"a": goal_with_limits(models["a"], 4.3, 1, 1, 3), "b": goal_with_limits(models["b"], 1.8, 1, 1, 3)}
    res = optimize_multi(models, goals, seed=1, n_starts=30)
    x = np.array([res["chosen"]["coded"][f] for f in F])
    A = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, -0.5]])
    np.testing.assert_allclose(x, np.linalg.pinv(A) @ np.array([0.3, -0.2]), atol=5e-3)
    # exactly on the fitted targets, and a KKT point of min |x|^2 on them: x in the span
    # of the constraint gradients
    assert res["chosen"]["desirability"] == pytest.approx(1.0, abs=1e-9)
    J = np.vstack([models[n].gradient(x) for n in ("a", "b")])
    lam, *_ = np.linalg.lstsq(J.T, x, rcond=None)
    np.testing.assert_allclose(J.T @ lam, x, atol=1e-7)
    ju = res["joint_uncertainty"]
    assert ju["alpha_each"] == pytest.approx(ju["alpha"] / 2)
    assert all(v["target_inside"] for v in ju["features"].values())
    assert ju["band"] is not None and 0 < ju["band"]["share_of_box"] < 1


def test_conflicting_targets_compromise_by_importance():
    """y1 = y2 = x1 with targets 0.5 and -0.5 on limits [-1, 1]: at x1 = t, d1 = (t + 1)/1.5
    (t <= 0.5) and d2 = (1 - t)/1.5 (t >= -0.5). Equal importances: the maximum at t = 0,
    D = 2/3; importances 3 and 1: at t = 0.5, D = (1^3 * 1/3)^(1/4)."""
    data = synthetic({"a": lambda x1, x2, x3: x1, "b": lambda x1, x2, x3: x1})
    models = {"a": fit(data, "a"), "b": fit(data, "b")}
    for (ra, rb), t, D in (((3, 3), 0.0, 2.0 / 3.0), ((3, 1), 0.5, (1.0 / 3.0) ** 0.25)):
        goals = {"a": Goal(0.5, -1.0, 1.0, 1.0, 1.0, ra), "b": Goal(-0.5, -1.0, 1.0, 1.0, 1.0, rb)}
        res = optimize_multi(models, goals, seed=2, n_starts=20)
        assert res["chosen"]["coded"]["X2"] == pytest.approx(t, abs=5e-3)
        assert res["chosen"]["desirability"] == pytest.approx(D, abs=5e-3)
        assert any("cannot be met together" in n for n in res["notes"])


# ---------------------------------------------------------------- the optimise stage
def _stage_inputs(tmp_path, cfg, extra=None):
    """responses.csv of a synthetic Box-Behnken in natural units, best.json with its levels,
    and the fit_bbd stage's model.json and feature_models.json."""
    from plugcal.io import atomic_write_json
    from plugcal.pipeline import fit_bbd_stage

    responses = {"max_force_n": lambda x1, x2, x3: 4.6 + 0.8 * x1 + 0.4 * x2 - 0.3 * x3 + 0.2 * x1 * x2 - 0.1 * x3**2}
    responses.update(extra or {})
    data = synthetic(responses, center=5)
    nat = LEVELS.to_natural(data[F].to_numpy())
    table = pd.DataFrame({"run": np.arange(1, len(data) + 1)})
    for j, f in enumerate(F):
        table[f] = nat[:, j]
    for name in responses:
        table[name] = data[name].to_numpy()
    table["peak_force_n"] = table["max_force_n"]
    table["residual_force_n"] = np.nan        # a window that left every simulated curve
    table.to_csv(tmp_path / "responses.csv", index=False)
    atomic_write_json(tmp_path / "best.json", {"bbd": {"levels": LEVELS.to_dict()}})
    return fit_bbd_stage(cfg, tmp_path / "best.json", tmp_path / "responses.csv", tmp_path / "model.json",
                         tmp_path / "features.json")


def _defaults():
    from snakemake.utils import validate

    import yaml

    cfg = yaml.safe_load(open("config/config.yaml"))
    # the synthetic Box-Behnken has no specimens: all 17 runs in one fit
    cfg.update(seed=5, optimise={"starts": 20}, bbd={**cfg["bbd"], "specimen_analysis": "pooled"})
    validate(cfg, "workflow/schemas/config.schema.yaml", set_default=True)
    return cfg


def test_peak_only_stage_is_todays_bit_for_bit(tmp_path, monkeypatch):
    from plugcal.io import atomic_write_json
    from plugcal.pipeline import optimise_stage

    monkeypatch.chdir(__import__("pathlib").Path(__file__).resolve().parents[2])
    cfg = _defaults()
    model = _stage_inputs(tmp_path, cfg)
    assert cfg["targets"]["features"] == ["peak_force_n"]
    assert json.loads((tmp_path / "features.json").read_text()) == {}
    # today's optimise stage: optimize_to_target with the config's starts, seed and rule
    atomic_write_json(tmp_path / "today.json", optimize_to_target(model, 4.633, n_starts=20, seed=5,
                                                                  rule="center").to_dict())
    for name, c in (("default.json", cfg), ("no_targets.json", {k: v for k, v in cfg.items() if k != "targets"})):
        optimise_stage(c, tmp_path / "model.json", tmp_path / name, tmp_path / "c.png", None,
                       tmp_path / "features.json")
        assert (tmp_path / name).read_bytes() == (tmp_path / "today.json").read_bytes()


def test_multi_response_stage(tmp_path, monkeypatch):
    from plugcal.pipeline import fit_bbd_stage, optimise_stage

    monkeypatch.chdir(__import__("pathlib").Path(__file__).resolve().parents[2])
    cfg = _defaults()
    cfg["targets"]["features"] = ["peak_force_n", "initial_stiffness_n_per_m"]
    cfg["targets"]["desirability"]["initial_stiffness_n_per_m"]["target"] = 820.0
    _stage_inputs(tmp_path, cfg, {"initial_stiffness_n_per_m": lambda x1, x2, x3: 800 + 60 * x2 + 40 * x3})
    fitted = json.loads((tmp_path / "features.json").read_text())
    assert list(fitted) == ["initial_stiffness_n_per_m"] and fitted["initial_stiffness_n_per_m"]["n_runs"] == 17
    optimise_stage(cfg, tmp_path / "model.json", tmp_path / "o.json", tmp_path / "c.png", None,
                   tmp_path / "features.json")
    opt = json.loads((tmp_path / "o.json").read_text())
    assert opt["goal"] == "multi_target"
    ch = opt["chosen"]
    assert ch["desirability"] == pytest.approx(1.0, abs=1e-9)
    assert ch["predicted_features"]["peak_force_n"] == pytest.approx(4.633, abs=1e-8)
    assert ch["predicted_features"]["initial_stiffness_n_per_m"] == pytest.approx(820.0, abs=1e-6)
    assert ch["predicted"] == pytest.approx(4.633, abs=1e-8)      # the peak, for the verification
    assert set(ch["natural"]) == set(F)
    assert opt["targets"]["initial_stiffness_n_per_m"]["source"] == "targets.desirability.initial_stiffness_n_per_m.target"
    # a listed feature the DEM curves leave undefined: a one-line error naming the file, no output
    cfg["targets"]["features"] = ["peak_force_n", "residual_force_n"]
    cfg["targets"]["desirability"]["residual_force_n"]["target"] = 2.0
    with pytest.raises(PlugcalError, match=r"responses.csv: feature residual_force_n is undefined in run\(s\) \[1, 2"):
        fit_bbd_stage(cfg, tmp_path / "best.json", tmp_path / "responses.csv", tmp_path / "m2.json",
                      tmp_path / "f2.json")
    assert not (tmp_path / "m2.json").exists() and not (tmp_path / "f2.json").exists()
