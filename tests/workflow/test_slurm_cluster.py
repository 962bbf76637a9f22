"""End-to-end tests of the SLURM profile on a real single-node SLURM cluster on localhost.

The session fixture starts the cluster with tests/slurm/start_local_slurm.sh (installing
slurm-wlm and munge with apt on first use). That needs root: as another user the tests are
skipped; as root (CI) a cluster that does not come up is a test failure, not a skip.

    .venv/bin/pytest -m slurm -v tests/workflow/test_slurm_cluster.py

Timings on the 2-core CI machine (docs/slurm.md): cluster install + start 5-12 s (0.4 s
when installed); toy test ~95 s including cluster start and stop; the real-workflow test
on config/quick.yaml, its first two stages under SLURM against the session's local run
(tests/workflow/conftest.py), a few minutes (marked slow).
"""

from __future__ import annotations

import csv
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
SLURM_TESTS = REPO / "tests" / "slurm"
TOY_SNAKEFILE = SLURM_TESTS / "toy" / "Snakefile"
SLURM_PROFILE = REPO / "workflow" / "profiles" / "slurm"
DEFAULT_PROFILE = REPO / "workflow" / "profiles" / "default"

# The jobs run `<this interpreter> -m snakemake`, so use the same one here (the venv's).
SNAKEMAKE = [sys.executable, "-m", "snakemake"]

# Only for tests: first status check 2 s after submission instead of the profile's 20 s
# (the plugin adds 10 s per check without news, so this mostly saves the first wait).
FAST_STATUS = ["--slurm-init-seconds-before-status-checks", "2"]

TOY_RUNS = {"screening": 6, "ascent": 3}  # design points per stage of the toy workflow
TOY_TIMEOUT = 300  # seconds, per snakemake call (a healthy run takes ~70 s)

# --- parameters of the real-workflow test (test_quick_workflow_under_slurm) -------------
QUICK_CONFIG = "config/quick.yaml"
QUICK_CORES = "2"
QUICK_TIMEOUT = 3600  # seconds, per snakemake call
QUICK_RTOL = 1e-9
# What a run needs: common.smk puts <workdir>/src on sys.path and tracks the kernel sources
# under src/plugcal/ as inputs of the DEM jobs, so src/ is copied too.
QUICK_COPY = ["Snakefile", "workflow", "config", "src"]
QUICK_RESULTS_GLOB = "results/**/*.csv"
QUICK_TARGET = "ascent"  # the Snakefile's target rule of the first two stages
# Columns that measure the run rather than the physics (wall-clock seconds): not compared.
QUICK_IGNORE_COLUMNS = re.compile(r"(^|_)wall(_s|_seconds)?$")

pytestmark = [pytest.mark.slurm, pytest.mark.workflow]


# --- fixtures ---------------------------------------------------------------------------
@pytest.fixture(scope="session")
def local_slurm():
    """A running local SLURM cluster; stopped again at the end if this fixture started it."""
    if os.geteuid() != 0:
        pytest.skip(
            "needs root: tests/slurm/start_local_slurm.sh installs slurm-wlm/munge and "
            "starts munged, slurmctld and slurmd"
        )
    start = subprocess.run(
        ["bash", str(SLURM_TESTS / "start_local_slurm.sh")],
        capture_output=True,
        text=True,
        timeout=900,  # a first install on a slow mirror
    )
    if start.returncode != 0:
        pytest.fail(
            "local SLURM cluster did not come up (start_local_slurm.sh exit "
            f"{start.returncode}):\n{start.stdout}\n{start.stderr}",
            pytrace=False,
        )
    started_here = "already running" not in start.stdout
    yield start.stdout
    if started_here:
        subprocess.run(
            ["bash", str(SLURM_TESTS / "stop_local_slurm.sh")],
            capture_output=True,
            text=True,
            timeout=120,
        )


# --- helpers ----------------------------------------------------------------------------
def run_snakemake(
    args: list[str], cwd: Path, timeout: int, extra_env: dict[str, str] | None = None
) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env.update(extra_env or {})
    # A test run inside a SLURM allocation would confuse the plugin (it warns and strips
    # the variables); keep the test environment clean.
    for key in list(env):
        if key.startswith(("SLURM_", "SBATCH_", "SRUN_")):
            del env[key]
    try:
        proc = subprocess.run(
            SNAKEMAKE + args,
            cwd=cwd,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired as exc:
        cancel_leftover_jobs()
        out = (exc.stdout or b"")[-5000:]
        err = (exc.stderr or b"")[-5000:]
        pytest.fail(f"snakemake timed out after {timeout}s: {args}\n{out!r}\n{err!r}")
    if proc.returncode != 0:
        cancel_leftover_jobs()
        pytest.fail(
            f"snakemake failed (exit {proc.returncode}): {args}\n"
            f"--- stdout ---\n{proc.stdout[-5000:]}\n--- stderr ---\n{proc.stderr[-10000:]}"
        )
    return proc


def cancel_leftover_jobs() -> None:
    ids = subprocess.run(
        ["squeue", "-h", "-o", "%i", "-t", "PENDING,RUNNING"],
        capture_output=True,
        text=True,
    ).stdout.split()
    if ids:
        subprocess.run(["scancel", *ids], capture_output=True)


def slurm_states(job_ids: set[str]) -> dict[str, str]:
    """State of each job as slurmctld reports it (finished jobs stay for MinJobAge)."""
    out = subprocess.run(
        ["squeue", "-h", "--states=all", "-o", "%i|%T", "-j", ",".join(sorted(job_ids))],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return dict(line.split("|", 1) for line in out.split())


def read_tsv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


def read_csv_rows(path: Path) -> list[list[str]]:
    with open(path, newline="") as fh:
        return list(csv.reader(fh))


def assert_csv_close(a: Path, b: Path, rtol: float, ignore: re.Pattern | None = None) -> None:
    """Same header and shape; numeric cells equal within rtol, other cells identical.

    Columns whose header matches `ignore` are skipped (timings)."""
    rows_a, rows_b = read_csv_rows(a), read_csv_rows(b)
    assert len(rows_a) == len(rows_b), f"{a}: {len(rows_a)} vs {len(rows_b)} rows"
    header = rows_a[0] if rows_a else []
    assert (rows_b[0] if rows_b else []) == header, f"{a}: headers differ"
    skip = {j for j, name in enumerate(header) if ignore is not None and ignore.search(name)}
    for i, (ra, rb) in enumerate(zip(rows_a, rows_b)):
        assert len(ra) == len(rb), f"{a} row {i}: {ra} vs {rb}"
        for j, (ca, cb) in enumerate(zip(ra, rb)):
            if j in skip:
                continue
            col = header[j] if j < len(header) else j
            try:
                fa, fb = float(ca), float(cb)
            except ValueError:
                assert ca == cb, f"{a} row {i} column {col}: {ca!r} vs {cb!r}"
                continue
            if math.isnan(fa) and math.isnan(fb):
                continue
            assert fa == fb or math.isclose(fa, fb, rel_tol=rtol, abs_tol=0.0), (
                f"{a} row {i} column {col}: {fa!r} vs {fb!r} (rtol {rtol})"
            )


def submissions(snakemake_stderr: str) -> list[str]:
    """SLURM job ids of the sbatch submissions the plugin logged."""
    return re.findall(r"has been submitted with SLURM jobid (\d+)", snakemake_stderr)


def profile_group_size(group: str) -> int:
    prof = yaml.safe_load((SLURM_PROFILE / "profile.yaml").read_text())
    return int(prof["group-components"][group])


# --- tests ------------------------------------------------------------------------------
def test_toy_workflow_under_slurm(local_slurm, tmp_path):
    """Toy two-stage DEM sweep through the SLURM profile: real sbatch jobs, grouped per
    stage, and the same results as a local run."""
    local_dir, slurm_dir = tmp_path / "local", tmp_path / "slurm"
    local_dir.mkdir()
    slurm_dir.mkdir()
    common = ["-s", str(TOY_SNAKEFILE), "--cores", "2", "--config"]
    common += [f"n_{stage}={n}" for stage, n in TOY_RUNS.items()]

    run_snakemake(
        common + ["--workflow-profile", str(DEFAULT_PROFILE), "--directory", str(local_dir)],
        cwd=local_dir,
        timeout=TOY_TIMEOUT,
    )
    proc = run_snakemake(
        common
        + ["--workflow-profile", str(SLURM_PROFILE), "--directory", str(slurm_dir)]
        + FAST_STATUS,
        cwd=slurm_dir,
        timeout=TOY_TIMEOUT,
    )

    group_size = profile_group_size("dem_{stage}")
    dem_ids, collect_ids = set(), set()
    for stage, n_runs in TOY_RUNS.items():
        res = Path("results") / stage
        # Same results as the local run (bit for bit: same code, same inputs).
        assert_csv_close(slurm_dir / res / "responses.csv", local_dir / res / "responses.csv", 0.0)

        # The local run really was local ...
        local_exec = read_tsv(local_dir / res / "execution.tsv")
        assert {r["slurm_job_id"] for r in local_exec} == {"local"}
        # ... and the SLURM run really went through sbatch.
        slurm_exec = read_tsv(slurm_dir / res / "execution.tsv")
        assert len(slurm_exec) == n_runs + 1
        assert all(r["slurm_job_id"].isdigit() for r in slurm_exec), slurm_exec

        # Grouping: a stage's DEM runs share sbatch jobs, group_size runs per job.
        stage_dem = {r["slurm_job_id"] for r in slurm_exec if r["job"].startswith("dem_puncture/")}
        assert len(stage_dem) == math.ceil(n_runs / group_size) < n_runs or n_runs == 1, stage_dem
        assert not stage_dem & dem_ids, "a DEM group spans two stages"
        dem_ids |= stage_dem
        collect_ids |= {r["slurm_job_id"] for r in slurm_exec if r["job"] == "collect_responses"}

        # `design` is a localrule: it ran in the main snakemake process, not in SLURM.
        design_log = (slurm_dir / "logs" / "design" / f"{stage}.log").read_text()
        assert "slurm_job_id=local" in design_log, design_log

    # Every sbatch submission is accounted for: DEM groups + one collect per stage.
    submitted = submissions(proc.stderr)
    all_ids = dem_ids | collect_ids
    assert sorted(submitted) == sorted(all_ids), (submitted, all_ids)
    assert len(dem_ids) < sum(TOY_RUNS.values())

    # ... and slurmctld itself ran them to completion.
    states = slurm_states(all_ids)
    assert states == {i: "COMPLETED" for i in all_ids}, states


@pytest.mark.slow
def test_quick_workflow_under_slurm(local_slurm, finished, tmp_path):
    """The real workflow on config/quick.yaml under the SLURM profile: its first two stages
    (target ``ascent``: the base specimen, the kernels, the 16 screening and the ascent runs,
    their collects and analyses) give the same tables as the session's local run of the
    whole workflow (``finished``, tests/workflow/conftest.py).

    Two DEM stages are what the profile's per-stage groups and the cross-stage dependency
    need; the later stages run the same rules (generate_block, dem_puncture,
    collect_responses) on other points, so running them under SLURM too would add minutes
    and no rule.
    """
    # The copy is of the local run's own tree (its code and config, not its results), so
    # that edits to the checkout during the session cannot make the two runs differ.
    work = tmp_path / "slurm"
    work.mkdir()
    for name in QUICK_COPY:
        src = finished / name
        if src.is_dir():
            shutil.copytree(src, work / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        else:
            shutil.copy2(src, work / name)
    args = [
        QUICK_TARGET,  # first: --group-components takes every word after it
        "--workflow-profile", "workflow/profiles/slurm",
        "--configfile", QUICK_CONFIG,
        "--cores", QUICK_CORES,
        "--directory", str(work),
        # one sbatch per stage instead of one per 8 runs: fewer status-poll waits
        *FAST_STATUS, "--group-components", "dem_{stage}=20",
    ]
    # The job scripts import plugcal from the venv, an editable install of the checkout:
    # point them at the copy instead. The numba cache is the session's (kernels are filed by
    # their path inside the package, so the copy finds those the local run compiled).
    env = {
        "PYTHONPATH": os.pathsep.join(
            [str(work / "src")] + ([os.environ["PYTHONPATH"]] if "PYTHONPATH" in os.environ else [])
        ),
    }
    proc = run_snakemake(args, cwd=work, timeout=QUICK_TIMEOUT, extra_env=env)

    assert submissions(proc.stderr), "no sbatch submission in the SLURM run"
    slurm_csvs = sorted(p.relative_to(work) for p in work.glob(QUICK_RESULTS_GLOB))
    stages = {rel.parts[1] for rel in slurm_csvs}
    assert {"screening", "ascent"} <= stages and not stages & {"bbd", "optimum", "verify"}, stages
    for rel in slurm_csvs:
        assert_csv_close(work / rel, finished / rel, QUICK_RTOL, QUICK_IGNORE_COLUMNS)
