"""Results that round-trip (issue 21, item 1).

Every result object a stage writes to JSON rebuilds from it (``from_dict``) into an object
that writes the same JSON again; the optimisation runs on the model loaded from
``model.json`` and gives the same optimum, to the last digit, as on the fitted model; and
the stages, rerun on the committed tables of ``reports/results/``, give the published
files again.
"""

from __future__ import annotations

import ast
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from plugcal import pipeline
from plugcal.doe.ascent import AscentPath, BBDLevels, BestStep
from plugcal.io import to_jsonable
from plugcal.stats.optimize import OptimizationResult, optimize_to_target
from plugcal.stats.quadratic import QuadraticResult, fit_quadratic
from plugcal.stats.screening import ScreeningResult, screening_anova
from plugcal.stats.verification import (IndependentTTest, OneSampleTTest, VerificationResult,
                                        independent_ttest, one_sample_ttest, verify)

ROOT = Path(__file__).resolve().parents[2]
PUBLISHED = ROOT / "reports" / "results"


def as_json(obj):
    """What a stage writes and a later stage reads: the JSON text, parsed."""
    return json.loads(json.dumps(to_jsonable(obj)))


def read(name):
    return json.loads((PUBLISHED / name).read_text())


@pytest.fixture(scope="module")
def cfg():
    """config/config.yaml with the two settings the published run used, read off its files
    (runs published before 2026-12-22 had the pooled Box-Behnken analysis and three
    verification specimens; a blocked model.json keeps its specimen effect)."""
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["bbd"]["specimen_analysis"] = "blocked" if "specimen_effect" in read("model.json") else "pooled"
    cfg["verify"]["replicates"] = len(read("ttest.json")["replicates"])
    return cfg


@pytest.fixture(scope="module")
def bbd_fit(cfg, tmp_path_factory):
    """The Box-Behnken model fitted by the fit_bbd stage on the committed responses."""
    out = tmp_path_factory.mktemp("fit") / "model.json"
    fitted = pipeline.fit_bbd_stage(cfg, PUBLISHED / "best.json", PUBLISHED / "bbd_responses.csv", out)
    return fitted, out


@pytest.fixture(scope="module")
def optimised(cfg, bbd_fit, tmp_path_factory):
    """The optimise stage run on that model.json: its output directory."""
    out = tmp_path_factory.mktemp("optimum")
    pipeline.optimise_stage(cfg, bbd_fit[1], out / "optimum.json", out / "level_set.png")
    return out


# ---------------------------------------------------------------- round trips
def test_quadratic_result_round_trips_and_predicts_to_the_last_digit(bbd_fit):
    fitted, path = bbd_fit
    stored = json.loads(path.read_text())
    loaded = QuadraticResult.from_dict(stored)
    assert as_json(loaded.to_dict()) == stored
    for name in ("X", "y", "beta", "fitted", "resid", "cov_unscaled", "leverage"):
        assert np.array_equal(getattr(loaded.fit, name), getattr(fitted.fit, name)), name
    assert (loaded.fit.sse, loaded.fit.mse, loaded.fit.sst) == (fitted.fit.sse, fitted.fit.mse, fitted.fit.sst)
    x = np.random.default_rng(3).uniform(-1, 1, size=(50, 3))
    assert np.array_equal(loaded.predict(x), fitted.predict(x))
    assert np.array_equal(loaded.gradient(x[0]), fitted.gradient(x[0]))
    assert loaded.prediction(x[1]) == fitted.prediction(x[1])
    assert loaded.levels == fitted.levels and loaded.alpha == fitted.alpha == 0.05


@pytest.mark.slow  # runs the optimiser (60 starts, ~6 s each on 2 cores)
def test_the_optimum_from_the_loaded_model_equals_the_optimum_from_the_fit(cfg, bbd_fit, optimised):
    """``optimise`` loads model.json instead of refitting: nothing changes, to the last digit,
    and it writes only its two declared outputs (no ``optimum.model.json`` any more)."""
    fitted, _ = bbd_fit
    opt = cfg["optimise"]
    from_fit = optimize_to_target(fitted, float(cfg["target_force"]), n_starts=int(opt["starts"]),
                                  seed=int(cfg["seed"]), rule=opt["rule"])
    assert sorted(p.name for p in optimised.iterdir()) == ["level_set.png", "optimum.json"]
    written = json.loads((optimised / "optimum.json").read_text())
    assert written == as_json(from_fit.to_dict())
    assert as_json(OptimizationResult.from_dict(written).to_dict()) == written


def test_a_model_written_before_round_tripping_is_refused_with_the_remedy():
    from plugcal.errors import PlugcalError

    before = {k: v for k, v in read("model.json").items() if k not in ("data", "fit")}
    with pytest.raises(PlugcalError, match="snakemake -R fit_bbd"):
        QuadraticResult.from_dict(before)


@pytest.mark.parametrize("cls, name, key", [
    (ScreeningResult, "anova.json", None),
    (AscentPath, "path.json", None),
    (BestStep, "best.json", "best"),
    (BBDLevels, "best.json", "bbd"),
    (OptimizationResult, "optimum.json", None),
    (OneSampleTTest, "ttest.json", "one_sample"),
])
def test_published_results_round_trip(cls, name, key):
    stored = read(name) if key is None else read(name)[key]
    rebuilt = cls.from_dict(stored)
    assert as_json(rebuilt.to_dict()) == stored
    text = rebuilt.summary()
    assert text.splitlines()[1] == "=" * 78 and text.endswith("=" * 78)


def test_screening_result_round_trips_and_its_summary_names_the_numbers(injection_molding):
    res = screening_anova(injection_molding, list("ABCDEF"), "shrinkage")
    rebuilt = ScreeningResult.from_dict(as_json(res.to_dict()))
    assert as_json(rebuilt.to_dict()) == as_json(res.to_dict())
    text = rebuilt.summary()
    assert f"R-sq: {res.fit_statistics['R-sq']:.6g}" in text
    assert f"t critical: {res.t_critical:.6g}" in text


def test_t_tests_round_trip():
    sims, phys = [4.52, 4.71, 4.60], [4.62, 4.66, 4.55, 4.71]
    one = one_sample_ttest(sims, 4.633)
    ind = independent_ttest(sims, phys)
    ver = verify(sims, reference=4.633, physical=phys)
    assert OneSampleTTest.from_dict(as_json(one.to_dict())) == one
    assert IndependentTTest.from_dict(as_json(ind.to_dict())) == ind
    assert VerificationResult.from_dict(as_json(ver.to_dict())) == ver
    # the summary prints SPSS's fields with their values (t by hand: (m - 4.633) / (s / sqrt 3))
    m, s = np.mean(sims), np.std(sims, ddof=1)
    assert f"t: {(m - 4.633) / (s / math.sqrt(3)):.6g}" in one.summary()
    assert f"levene_f: {ind.levene_f:.6g}" in ind.summary()


def test_quadratic_summary_lists_the_anova_and_the_equations(viscosity_bbd):
    res = fit_quadratic(viscosity_bbd, list("ABC"), "viscosity")
    text = QuadraticResult.from_dict(as_json(res.to_dict())).summary()
    assert f"R-squared: {res.fit_statistics['R-squared']:.6g}" in text
    assert "Lack of Fit" in text and "Pure Error" in text      # the design has 3 centre points
    assert "coded: " + res.coded_equation["text"] in text


# ---------------------------------------------------------------- one fit, one alpha
def test_no_box_behnken_fit_outside_fit_bbd():
    """``fit_quadratic`` is called by the fit_bbd stage only (and by the paper replay and
    ``plugcal analyze rsm``, which fit data of their own), not by the optimisation or the report."""
    allowed = {("pipeline.py", "fit_bbd_stage"), ("stats/replay.py", "_bbd"), ("stats/commands.py", "_run_rsm")}
    callers = set()
    src = ROOT / "src" / "plugcal"
    for path in src.rglob("*.py"):
        tree = ast.parse(path.read_text())
        for fn in ast.walk(tree):
            if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for node in ast.walk(fn):
                    if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", None)) == "fit_quadratic":
                        callers.add((path.relative_to(src).as_posix(), fn.name))
    assert ("pipeline.py", "fit_bbd_stage") in callers
    assert callers <= allowed, callers - allowed


def test_the_verification_t_test_uses_the_configured_alpha(cfg, tmp_path):
    cfg = {**cfg, "screening": {**cfg["screening"], "alpha": 0.1}}
    pipeline.verify_ttest_stage(cfg, PUBLISHED / "verify_responses.csv", tmp_path / "ttest.json")
    got = json.loads((tmp_path / "ttest.json").read_text())["one_sample"]
    sims = pd.read_csv(PUBLISHED / "verify_responses.csv")["max_force_n"]
    assert got == as_json(one_sample_ttest(sims, 4.633, confidence=0.9).to_dict())
    assert got["confidence"] == 0.9


# ---------------------------------------------------------------- the published numbers
def test_the_stages_rerun_on_the_committed_tables_give_the_published_files(cfg, tmp_path):
    """Path, best step, the Box-Behnken and verification designs come out of elementwise
    arithmetic: the same to the last digit on any machine; so does the t-test (statsmodels'
    ``DescrStatsW`` tests, scipy's distributions)."""
    pipeline.ascent_design(cfg, PUBLISHED / "anova.json", tmp_path / "ascent.csv", tmp_path / "a", tmp_path / "path.json")
    assert json.loads((tmp_path / "path.json").read_text()) == read("path.json")
    assert pd.read_csv(tmp_path / "ascent.csv").equals(pd.read_csv(PUBLISHED / "ascent_design.csv"))
    pipeline.select_best_step(cfg, PUBLISHED / "path.json", PUBLISHED / "ascent_responses.csv", tmp_path / "best.json")
    assert json.loads((tmp_path / "best.json").read_text()) == read("best.json")
    pipeline.bbd_design(cfg, PUBLISHED / "best.json", tmp_path / "bbd.csv", tmp_path / "b")
    assert pd.read_csv(tmp_path / "bbd.csv").equals(pd.read_csv(PUBLISHED / "bbd_design.csv"))
    pipeline.verify_design(cfg, PUBLISHED / "optimum.json", tmp_path / "verify.csv", tmp_path / "v")
    assert pd.read_csv(tmp_path / "verify.csv").equals(pd.read_csv(PUBLISHED / "verify_design.csv"))
    pipeline.verify_ttest_stage(cfg, PUBLISHED / "verify_responses.csv", tmp_path / "ttest.json")
    assert json.loads((tmp_path / "ttest.json").read_text()) == read("ttest.json")


def _floats_differ(a, b, path=""):
    """Paths where two JSON documents differ: ``(path, a, b)``; floats listed with both values."""
    if isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        return [d for k in a for d in _floats_differ(a[k], b[k], f"{path}/{k}")]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for k, (x, y) in enumerate(zip(a, b)) for d in _floats_differ(x, y, f"{path}[{k}]")]
    return [] if a == b else [(path, a, b)]


@pytest.fixture(scope="module")
def recomputed(cfg, bbd_fit, optimised, tmp_path_factory):
    """anova.json, model.json and optimum.json recomputed from the committed responses."""
    out = tmp_path_factory.mktemp("stages")
    pipeline.analyze_screening_stage(cfg, PUBLISHED / "screening_responses.csv", out / "anova.json", out / "p.png")
    model = json.loads(bbd_fit[1].read_text())
    return {"anova.json": json.loads((out / "anova.json").read_text()), "model.json": model,
            "optimum.json": json.loads((optimised / "optimum.json").read_text())}


@pytest.mark.slow  # runs the optimiser (60 starts, ~6 s each on 2 cores)
@pytest.mark.parametrize("name", ["anova.json", "model.json", "optimum.json"])
def test_the_least_squares_results_agree_with_the_published_files(recomputed, name):
    """The fits go through LAPACK and BLAS (statsmodels' pseudo-inverse of X), whose last
    digits depend on the CPU's kernels (the published run: a 2-core AMD EPYC, AVX2; the run
    published before it, on an AVX-512 Xeon by the former solver, the inverse of X'X, agreed
    with this code to 5e-13 relative at most). Every non-float field equal, every float
    within 1e-10 relative of the published one (a sum of squares 1e-5 of the total loses
    digits to cancellation; the optimiser's other solutions converge to ~1e-11), the chosen
    point within 1e-13."""
    differ = _floats_differ(recomputed[name], read(name))
    others = [d for d in differ if not all(isinstance(v, float) for v in d[1:])]
    assert others == []

    def worst(paths):
        return max((abs(a - b) / max(abs(b), 1e-300) for _, a, b in paths), default=0.0)

    assert worst(differ) < 1e-10
    assert worst([d for d in differ if d[0].startswith("/chosen")]) < 1e-13


@pytest.mark.slow  # runs the optimiser (60 starts, ~6 s each on 2 cores)
@pytest.mark.parametrize("name", ["anova.json", "model.json", "optimum.json"])
def test_the_least_squares_results_equal_the_published_files_to_the_last_digit(recomputed, bbd_fit, name):
    """Where this CPU's BLAS reproduces the published coefficients bit for bit (the publishing
    run's kind of machine), every digit of the published ANOVA, model and optimum comes out
    again."""
    published_b = [c["coefficient"] for c in read("model.json")["coded_equation"]["coefficients"]]
    ours_b = [c["coefficient"] for c in recomputed["model.json"]["coded_equation"]["coefficients"]]
    if ours_b != published_b:
        pytest.skip("this solver and CPU's BLAS kernels give other last digits than the publishing run's "
                    "(see test_the_least_squares_results_agree_with_the_published_files)")
    assert recomputed[name] == read(name)


@pytest.mark.slow  # runs the optimiser (60 starts, ~6 s each on 2 cores)
def test_the_published_calibrated_set_at_its_printed_precision(recomputed):
    """The README's numbers: X1 = 1.330 mm, X6 = 1.321 mm, X5 = 2303 Pa, adjusted R^2 0.992,
    lack of fit p = 0.51."""
    chosen = recomputed["optimum.json"]["chosen"]["natural"]
    assert (f"{chosen['X1'] * 1e3:.3f}", f"{chosen['X6'] * 1e3:.3f}", f"{chosen['X5']:.0f}") == ("1.330", "1.321", "2303")
    model = recomputed["model.json"]
    assert f"{model['fit_statistics']['Adjusted R-squared']:.3f}" == "0.992"
    lof = {row["Source"]: row for row in model["anova"]}["Lack of Fit"]
    assert f"{lof['p-value']:.2f}" == "0.51"
