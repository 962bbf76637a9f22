"""The code trace behind the workflow's rerun triggers (plugcal.workflow_code; issue 21,
item 3): what each rule's ``params.code`` covers, without running Snakemake."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from plugcal import workflow_code, workflow_step
from plugcal.workflow_code import reached, rule_code

REPO = Path(__file__).resolve().parents[1]
RULES = REPO / "workflow" / "rules"
STEP = "plugcal.workflow_step:step"


def rules_in(text: str) -> dict[str, str]:
    """``{rule name: its body}`` of a .smk file."""
    parts = re.split(r"^rule (\w+):\n", text, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2]))


ALL_RULES = {name: body for f in sorted(RULES.glob("*.smk")) for name, body in rules_in(f.read_text()).items()}


def test_each_step_rule_hashes_the_code_of_its_own_entry_point():
    step_rules = {n for n, body in ALL_RULES.items() if "../scripts/step.py" in body}
    assert step_rules == set(workflow_step.STEPS)
    for name in step_rules:
        body = ALL_RULES[name]
        assert re.findall(r'code=code_of\("(\w+)"\)', body) == [name], name
        assert "log:" in body and "step=" not in body, name
        assert callable(getattr(workflow_step, name))


def test_the_rules_that_read_the_paper_declare_its_files():
    for name in ("render_report", "paper_replay_audit", "collect_paper_points", "render_paper_points",
                 "screening_design"):
        assert "paper=PAPER_FILES" in ALL_RULES[name], name
    for name in ("compile_kernels", "generate_block", "dem_puncture"):
        assert "TABLE1" in ALL_RULES[name], name
    assert "results/benchmarks/dem_puncture/" in ALL_RULES["render_report"]


def top_packages(mods) -> set[str]:
    return {m.split(".")[1] if "." in m else "" for m in mods}


def test_the_dem_jobs_run_the_engine_and_the_specimen_only():
    """So their trigger, KERNEL_SOURCES, never needs a statistics or report module; and
    every file KERNEL_SOURCES names is code a DEM job runs."""
    common = (RULES / "common.smk").read_text()
    kernel = set(re.findall(r'"((?:dem|specimen)/\w+\.py)"', common))
    assert len(kernel) >= 10
    for rule in ("compile_kernels", "generate_block", "dem_puncture"):
        mods = reached(f"plugcal.workflow_step:{rule}")
        assert top_packages(mods) <= {"", "dem", "specimen", "errors", "io", "paper_data", "interrupts",
                                      "workflow_step"}, rule
    mods = reached("plugcal.workflow_step:dem_puncture", "plugcal.workflow_step:generate_block")
    files = {m.split(".", 1)[1].replace(".", "/") + ".py" for m in mods if "." in m}
    assert kernel <= files


def test_only_the_fit_and_what_reads_its_model_reach_the_quadratic_module():
    reach = {r: "plugcal.stats.quadratic" in reached(STEP, f"plugcal.workflow_step:{r}")
             for r in workflow_step.STEPS}
    assert {r for r, yes in reach.items() if yes} == {"fit_bbd", "optimise", "render_report",
                                                      "paper_replay_audit"}


@pytest.fixture
def package(tmp_path):
    pkg = tmp_path / "plugcal"
    (pkg / "stats").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "stats" / "__init__.py").write_text("")
    (pkg / "stats" / "fit.py").write_text("import numpy\n\n\ndef fit():\n    return 1\n")
    (pkg / "stats" / "anova.py").write_text("def anova():\n    return 2\n")
    (pkg / "pipeline.py").write_text(
        "from .errors import Oops\n\n\n"
        "def helper():\n    return 0\n\n\n"
        "def fit_stage():\n    from .stats.fit import fit\n    return fit() + helper()\n\n\n"
        "def anova_stage():\n    from .stats import anova\n    return anova.anova()\n")
    (pkg / "errors.py").write_text("class Oops(Exception):\n    pass\n")
    return pkg


def test_the_trace_follows_functions_not_whole_modules(package):
    got = reached("plugcal.pipeline:fit_stage", root=package)
    assert got == {"plugcal.pipeline": {"fit_stage", "helper"}, "plugcal.stats.fit": {"fit"},
                   "plugcal": set(), "plugcal.stats": set(), "plugcal.errors": {"Oops"}}
    # a module imported as a module is reached whole
    assert reached("plugcal.pipeline:anova_stage", root=package)["plugcal.stats.anova"] == {"*"}


def test_the_hash_changes_with_the_code_reached_only(package):
    before = rule_code("plugcal.pipeline:fit_stage", root=package)
    assert set(before) == {"plugcal/__init__.py", "plugcal/errors.py", "plugcal/pipeline.py",
                           "plugcal/stats/__init__.py", "plugcal/stats/fit.py"}
    workflow_code._load.cache_clear()
    pipeline = package / "pipeline.py"
    # an edit to a function the stage does not call: the same value
    pipeline.write_text(pipeline.read_text().replace("anova.anova()", "anova.anova() + 1"))
    assert rule_code("plugcal.pipeline:fit_stage", root=package) == before
    # a comment appended to a module it reaches: that module's hash, and only it, changes
    workflow_code._load.cache_clear()
    fit = package / "stats" / "fit.py"
    fit.write_text(fit.read_text() + "# a comment\n")
    after = rule_code("plugcal.pipeline:fit_stage", root=package)
    assert {k for k in before if before[k] != after[k]} == {"plugcal/stats/fit.py"}
