"""``plugcal replay-paper``: recomputed Table 4 / Table 8 match the paper where it is
self-consistent, and the audit flags the inconsistent numbers."""

import json

import pandas as pd
import pytest

from plugcal.cli import main


@pytest.fixture(scope="module")
def replay(tmp_path_factory):
    out = tmp_path_factory.mktemp("replay") / "paper"
    assert main(["replay-paper", "--out", str(out)]) == 0
    audit = pd.read_csv(out / "audit.csv")
    audit.index = audit["section"] + ": " + audit["item"]
    assert audit.index.is_unique
    return out, audit, json.loads((out / "replay.json").read_text())


def verdict(audit, item):
    return audit.loc[item, "verdict"]


def test_outputs_exist(replay):
    out, audit, doc = replay
    # and the manifest that marks the directory as plugcal's (issue 20)
    assert {p.name for p in out.iterdir()} == {"audit.csv", "replay.json", "replay.html", ".plugcal-manifest.json"}
    assert list(pd.read_csv(out / "audit.csv").columns) == ["section", "item", "published", "recomputed", "difference", "decimals", "verdict", "explanation"]
    assert set(audit["verdict"]) == {"agrees", "disagrees", "derived"}
    html = (out / "replay.html").read_text()
    assert "data:image/png;base64," in html and "<link" not in html and "<script" not in html


def test_table4_matches_except_the_x2_p_value(replay):
    _, audit, _ = replay
    t4 = audit[audit["section"] == "Table 4"]
    bad = t4[t4["verdict"] == "disagrees"]["item"].tolist()
    assert bad == ["X2 P-value (printed <0.0001**)"]
    for item in ["Model F-value", "X2 F-value", "X6 Sum of squares", "Residual Mean square", "significant factors (alpha 0.05)"]:
        assert verdict(audit, "Table 4: " + item) == "agrees"


def test_table5_uses_4630(replay):
    _, audit, doc = replay
    for k in range(1, 7):
        assert verdict(audit, f"Table 5: step {k} relative error (%) with F_P = 4.633 N") == "disagrees"
        assert verdict(audit, f"Table 5: step {k} relative error (%), hypothesis F_P = 4.630 N") == "agrees"
    assert verdict(audit, "Table 5: best step (smallest relative error)") == "agrees"


def test_table8_and_eq2(replay):
    _, audit, doc = replay
    t8 = audit[audit["section"] == "Table 8"]
    bad = sorted(t8[t8["verdict"] == "disagrees"]["item"])
    assert bad == ["Model Sum of squares", "X2^2 Mean square", "X2^2 Sum of squares"]
    key = "Table 8: printed columns consistent with their labels (MS = SS/df in every row)"
    assert verdict(audit, key) == "derived" and str(audit.loc[key, "recomputed"]) == "True"
    for item in ["R-squared", "Adjusted R-squared", "C.V. %"]:
        assert verdict(audit, "Table 8 text: " + item) == "agrees"
    eq = audit[audit["section"] == "Eq. 2"]
    table6 = eq[eq["item"].str.contains("Table 6 coding")]
    assert len(table6) == 10 and (table6["verdict"] == "disagrees").all()
    hyp = eq[eq["item"].str.contains("steps 4..5")]
    assert (hyp["verdict"] == "agrees").sum() == 8
    assert doc["eq2"]["rms_published_vs_table7_n"] > 1.0


def test_optimum_and_verification(replay):
    _, audit, doc = replay
    assert verdict(audit, "Optimum: predicted force at the published optimum (Table 6 coding), N") == "disagrees"
    assert verdict(audit, "Optimum: predicted force at the published optimum if ranges were entered as steps 4..5, N") == "agrees"
    assert doc["optimum"]["ours"]["chosen"]["predicted"] == pytest.approx(4.633, abs=1e-8)
    assert verdict(audit, "Verification: relative error (%) of the mean 4.72 N vs 4.633 N (Eq. 1)") == "agrees"
    v = doc["verification"]
    assert v["sd_required"] == pytest.approx(0.519, abs=1e-3) and v["p_with_pure_error_sd"] < 0.5
    assert any("P = 0.799 is not consistent" in f for f in doc["findings"])
