"""The quick workflow in a temporary copy of the repository (tests/workflow/conftest.py
runs it once per test session, for test_workflow.py and test_rerun_triggers.py)."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def smk(workdir, *args, check=True):
    # the copy's src first, for the jobs too (common.smk puts it first for the Snakefile):
    # the code the rerun triggers hash is the code that runs
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(Path(workdir) / "src")]
                                                       + [p for p in [os.environ.get("PYTHONPATH")] if p])}
    done = subprocess.run(SNAKEMAKE + ["--configfile", "config/quick.yaml", "--cores", "2", *args],
                          cwd=workdir, capture_output=True, text=True, env=env)
    if check and done.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{done.stdout[-4000:]}\n{done.stderr[-4000:]}")
    return done


def copy_workflow(dest: Path, source: Path = REPO) -> Path:
    """What the workflow needs: the Snakefile, workflow/, config/ and the package's source,
    from the checkout or from an earlier copy (``source``), not its results."""
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy(source / "Snakefile", dest / "Snakefile")
    shutil.copytree(source / "workflow", dest / "workflow")
    shutil.copytree(source / "config", dest / "config")
    shutil.copytree(source / "src" / "plugcal", dest / "src" / "plugcal",
                    ignore=shutil.ignore_patterns("__pycache__"))
    return dest


def job_counts(dry_run_stdout: str) -> dict[str, int]:
    table = dry_run_stdout.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, flags=re.M)}
