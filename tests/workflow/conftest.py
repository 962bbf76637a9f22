"""One quick workflow run per test session (~3-4 min on 2 cores), shared by the workflow
tests: test_workflow.py (the report, reruns by config) and test_rerun_triggers.py (reruns
by code)."""

import pytest
from quickrun import copy_workflow, smk


@pytest.fixture(scope="session")
def finished(tmp_path_factory):
    work = copy_workflow(tmp_path_factory.mktemp("wf"))
    smk(work, "--workflow-profile", "workflow/profiles/default")
    return work
