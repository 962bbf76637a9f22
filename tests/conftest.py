"""Suite-wide test selection for ``make test-fast``, and the SLURM controller kept up.

``make test`` runs everything. ``make test-fast`` deselects the markers ``slow``,
``workflow`` and ``slurm`` (``pyproject.toml``) to keep the edit loop under two minutes on
the 2-core machine. The ``workflow`` and ``slurm`` tests carry their markers in their
modules; the DEM tests below are marked ``slow`` here, in one list, because each takes
several seconds of simulation (measured with ``pytest --durations``: 2–14 s each, 80 s
together on a loaded machine) while the engine's quicker tests of the same code stay in
the fast set. A node id without parameters marks every parametrisation.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

SLURM_SCRIPTS = Path(__file__).resolve().parent / "slurm"

SLOW = (
    # whole verification cases that run bonded chains and rotating pairs (10-14 s each)
    "tests/dem/test_dem_verification.py::test_verification_case[cantilever]",
    "tests/dem/test_dem_verification.py::test_verification_case[objectivity]",
    "tests/dem/test_dem_verification.py::test_verification_case[bond_normal_stress]",
    "tests/dem/test_dem_verification.py::test_verification_case[bond_pair]",
    # the bond kernel against its one-bond reference and on two threads (1-10 s each)
    "tests/dem/test_dem_bond_kernel.py::test_thread_count_changes_results_only_at_round_off",
    "tests/dem/test_dem_bond_kernel.py::test_kernel_matches_the_one_bond_reference",
    # whole puncture tests on the small block (2-8 s each)
    "tests/specimen/test_specimen_puncture.py::test_shared_network_and_contact_lifetime",
    "tests/specimen/test_specimen_puncture.py::test_cli_puncture_and_error_paths",
    "tests/specimen/test_specimen_puncture.py::test_auto_step_reruns_smaller_when_the_stability_monitor_stops_it",
    "tests/specimen/test_specimen_puncture.py::test_stiffer_or_stronger_bonds_raise_the_force",
    # compiles the packing kernel twice in fresh processes (10-14 s)
    "tests/dem/test_dem_kernel_cache.py::test_a_second_copy_loads_the_first_copys_kernels_and_an_edited_copy_compiles_its_own",
    # optimisation stages and multi-start searches run whole (4-14 s each)
    "tests/stats/test_multiresponse.py::test_peak_only_stage_is_todays_bit_for_bit",
    "tests/stats/test_multiresponse.py::test_conflicting_targets_compromise_by_importance",
    "tests/stats/test_multiresponse.py::test_two_targets_met_together_nearest_the_centre",
    "tests/stats/test_multiresponse.py::test_multi_response_stage",
    "tests/stats/test_stats_cli.py::test_rsm_cli_with_target",
)


def _is_slow(nodeid: str) -> bool:
    return any(nodeid == s or (("[" not in s) and nodeid.startswith(s + "[")) for s in SLOW)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _is_slow(item.nodeid):
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session", autouse=True)
def slurm_controller_if_installed():
    """Keep the local SLURM test cluster up for the session where slurm is installed.

    The SLURM executor plugin, installed with the project, asks slurmctld for its
    configuration (``scontrol show config``, timeout 10 s) whenever Snakemake starts, to
    word its help text. With slurm installed and no controller running that costs 9 s per
    ``snakemake`` call, and the suite makes many (dry runs of the start-up checks and
    the rerun triggers, the quick runs). With the cluster up the call answers at once; the
    SLURM test (tests/workflow/test_slurm_cluster.py) uses the same cluster. Nothing is
    installed here: on a machine without slurm, or not as root, this does nothing and the
    SLURM test installs and starts the cluster itself.
    """
    if os.geteuid() != 0 or not shutil.which("slurmctld"):
        yield
        return
    start = subprocess.run(["bash", str(SLURM_SCRIPTS / "start_local_slurm.sh")],
                           capture_output=True, text=True, timeout=300)
    # a cluster that does not come up is the SLURM test's failure to report, not every test's
    started_here = start.returncode == 0 and "already running" not in start.stdout
    yield
    if started_here:
        subprocess.run(["bash", str(SLURM_SCRIPTS / "stop_local_slurm.sh")],
                       capture_output=True, text=True, timeout=120)
