"""benchmarks/workflow_cost_model.py: the per-step cost fit against jobs of known cost."""

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import workflow_cost_model as model  # noqa: E402

A, B = 400e-6, 15e-9          # s per step, s per bond-step


def _job(root, stage, run, steps, bonds_curve, overhead=0.5):
    d = root / stage / "runs" / run
    d.mkdir(parents=True)
    pd.DataFrame({"bonds_intact": bonds_curve}).to_csv(d / "force_displacement.csv", index=False)
    kernel = steps * (A + B * np.mean(bonds_curve))
    (d / "result.json").write_text(json.dumps({
        "steps": steps, "kernel_seconds": kernel, "wall_seconds": kernel + overhead,
        "bonds_formed": int(bonds_curve[0])}))
    return kernel


def test_fit_recovers_the_costs_the_jobs_were_made_with(tmp_path, capsys):
    rng = np.random.default_rng(3)
    kernels = []
    for k in range(6):
        formed = int(rng.integers(10_000, 70_000))
        curve = np.linspace(formed, formed * rng.uniform(0.5, 1.0), 50).round()
        kernels.append(_job(tmp_path, "screening", f"{k + 1:03d}", int(rng.integers(60_000, 150_000)),
                            curve))
    jobs = model.jobs_of(tmp_path)
    a, b, r2 = model.fit(jobs)
    assert a == pytest.approx(A, rel=1e-9)
    assert b == pytest.approx(B, rel=1e-9)
    assert r2 == pytest.approx(1.0, abs=1e-12)
    # the speed-up of both parts at once: kernel time over what a 10-min target leaves
    model.main(["--results", str(tmp_path), "--target-min", "10", "--overhead-min", "1"])
    out = capsys.readouterr().out
    need = 2 * (10 - 1) - 6 * 0.5 / 60           # min of kernel time the target leaves
    assert f"{sum(kernels) / 60 / need:.2f}" in out


def test_a_directory_without_runs_is_a_one_line_error(tmp_path):
    with pytest.raises(SystemExit, match="no \\*/runs/\\*/result.json"):
        model.main(["--results", str(tmp_path), "--overhead-min", "1"])
