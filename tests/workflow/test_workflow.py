"""The quick configuration end to end through Snakemake, in a temporary directory.

One session-scoped run (tests/workflow/conftest.py, ~3-4 min on 2 cores; shared with
test_rerun_triggers.py) backs every test: the report, the no-op second dry run, a forced
rerun of the fit (only what follows it), and a factor-range edit (only the screening jobs
whose parameters changed).
"""

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from quickrun import job_counts, smk

pytestmark = pytest.mark.workflow

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def test_lint_is_clean():
    done = subprocess.run(SNAKEMAKE + ["--lint", "--configfile", "config/quick.yaml"], cwd=REPO,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_report_has_every_section(finished):
    html = (finished / "reports" / "calibration_report.html").read_text()
    for heading in ("Calibrated parameters", "Assumptions the paper left open", "Specimen",
                    "Table 3", "Table 4", "Table 5", "Tables 6 and 7", "Table 8",
                    "Optimisation to the target force", "Verification",
                    "Our DEM at the paper&#39;s optimum", "Paper replay audit",
                    "Provenance"):
        assert heading in html, heading
    # issue 22: the differences first, the parameter uncertainty under the optimisation
    assert html.index("Differences from the paper, and why") < html.index("Calibrated parameters")
    assert "Parameter uncertainty: what the data determine" in html and "docs/edem-parity.md" in html
    unc = json.loads((finished / "results/optimum/uncertainty.json").read_text())
    assert set(unc["verdicts"].values()) <= {"determined", "determined given the others", "not determined"}
    assert unc["bootstrap"]["n_draws"] == 500 and f"{unc['band']['low']:.3f}–{unc['band']['high']:.3f} N" in html
    assert html.count("data:image/png;base64,") >= 8      # figures are inlined
    assert "http://" not in html and "https://" not in html  # self-contained


def test_the_fresh_report_fits_a_1280px_browser(finished):
    """The report this run rendered, in headless chromium (tests/report/browser.py): nothing
    wider than the 1280 px viewport outside a scrolling box, no dead internal link."""
    sys.path.insert(0, str(REPO / "tests" / "report"))
    from browser import assert_page_fits, chromium

    with chromium() as driver:
        got = assert_page_fits(driver, finished / "reports" / "calibration_report.html")
    assert got["count"] == 0 and got["scrollWidth"] <= 1280


def test_the_report_shows_the_verification_and_the_page_fixes(finished):
    """Issue 22: the banner gives the t-test with its power and the TOST result; heads in
    words; the reversed Box-Behnken levels explained; the audit rows it calls highlighted are."""
    html = (finished / "reports" / "calibration_report.html").read_text()
    tt = json.loads((finished / "results/verify/ttest.json").read_text())
    assert {"equivalence", "power", "prediction_interval"} <= tt.keys()
    assert f"{100 * tt['power']['ttest_power']:.2g} % power" in html
    assert "TOST equivalence test" in html and f"p = {tt['equivalence']['p_value']:.3g}" in html
    for code in ("<th>max_force_n</th>", "<th>sig_two_tailed</th>", "<th>bonds_broken_at_max</th>"):
        assert code not in html, code
    assert "<th>max force [N]</th>" in html and "<th>P (two-tailed)</th>" in html
    best = json.loads((finished / "results/ascent/best.json").read_text())["bbd"]["levels"]
    if any(lo > hi for lo, hi in zip(best["low"], best["high"])):
        assert "Reversed coded levels" in html
    assert 'class="tablebox"' in html
    audit = pd.read_csv(finished / "results/paper_replay/audit.csv")
    assert html.count('<tr class="hl">') == int((audit["verdict"] == "disagrees").sum()) > 0


def test_the_report_overlays_the_verification_curves_with_their_features(finished):
    """Issue 23, item 5: the verification runs' curves with the features marked, and the
    table of their features in display units, each run's peak force its result.json's."""
    from plugcal.report.figures import FEATURE_DISPLAY
    from plugcal.report.html import format_value

    html = (finished / "reports" / "calibration_report.html").read_text()
    assert "Force–displacement curves: verification runs" in html
    for head, _ in FEATURE_DISPLAY.values():
        assert f"<th>{head}</th>" in html, head
    for run in sorted((finished / "results/verify/runs").iterdir()):
        res = json.loads((run / "result.json").read_text())
        assert f"<td>verification run {run.name} (seed {res['block_seed']})</td>" in html
        assert f"<td>{format_value(res['features']['peak_force_n'])}</td>" in html
    assert "verification runs: mean ± SD" in html
    # the quick config names no other published result
    assert "The other published seed" not in html


def test_stage_tables_are_consistent(finished):
    scr = pd.read_csv(finished / "results/screening/responses.csv")
    assert len(scr) == 16 and scr["max_force_n"].gt(0).all()
    bbd = pd.read_csv(finished / "results/bbd/responses.csv")
    assert len(bbd) == 12 + 3          # 3 factors, 3 centre points in the quick config
    ver = pd.read_csv(finished / "results/verify/responses.csv")
    assert ver["block_seed"].nunique() == 3
    # the centre-point replicates run on specimens of their own, so they scatter and the
    # lack-of-fit test has a pure error to compare with
    coded = [c for c in bbd if c.endswith("_coded")]
    centre = bbd[(bbd[coded] == 0).all(axis=1)]
    assert centre["block_seed"].nunique() == 3 and centre["max_force_n"].nunique() == 3
    assert set(centre["block_seed"]).isdisjoint(ver["block_seed"])
    anova = pd.DataFrame(json.loads((finished / "results/bbd/model.json").read_text())["anova"])
    pure = anova.set_index(anova.columns[0]).loc["Pure Error"]
    assert pure.iloc[0] > 0 and pure.iloc[1] == 2


def test_second_dry_run_schedules_nothing(finished):
    done = smk(finished, "-n")
    assert "Nothing to be done" in done.stdout + done.stderr


def test_forcing_the_fit_reruns_only_what_follows(finished):
    counts = job_counts(smk(finished, "-n", "-R", "fit_bbd").stdout)
    assert set(counts) == {"fit_bbd", "optimise", "verify_design", "dem_puncture",
                           "collect_responses", "verify_ttest", "render_report", "all"}
    assert counts["dem_puncture"] == 3           # the verification runs only


def test_one_factor_range_reruns_only_the_affected_screening_jobs(finished, tmp_path):
    work = finished
    cfg_path = work / "config" / "quick.yaml"
    original = cfg_path.read_text()
    try:
        cfg = yaml.safe_load(original)
        full = yaml.safe_load((work / "config" / "config.yaml").read_text())
        factors = full["factors"]
        factors[3] = {**factors[3], "low": 2000.0}          # X4: critical normal stress
        cfg["factors"] = factors
        cfg_path.write_text(yaml.safe_dump(cfg))
        out = smk(work, "-n").stdout
    finally:
        cfg_path.write_text(original)
    design = pd.read_csv(work / "results/screening/design.csv")
    assert int((design["X4_coded"] < 0).sum()) == 8
    # a screening job reruns because its own parameters changed (its reason prints the new
    # point, keys sorted, bond_radius first): exactly the 8 runs at the low X4 level
    assert out.count("now: {'bond_radius'") == 8
    assert out.count("'critical_normal_stress': 2000.0") == 8
    # ... then every later DEM job (the analysis they feed has changed), and no other
    n_later = sum(len(pd.read_csv(work / f"results/{st}/design.csv")) for st in ("ascent", "bbd", "verify"))
    assert job_counts(out)["dem_puncture"] == 8 + n_later


def test_time_step_row_reports_the_steps_the_jobs_used(tmp_path):
    # dt: auto is decided per design point; the report must show what was used, not
    # "auto", how many runs the stability monitor sent back, and quote the defaults'
    # evidence only for the defaults
    import dataclasses

    from plugcal.io import atomic_write_json
    from plugcal.report.calibration import _benchmarks, _time_step_row
    from plugcal.specimen.puncture import PunctureSpec

    dirs = []
    for k, dt in enumerate([6.57e-6, 1.27e-5, 2.0e-5]):
        d = tmp_path / "stage" / "runs" / f"r{k}"
        d.mkdir(parents=True)
        restarts = [{"dt_s": 2.5e-5, "t_s": 0.3, "contact_stability": 1.01}] if k == 2 else []
        atomic_write_json(d / "result.json", {"dt_s": dt, "particles": 10, "steps": 5, "dt_restarts": restarts,
                                              "wall_seconds": 1.0, "particle_steps_per_second": 50.0})
        dirs.append(str(d))
    table = _benchmarks(dirs)
    used, restarts = table["dt_s"].tolist(), int(table["restarts"].sum())
    auto = PunctureSpec(dt="auto")
    row = _time_step_row(auto, used, restarts)
    assert "6.57e-06–2e-05 s over 3 DEM runs" in row["value"] and "auto" in row["value"]
    assert (f"min({auto.dt_rayleigh_fraction:g} x Rayleigh time, {auto.dt_bond_fraction:g} x the bond network"
            in row["why"])
    assert "(1 of 3 were)" in row["why"] and "The defaults" in row["why"]
    other = _time_step_row(dataclasses.replace(auto, dt_bond_fraction=0.3), used, restarts)
    assert "0.3 x the bond network" in other["why"] and "not plugcal's defaults" in other["why"]
    assert _time_step_row(PunctureSpec(dt=1e-5), used[:1], 0)["value"] == "1e-05 s"
