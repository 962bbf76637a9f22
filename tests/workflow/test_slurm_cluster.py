"""End-to-end test of the SLURM profile on a real single-node SLURM cluster on localhost.

The session fixture starts the cluster with tests/slurm/start_local_slurm.sh (installing
slurm-wlm and munge with apt on first use). That needs root: as another user the test is
skipped; as root (CI) a cluster that does not come up is a test failure, not a skip.

    .venv/bin/pytest -m slurm -v tests/workflow/test_slurm_cluster.py

The test runs the first two stages of the quick workflow (config/quick.yaml) under the
SLURM profile and compares them with the session's local run of the whole workflow
(tests/workflow/conftest.py); timings in docs/slurm.md (cluster start 0.4 s when
installed, the SLURM part about 5 minutes on 2 cores).
"""

from __future__ import annotations

import csv
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from quickrun import copy_workflow

REPO = Path(__file__).resolve().parents[2]
SLURM_TESTS = REPO / "tests" / "slurm"

# The jobs run `<this interpreter> -m snakemake`, so use the same one here (the venv's).
SNAKEMAKE = [sys.executable, "-m", "snakemake"]

# Only for tests: first status check 2 s after submission instead of the profile's 20 s
# (the plugin adds 10 s per check without news, so this mostly saves the first wait).
FAST_STATUS = ["--slurm-init-seconds-before-status-checks", "2"]


# --- parameters of the real-workflow test (test_quick_workflow_under_slurm) -------------
QUICK_CONFIG = "config/quick.yaml"
QUICK_CORES = "2"
QUICK_TIMEOUT = 3600  # seconds, per snakemake call
QUICK_RTOL = 1e-9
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


def slurm_jobs() -> dict[str, tuple[str, str]]:
    """Every job slurmctld still lists (finished ones stay for MinJobAge): its own job id
    (an array task's ``SLURM_JOB_ID``) -> (the id it was submitted as: the array's for a
    task, its own otherwise; its state)."""
    out = subprocess.run(
        ["squeue", "-h", "--states=all", "-o", "%A|%F|%T"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return {own: (submitted, state) for own, submitted, state in (line.split("|") for line in out.split())}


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


def submissions(snakemake_stderr: str) -> tuple[list[str], dict[str, int]]:
    """The sbatch submissions the plugin logged: the ids of the single jobs, and per job
    array its id and the number of Snakemake jobs in it."""
    single = re.findall(r"has been submitted with SLURM jobid (\d+)", snakemake_stderr)
    arrays = {job_id: len(members.split(",")) for members, job_id in re.findall(
        r"Submitted array job with Snakemake IDs ([\d,]+) and SLURM job ID (\d+)", snakemake_stderr)}
    return single, arrays


# --- tests ------------------------------------------------------------------------------
@pytest.mark.slow
def test_quick_workflow_under_slurm(local_slurm, finished, tmp_path):
    """The real workflow on config/quick.yaml under the SLURM profile: its first two stages
    (target ``ascent``: the base specimen, the kernels, the 16 screening and the 4 ascent
    runs, their collects and analyses) go through sbatch as the profile says and give the
    same tables as the session's local run of the whole workflow (``finished``,
    tests/workflow/conftest.py).

    Two DEM stages are what the per-stage job arrays and the dependency of one stage's runs
    on the other's need; the later stages run the same rules (generate_block, dem_puncture,
    collect_responses) on other points, so running them under SLURM too would add minutes
    and no rule.
    """
    # The copy is of the local run's own tree (its code and config, not its results), so
    # that edits to the checkout during the session cannot make the two runs differ.
    work = copy_workflow(tmp_path / "slurm", source=finished)
    args = [
        QUICK_TARGET,
        "--workflow-profile", "workflow/profiles/slurm",
        "--configfile", QUICK_CONFIG,
        "--cores", QUICK_CORES,
        "--directory", str(work),
        *FAST_STATUS,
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

    # What went through sbatch: the specimen as one job, each stage's DEM runs as one job
    # array (a task per run, each logged under the array's id), nothing else: the
    # bookkeeping rules are localrules and ran in this process.
    single, arrays = submissions(proc.stderr)
    assert len(single) == 1 and sorted(arrays.values()) == [4, 16], (single, arrays)
    logs = work / ".snakemake" / "slurm_logs"
    assert sorted(d.name for d in logs.iterdir()) == ["rule_dem_puncture", "rule_generate_block"]
    tasks = sorted(f.stem for f in (logs / "rule_dem_puncture").glob("*.log"))
    assert tasks == sorted(f"{a}_{t}" for a, n in arrays.items() for t in range(1, n + 1)), tasks
    # ... and slurmctld ran them to completion: every one it still lists is COMPLETED.
    # It lists a finished job for MinJobAge (300 s), so the earlier ones may be gone on a
    # slow machine; the ascent array's four tasks, the last to finish, are all there.
    jobs = slurm_jobs()
    ran = {own: (submitted, state) for own, (submitted, state) in jobs.items()
           if submitted in set(single) | set(arrays)}
    assert {state for _, state in ran.values()} == {"COMPLETED"}, ran
    last_array = next(a for a, n in arrays.items() if n == 4)
    assert sum(submitted == last_array for submitted, _ in ran.values()) == 4, ran

    slurm_csvs = sorted(p.relative_to(work) for p in work.glob(QUICK_RESULTS_GLOB))
    stages = {rel.parts[1] for rel in slurm_csvs}
    assert {"screening", "ascent"} <= stages and not stages & {"bbd", "optimum", "verify"}, stages
    for rel in slurm_csvs:
        assert_csv_close(work / rel, finished / rel, QUICK_RTOL, QUICK_IGNORE_COLUMNS)
