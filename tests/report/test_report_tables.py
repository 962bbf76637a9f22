"""The report's words, without a browser: column heads, p-value digits, the reversed coded
levels of the published Box-Behnken and the verification banner on the published replicates."""

import json
from pathlib import Path

import pandas as pd
import pytest
import yaml

from plugcal import pipeline
from plugcal.report.calibration import _table, heads, reversed_levels, reversed_levels_note, verification_banner
from plugcal.report.html import Page

REPO = Path(__file__).resolve().parents[2]
PUBLISHED = REPO / "reports" / "results"


def test_heads_are_words_with_units():
    frame = pd.DataFrame(columns=["max_force_n", "sig_two_tailed", "bonds_broken_at_max", "X1_coded", "dt_s", "Adj SS"])
    assert list(heads(frame)) == ["max force [N]", "P (two-tailed)", "bonds broken at the peak", "X1 (coded)",
                                  "time step [s]", "Adj SS [N²]"]


def test_p_values_get_three_significant_digits_and_text_numbers_become_numbers():
    sec = Page("t").section("s")
    _table(sec, pd.DataFrame({"P-Value": [0.003410115664324912, 2.592072634064733e-07, 0.9460621774475145],
                              "recomputed": ["0.00018098882633280446", "<0.0001", "87.04942801640406"]}),
           numeric_text=True)
    block = sec.blocks[0].data
    assert block["columns"] == ["P", "recomputed"]
    assert [r[0] for r in block["rows"]] == ["0.00341", "2.59e-07", "0.946"]
    assert [r[1] for r in block["rows"]] == ["1.810e-04", "<0.0001", "87.05"]


def test_the_published_box_behnken_levels_are_reversed_and_the_note_says_which_way():
    levels = json.loads((PUBLISHED / "best.json").read_text())["bbd"]["levels"]
    assert reversed_levels(levels) == ["X1", "X6", "X5"]
    note = reversed_levels_note(levels)
    assert "X1: low (-1) = 1.5 mm, high (+1) = 1.1 mm" in note and "X5: low (-1) = 2500 Pa, high (+1) = 2100 Pa" in note
    assert reversed_levels_note({**levels, "low": levels["high"], "high": levels["low"]}) == ""


def test_the_banner_gives_the_power_and_the_equivalence_result(tmp_path):
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    pipeline.verify_ttest_stage(cfg, PUBLISHED / "verify_responses.csv", tmp_path / "ttest.json")
    tt = json.loads((tmp_path / "ttest.json").read_text())
    text = verification_banner(tt, 0.05)
    # the published seed (5 specimens): p = 0.937, t-test power 47 % against +-5 %, TOST p = 0.0377
    assert "does not reject equality at α = 0.05 (p = 0.937)" in text
    assert "47 % power to detect a 5 % difference (0.232 N): not rejecting is weak evidence" in text
    assert "shows the mean within ±5 % of the target (p = 0.0377; 90 % CI 4.425–4.825 N inside 4.401–4.865 N)" in text
    assert "prediction interval" in text and "specimens would give 80 %" not in text  # shown: no hint needed
    # a ttest.json written before issue 22 gives the bare t-test sentence
    old = {k: v for k, v in tt.items() if k not in ("equivalence", "power", "prediction_interval")}
    assert verification_banner(old, 0.05).endswith("(p = 0.937).")
    assert tt["power"]["ttest_power"] == pytest.approx(0.4688, abs=1e-4)
