# plugcal: DEM calibration of plug-seedling substrate-block bonding parameters
# (Bai et al. 2023) as a reproducible workflow.  Run:  make reproduce   (or)
#   snakemake --workflow-profile workflow/profiles/default --configfile config/config.yaml
from snakemake.utils import min_version

min_version("9.19")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/stages.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/parity.smk"


rule all:
    default_target: True
    input:
        "reports/calibration_report.html",
        "results/paper_replay/audit.csv",


rule screening:
    input:
        "results/screening/anova.json",


rule ascent:
    input:
        "results/ascent/best.json",


rule bbd:
    input:
        "results/bbd/model.json",
        "results/optimum/optimum.json",


rule verify:
    input:
        "results/verify/ttest.json",


rule paper_optimum:
    input:
        "results/paper_optimum/runs/001",


rule paper_points:
    input:
        "reports/paper_points.html",


rule report:
    input:
        "reports/calibration_report.html",


rule paper_replay:
    input:
        "results/paper_replay/audit.csv",
