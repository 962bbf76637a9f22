# Thin adapter: all logic lives in plugcal.workflow_step / plugcal.pipeline.
from plugcal import workflow_step

workflow_step.step(snakemake)  # noqa: F821 (injected by Snakemake); runs workflow_step.<rule>
