"""The report's first section, "Differences from the paper, and why" (issue 22, item 1),
built from the committed tables of reports/results/ and the paper replay: every number it
states is read from those files or computed from them, and the parameter-uncertainty
sentences follow the verdicts of uncertainty.json."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from plugcal.paper_data import block_model_counts
from plugcal.report.calibration import differences_from_paper, uncertainty_tables
from plugcal.stats.paper import load_paper_tables

REPO = Path(__file__).resolve().parents[2]
PUBLISHED = REPO / "reports" / "results"


def read(name):
    return json.loads((PUBLISHED / name).read_text())


@pytest.fixture(scope="module")
def replay(tmp_path_factory):
    from plugcal.report.replay import replay_paper

    out = tmp_path_factory.mktemp("replay")
    replay_paper(out)
    return json.loads((out / "replay.json").read_text())


@pytest.fixture(scope="module")
def sentences(replay):
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    paper = load_paper_tables()
    return differences_from_paper(
        cfg, paper, block_model_counts(paper.paper_dir), read("anova.json"),
        pd.read_csv(PUBLISHED / "screening_responses.csv"), pd.read_csv(PUBLISHED / "ascent_responses.csv"),
        read("optimum.json"), read(f"seed{cfg['seed']}.json"), replay, read("ttest.json"))


def test_one_sentence_per_difference_and_the_pointer_to_the_parity_study(sentences):
    heads = [s.split(":")[0] for s in sentences]
    assert heads == ["Screening", "Force scale", "Bonds", "Ascent direction", "Calibrated values", "Eq. 2",
                     "P = 0.799", "What closes the force-scale gap"]
    assert "docs/edem-parity.md" in sentences[-1]


def test_the_significant_factors_are_the_published_anovas_and_table_4s(sentences):
    an = read("anova.json")
    assert an["significant"] == ["X1", "X6"]
    p = {c["Term"]: c["P-Value"] for c in an["coefficients"]}
    assert f"X6 (bond radius, p = {p['X6']:.2g})" in sentences[0]
    assert "X2 (normal stiffness, p < 0.0001)" in sentences[0] and "X3 (tangential stiffness, p = 0.042)" in sentences[0]
    bonds = read("seed20230617.json")["bonds_by_contact_radius_mm"]
    assert f"{bonds['1.2']} bonds form at 1.2 mm and {bonds['2.0']} at 2 mm" in sentences[0]


def test_the_force_scale_is_the_median_ratio_at_table_3s_points(sentences):
    ours = pd.read_csv(PUBLISHED / "screening_responses.csv")
    t3 = pd.read_csv(REPO / "config" / "paper" / "table3_screening_runs.csv", comment="#")
    cols = {"X1": "x1_contact_radius_m", "X2": "x2_normal_stiffness_n_per_m3", "X3": "x3_shear_stiffness_n_per_m3",
            "X4": "x4_critical_normal_stress_pa", "X5": "x5_critical_shear_stress_pa", "X6": "x6_bond_radius_m"}
    ratios = []
    for _, row in ours.iterrows():
        hit = np.ones(len(t3), bool)
        for k, c in cols.items():
            hit &= np.isclose(t3[c].to_numpy(float), row[k], rtol=1e-6)
        assert hit.sum() == 1
        ratios.append(row["max_force_n"] / float(t3.loc[hit, "max_force_n"].iloc[0]))
    assert f"our maximum force is {np.median(ratios):.2f} times" in sentences[1]
    assert "3.16 times" in sentences[1]  # docs/comparison.md's 3.2x


def test_bonds_per_particle_and_the_ascent_and_the_calibrated_values(sentences):
    blk = read("seed20230617.json")
    assert f"{blk['paper_particles']} particles and {blk['paper_bonds']} bonds, " \
           f"{blk['paper_bonds'] / blk['paper_particles']:.2f} bonds per particle" in sentences[2]
    assert f"{blk['bonds_by_contact_radius_mm']['1.2'] / blk['particles']:.2f}–" in sentences[2]
    asc = pd.read_csv(PUBLISHED / "ascent_responses.csv")["max_force_n"]
    assert f"our path falls from {asc.iloc[0]:.2f} to {asc.iloc[-1]:.2f} N" in sentences[3]
    assert "the paper's rises from 0.60 to 5.91 N" in sentences[3]
    scr = pd.read_csv(PUBLISHED / "screening_responses.csv")["max_force_n"]
    assert f"{scr.mean():.2f} N here (above the target" in sentences[3]
    x6 = read("optimum.json")["chosen"]["natural"]["X6"]
    assert f"X6 = {x6 * 1e3:.4g} mm against X6 = 1.813 mm" in sentences[4]
    assert "X2 = 7.3 x10^6 N/m^3, X3 = 6.775 x10^6 N/m^3" in sentences[4]


def test_eq2_and_the_p_value_come_from_the_replay(sentences, replay):
    assert f"RMS error {replay['eq2']['rms_published_vs_table7_n']:.2f} N" in sentences[5]
    assert "reproduces 8 of its 10 coefficients" in sentences[5]
    v = replay["verification"]
    assert f"replicate SD of {v['sd_required']:.3f} N" in sentences[6]
    assert f"would give P = {v['p_with_pure_error_sd']:.2f}" in sentences[6]
    tt = read("ttest.json")
    assert f"our {len(tt['replicates'])} runs give P = {tt['one_sample']['sig_two_tailed']:.3g}" in sentences[6]


def test_the_uncertainty_sentences_follow_the_verdicts():
    band = {"low": 4.3, "high": 4.96, "half_width": 0.33, "alpha": 0.05, "share_of_box": 0.2, "threshold": 0.5,
            "factors": [{"factor": f, "joint_share": js, "alone_share": a, "joint_min_natural": 1e-3,
                         "joint_max_natural": 1.5e-3, "alone_min_natural": 1.2e-3, "alone_max_natural": 1.3e-3}
                        for f, js, a in (("X1", 0.3, 0.1), ("X6", 1.0, 0.3), ("X5", 1.0, 1.0))]}
    boot = {"n_draws": 500, "n_failed": 0, "seed": 1, "sd_source": "residual", "sd": 0.128, "level": 0.9,
            "rule": "center", "threshold": 0.5,
            "factors": [{"factor": f, "chosen_natural": 1.3e-3, "low_natural": 1.29e-3, "high_natural": 1.31e-3,
                         "share": 0.03} for f in ("X1", "X6", "X5")]}
    unc = {"band": band, "bootstrap": boot,
           "verdicts": {"X1": "determined", "X6": "determined given the others", "X5": "not determined"}}
    text, tables = uncertainty_tables(unc)
    assert text[0].startswith("The data determine X1:")
    assert text[1].startswith("X6: determined only given the others")
    assert text[2].startswith("X5: not determined by the data")
    frame, caption = tables[0]
    assert list(frame["the data"]) == ["determined", "determined given the others", "not determined"]
    assert "4.300–4.960 N" in caption and "500 refits" in caption
