# Shared set-up: config validation, run lists, config slices for params, code tracking.
import json
import os
import sys

sys.path.insert(0, os.path.join(workflow.basedir, "src"))

from snakemake.utils import validate

from plugcal import pipeline
from plugcal.config import check_workflow_config
from plugcal.dem import settings as dem_settings
from plugcal.errors import PlugcalError
from plugcal.paper_data import TABLE1_FILE, default_paper_dir
from plugcal.workflow_code import rule_code


def _startup_check():
    """Schema, finiteness and design-range checks of the merged config, before any job:
    one line naming the file, line and key, never Snakemake's dump of the schema."""
    user = [str(f) for f in workflow.overwrite_configfiles or []]
    files = [str(f) for f in workflow.configfiles if str(f) not in user] + user
    try:
        check_workflow_config(config, files=files, user_files=user)
    except PlugcalError as exc:
        print(f"plugcal: error: {exc}", file=sys.stderr)
        sys.exit(2)


_startup_check()
# the defaults of the schema (the check above has passed: this cannot fail)
validate(config, "../schemas/config.schema.yaml", set_default=True)

STAGES = ["screening", "ascent", "bbd", "verify"]
# the warm-up marker: engine sources and code-generation variant (settings.cache_dir)
KERNEL_HASH = dem_settings.cache_dir().name
# Python modules imported by scripts are invisible to Snakemake's code tracking: the
# engine and puncture sources are declared as inputs of the DEM jobs instead.
# Only the sources that change what a DEM job computes (not its CLI, docs or tests).
PACKAGE_DIR = os.path.dirname(pipeline.__file__)
KERNEL_SOURCES = [
    os.path.join(PACKAGE_DIR, f)
    for f in (
        "dem/bond.py",
        "dem/contact/__init__.py",
        "dem/contact/normal_hertz.py",
        "dem/contact/rolling_cdt.py",
        "dem/contact/tangential_history.py",
        "dem/engine.py",
        "dem/model.py",
        "dem/neighbours.py",
        "dem/properties.py",
        "dem/settings.py",
        "dem/simulation.py",
        "dem/walls.py",
        "specimen/block.py",
        "specimen/features.py",
        "specimen/packing.py",
        "specimen/puncture.py",
        "specimen/setup.py",
    )
]
# the screening design depends on the config alone: each DEM job gets its row as params
SCREENING = pipeline.screening_table(config)
# the paper's transcribed tables, where the code reads them (plugcal.paper_data)
PAPER_FILES = sorted(str(p) for p in default_paper_dir().iterdir() if p.suffix in (".csv", ".yaml"))
# Table 1 and the block model's counts: read by every DEM job (specimen.block at import,
# dem.material_config), so a declared input of each
TABLE1 = str(default_paper_dir() / TABLE1_FILE)


def code_of(rule):
    """The plugcal code a statistics or report rule runs (its entry point
    plugcal.workflow_step.<rule>, traced by plugcal.workflow_code), one hash per module.

    A params value, not input files: Snakemake compares params by content, so only an edit
    of the code the rule reaches reruns it (not a touch, a checkout or a branch switch that
    leaves the text as it was, and restoring the text restores the value); the value names
    the module that changed (`snakemake -n --list-changes params`); and a function's own
    code counts, not its whole module, so an edit to pipeline.fit_bbd_stage reruns fit_bbd
    and not the screening analysis. The DEM jobs keep KERNEL_SOURCES as inputs: the code
    they reach is the engine, the specimen and the base modules (errors, io, paper_data;
    tests/workflow/test_rerun_triggers.py), so an edit to the statistics or the report
    never reruns one."""
    return rule_code("plugcal.workflow_step:step", f"plugcal.workflow_step:{rule}")


wildcard_constraints:
    stage="screening|ascent|bbd|verify|paper_optimum|paper_points",
    run=r"\d{3}",
    seed=r"\d+",


def runs_of(stage):
    return pipeline.run_ids(pipeline.n_runs(config, stage))


def point_file_of(wildcards):
    """Later stages' design points come from upstream results, one file per run."""
    if wildcards.stage in ("screening", pipeline.PAPER_OPTIMUM_STAGE, pipeline.PAPER_POINTS_STAGE):
        return []
    return f"results/{wildcards.stage}/points/{wildcards.run}.yaml"


def point_params_of(wildcards):
    """Screening points, the paper's optimum and its published points as plain params
    (None for the file-based stages)."""
    if wildcards.stage == pipeline.PAPER_OPTIMUM_STAGE:
        return canonical(pipeline.paper_optimum_point(config))
    if wildcards.stage == pipeline.PAPER_POINTS_STAGE:
        return canonical(pipeline.paper_point(config, int(wildcards.run)))
    if wildcards.stage != "screening":
        return None
    return canonical(pipeline.point_of(SCREENING, config, int(wildcards.run)))


def dem_priority(wildcards):
    return pipeline.dem_job_priority(
        config, wildcards.stage, int(wildcards.run), point_params_of(wildcards)
    )


def block_priority(wildcards):
    return pipeline.block_job_priority(config, int(wildcards.seed))


def block_of(wildcards):
    seed = pipeline.block_seed(config, wildcards.stage, int(wildcards.run))
    return f"results/blocks/seed{seed}.npz"


def canonical(value):
    """Plain, key-sorted copy: Snakemake compares params by repr(), so the order of keys
    in a config file must not look like a change."""
    return json.loads(json.dumps(value, sort_keys=True))


def dem_slice():
    """The config keys a DEM job depends on (params: a change reruns the DEM jobs)."""
    return cfg_slice("materials", "interactions", "puncture")


def block_slice():
    return cfg_slice("materials", "interactions", "block")


def cfg_slice(*keys, **subkeys):
    """Only the config keys a rule reads, so an edit elsewhere does not rerun it. Whole
    sections by name, or some keys of a section (``bbd=["center_points"]``)."""
    out = {k: config[k] for k in keys}
    out.update({k: {s: config[k][s] for s in sub} for k, sub in subkeys.items()})
    return canonical(out)
