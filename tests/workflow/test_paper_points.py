"""Stage paper_points: the paper's 39 published EDEM points, collected and compared."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from plugcal import pipeline
from plugcal.stats.paper import load_paper_tables
from plugcal.stats.parity import POINT_COLUMNS, parity_summary


@pytest.fixture(scope="module")
def cfg():
    from pathlib import Path

    return yaml.safe_load((Path(__file__).resolve().parents[2] / "config" / "config.yaml").read_text())


def test_the_39_points_as_the_paper_prints_them(cfg):
    pts = pipeline.paper_points_table()
    assert list(pts.groupby("table").size()) == [16, 6, 17]
    t7 = pts[pts["table"] == 7].set_index("run")
    # Table 7 run 16 is (-1, 0, -1) in Table 6's levels: 5.7, 7.3 (x10^6 N/m^3), 1.7 mm;
    # the factors the Box-Behnken did not vary at Table 2's mid-levels
    assert t7.loc[16, ["X2", "X3", "X6"]].tolist() == [5.7e6, 7.3e6, 1.7e-3]
    assert t7.loc[16, ["X1", "X4", "X5"]].tolist() == pytest.approx([1.6e-3, 2600.0, 2600.0], rel=1e-15)
    assert t7.loc[16, "paper_n"] == 3.72
    t5 = pts[pts["table"] == 5].set_index("run")
    assert t5.loc[1, ["X2", "X3", "X6", "paper_n"]].tolist() == [0.9e6, 0.9e6, 1.1e-3, 0.600]
    # identical points share a run: Table 7's five centre runs and Table 5's step 5
    centre = pts[(pts["table"] == 7) & pts["run"].isin([3, 4, 7, 14, 15])]["point_run"]
    assert centre.nunique() == 1
    assert centre.iloc[0] == t5.loc[5, "point_run"]
    assert pts["point_run"].max() == 34 == pipeline.n_runs(cfg, "paper_points")
    assert pipeline.paper_point(cfg, 17) == {
        "contact_radius": pytest.approx(1.6e-3), "normal_stiffness": 0.9e6,
        "tangential_stiffness": 0.9e6, "critical_normal_stress": 2600.0,
        "critical_tangential_stress": 2600.0, "bond_radius": 1.1e-3}


def test_the_points_are_parsed_once_per_version_of_the_tables(tmp_path, monkeypatch):
    """Building the DAG asks for the points once per DEM job: the tables are parsed once,
    each caller gets its own copy, and an edited table is read again (its points are the
    DEM jobs' params, so a stale cache would hide a change from Snakemake's rerun test)."""
    import shutil

    from plugcal import paper_data

    paper = tmp_path / "paper"
    shutil.copytree(paper_data.default_paper_dir(), paper)
    monkeypatch.setattr(paper_data, "default_paper_dir", lambda: paper)
    pipeline._paper_points_of.cache_clear()
    first = pipeline.paper_points_table()
    first.loc[:, "paper_n"] = 0.0                    # a caller's edit stays its own
    again = pipeline.paper_points_table()
    assert pipeline._paper_points_of.cache_info().misses == 1
    assert (again["paper_n"] > 0).all()
    t7 = paper / "table7_bbd_runs.csv"
    t7.write_text(t7.read_text().replace("16,-1,0,-1,3.72", "16,-1,0,-1,3.725"))
    edited = pipeline.paper_points_table()
    assert pipeline._paper_points_of.cache_info().misses == 2
    assert edited[edited["table"] == 7].set_index("run").loc[16, "paper_n"] == 3.725
    pipeline._paper_points_of.cache_clear()


def test_our_anova_of_the_papers_own_table3_responses_is_its_table4():
    """Fed the paper's own Table 3 forces, the summary's screening ANOVA gives Table 4's
    P-values (Minitab, as printed) and its significant factors X2, X3, X6."""
    pts = pipeline.paper_points_table()
    pts = pts.assign(ours_n=pts["paper_n"], bonds_formed=0, bonds_broken_at_max=0, lost_particles=0)
    s = parity_summary(pts)
    assert s["significant"] == ["X2", "X3", "X6"]
    t4 = load_paper_tables().table4.set_index("source")
    for f in ("X1", "X3", "X4", "X5", "X6"):
        assert s["p_values"][f] == pytest.approx(t4.loc[f, "p_value"], abs=6e-4), f
    # printed "<0.0001"; F = 37.11 on 1 and 9 degrees of freedom is P = 1.8e-4
    assert 1e-4 < s["p_values"]["X2"] < 2e-4
    assert s["all"]["median_ratio"] == 1.0 and s["table3"]["r_log"] == pytest.approx(1.0)


def test_collect_writes_one_row_per_published_point(tmp_path):
    pts = pipeline.paper_points_table()
    dirs = []
    for run in range(1, pts["point_run"].max() + 1):
        paper = float(pts.loc[pts["point_run"] == run, "paper_n"].iloc[0])
        d = tmp_path / f"{run:03d}"
        d.mkdir()
        # ours = twice the paper's, the bond counts a function of the run
        (d / "result.json").write_text(json.dumps({
            "max_force_n": 2.0 * paper, "bonds_formed": 1000 + run, "bonds_broken_at_max": run,
            "lost_particles": 0, "particles": 3961}))
        dirs.append(d)
    csv, js = tmp_path / "paper_points.csv", tmp_path / "paper_points.json"
    pipeline.collect_paper_points(dirs, csv, js)
    out = pd.read_csv(csv)
    assert list(out.columns[:len(POINT_COLUMNS)]) == POINT_COLUMNS and len(out) == 39
    first = out.groupby("point_run")["paper_n"].transform("first")   # a shared run's value
    np.testing.assert_allclose(out["ours_n"], 2.0 * first)
    assert (first != out["paper_n"]).sum() == 3            # Table 7 centres 7, 14, 15
    assert (out["bonds_formed"] == 1000 + out["point_run"]).all()
    s = json.loads(js.read_text())
    for key in ("table3", "table5"):
        assert s[key]["median_ratio"] == pytest.approx(2.0)
        assert s[key]["r_log"] == pytest.approx(1.0)
    assert s["table7"]["median_ratio"] == pytest.approx(2.0)
    assert 0.9 < s["table7"]["r_log"] < 1.0
    with pytest.raises(Exception, match="34 runs expected"):
        pipeline.collect_paper_points(dirs[:-1], csv, js)


def test_the_page_shows_every_point_and_the_anova_beside_table4(tmp_path):
    from plugcal.report.parity import render_paper_points_page

    pts = pipeline.paper_points_table()
    pts = pts.assign(ours_n=1.5 * pts["paper_n"], bonds_formed=11610, bonds_broken_at_max=7,
                     lost_particles=0, particles=3961)
    csv, js = tmp_path / "p.csv", tmp_path / "p.json"
    pts.to_csv(csv, index=False)
    js.write_text(json.dumps(parity_summary(pts)))
    html = render_paper_points_page(csv, js, tmp_path / "p.html",
                                    switches={"bond_lifetime": "contact"}).read_text()
    assert "Our DEM at the paper&#39;s 39 EDEM points" in html or "Our DEM at the paper's 39 EDEM points" in html
    assert "bond_lifetime = contact" in html and html.count("<tr") >= 39 + 4 + 6
    assert "data:image/png;base64," in html and "&lt;0.0001**" in html   # Table 4's printed P
