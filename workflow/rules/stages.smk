# The statistical stages: designs, analyses, steepest ascent, Box-Behnken, optimum,
# verification. Each rule's entry point is plugcal.workflow_step.<rule> (scripts/step.py),
# which calls one function of plugcal.pipeline; params.code: the code it runs (common.smk).
# They take seconds, so on a cluster they run on the submitting node (no sbatch polling).


localrules:
    screening_design,
    analyze_screening,
    ascent_design,
    select_best_step,
    bbd_design,
    fit_bbd,
    optimise,
    verify_design,
    verify_ttest,


rule screening_design:
    input:
        # the paper's run order is read from its Table 3
        paper=PAPER_FILES if config["screening"]["run_order"] == "paper" else [],
    output:
        design="results/screening/design.csv",
    log:
        "logs/screening_design.log",
    params:
        code=code_of("screening_design"),
        cfg=cfg_slice("factors", "screening", "seed"),
    message:
        "Stage screening: 2^(6-2) design (Table 3)"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule analyze_screening:
    input:
        responses="results/screening/responses.csv",
    output:
        anova=report(
            "results/screening/anova.json", caption="../report/screening.rst", category="Screening"
        ),
        pareto=report("results/screening/pareto.png", caption="../report/screening.rst", category="Screening"),
    log:
        "logs/analyze_screening.log",
    params:
        code=code_of("analyze_screening"),
        cfg=cfg_slice("factors", "screening"),
    message:
        "Stage screening: main-effects ANOVA (Table 4)"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule ascent_design:
    input:
        anova="results/screening/anova.json",
    output:
        design="results/ascent/design.csv",
        path="results/ascent/path.json",
        points=expand("results/ascent/points/{run}.yaml", run=runs_of("ascent")),
    log:
        "logs/ascent_design.log",
    params:
        code=code_of("ascent_design"),
        cfg=cfg_slice("factors", "ascent", "target_force"),
    message:
        "Stage ascent: steepest-ascent path (Table 5)"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule select_best_step:
    input:
        path="results/ascent/path.json",
        responses="results/ascent/responses.csv",
    output:
        report("results/ascent/best.json", caption="../report/ascent.rst", category="Ascent"),
    log:
        "logs/select_best_step.log",
    params:
        code=code_of("select_best_step"),
        cfg=cfg_slice("ascent", "target_force"),
    message:
        "Stage ascent: best step and Box-Behnken levels (Table 6)"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule bbd_design:
    input:
        best="results/ascent/best.json",
    output:
        design="results/bbd/design.csv",
        points=expand("results/bbd/points/{run}.yaml", run=runs_of("bbd")),
    log:
        "logs/bbd_design.log",
    params:
        code=code_of("bbd_design"),
        # not bbd.specimen_analysis: the analysis does not change the runs
        cfg=cfg_slice("factors", "ascent", "seed", bbd=["center_points", "replicate_specimens"]),
    message:
        "Stage bbd: Box-Behnken design (Table 7)"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule fit_bbd:
    input:
        best="results/ascent/best.json",
        responses="results/bbd/responses.csv",
    output:
        model=report("results/bbd/model.json", caption="../report/bbd.rst", category="Box-Behnken"),
        # one surface per feature of targets.features other than the peak ({} by default)
        features="results/bbd/feature_models.json",
    log:
        "logs/fit_bbd.log",
    params:
        code=code_of("fit_bbd"),
        cfg=cfg_slice("screening", "targets", "seed", bbd=["specimen_analysis"]),
    message:
        "Stage bbd: quadratic fit and ANOVA (Table 8, Eq. 2)"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule optimise:
    input:
        model="results/bbd/model.json",
        # read only when targets.features lists more than the peak (multi-response)
        features="results/bbd/feature_models.json",
        measured=config["targets"]["measured_curves"],
    output:
        optimum=report("results/optimum/optimum.json", caption="../report/optimum.rst", category="Optimum"),
        contour=report("results/optimum/level_set.png", caption="../report/optimum.rst", category="Optimum"),
        uncertainty="results/optimum/uncertainty.json",
    log:
        "logs/optimise.log",
    params:
        code=code_of("optimise"),
        cfg=cfg_slice("optimise", "target_force", "seed", "targets", "puncture"),
    message:
        "Stage optimum: desirability optimisation to the target force"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule verify_design:
    input:
        optimum="results/optimum/optimum.json",
    output:
        design="results/verify/design.csv",
        points=expand("results/verify/points/{run}.yaml", run=runs_of("verify")),
    log:
        "logs/verify_design.log",
    params:
        code=code_of("verify_design"),
        cfg=cfg_slice("factors", "verify", "seed"),
    message:
        "Stage verify: triplicate at the optimum, new specimens"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"


rule verify_ttest:
    input:
        responses="results/verify/responses.csv",
        # read only when targets.features lists more than the peak (each feature's tests)
        measured=config["targets"]["measured_curves"],
    output:
        report("results/verify/ttest.json", caption="../report/verification.rst", category="Verification"),
    log:
        "logs/verify_ttest.log",
    params:
        code=code_of("verify_ttest"),
        cfg=cfg_slice("target_force", "verify", "screening", "targets", "puncture"),
    message:
        "Stage verify: one-sample t-test"
    conda:
        "../envs/plugcal.yaml"
    script:
        "../scripts/step.py"
