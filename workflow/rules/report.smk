# The paper replay and the self-contained calibration report.


localrules:
    paper_replay_audit,
    render_report,


rule paper_replay_audit:
    input:
        paper=PAPER_FILES,
    output:
        audit="results/paper_replay/audit.csv",
        replay="results/paper_replay/replay.json",
        html="results/paper_replay/replay.html",
    log:
        "logs/paper_replay.log",
    params:
        code=code_of("paper_replay_audit"),
    message:
        "Paper replay: recompute the published tables"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule render_report:
    input:
        screening_design="results/screening/design.csv",
        screening="results/screening/responses.csv",
        anova="results/screening/anova.json",
        pareto="results/screening/pareto.png",
        path="results/ascent/path.json",
        ascent="results/ascent/responses.csv",
        best="results/ascent/best.json",
        bbd="results/bbd/responses.csv",
        model="results/bbd/model.json",
        optimum="results/optimum/optimum.json",
        level_set="results/optimum/level_set.png",
        uncertainty="results/optimum/uncertainty.json",
        verify="results/verify/responses.csv",
        ttest="results/verify/ttest.json",
        replay="results/paper_replay/replay.json",
        audit="results/paper_replay/audit.csv",
        blocks=lambda wildcards: [
            f"results/blocks/seed{s}.json" for s in pipeline.specimen_seeds(config)
        ],
        runs=lambda wildcards: [
            f"results/{stage}/runs/{run}" for stage in STAGES for run in runs_of(stage)
        ],
        paper_optimum=f"results/{pipeline.PAPER_OPTIMUM_STAGE}/runs/001",
        # the provenance table reads each DEM job's benchmark beside its run
        benchmarks=lambda wildcards: [
            f"results/benchmarks/dem_puncture/{stage}/{run}.tsv" for stage in STAGES for run in runs_of(stage)
        ],
        paper=PAPER_FILES,
        # drawn beside the verification runs' curves (runs above), features marked
        measured=config["targets"]["measured_curves"],
        # the other published seed's verification, named in the verification section
        compare_with=lambda wildcards: pipeline.compare_with_ttest(config) or [],
    output:
        report("reports/calibration_report.html", caption="../report/workflow.rst", category="Report"),
    log:
        "logs/render_report.log",
    params:
        code=code_of("render_report"),
        cfg=lambda wildcards: canonical(dict(config)),
    message:
        "Report: reports/calibration_report.html"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"
