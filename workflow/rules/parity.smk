# Our DEM at the paper's 39 published EDEM points (Tables 3, 5, 7), on the base specimen
# with the calibration's puncture protocol: how far our model answers as the paper's EDEM
# did (docs/edem-parity.md). Not part of the calibration; run it with `snakemake paper_points`.


localrules:
    collect_paper_points,
    render_paper_points,


rule collect_paper_points:
    input:
        runs=expand("results/paper_points/runs/{run}", run=runs_of("paper_points")),
        paper=PAPER_FILES,
    output:
        csv="results/paper_points/paper_points.csv",
        summary="results/paper_points/paper_points.json",
    log:
        "logs/collect_paper_points.log",
    params:
        code=code_of("collect_paper_points"),
        cfg=cfg_slice("screening"),
    message:
        "Paper points: our DEM beside the paper's 39 EDEM runs"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule render_paper_points:
    input:
        csv="results/paper_points/paper_points.csv",
        summary="results/paper_points/paper_points.json",
        paper=PAPER_FILES,
    output:
        "reports/paper_points.html",
    log:
        "logs/render_paper_points.log",
    params:
        code=code_of("render_paper_points"),
        cfg=cfg_slice("puncture"),
    message:
        "Report: reports/paper_points.html"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"
