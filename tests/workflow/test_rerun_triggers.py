"""Code a rule runs is a rerun trigger (issue 21, item 3), on the session's quick run
(tests/workflow/conftest.py): an edit to the statistics reruns the fit and what follows it
and no DEM job for its own sake; an edit to the engine reruns the DEM jobs.

Each edit appends a comment to a file of the copy's ``src/plugcal`` and is undone (text and
modification time) before the next test, so the other tests of the session see the
finished run."""

import os
import re
from contextlib import contextmanager

import pytest
from quickrun import job_counts, smk

pytestmark = pytest.mark.workflow


@contextmanager
def edited(path):
    text, st = path.read_text(), path.stat()
    path.write_text(text + "\n# an edit of the rerun-trigger test\n")
    try:
        yield
    finally:
        path.write_text(text)
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


def rules_by_reason(dry_run_stdout: str) -> dict[str, set[str]]:
    """The dry run's closing summary: reason -> the rules with a job for it."""
    summary = dry_run_stdout.split("\nReasons:\n")[1].split("\nThis was a dry-run")[0]
    out, reason = {}, None
    for line in summary.splitlines():
        if line.startswith("        ") and reason:
            out[reason] = {r.strip() for r in line.split(",")}
        elif line.startswith("    ") and line.rstrip().endswith(":"):
            reason = line.strip()[:-1]
    return out


def dem_jobs(dry_run_stdout: str) -> list[tuple[str, str, str]]:
    """``(stage, run, reason)`` of every DEM job a dry run lists (by its message)."""
    return re.findall(r"^Job \d+: Stage (\w+): DEM puncture run (\d{3})\nReason: (.*)$", dry_run_stdout, flags=re.M)


def test_a_statistics_edit_reruns_the_fit_and_what_follows_and_no_dem_job_of_its_own(finished):
    with edited(finished / "src/plugcal/stats/quadratic.py"):
        out = smk(finished, "-n").stdout
    counts = job_counts(out)
    # the rules whose code reaches stats.quadratic, and what follows them
    assert set(counts) == {"fit_bbd", "optimise", "verify_design", "dem_puncture", "collect_responses",
                           "verify_ttest", "render_report", "paper_replay_audit", "all"}
    # rerun for their code: the fit and the replay (the optimisation and the report too, but
    # Snakemake names only the first reason of a job, here their refitted input)
    assert rules_by_reason(out)["params have changed since last execution"] == {"fit_bbd", "paper_replay_audit"}
    # no DEM job reruns for its own code: the only ones are the verification runs at the
    # refitted optimum, downstream of verify_design (as with `snakemake -R fit_bbd`); no
    # specimen is rebuilt
    dem = dem_jobs(out)
    assert counts["dem_puncture"] == len(dem) == 3
    assert all(stage == "verify" and reason.startswith("Input files updated by another job: results/verify/points/")
               for stage, _, reason in dem)
    # the text restored, the value is the recorded one again: nothing to do
    done = smk(finished, "-n")
    assert "Nothing to be done" in done.stdout + done.stderr


def test_an_engine_edit_reruns_every_dem_job(finished):
    with edited(finished / "src/plugcal/dem/bond.py"):
        counts = job_counts(smk(finished, "-n").stdout)
    n_runs = sum(1 for p in (finished / "results").glob("*/runs/*") if p.is_dir())
    n_blocks = len(list((finished / "results/blocks").glob("seed*.npz")))
    assert counts["compile_kernels"] == 1
    assert counts["generate_block"] == n_blocks > 0
    assert counts["dem_puncture"] == n_runs > 16
    done = smk(finished, "-n")
    assert "Nothing to be done" in done.stdout + done.stderr
