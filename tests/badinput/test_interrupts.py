"""SIGINT and SIGTERM end a run cleanly; a SIGKILLed run's temporary is removed by the next
(issue 20, item 3).

Each test starts a long run (``plugcal puncture`` of a 30-particle block at a crawling
cone speed, or ``plugcal dem run`` of six particles) and signals it once its temporary
output directory exists (the run is then inside its compiled chunks). No assertion is on
time: the loops only wait for the process to get there.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

SCENE = {
    "dt": 1.0e-5, "duration": 1.0, "gravity": [0, 0, -9.81],
    "materials": {"block": {"density": 395, "youngs": 1.25e6, "poisson": 0.43},
                  "steel": {"density": 7850, "youngs": 7.0e10, "poisson": 0.35}},
    "interactions": [
        {"pair": ["block", "block"], "restitution": 0.2, "static_friction": 0.65},
        {"pair": ["block", "steel"], "restitution": 0.21, "static_friction": 0.44}],
    "particles": {"material": "block",
                  "list": [{"x": 0.003 * k, "y": 0, "z": 0.002, "r": 0.001} for k in range(6)]},
    "walls": [{"type": "plane", "name": "floor", "material": "steel",
               "point": [0, 0, 0], "normal": [0, 0, 1]}],
    "output": {"interval": 1.0e-3},
}


def _scene(path: Path, duration: float) -> Path:
    path.write_text(yaml.safe_dump({**SCENE, "duration": duration}))
    return path


def _temporaries(directory: Path):
    return sorted(p.name for p in directory.iterdir() if p.name.startswith(".out.") and p.name.endswith(".tmp"))


TINY = {"block": {"top_side": 0.008, "bottom_side": 0.006, "height": 0.006, "target_particles": 40,
                  "max_settle_time": 1.0},
        "puncture": {"speed": 1.0e-5, "dt": 1.0e-5, "depth_fraction": 0.3, "trigger_force": 0.05,
                     "max_overlap_fraction": 5.0,
                     "cone": {"included_angle": 60.0, "base_diameter": 0.004, "shank_height": 0.004}}}
PARAMS = {"contact_radius": 1.5e-3, "normal_stiffness": 4.5e6, "tangential_stiffness": 4.5e6,
          "critical_normal_stress": 2600.0, "critical_tangential_stress": 2600.0, "bond_radius": 1.5e-3}


@pytest.fixture(scope="module")
def tiny_block(tmp_path_factory):
    """A 30-particle block and a config whose cone crawls (the stroke takes hours)."""
    d = tmp_path_factory.mktemp("tiny")
    (d / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    (d / "params.yaml").write_text(yaml.safe_dump(PARAMS))
    subprocess.run([sys.executable, "-m", "plugcal", "block", "--config", str(d / "tiny.yaml"), "--seed", "1",
                    "--out", str(d / "tiny.npz")], check=True, capture_output=True)
    return d


def _start_and_wait(tmp_path, argv=None):
    """A long run, returned once its temporary output directory exists."""
    if argv is None:
        argv = ["dem", "run", str(_scene(tmp_path / "long.yaml", 1000.0))]
    proc = subprocess.Popen([sys.executable, "-m", "plugcal", *argv, "--out", "out"],
                            cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    while not _temporaries(tmp_path):
        if proc.poll() is not None:
            pytest.fail(f"the run ended before it started: {proc.stderr.read()}")
        time.sleep(0.2)
    time.sleep(1.0)                  # into the compiled chunks (not an assertion)
    return proc


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_ends_run_with_one_line_and_no_litter(tmp_path, sig, tiny_block):
    proc = _start_and_wait(tmp_path, ["puncture", "--block", str(tiny_block / "tiny.npz"),
                                      "--params", str(tiny_block / "params.yaml"),
                                      "--config", str(tiny_block / "tiny.yaml")])
    proc.send_signal(sig)
    err = proc.communicate()[1]
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "SystemError" not in err
    assert err.strip().splitlines()[-1] == "plugcal: interrupted"
    assert not (tmp_path / "out").exists()
    assert _temporaries(tmp_path) == []


def test_killed_runs_temporary_is_removed_by_the_next_run(tmp_path):
    proc = _start_and_wait(tmp_path)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()
    left = _temporaries(tmp_path)
    assert len(left) == 1                         # SIGKILL cannot be caught: litter
    scene = _scene(tmp_path / "short.yaml", 2.0e-3)
    done = subprocess.run([sys.executable, "-m", "plugcal", "dem", "run", str(scene), "--out", "out"],
                          cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert _temporaries(tmp_path) == []
    assert (tmp_path / "out" / "summary.json").is_file()


def test_workflow_job_interrupt_is_one_line_in_its_log(tmp_path):
    # a DEM job stopped by Snakemake (SIGTERM): exit 130, its log ends 'plugcal: interrupted'
    from types import SimpleNamespace

    from plugcal.workflow_step import logged

    log = tmp_path / "job.log"
    with pytest.raises(SystemExit) as stop:
        with logged(SimpleNamespace(log=[str(log)])):
            signal.raise_signal(signal.SIGTERM)
    assert stop.value.code == 130
    assert log.read_text().strip().splitlines()[-1] == "plugcal: interrupted"
    assert "Traceback" not in log.read_text()
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL      # the handler is restored
