"""The report's sentence on the other published seed's verification (issue 22, item 2,
``report.compare_with``): built from a synthetic and the published ttest.json, and the
one-line error of a missing or malformed file, in the report and at start-up."""

import json
from pathlib import Path

import pytest
import yaml

from plugcal import pipeline
from plugcal.config import check_compare_with
from plugcal.errors import PlugcalError
from plugcal.report.calibration import other_seed_sentence, read_other_seed_ttest
from plugcal.stats.verification import equivalence_test

REPO = Path(__file__).resolve().parents[2]


def write(tmp_path, data, name="ttest.json"):
    path = tmp_path / "other" / name
    path.parent.mkdir(exist_ok=True)
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


SYNTHETIC = {"replicates": [4.60, 4.70, 4.80], "mean_n": 4.70, "target_n": 4.633,
             "one_sample": {"n": 3, "sig_two_tailed": 0.3781},
             "equivalence": {"margin": 0.05, "p_value": 0.0456, "equivalent": True}}


def test_the_sentence_gives_the_other_seeds_numbers(tmp_path):
    path = write(tmp_path, SYNTHETIC)
    text = other_seed_sentence(read_other_seed_ttest(path, 4.633, 0.05, 0.05), 0.05)
    assert str(path) in text and "mean of 3 specimens 4.700 N" in text
    assert "0.067 N (1.45 %) above the target 4.633 N" in text
    assert "does not reject equality at α = 0.05 (p = 0.378)" in text
    assert "its TOST shows the mean within ±5 % of the target (p = 0.0456; from its file)" in text
    assert text.count(". ") == 0 and text.endswith(".")            # one sentence
    # a file from before the TOST: computed from its replicates at this run's margin, and said so
    old = write(tmp_path, {k: v for k, v in SYNTHETIC.items() if k != "equivalence"}, "old.json")
    text = other_seed_sentence(read_other_seed_ttest(old, 4.633, 0.10, 0.05), 0.05)
    eq = equivalence_test([4.60, 4.70, 4.80], 4.633, 0.10, 0.05)
    assert f"±10 % of the target (p = {eq.p_value:.3g}; computed here from its replicates" in text
    assert ("shows" if eq.equivalent else "does not show") + " the mean" in text


def test_the_published_second_seed_is_named_with_its_own_numbers():
    path = REPO / "reports" / "results_seed2" / "ttest.json"
    tt = json.loads(path.read_text())
    text = other_seed_sentence(read_other_seed_ttest(path, 4.633, 0.05, 0.05), 0.05)
    diff = tt["mean_n"] - tt["target_n"]
    assert f"{tt['mean_n']:.3f} N, {diff:.3f} N ({100 * diff / tt['target_n']:.2f} %) above" in text
    assert "4.785 N, 0.152 N (3.29 %) above the target 4.633 N" in text
    assert "rejects equality at α = 0.05 (p = 0.01)" in text
    # its 90 % CI 4.74-4.83 N lies inside 4.40-4.86 N: equivalent within ±5 %
    assert "its TOST shows the mean within ±5 %" in text


@pytest.mark.parametrize("content, expect", [
    (None, "file not found: {path}"),
    ("{not json", "{path}: not valid JSON"),
    ("[1, 2]", "{path}: expected a mapping"),
    ({**SYNTHETIC, "one_sample": {"n": 3}}, "{path}: no one_sample.sig_two_tailed (not a ttest.json"),
    ({**SYNTHETIC, "mean_n": "4.7"}, "{path}: mean_n must be a finite number, got '4.7'"),
    ({**SYNTHETIC, "target_n": 0.6}, "{path}: tested against 0.6 N, not this run's target_force 4.633 N"),
    ({k: v for k, v in SYNTHETIC.items() if k != "equivalence"} | {"replicates": [4.7]},
     "{path}: no equivalence test and no replicates"),
    ({k: v for k, v in SYNTHETIC.items() if k != "equivalence"} | {"replicates": [4.7, 4.7]},
     "{path}: equivalence test: the replicates are identical"),
])
def test_a_bad_other_seed_file_is_one_line_naming_it(tmp_path, content, expect):
    path = tmp_path / "other" / "ttest.json"
    if content is not None:
        write(tmp_path, content)
    with pytest.raises(PlugcalError) as err:
        read_other_seed_ttest(path, 4.633, 0.05, 0.05)
    message = str(err.value)
    assert expect.format(path=path) in message and "\n" not in message
    # the start-up check says the same, after the config key
    cfg = {"target_force": 4.633, "screening": {"alpha": 0.05}, "verify": {"equivalence_margin": 0.05},
           "report": {"compare_with": str(path.parent)}}
    with pytest.raises(PlugcalError, match="^user.yaml, line 3: report.compare_with: ") as err:
        check_compare_with(cfg, "user.yaml, line 3")
    assert expect.format(path=path) in str(err.value)


def test_no_compare_with_means_no_file_and_no_check():
    assert pipeline.compare_with_ttest({}) is None
    assert pipeline.compare_with_ttest({"report": {"compare_with": None}}) is None
    assert pipeline.compare_with_ttest({"report": {"compare_with": "reports/results_seed2/"}}) == \
        str(Path("reports/results_seed2") / "ttest.json")
    check_compare_with({"report": {"compare_with": None}, "target_force": 4.633})


def test_each_published_seed_names_the_other_and_the_other_experiments_none(monkeypatch):
    def report_of(name):
        return (yaml.safe_load((REPO / "config" / name).read_text()).get("report") or {}).get("compare_with")

    assert report_of("config.yaml") == "reports/results_seed2" and report_of("seed2.yaml") == "reports/results"
    assert all(report_of(n) is None for n in ("quick.yaml", "dt_previous.yaml", "edem_semantics.yaml"))
    monkeypatch.chdir(REPO)          # the workflow's working directory: the paths are relative to it
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    for other in ("reports/results_seed2", "reports/results"):
        check_compare_with({**cfg, "report": {"compare_with": other}})
